"""scripts/segmentation_eval.py: the counts on constructed labels, and a run on the bundled OSD scenes."""
import importlib.util
import os
import shutil

import numpy as np
import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
spec = importlib.util.spec_from_file_location("segmentation_eval", os.path.join(ROOT, "scripts", "segmentation_eval.py"))
seg = importlib.util.module_from_spec(spec)
spec.loader.exec_module(seg)


def test_counts_on_constructed_labels():
    # Truth: objects 20..24 of 100 points each, then 100 table points (label 1).
    truth = np.repeat([20, 21, 22, 23, 24, 1], 100)
    pred = np.zeros_like(truth)
    pred[0:100] = 2                 # 20: matched (IoU 1)
    pred[100:300] = 3               # 21 and 22: one predicted object holds both (and 10 table points):
    pred[500:510] = 3               # IoU 100 / 210 each, merged, merged
    pred[300:340] = 4               # 23: 40 + 40 points in two objects: split
    pred[340:380] = 5
    pred[400:430] = 6               # 24: 30 of its points only: missed
    pred[510:600] = 1               # the table predicted as table
    c = seg.score_scene(truth, pred, 0.5, 20)
    assert c == {"objects": 5, "matched": 1, "merged": 2, "split": 1, "missed": 1, "predicted": 5}
    # The same, organized (H x W), with the IoU bar lowered below 0.476: 21 and 22 match.
    c = seg.score_scene(truth.reshape(6, 100), pred.reshape(6, 100), 0.45, 20)
    assert c["matched"] == 3 and c["merged"] == 0


def test_an_object_predicted_with_table_points_still_matches_above_the_bar():
    truth = np.repeat([20, 1], 100)
    pred = np.zeros_like(truth)
    pred[0:100] = 2
    pred[100:160] = 2  # 60 table points too: IoU 100 / 160 = 0.625
    assert seg.score_scene(truth, pred, 0.5, 20)["matched"] == 1
    assert seg.score_scene(truth, pred, 0.7, 20)["matched"] == 0


def test_run_on_the_bundled_osd_scenes(tmp_path, capsys, monkeypatch):
    real = os.path.join(ROOT, "data", "samples", "real")
    for name in sorted(os.listdir(real)):
        if name.startswith("osd_learn"):
            shutil.copy(os.path.join(real, name), tmp_path / name)
    (tmp_path / "broken.pcd").write_bytes(b"# not a PCD\n")
    out = tmp_path / "eval.json"
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--json", str(out), "--per-scene"])
    assert seg.main() == 1  # the broken file is named and counted as a failure; the others still count
    err = capsys.readouterr().err
    assert "broken.pcd" in err
    import json
    d = json.load(open(out))
    assert len(d["scenes"]) == len([n for n in os.listdir(real) if n.startswith("osd_learn")])
    t = d["total"]
    assert t["objects"] == t["matched"] + t["merged"] + t["split"] + t["missed"] > 0
    assert d["recall"] == pytest.approx(t["matched"] / t["objects"])
    # A setting reaches the method: no cluster has a million points, so nothing matches.
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--json", str(out),
                                     "--set", "cluster.min_points=1000000"])
    seg.main()
    assert json.load(open(out))["total"]["matched"] == 0
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--set", "cluster.nope=1"])
    assert seg.main() == 2


def lccp_available():
    import geograsp
    s = geograsp.Settings()
    s.set("cluster.method", "lccp")
    cloud = geograsp.read_cloud(os.path.join(ROOT, "data", "samples", "real", "osd_learn0.pcd"))
    try:
        geograsp.compute_grasps(cloud, settings=s)
        return True
    except geograsp.Error as e:
        assert "not in this build" in str(e)
        return False


