#!/usr/bin/env python3
"""The Python module's overhead (issue 18): per call on one cloud, side by side,
the library's own time in process (timings_ms.total), the Python call
(geograsp.compute_grasps, wall), and the CLI (geograsp-cli grasp in a
subprocess, wall, loading the file included). Medians of REPEAT calls, one
thread (compute.threads=1) so that the machine's other load matters less.

    PYTHONPATH=build/python python3 scripts/bench_python.py [CLOUD] [REPEAT]
"""
import os
import statistics
import subprocess
import sys
import time

import geograsp

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
cloud_path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "data", "samples", "real", "osd_learn33.pcd")
repeat = int(sys.argv[2]) if len(sys.argv) > 2 else 15
cli = os.environ.get("GEOGRASP_CLI", os.path.join(root, "build", "bin", "geograsp-cli"))

settings = geograsp.Settings()
settings["compute.threads"] = 1
cloud = geograsp.read_cloud(cloud_path)
inside, wall, overhead, reading = [], [], [], []
for _ in range(repeat + 2):
    t = time.perf_counter()
    result = geograsp.compute_grasps(cloud, settings=settings)
    w = (time.perf_counter() - t) * 1e3
    t = time.perf_counter()
    best = [o.grasps[0].hand.position_m for o in result.objects if o.grasps]  # every object read into Python
    reading.append((time.perf_counter() - t) * 1e3)
    wall.append(w)
    inside.append(result.timings_ms["total"])
    overhead.append(w - result.timings_ms["total"])
wall, inside, overhead, reading = wall[2:], inside[2:], overhead[2:], reading[2:]  # the first calls warm up
runs = []
for _ in range(max(3, repeat // 3)):
    t = time.perf_counter()
    subprocess.run([cli, "grasp", cloud_path, "-q", "--set", "compute.threads=1", "-o", os.devnull], check=False)
    runs.append((time.perf_counter() - t) * 1e3)
med = statistics.median
print(f"{os.path.basename(cloud_path)}: {cloud.points.shape[0] if cloud.points.ndim == 2 else cloud.points.shape[0] * cloud.points.shape[1]} points, one thread, medians of {repeat} calls (ms)")
print(f"  C++ in process (the library's timings_ms.total): {med(inside):7.2f}")
print(f"  Python compute_grasps (wall):                    {med(wall):7.2f}   overhead {med(overhead):.2f} (max {max(overhead):.2f})")
print(f"  then reading every object and grasp (first use):  {med(reading):7.2f}")
print(f"  geograsp-cli grasp in a subprocess (wall):       {med(runs):7.2f}   (loading the file and starting the process included)")
