#!/usr/bin/env python3
"""Writes tests/io/data/three_clouds.bag (and _lz4.bag, _bz2.bag: the same messages in
compressed chunks) with Debian's python3-rosbag (and python3-roslz4): three
sensor_msgs/PointCloud2 messages on /cloud (a 4 x 5 organized cloud whose point k
of message m is (0.01 k, -0.02 k, 0.5 + 0.1 m), in 16-byte points with an rgb
field, pixel 3 NaN), each followed by a std_msgs/String on /chatter. Stamps
100 + m s; bag times 200 + m s. test_rosbag.cpp reads it without ROS.
"""
import os

import numpy as np
import rosbag
import rospy
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import String

here = os.path.dirname(os.path.abspath(__file__))
for suffix, compression in (("", "none"), ("_lz4", "lz4"), ("_bz2", "bz2")):
    out = os.path.join(here, "three_clouds%s.bag" % suffix)
    # Compressed: a chunk per cloud (256-byte threshold), several chunks to cut between.
    options = {"compression": compression} if compression == "none" else {"compression": compression,
                                                                          "chunk_threshold": 256}
    with rosbag.Bag(out, "w", **options) as bag:
        for m in range(3):
            k = np.arange(20, dtype=np.float32)
            rec = np.zeros(20, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rgb", "<f4")])
            rec["x"], rec["y"], rec["z"] = 0.01 * k, -0.02 * k, 0.5 + 0.1 * m
            rec["x"][3] = rec["y"][3] = rec["z"][3] = np.nan
            msg = PointCloud2()
            msg.header.stamp = rospy.Time(100 + m, 0)
            msg.header.frame_id = "camera"
            msg.height, msg.width = 4, 5
            msg.fields = [PointField("x", 0, PointField.FLOAT32, 1), PointField("y", 4, PointField.FLOAT32, 1),
                          PointField("z", 8, PointField.FLOAT32, 1), PointField("rgb", 12, PointField.FLOAT32, 1)]
            msg.is_bigendian = False
            msg.point_step, msg.row_step = 16, 80
            msg.data = rec.tobytes()
            msg.is_dense = False
            bag.write("/cloud", msg, t=rospy.Time(200 + m, 0))
            bag.write("/chatter", String(data="after %d" % m), t=rospy.Time(200 + m, 1))
    print(out)
