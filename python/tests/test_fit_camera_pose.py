"""scripts/fit_camera_pose.py: a known camera pose recovered from a cloud that keeps its image order."""
import importlib.util
import json
import os

import numpy as np
import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
spec = importlib.util.spec_from_file_location("fit_camera_pose", os.path.join(ROOT, "scripts", "fit_camera_pose.py"))
fit = importlib.util.module_from_spec(spec)
spec.loader.exec_module(fit)

# A camera 0.4 m behind and 0.5 m above a z-up frame's origin, looking along +x and down at 45 degrees
# (camera x right = -y, y down, z forward).
c, s = np.cos(np.radians(45)), np.sin(np.radians(45))
T_TRUE = np.array([[0.0, -s, c, -0.40],
                   [-1.0, 0.0, 0.0, 0.05],
                   [0.0, -c, -s, 0.50],
                   [0.0, 0.0, 0.0, 1.0]])


def write_pcd(path, points):
    with open(path, "w") as f:
        f.write("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                f"WIDTH {len(points)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(points)}\nDATA ascii\n")
        np.savetxt(f, points.astype(np.float32), fmt="%.8g")


def robot_frame_cloud(tmp_path):
    """The bundled osd_learn27_quarter (160 x 120, camera frame) without its empty pixels, in image order,
    moved into the z-up frame by T_TRUE: what a robot's pipeline records."""
    import geograsp
    cloud = geograsp.read_cloud(os.path.join(ROOT, "data", "samples", "real", "osd_learn27_quarter.pcd"))
    p = np.asarray(cloud.points, dtype=float).reshape(-1, 3)
    p = p[np.isfinite(p).all(axis=1)]
    path = tmp_path / "zup.pcd"
    write_pcd(path, p @ T_TRUE[:3, :3].T + T_TRUE[:3, 3])
    return path


def angle_deg(A, B):
    return float(np.degrees(np.arccos(np.clip((np.trace(A[:3, :3].T @ B[:3, :3]) - 1) / 2, -1, 1))))


def test_a_pose_guessed_8_cm_and_6_degrees_off_is_recovered(tmp_path, monkeypatch, capsys):
    cloud = robot_frame_cloud(tmp_path)
    guess = T_TRUE.copy()
    guess[:3, :3] = T_TRUE[:3, :3] @ fit.rotation(np.array([0.06, -0.05, 0.04]))
    guess[:3, 3] += [0.05, -0.04, 0.05]
    assert angle_deg(guess, T_TRUE) > 4 and np.linalg.norm(guess[:3, 3] - T_TRUE[:3, 3]) > 0.07
    (tmp_path / "guess.json").write_text(json.dumps({"description": "kept", "input": {
        "frame": "zup", "T_zup_camera": guess.tolist()}}))
    out, report = tmp_path / "fitted.json", tmp_path / "report.json"
    monkeypatch.setattr("sys.argv", ["fit_camera_pose.py", str(cloud), "-c", str(tmp_path / "guess.json"),
                                     "-o", str(out), "--json", str(report), "--min-row-points", "40"])
    assert fit.main() == 0
    fitted = json.load(open(out))
    assert fitted["description"] == "kept" and fitted["input"]["frame"] == "zup"
    T = np.array(fitted["input"]["T_zup_camera"])
    assert np.linalg.norm(T[:3, 3] - T_TRUE[:3, 3]) < 0.003
    assert angle_deg(T, T_TRUE) < 0.1
    r = json.load(open(report))
    # Seen from the fitted pose the rows lie at one height each and on the pixel lattice: the quarter
    # cloud's pixels are 4 of OSD's Kinect pixels (4 / 525 rad).
    assert r["after"]["row spread (mrad, median)"] < 0.01 < r["before"]["row spread (mrad, median)"]
    assert r["lattice_sharpness"] > 0.95
    assert r["after"]["pitch across rows (mrad)"] == pytest.approx(4000 / 525, rel=0.01)
    assert "camera moved" in capsys.readouterr().err


def test_a_cloud_out_of_image_order_is_refused(tmp_path, monkeypatch, capsys):
    cloud = robot_frame_cloud(tmp_path)
    import geograsp
    p = np.asarray(geograsp.read_cloud(str(cloud)).points, dtype=float).reshape(-1, 3)
    write_pcd(tmp_path / "shuffled.pcd", p[np.random.default_rng(0).permutation(len(p))])
    (tmp_path / "guess.json").write_text(json.dumps({"input": {"frame": "zup", "T_zup_camera": T_TRUE.tolist()}}))
    monkeypatch.setattr("sys.argv", ["fit_camera_pose.py", str(tmp_path / "shuffled.pcd"), "-c",
                                     str(tmp_path / "guess.json"), "-o", str(tmp_path / "out.json")])
    assert fit.main() == 1
    assert "shuffled.pcd" in capsys.readouterr().err
    assert not (tmp_path / "out.json").exists()
    # A guess without a pose, and a missing cloud: one line each, exit 1.
    (tmp_path / "bad.json").write_text(json.dumps({"input": {"frame": "zup"}}))
    monkeypatch.setattr("sys.argv", ["fit_camera_pose.py", str(cloud), "-c", str(tmp_path / "bad.json")])
    assert fit.main() == 1
    assert "bad.json" in capsys.readouterr().err
    monkeypatch.setattr("sys.argv", ["fit_camera_pose.py", str(tmp_path / "none.pcd"), "-c",
                                     str(tmp_path / "guess.json")])
    assert fit.main() == 1
    assert "none.pcd" in capsys.readouterr().err


def test_a_fit_that_finds_no_camera_is_refused(tmp_path, monkeypatch, capsys):
    # gpd's mug: a camera-frame cloud in image order, with a z-up guess that has nothing to do with it.
    # The rows straighten only for a camera over 100 m away, with no pixel lattice: refused.
    monkeypatch.setattr("sys.argv", ["fit_camera_pose.py", os.path.join(ROOT, "data", "samples", "real",
                                                                        "gpd_table_mug.pcd"),
                                     "-c", os.path.join(ROOT, "config", "haf-zup.json"),
                                     "-o", str(tmp_path / "out.json"), "--iterations", "300"])
    assert fit.main() == 1
    assert "no camera found" in capsys.readouterr().err
    assert not (tmp_path / "out.json").exists()
