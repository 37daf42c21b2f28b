"""scripts/clearing_trials.py on one bundled clutter scene: the attempts it logs add up to its totals."""
import json
import os
import shutil
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("GEOGRASP_CLI", os.path.join(ROOT, "build", "bin", "geograsp-cli"))
BUILD = os.path.dirname(os.path.dirname(CLI))
SCRIPT = os.path.join(ROOT, "scripts", "clearing_trials.py")
SCENE = "clutter_019"  # 3 objects: one attempt fails, two succeed, then nothing is left to try


def run(folder, out, meshes):
    return subprocess.run([sys.executable, SCRIPT, folder, "--build", BUILD, "--meshes", meshes, "--json", out],
                          capture_output=True, text=True)


def test_the_attempt_log_adds_up_to_the_totals(tmp_path):
    clutter = tmp_path / "clutter"
    clutter.mkdir()
    for ext in (".pcd", ".truth.json"):
        shutil.copy(os.path.join(ROOT, "data", "samples", "clutter", SCENE + ext), clutter)
    meshes = os.path.join(ROOT, "data", "samples", "meshes")
    os.symlink(meshes, tmp_path / "meshes")  # the truth file names its meshes as ../meshes
    r = run(str(clutter), str(tmp_path / "t.json"), meshes)
    assert r.returncode == 0, r.stderr
    doc = json.loads((tmp_path / "t.json").read_text())
    (scene,) = doc["scenes"]
    log = scene["attempt_log"]
    assert scene["scene"] == SCENE and scene["objects"] == 3
    assert len(log) == scene["attempts"] > 0
    assert sum(a["success"] for a in log) == scene["successes"] == scene["removed"]
    for a in log:
        assert a["success"] == (not a["failed"] and a["collision"] is None)
        assert isinstance(a["name"], str) and a["step"] >= 0
    # steps count the successes before each attempt
    assert [a["step"] for a in log] == [sum(b["success"] for b in log[:i]) for i in range(len(log))]
    failed = scene["attempts"] - scene["successes"]
    assert sum(doc["totals"]["failed_attempts_by_name"].values()) == failed
    if scene["removed"] == scene["objects"]:
        assert scene["stopped"] == "cleared"
    else:
        assert scene["stopped"].startswith(("no object left to try", "3 failures in a row"))
    assert "clearance rate %.3f" % doc["totals"]["clearance_rate"] in r.stdout


def test_a_scene_whose_truth_cannot_be_scored_is_named(tmp_path):
    clutter = tmp_path / "clutter"
    clutter.mkdir()
    for ext in (".pcd", ".truth.json"):
        shutil.copy(os.path.join(ROOT, "data", "samples", "clutter", "clutter_000" + ext), clutter)
    # no ../meshes beside it: its mustard bottle's mesh cannot be read
    r = run(str(clutter), str(tmp_path / "t.json"), os.path.join(ROOT, "data", "samples", "meshes"))
    assert r.returncode != 0
    assert "clutter_000.pcd: no truth verdict" in r.stderr and "cannot open the mesh" in r.stderr
    assert not (tmp_path / "t.json").exists()