def test_methods_side_by_side_on_the_bundled_osd_scenes(tmp_path, capsys, monkeypatch):
    real = os.path.join(ROOT, "data", "samples", "real")
    for name in sorted(os.listdir(real)):
        if name.startswith("osd_learn"):
            shutil.copy(os.path.join(real, name), tmp_path / name)
    methods = ["euclidean", "convex"] + (["lccp"] if lccp_available() else [])
    out = tmp_path / "eval.json"
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--methods", ",".join(methods),
                                     "--json", str(out)])
    assert seg.main() == 0
    printed = capsys.readouterr().out
    import json
    d = json.load(open(out))
    assert sorted(d["methods"]) == sorted(methods)
    for m in methods:
        block = d["methods"][m]
        assert len(block["scenes"]) == len([n for n in os.listdir(real) if n.startswith("osd_learn")])
        t = block["total"]
        assert t["objects"] == t["matched"] + t["merged"] + t["split"] + t["missed"] > 0
        assert block["clusters_ms_per_scene"] > 0
        assert any(line.startswith(m + " ") for line in printed.splitlines())
    # The same labelled objects for every method; convex splits what Euclidean clusters merge
    # (osd_learn20's stacked boxes, osd_learn33's touching objects).
    assert len({d["methods"][m]["total"]["objects"] for m in methods}) == 1
    assert d["methods"]["convex"]["total"]["matched"] > d["methods"]["euclidean"]["total"]["matched"]
    if "lccp" in methods:
        assert d["methods"]["lccp"]["total"]["matched"] > d["methods"]["euclidean"]["total"]["matched"]


def test_a_configuration_file_reaches_the_method(tmp_path, capsys, monkeypatch):
    real = os.path.join(ROOT, "data", "samples", "real")
    for name in ("osd_learn20.pcd", "osd_learn40.pcd"):
        shutil.copy(os.path.join(real, name), tmp_path / name)
    import json
    out = tmp_path / "eval.json"
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--json", str(out)])
    assert seg.main() == 0
    default = json.load(open(out))["total"]
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--json", str(out),
                                     "-c", os.path.join(ROOT, "config", "paper.json")])
    assert seg.main() == 0
    paper = json.load(open(out))["total"]
    # osd_learn20's stacked boxes and osd_learn40's flat things: all found by the default, not by the
    # paper's segmentation (config/paper.json).
    assert default["matched"] == default["objects"] == paper["objects"]
    assert paper["matched"] < default["matched"]
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "-c", str(tmp_path / "none.json")])
    assert seg.main() == 2
    assert "none.json" in capsys.readouterr().err


def test_object_points_counts_only_objects_of_that_size():
    # 20: 100 points, in an object that also holds half of 21 (IoU 0.4: merged); 21: 300 points, the
    # other half alone in an object (IoU 0.5: matched).
    truth = np.repeat([20, 21, 1], [100, 300, 100])
    pred = np.zeros_like(truth)
    pred[0:250] = 2
    pred[250:400] = 3
    assert seg.score_scene(truth, pred, 0.5, 20) == {"objects": 2, "matched": 1, "merged": 1, "split": 0,
                                                     "missed": 0, "predicted": 2}
    # Only 20 counts at 50-150 points (21, not counted, still makes it a merge); only 21 at 200-350.
    c = seg.score_scene(truth, pred, 0.5, 20, (50, 150))
    assert c["objects"] == 1 and c["matched"] == 0 and c["merged"] == 1
    c = seg.score_scene(truth, pred, 0.5, 20, (200, 350))
    assert c["objects"] == 1 and c["matched"] == 1 and c["merged"] == 0
    assert seg.score_scene(truth, pred, 0.5, 20, (1000, 2000))["objects"] == 0


