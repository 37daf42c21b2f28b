#!/usr/bin/env python3
"""Writes clouds into a ROS 1 bag with the rosbag API (Debian's python3-rosbag),
one sensor_msgs/PointCloud2 message each, on one topic. The tests read it back
with `geograsp-cli batch BAG --topic T`.

  write_bag.py OUT.bag TOPIC [--layout padded|float64|bigendian] [--compression none|lz4|bz2] CLOUD...

Layouts: padded (x, y, z float32 in a 16-byte point, as PCL publishes them: read
in place), float64 (x, y, z as float64 behind an rgb field: copied), bigendian.
Each message's stamp is 1000 s + its index; a std_msgs/String on /chatter sits
between the clouds, as other topics do in a recording.
"""
import argparse
import struct

import numpy as np
import rosbag
import rospy
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import String

import geograsp


def message(cloud, layout, stamp, frame_id):
    pts = np.asarray(cloud.points, dtype=np.float32)
    height, width = (pts.shape[0], pts.shape[1]) if pts.ndim == 3 else (1, pts.shape[0])
    pts = pts.reshape(-1, 3)
    n = len(pts)
    msg = PointCloud2()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.height, msg.width = height, width
    if layout == "padded":
        msg.fields = [PointField("x", 0, PointField.FLOAT32, 1), PointField("y", 4, PointField.FLOAT32, 1),
                      PointField("z", 8, PointField.FLOAT32, 1)]
        msg.point_step = 16
        buf = np.zeros((n, 4), dtype="<f4")
        buf[:, :3] = pts
        msg.is_bigendian = False
    elif layout == "float64":
        msg.fields = [PointField("rgb", 0, PointField.FLOAT32, 1), PointField("z", 4, PointField.FLOAT64, 1),
                      PointField("x", 12, PointField.FLOAT64, 1), PointField("y", 20, PointField.FLOAT64, 1)]
        msg.point_step = 28
        rec = np.zeros(n, dtype=[("rgb", "<f4"), ("z", "<f8"), ("x", "<f8"), ("y", "<f8")])
        rec["x"], rec["y"], rec["z"] = pts[:, 0], pts[:, 1], pts[:, 2]
        buf = rec
        msg.is_bigendian = False
    else:  # bigendian
        msg.fields = [PointField("x", 0, PointField.FLOAT32, 1), PointField("y", 4, PointField.FLOAT32, 1),
                      PointField("z", 8, PointField.FLOAT32, 1)]
        msg.point_step = 12
        buf = pts.astype(">f4")
        msg.is_bigendian = True
    msg.row_step = msg.point_step * msg.width
    msg.data = buf.tobytes()
    msg.is_dense = False
    return msg


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("topic")
    ap.add_argument("clouds", nargs="+")
    ap.add_argument("--layout", default="padded", choices=["padded", "float64", "bigendian"])
    ap.add_argument("--frame-id", default="camera_depth_optical_frame")
    ap.add_argument("--compression", default="none", choices=["none", "lz4", "bz2"])
    a = ap.parse_args()
    with rosbag.Bag(a.out, "w", compression=a.compression) as bag:
        for i, path in enumerate(a.clouds):
            stamp = rospy.Time(1000 + i, 250)
            bag.write(a.topic, message(geograsp.read_cloud(path), a.layout, stamp, a.frame_id), t=stamp)
            bag.write("/chatter", String(data="between %d and %d" % (i, i + 1)), t=stamp)
    print(a.out)


if __name__ == "__main__":
    main()
