#!/usr/bin/env python3
"""Latency of geograsp_node: a cloud published N times (one at a time, each
after the last one's ~result), under a roscore of its own.

  PYTHONPATH=build/python scripts/bench_ros.py build/bin/geograsp_node CLOUD [N]

Prints, as medians over the N clouds: compute_grasps() alone and receipt to
~result published (the node's own clock, its debug log), and publish to
~result received (this process: rospy's serialization and the transport too).
"""
import json
import os
import re
import statistics
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "tests", "ros"))
from master import Master  # noqa: E402

node_bin, cloud_path = sys.argv[1:3]
n = int(sys.argv[3]) if len(sys.argv) > 3 else 20

with Master() as m:
    config = os.path.join(m.tmp, "rosconsole.config")
    with open(config, "w") as f:
        f.write("log4j.logger.ros=INFO\nlog4j.logger.ros.geograsp=DEBUG\n")
    m.start([node_bin, "__name:=bench", "cloud_in:=/bench/cloud", "_set:=[output.timings=false]"], "node.log",
            env={"ROSCONSOLE_CONFIG_FILE": config})
    import rospy
    from sensor_msgs.msg import PointCloud2
    from std_msgs.msg import String

    import geograsp
    from write_bag import message

    rospy.init_node("bench", anonymous=True, disable_signals=True)
    got = []
    rospy.Subscriber("/bench/result", String, lambda msg: got.append((time.perf_counter(), msg)))
    pub = rospy.Publisher("/bench/cloud", PointCloud2, queue_size=1)
    while pub.get_num_connections() == 0:
        time.sleep(0.1)
    time.sleep(1.0)
    msg = message(geograsp.read_cloud(cloud_path), "padded", rospy.Time.now(), "camera")
    round_trip = []
    for i in range(n + 1):  # the first warms up
        before = len(got)
        t0 = time.perf_counter()
        pub.publish(msg)
        while len(got) == before:
            time.sleep(0.0005)
        if i:
            round_trip.append(1e3 * (got[-1][0] - t0))
        assert "error" not in json.loads(got[-1][1].data)
    time.sleep(0.5)
    lines = re.findall(r"compute_grasps ([0-9.]+) ms, receipt to ~result ([0-9.]+) ms", m.log("node.log"))[1:]
    compute = [float(a) for a, _ in lines]
    in_node = [float(b) for _, b in lines]
    print("%s, %d clouds (medians):" % (os.path.basename(cloud_path), n))
    if lines:
        print("  compute_grasps() alone            %7.1f ms" % statistics.median(compute))
        print("  node: receipt to ~result          %7.1f ms  (+%.1f ms)" %
              (statistics.median(in_node), statistics.median(b - a for a, b in zip(compute, in_node))))
    else:
        print("  (the node's debug lines were not found: %s)" % m.log("node.log")[-500:])
    print("  publish to ~result received       %7.1f ms" % statistics.median(round_trip))
