"""The Python module against the CLI, and its handling of arrays, errors,
threads and memory. Run by ctest (python_tests) with PYTHONPATH=build/python."""
import gc
import json
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import geograsp

SOURCE = os.environ.get("GEOGRASP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("GEOGRASP_CLI", os.path.join(SOURCE, "build", "bin", "geograsp-cli"))
OSD33 = os.path.join(SOURCE, "data", "samples", "real", "osd_learn33.pcd")
MILK = os.path.join(SOURCE, "data", "samples", "real", "milk.pcd")


def quiet_settings():
    s = geograsp.Settings()
    s["output.timings"] = False
    return s


@pytest.fixture(scope="module")
def osd33():
    return geograsp.read_cloud(OSD33)


@pytest.fixture(scope="module")
def osd33_result(osd33):
    return geograsp.compute_grasps(osd33, settings=quiet_settings())


def objects_of(result):
    return [(o.id, o.status, [g.contacts.tolist() for g in o.grasps]) for o in result.objects]


def test_same_document_as_the_cli(osd33_result):
    cli = json.loads(subprocess.run([CLI, "grasp", OSD33, "-q", "--set", "output.timings=false"],
                                    check=True, capture_output=True, text=True).stdout)
    doc = osd33_result.to_dict()
    doc["input"]["path"] = cli["input"]["path"]  # given here as an absolute path
    assert doc == cli
    assert json.loads(osd33_result.to_json()) == osd33_result.to_dict()


def test_objects_and_grasps_are_the_documents_numbers(osd33_result):
    doc = osd33_result.to_dict()
    assert len(osd33_result.objects) == len(doc["objects"]) == 8  # its 8 labelled objects (the two that touch split)
    with_grasp = 0
    for o, d in zip(osd33_result.objects, doc["objects"]):
        assert o.status == d["status"]
        assert o.points.shape == (d["points"], 3)
        assert np.all(osd33_result.labels.reshape(-1)[o.indices] == 2 + o.id)
        np.testing.assert_array_equal(o.centroid, d["centroid"])
        for g, dg in zip(o.grasps, d["grasps"]):
            with_grasp += 1
            np.testing.assert_array_equal(g.contacts, dg["contacts"])
            assert g.contacts.shape == (2, 3) and g.normals.shape == (2, 3)
            assert g.width_m == dg["width_m"] and g.rank == dg["rank"]
            T = g.hand.T_camera_palm
            assert T.shape == (4, 4)
            np.testing.assert_array_equal(T[:3, 3], g.hand.position_m)
            w, x, y, z = g.hand.quaternion_wxyz
            np.testing.assert_array_equal(g.hand.quaternion_xyzw, [x, y, z, w])
            # The quaternion is the palm's rotation.
            R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                          [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                          [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
            np.testing.assert_allclose(R, T[:3, :3], atol=1e-5)
            assert set(g.arm) == {"pregrasp", "grasp", "lift"}
    # The bowl (object 0) has no grasp: too wide for the Allegro across its axis, and the narrower lines
    # of level slices below its rim (grasp.level_lines) meet the rim. Any other object without a grasp is
    # blocked: no grasp's hand clears its neighbours and the table (grasp.clearance).
    blocked = [o for o in osd33_result.objects if o.status == "blocked"]
    assert not osd33_result.objects[0].grasps and osd33_result.objects[0].status in ("too_wide", "blocked")
    assert with_grasp + len(blocked) + (osd33_result.objects[0].status == "too_wide") == 8
    for o in blocked:
        assert not o.grasps and o.id in osd33_result.pick_order
        ids = {x.id for x in osd33_result.objects}
        assert all(b in ids and b != o.id for b in o.blocked_by)
        # picked after those in its way that are picked (the bowl in its way is not: too wide)
        at = osd33_result.pick_order.index(o.id)
        assert all(osd33_result.pick_order.index(b) < at for b in o.blocked_by
                   if b in osd33_result.pick_order and osd33_result.objects[b].status != "blocked"
                   and b not in o.rests_on)
    assert {p["id"] for p in osd33_result.not_picked} | set(osd33_result.pick_order) == \
        {o.id for o in osd33_result.objects}
    assert osd33_result.labels.shape == (480, 640)
    assert set(np.unique(osd33_result.labels)) == {0, 1} | {2 + o.id for o in osd33_result.objects}


def test_each_object_gives_the_hidden_side_the_method_assumed(osd33, osd33_result):
    doc = osd33_result.to_dict()
    mirrored = 0
    for o, d in zip(osd33_result.objects, doc["objects"]):
        assert o.hidden_points.dtype == np.float32 and o.hidden_points.ndim == 2 and o.hidden_points.shape[1] == 3
        assert o.completion == d.get("completion")
        if o.completion is None or not o.completion["mirrored"]:
            assert o.hidden_points.shape[0] == 0
            continue
        mirrored += 1
        assert o.hidden_points.shape[0] == d["points_filtered"]  # one mirror image per point kept
        # the mirror lies behind what the camera saw: farther from it, on average
        seen = np.linalg.norm(o.points, axis=1).mean()
        assert np.linalg.norm(o.hidden_points, axis=1).mean() > seen
        with pytest.raises(ValueError):
            o.hidden_points[0, 0] = 0.0  # read-only, like indices
    assert mirrored >= 4
    paper = geograsp.compute_grasps(osd33, settings={"grasp.method": "paper"})
    assert all(o.hidden_points.shape == (0, 3) and o.completion is None for o in paper.objects)


def test_flat_float64_and_strided_input_give_the_same_grasps(osd33, osd33_result):
    grid = osd33.points  # (480, 640, 3) float32
    expected = objects_of(osd33_result)
    # The same grid given as N x 3 with its shape, as float64, and as a strided view.
    flat = grid.reshape(-1, 3)
    assert objects_of(geograsp.compute_grasps(flat, organized=(480, 640), settings=quiet_settings())) == expected
    assert objects_of(geograsp.compute_grasps(grid.astype(np.float64), settings=quiet_settings())) == expected
    wide = np.zeros((flat.shape[0], 5), dtype=np.float32)
    wide[:, 1:4] = flat
    strided = wide[:, 1:4]
    assert not strided.flags["C_CONTIGUOUS"]
    r = geograsp.compute_grasps(strided, organized=(480, 640), settings=quiet_settings())
    assert objects_of(r) == expected
    # Fortran order.
    assert objects_of(geograsp.compute_grasps(np.asfortranarray(flat), organized=(480, 640),
                                              settings=quiet_settings())) == expected


def test_unorganized_input(osd33):
    flat = osd33.points.reshape(-1, 3)
    finite = flat[np.isfinite(flat).all(axis=1)]
    r = geograsp.compute_grasps(finite, settings=quiet_settings())
    assert r.to_dict()["input"]["organized"] is False
    assert r.labels.shape == (finite.shape[0],)
    # the same scene without its grid: a grasp, or blocked by its neighbours
    assert sum(1 for o in r.objects if o.grasps or o.status == "blocked") >= 5
    milk = geograsp.read_cloud(MILK)
    assert not milk.organized
    assert any(o.grasps for o in geograsp.compute_grasps(milk).objects)


def test_colors_as_rgb_and_packed(osd33):
    packed = osd33._rgba
    assert packed is not None and osd33.colors.shape == (480, 640, 3)
    a = geograsp.compute_grasps(osd33.points, colors=osd33.colors, settings=quiet_settings())
    b = geograsp.compute_grasps(osd33.points, colors=packed, settings=quiet_settings())
    assert objects_of(a) == objects_of(b)


def test_bad_arrays_raise_clear_errors():
    with pytest.raises(geograsp.InputError, match="no points"):
        geograsp.compute_grasps(np.zeros((0, 3), dtype=np.float32))
    with pytest.raises(geograsp.InputError, match="no finite point"):
        geograsp.compute_grasps(np.full((1000, 3), np.nan, dtype=np.float32))
    with pytest.raises(geograsp.InputError, match="N x 3"):
        geograsp.compute_grasps(np.zeros((10, 4), dtype=np.float32))
    with pytest.raises(geograsp.InputError, match="float32 or float64"):
        geograsp.compute_grasps(np.zeros((10, 3), dtype=np.int32))
    with pytest.raises(geograsp.InputError, match="organized as"):
        geograsp.compute_grasps(np.zeros((10, 3), dtype=np.float32), organized=(4, 4))
    with pytest.raises(geograsp.InputError, match="nope.pcd"):
        geograsp.read_cloud("/nonexistent/nope.pcd")
    assert issubclass(geograsp.InputError, ValueError) and issubclass(geograsp.InputError, geograsp.Error)


def test_settings_keys_validation_and_profiles():
    s = geograsp.Settings()
    keys = s.keys()
    with open(os.path.join(SOURCE, "config", "default.json")) as f:
        default = json.load(f)
    assert s.to_dict() == default
    assert "grasp.method" in keys and "cluster.tolerance_m" in keys
    s.set("grasp.method", "paper")
    s["cluster.tolerance_m"] = 0.012
    assert s["grasp.method"] == "paper" and s["cluster.tolerance_m"] == 0.012
    with pytest.raises(ValueError, match="grasp.no_such_key"):
        s.set("grasp.no_such_key", 1)
    with pytest.raises(geograsp.ConfigError, match="cluster.tolerance_m"):
        s["cluster.tolerance_m"] = -1
    with pytest.raises(geograsp.ConfigError, match="grasp.method"):
        s["grasp.method"] = "magic"
    with pytest.raises(KeyError):
        s["no.such"]
    s["hand.profile"] = "robotiq-2f-85"  # applies the profile, as --hand does
    assert s["hand.kind"] == "parallel"
    d = geograsp.Settings.from_json({"grasp": {"method": "original"}})
    assert d["grasp.method"] == "original"
    with pytest.raises(geograsp.ConfigError):
        geograsp.Settings.from_json({"grasp": {"nope": 1}})
    f = geograsp.Settings.from_json(os.path.join(SOURCE, "config", "default.json"))
    assert f.to_dict() == default


def test_settings_as_a_dict(osd33, osd33_result):
    # Dotted keys (as --set) or nested by section (as a file), on the defaults; the same result as Settings.
    dotted = geograsp.compute_grasps(osd33, settings={"output.timings": False})
    nested = geograsp.compute_grasps(osd33, settings={"output": {"timings": False}})
    assert objects_of(dotted) == objects_of(osd33_result) == objects_of(nested)
    paper = geograsp.compute_grasps(osd33, settings={"grasp.method": "paper", "output.timings": False})
    assert objects_of(paper) != objects_of(osd33_result)
    with pytest.raises(geograsp.ConfigError, match="grasp.nope"):
        geograsp.compute_grasps(osd33, settings={"grasp.nope": 1})
    with pytest.raises(TypeError, match="settings"):
        geograsp.compute_grasps(osd33, settings=["grasp.method=paper"])


def test_zup_frame_needs_its_pose(osd33):
    with pytest.raises(geograsp.ConfigError, match="T_zup_camera"):
        geograsp.compute_grasps(osd33.points, frame="zup")


def test_two_threads_at_once_give_the_same_results(osd33, osd33_result):
    expected = osd33_result.to_dict()
    out = [None, None]

    def work(i):
        out[i] = geograsp.compute_grasps(osd33, settings=quiet_settings()).to_dict()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out[0] == expected and out[1] == expected


def rss_mb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def small_scene():
    """A 6 x 4 x 10 cm box standing on a table 0.7 m in front of the camera, 30
    degrees below it: about 4,000 points, a millisecond per call."""
    rng = np.random.default_rng(7)
    u, v = np.meshgrid(np.linspace(-0.2, 0.2, 60), np.linspace(-0.2, 0.2, 50))
    table = np.stack([u.ravel(), v.ravel(), np.zeros(u.size)], axis=1)
    faces = []
    for x in np.linspace(-0.03, 0.03, 13):
        for z in np.linspace(0.0, 0.1, 21):
            faces += [[x, -0.02, z], [x, 0.02, z]]
    for y in np.linspace(-0.02, 0.02, 9):
        for z in np.linspace(0.0, 0.1, 21):
            faces += [[-0.03, y, z], [0.03, y, z]]
    world = np.vstack([table, np.array(faces)]) + rng.normal(0, 0.0005, (len(table) + len(faces), 3))
    a = np.radians(30)  # camera frame: x right, y down, z forward, looking down at the table
    R = np.array([[1, 0, 0], [0, -np.sin(a), -np.cos(a)], [0, np.cos(a), -np.sin(a)]])
    return ((world - [0, -0.7 * np.cos(a), 0.7 * np.sin(a)]) @ R.T).astype(np.float32)


def test_no_leak_over_a_thousand_calls():
    scene = small_scene()
    s = quiet_settings()
    assert any(o.grasps for o in geograsp.compute_grasps(scene, settings=s).objects)
    for _ in range(50):  # warm: allocator pools, caches
        geograsp.compute_grasps(scene, settings=s)
    gc.collect()
    objects, rss = len(gc.get_objects()), rss_mb()
    for _ in range(1000):
        r = geograsp.compute_grasps(scene, settings=s)
    del r
    gc.collect()
    assert len(gc.get_objects()) - objects < 100
    grown = rss_mb() - rss
    assert grown < (48 if os.environ.get("GEOGRASP_SANITIZED") else 16), f"resident memory grew {grown:.1f} MB"


def test_from_open3d(osd33_result):
    o3d = pytest.importorskip("open3d")
    pcd = o3d.io.read_point_cloud(MILK)
    cloud = geograsp.from_open3d(pcd)
    assert cloud.points.dtype == np.float32 and cloud.points.shape == (len(pcd.points), 3)
    mine = geograsp.compute_grasps(cloud, settings=quiet_settings())
    theirs = geograsp.compute_grasps(geograsp.read_cloud(MILK), settings=quiet_settings())
    assert objects_of(mine) == objects_of(theirs)


def test_examples(tmp_path):
    examples = os.path.join(SOURCE, "examples", "python")
    folder = tmp_path / "clouds"
    folder.mkdir()
    for name in ("milk.pcd", "osd_learn28.pcd"):
        (folder / name).write_bytes(open(os.path.join(SOURCE, "data", "samples", "real", name), "rb").read())
    (folder / "broken.pcd").write_text("VERSION .7\nFIELDS x y z\nPOINTS 1000000000\n")
    out = tmp_path / "g.csv"
    subprocess.run([os.sys.executable, os.path.join(examples, "grasps_to_csv.py"), str(folder), str(out)], check=True,
                   capture_output=True)
    rows = out.read_text().splitlines()
    broken = [r for r in rows if "broken.pcd" in r]
    assert len(broken) == 1 and "broken.pcd" in broken[0].split(",", 1)[1]  # the error names the file
    expected = 1 + len(geograsp.compute_grasps(geograsp.read_cloud(folder / "milk.pcd")).objects) + \
        len(geograsp.compute_grasps(geograsp.read_cloud(folder / "osd_learn28.pcd")).objects) + 1
    assert len(rows) == expected
    pytest.importorskip("open3d")
    ply = tmp_path / "g.ply"
    run = subprocess.run([sys.executable, os.path.join(examples, "open3d_grasps.py"), str(folder / "osd_learn28.pcd"),
                          str(ply)], check=True, capture_output=True, text=True)
    assert "width" in run.stdout and ply.stat().st_size > 0


def test_import_loads_no_pcl():
    # PCL's libraries (for cluster.method=lccp only) load from the plugin when a call asks for lccp;
    # linked into the module they cost every import about 70 ms (lib/lccp/plugin.hpp).
    env = dict(os.environ, LD_DEBUG="files")
    run = subprocess.run([sys.executable, "-c", "import geograsp; geograsp.compute_grasps(geograsp.read_cloud(%r))"
                          % MILK], env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "calling init" in run.stderr  # the loader's listing is there
    assert "libpcl" not in run.stderr


def test_read_bag_gives_each_pointcloud2_message_and_says_where_a_cut_bag_stops(tmp_path):
    import geograsp
    bag = os.path.join(os.environ.get("GEOGRASP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")),
                       "tests", "io", "data", "three_clouds.bag")
    got = list(geograsp.read_bag(bag, "/cloud"))
    assert [m.index for m, _ in got] == [0, 1, 2]
    m, c = got[2]
    assert m.stamp == (102, 0) and m.bag_time == (202, 0) and m.frame_id == "camera" and m.topic == "/cloud"
    assert c.points.shape == (4, 5, 3) and c.format == "rosbag/PointCloud2"
    assert np.isnan(c.points[0, 3]).all()  # invalid pixels kept
    assert c.points[1, 2, 2] == pytest.approx(0.7)
    assert [m.index for m, _ in geograsp.read_bag(bag, "/cloud", every=2)] == [0, 2]
    with pytest.raises(geograsp.InputError, match="carries std_msgs/String"):
        list(geograsp.read_bag(bag, "/chatter"))
    with pytest.raises(geograsp.InputError, match="its PointCloud2 topics: /cloud"):
        list(geograsp.read_bag(bag, "/camera"))
    data = open(bag, "rb").read()
    cut = tmp_path / "cut.bag"
    cut.write_bytes(data[: len(data) * 2 // 3])
    seen = []
    with pytest.raises(geograsp.InputError, match="truncated"):
        for m, _ in geograsp.read_bag(cut, "/cloud"):
            seen.append(m.index)
    assert seen == [0]  # the second message lies past the cut
