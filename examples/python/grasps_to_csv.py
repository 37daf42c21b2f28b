#!/usr/bin/env python3
"""Scores a folder of clouds into a CSV (no pandas): one row per object with its
status and best grasp (contacts, width, rank, palm position and quaternion).
A cloud that cannot be read gets a row with its error; the others go on.

    python3 examples/python/grasps_to_csv.py data/samples/real grasps.csv [key=value ...]
"""
import csv
import pathlib
import sys

import geograsp

COLUMNS = ["cloud", "object", "points", "status", "width_m", "rank", "x1", "y1", "z1", "x2", "y2", "z2",
           "palm_x", "palm_y", "palm_z", "qx", "qy", "qz", "qw", "message"]


def main(folder, out_path, overrides):
    settings = geograsp.Settings()
    for kv in overrides:  # as the CLI's --set
        key, value = kv.split("=", 1)
        settings.set(key, value)
    clouds = sorted(p for p in pathlib.Path(folder).rglob("*") if p.suffix in (".pcd", ".ply"))
    with open(out_path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(COLUMNS)
        for path in clouds:
            try:
                result = geograsp.compute_grasps(geograsp.read_cloud(path), settings=settings)
            except geograsp.Error as e:
                out.writerow([str(path)] + [""] * (len(COLUMNS) - 2) + [str(e)])
                continue
            for obj in result.objects:
                row = [str(path), obj.id, len(obj.points), obj.status]
                if obj.grasps:
                    g = obj.grasps[0]
                    row += [g.width_m, g.rank, *g.contacts[0], *g.contacts[1]]
                    row += [*g.hand.position_m, *g.hand.quaternion_xyzw] if g.hand else [""] * 7
                else:
                    row += [""] * 15
                out.writerow(row + [obj.message])
    print(f"wrote {out_path}: {len(clouds)} clouds")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit("usage: grasps_to_csv.py FOLDER OUT.csv [key=value ...]")
    main(sys.argv[1], sys.argv[2], sys.argv[3:])
