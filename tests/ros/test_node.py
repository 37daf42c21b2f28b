#!/usr/bin/env python3
"""geograsp_node under a real roscore, against the CLI.

  test_node.py NODE CLI SOURCE_DIR

Starts roscore on 127.0.0.1 at a free port (its own session, ROS_HOME in a
temporary folder), then the node, and publishes bundled clouds with rospy:
- osd_learn33 in a camera frame, poses asked for in "world" (a static transform):
  ~result equals the CLI's document of the PCD file (but for input), ~grasps holds
  the CLI's palm poses mapped into world, in pick order; ~labels has the points;
- haf_table1_zup in base_link with input.frame=zup and the camera pose from TF
  only (the node's config has none): ~result equals the CLI's with config/haf-zup.json;
- malformed messages: each answered with an error on ~result, the node alive;
  a good cloud after them still gets its grasps.
Everything started is stopped by its process id.
"""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np

node_bin, cli, src = sys.argv[1:4]
sys.path.insert(0, os.path.join(src, "tests", "ros"))

from master import Master  # noqa: E402 (from the folder just added)

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


master = Master().__enter__()
tmp, env, started, start, log_of = master.tmp, master.env, master.started, master.start, master.log
try:
    import rospy
    from geometry_msgs.msg import TransformStamped
    from geometry_msgs.msg import PoseArray
    from sensor_msgs.msg import PointCloud2, PointField
    from std_msgs.msg import String
    from tf2_msgs.msg import TFMessage
    from visualization_msgs.msg import MarkerArray

    import geograsp
    from write_bag import message

    rospy.init_node("geograsp_test", anonymous=True, disable_signals=True)
    got = {}

    def keep(name):
        def cb(msg):
            got.setdefault(name, []).append(msg)
        return cb

    def cli_doc(path, *args):
        out = subprocess.run([cli, "grasp", path, "--set", "output.timings=false", "-q", *args], capture_output=True,
                             text=True, check=False)
        return json.loads(out.stdout)

    def without_input(doc):
        d = dict(doc)
        d.pop("input", None)
        return d

    def wait_for(name, n, timeout=60):
        deadline = time.time() + timeout
        while len(got.get(name, [])) < n and time.time() < deadline:
            time.sleep(0.05)
        return len(got.get(name, [])) >= n

    def T_of(matrix):
        return np.array(matrix, dtype=float)

    def rotation_of(w, x, y, z):
        return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])

    def matrix_of_pose(p):
        q = p.orientation
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = rotation_of(q.w, q.x, q.y, q.z), [p.position.x, p.position.y, p.position.z]
        return T

    def palm_poses(doc):
        by_id = {o["id"]: o for o in doc["objects"]}
        return [T_of(by_id[i]["grasps"][0]["hand"]["T_camera_palm"]) for i in doc["pick_order"]
                if by_id[i]["grasps"] and by_id[i]["grasps"][0].get("hand")]

    def quaternion_of(R):
        w = np.sqrt(max(1e-12, 1 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
        q = np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)])
        return q / np.linalg.norm(q)

    def rigid(T):
        """T with its rotation made exactly that of a unit quaternion (as TF carries it)."""
        out = np.eye(4)
        out[:3, :3], out[:3, 3] = rotation_of(*quaternion_of(T[:3, :3])), T[:3, 3]
        return out

    def static_tf(parent, child, T):
        t = TransformStamped()
        t.header.stamp = rospy.Time(0)
        t.header.frame_id, t.child_frame_id = parent, child
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = T[:3, 3]
        w, x, y, z = quaternion_of(T[:3, :3])
        t.transform.rotation.w, t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z = w, x, y, z
        return t

    def run_node(name, params):
        args = [node_bin, "__name:=" + name, "cloud_in:=/" + name + "/cloud"] + ["_%s:=%s" % kv for kv in params]
        p = start(args, name + ".log")
        for topic, kind in (("result", String), ("grasps", PoseArray), ("markers", MarkerArray),
                            ("labels", PointCloud2)):
            rospy.Subscriber("/%s/%s" % (name, topic), kind, keep(name + "/" + topic))
        pub = rospy.Publisher("/%s/cloud" % name, PointCloud2, queue_size=1)
        deadline = time.time() + 30
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        # The node subscribes to cloud_in, and we to its outputs.
        deadline = time.time() + 30
        while time.time() < deadline:
            topics = dict(rospy.get_published_topics())
            if "/%s/result" % name in topics:
                break
            time.sleep(0.1)
        time.sleep(1.0)
        return p, pub

    # TF: world <- camera (a turn about z and a shift), base_link <- camera (haf-zup's camera pose).
    T_world_camera = np.eye(4)
    c, s = np.cos(0.7), np.sin(0.7)
    T_world_camera[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    T_world_camera[:3, 3] = [0.4, -0.2, 1.1]
    with open(os.path.join(src, "config", "haf-zup.json")) as f:
        haf = json.load(f)
    T_base_camera = rigid(T_of(haf["input"]["T_zup_camera"]))
    tf_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
    tf_pub.publish(TFMessage([static_tf("world", "camera_depth_optical_frame", T_world_camera),
                              static_tf("base_link", "haf_camera", T_base_camera)]))

    # 1. osd_learn33, poses in world.
    osd = os.path.join(src, "data", "samples", "real", "osd_learn33.pcd")
    node_a, pub_a = run_node("grasp_a", [("target_frame", "world"), ("set", "[output.timings=false]")])
    cloud = geograsp.read_cloud(osd)
    stamp = rospy.Time.now()
    pub_a.publish(message(cloud, "padded", stamp, "camera_depth_optical_frame"))
    check(wait_for("grasp_a/result", 1) and wait_for("grasp_a/grasps", 1), "osd_learn33: ~result and ~grasps arrive")
    doc = json.loads(got["grasp_a/result"][0].data)
    want = cli_doc(osd)
    check(without_input(doc) == without_input(want), "osd_learn33: ~result equals the CLI's document but for input")
    check(doc["input"]["path"] == "/grasp_a/cloud" and doc["input"]["format"] == "ros/PointCloud2",
          "osd_learn33: input names the topic")
    import jsonschema
    with open(os.path.join(src, "docs", "output-schema.json")) as f:
        validator = jsonschema.Draft7Validator(json.load(f))
    check(not list(validator.iter_errors(doc)), "osd_learn33: ~result is valid against docs/output-schema.json")
    poses = got["grasp_a/grasps"][0]
    want_poses = [T_world_camera @ T for T in palm_poses(want)]
    check(poses.header.frame_id == "world" and len(poses.poses) == len(want_poses) and len(want_poses) >= 3,
          "osd_learn33: one pose per grasped object, in world (%d)" % len(poses.poses))
    check(all(np.allclose(matrix_of_pose(p), T, atol=1e-5) for p, T in zip(poses.poses, want_poses)),
          "osd_learn33: ~grasps holds the CLI's palm poses through TF, in pick order")
    check(wait_for("grasp_a/markers", 1) and len(got["grasp_a/markers"][0].markers) > 3, "osd_learn33: ~markers")
    check(wait_for("grasp_a/labels", 1) and got["grasp_a/labels"][0].width * got["grasp_a/labels"][0].height ==
          307200, "osd_learn33: ~labels has every point")

    # 2. Malformed messages, then a good one.
    good = message(geograsp.read_cloud(os.path.join(src, "data", "samples", "real", "milk.pcd")), "padded",
                   rospy.Time.now(), "camera_depth_optical_frame")

    def broken(**change):
        m = message(geograsp.read_cloud(os.path.join(src, "data", "samples", "real", "milk.pcd")), "padded",
                    rospy.Time.now(), "camera_depth_optical_frame")
        for k, v in change.items():
            setattr(m, k, v)
        return m

    bad = [("no z", broken(fields=[PointField("x", 0, 7, 1), PointField("y", 4, 7, 1)]), "no field z"),
           ("row_step", broken(row_step=8), "row_step"),
           ("data size", broken(data=b"\0" * 100), "data holds 100 bytes"),
           ("huge claim", broken(width=2 ** 31, height=2 ** 31 - 1, data=b"\0" * 64, row_step=2 ** 32 - 1),
            "more than input.max_points"),
           ("int16 x", broken(fields=[PointField("x", 0, 3, 1), PointField("y", 4, 7, 1), PointField("z", 8, 7, 1)]),
            "datatype 3")]
    for i, (what, m, words) in enumerate(bad):
        pub_a.publish(m)
        ok = wait_for("grasp_a/result", 2 + i, timeout=30)
        err = json.loads(got["grasp_a/result"][-1].data).get("error", "") if ok else ""
        check(ok and words in err, "malformed (%s): an error on ~result: %s" % (what, err))
        check(node_a.poll() is None, "malformed (%s): the node lives" % what)
        check(ok and not list(validator.iter_errors(json.loads(got["grasp_a/result"][-1].data))),
              "malformed (%s): its error document is valid against the schema" % what)
        time.sleep(0.1)
    pub_a.publish(good)
    n = len(got["grasp_a/result"])
    check(wait_for("grasp_a/result", n + 1) and "error" not in json.loads(got["grasp_a/result"][-1].data),
          "a good cloud after the malformed ones gets its grasps")

    # 3. haf_table1_zup in base_link, the camera pose from TF alone.
    haf_cloud = os.path.join(src, "data", "samples", "real", "haf_table1_zup.pcd")
    no_pose = os.path.join(tmp, "zup-without-pose.json")
    with open(no_pose, "w") as f:
        json.dump({"input": {"frame": "zup"}}, f)
    node_b, pub_b = run_node("grasp_b", [("config", no_pose), ("camera_frame", "haf_camera"),
                                         ("target_frame", "base_link"), ("set", "[output.timings=false]")])
    pub_b.publish(message(geograsp.read_cloud(haf_cloud), "float64", rospy.Time.now(), "base_link"))
    check(wait_for("grasp_b/result", 1) and wait_for("grasp_b/grasps", 1), "haf_table1_zup: ~result and ~grasps")
    doc_b = json.loads(got["grasp_b/result"][0].data)
    # The CLI gets the same camera pose in a file, at full precision.
    with_pose = os.path.join(tmp, "zup-with-pose.json")
    with open(with_pose, "w") as f:
        json.dump({"input": {"frame": "zup", "T_zup_camera": T_base_camera.tolist()}}, f)
    want_b = cli_doc(haf_cloud, "-c", with_pose)
    check(np.allclose(T_of(doc_b["config"]["input"]["T_zup_camera"]), T_base_camera, atol=2e-6),
          "haf_table1_zup: input.T_zup_camera from TF")
    doc_b["config"]["input"]["T_zup_camera"] = want_b["config"]["input"]["T_zup_camera"]  # equal to 1e-15
    same = without_input(doc_b) == without_input(want_b)
    if not same:
        for k in want_b:
            if doc_b.get(k) != want_b[k]:
                print("  differs:", k)
                if isinstance(want_b[k], dict):
                    for kk in want_b[k]:
                        if doc_b[k].get(kk) != want_b[k][kk]:
                            print("    ", kk, doc_b[k].get(kk), want_b[k][kk])
    check(same, "haf_table1_zup: ~result equals the CLI's with that camera pose in a file, but for input")
    poses_b = got["grasp_b/grasps"][0]
    want_b_poses = [T_base_camera @ T for T in palm_poses(want_b)]
    check(poses_b.header.frame_id == "base_link" and len(poses_b.poses) == len(want_b_poses) and
          all(np.allclose(matrix_of_pose(p), T, atol=1e-3) for p, T in zip(poses_b.poses, want_b_poses)),
          "haf_table1_zup: palm poses in base_link (%d)" % len(poses_b.poses))
    check(node_a.poll() is None and node_b.poll() is None, "both nodes still run")
    # The launch file, found without catkin through the build's package folder.
    launch = subprocess.run(["roslaunch", "--args", "/geograsp", "geograsp", "geograsp.launch", "cloud:=/cam/points"],
                            env=dict(env, ROS_PACKAGE_PATH=os.path.join(os.path.dirname(os.path.dirname(
                                os.path.abspath(node_bin))), "ros")), capture_output=True, text=True, timeout=60)
    check(launch.returncode == 0 and "geograsp_node cloud_in:=/cam/points" in launch.stdout,
          "roslaunch geograsp geograsp.launch starts the node on the cloud asked for: " + launch.stdout.strip())
finally:
    master.stop()

for p in started[1:]:
    check(p.returncode == 0 or p.returncode == -signal.SIGINT, "node %d exits cleanly on SIGINT (status %s)" %
          (p.pid, p.returncode))
if failures:
    for name in os.listdir(tmp):
        if name.endswith(".log") and name.startswith("grasp"):
            print("---", name)
            print(log_of(name)[-3000:])
    sys.exit("%d checks failed" % len(failures))
print("all checks passed")