def test_every_reads_organized_clouds_at_a_lower_resolution(tmp_path, capsys, monkeypatch):
    real = os.path.join(ROOT, "data", "samples", "real")
    shutil.copy(os.path.join(real, "osd_learn27_quarter.pcd"), tmp_path / "q.pcd")
    shutil.copy(os.path.join(real, "milk.pcd"), tmp_path / "milk.pcd")  # unorganized, unlabelled: skipped
    import json
    out = tmp_path / "eval.json"
    counts = {}
    for n in (1, 2):
        monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--every", str(n), "--json", str(out),
                                         "--object-points", "100-100000"])
        assert seg.main() == 0
        d = json.load(open(out))
        assert d["every"] == n and d["object_points"] == [100, 100000]
        counts[n] = d["total"]
    # At 160 x 120 the two labelled objects of 100 points or more (1440 and 245) are both found; at 80 x 60
    # the smaller keeps about 60 points, below the range, and the larger about 360.
    assert counts[1]["objects"] == 2 and counts[1]["matched"] == 2
    assert counts[2]["objects"] == 1
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--every", "0"])
    assert seg.main() == 2
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--object-points", "a-b"])
    assert seg.main() == 2


def test_folds_choose_on_the_other_folds_and_measure_on_the_held_out_one(tmp_path, capsys, monkeypatch):
    import json
    real = os.path.join(ROOT, "data", "samples", "real")
    for name in ("osd_learn0.pcd", "osd_learn20.pcd", "osd_learn27_quarter.pcd", "osd_learn28.pcd"):
        shutil.copy(os.path.join(real, name), tmp_path / name)
    out = tmp_path / "folds.json"
    # A useless candidate (a 15 cm table band: the objects' lower parts become table) beside the default.
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--folds", "2", "--grid",
                                     "table.distance_threshold_m=0.15,0.006", "--json", str(out)])
    assert seg.main() == 0
    d = json.load(open(out))
    assert len(d["folds"]) == 2
    for f in d["folds"]:
        assert f["chosen"] == {"table.distance_threshold_m": "0.006"}  # chosen on the other fold's scenes
        assert f["held_out"] == f["configured_held_out"]
        assert len(f["scenes"]) == 2
    assert d["folds"][0]["scenes"] == ["osd_learn0.pcd", "osd_learn27_quarter.pcd"]  # scene i to fold i mod 2
    assert d["held_out"] == d["configured"]
    assert d["held_out"][1] == sum(f["held_out"][1] for f in d["folds"])
    assert "cross-validated (2 folds, 2 combinations, 4 scenes)" in capsys.readouterr().out
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--folds", "1"])
    assert seg.main() == 2
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--folds", "2", "--grid", "nokey"])
    assert seg.main() == 2


def test_group_by_counts_the_matched_objects_by_a_field_of_the_truth_files(tmp_path, capsys, monkeypatch):
    import json
    piles = os.path.join(ROOT, "data", "samples", "piles")
    shutil.copy(os.path.join(piles, "piles_000.pcd"), tmp_path / "piles_000.pcd")
    truth = json.load(open(os.path.join(piles, "piles_000.truth.json")))
    flat = {"lid", "notebook", "tray", "card_box"}
    for o in truth["objects"]:
        if o["name"] in flat:
            o["group"] = "flat"
    json.dump(truth, open(tmp_path / "piles_000.truth.json", "w"))
    out = tmp_path / "eval.json"
    monkeypatch.setattr("sys.argv", ["segmentation_eval.py", str(tmp_path), "--object-min-label", "2",
                                     "--methods", "convex", "--group-by", "group", "--json", str(out)])
    assert seg.main() == 0
    assert "by group:" in capsys.readouterr().out
    d = json.load(open(out))["methods"]["convex"]
    groups = d["groups"]
    assert set(groups) == {"flat", "(none)"}
    flats = sum(1 for o in truth["objects"] if o["name"] in flat)
    assert groups["flat"]["objects"] == flats
    assert sum(g["objects"] for g in groups.values()) == d["total"]["objects"]
    assert sum(g["matched"] for g in groups.values()) == d["total"]["matched"]
    assert 0 < groups["flat"]["matched"] <= flats
