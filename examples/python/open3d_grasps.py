#!/usr/bin/env python3
"""Loads a scene with Open3D, computes grasps, and writes the cloud with grasp
markers (a sphere at each contact: thumb magenta, finger cyan; the contact line
as a row of small spheres) to a PLY that MeshLab or Open3D's viewer opens.

    python3 examples/python/open3d_grasps.py data/samples/real/osd_learn33.pcd grasps.ply
"""
import sys

import numpy as np
import open3d as o3d

import geograsp


def marker(centre, radius, rgb):
    m = o3d.geometry.TriangleMesh.create_sphere(radius=radius, resolution=8)
    m.translate(centre)
    m.paint_uniform_color(rgb)
    return m


def main(scene_path, out_path):
    pcd = o3d.io.read_point_cloud(scene_path)
    result = geograsp.compute_grasps(geograsp.from_open3d(pcd, scene_path))
    markers = o3d.geometry.TriangleMesh()
    for obj in result.objects:
        if not obj.grasps:
            print(f"object {obj.id}: {obj.status} ({obj.message})")
            continue
        g = obj.grasps[0]
        q1, q2 = g.contacts
        markers += marker(q1, 0.006, [1, 0, 1])
        markers += marker(q2, 0.006, [0, 0.9, 1])
        for t in np.linspace(0, 1, 12)[1:-1]:
            markers += marker(q1 + t * (q2 - q1), 0.0015, [0, 0, 0])
        print(f"object {obj.id}: width {g.width_m:.3f} m, palm at {np.round(g.hand.position_m, 3).tolist()}, "
              f"quaternion xyzw {np.round(g.hand.quaternion_xyzw, 3).tolist()}")
    # The cloud as small vertices of the same mesh: one PLY holds both.
    finite = np.isfinite(np.asarray(pcd.points)).all(axis=1)
    cloud = pcd.select_by_index(np.flatnonzero(finite))
    scene = o3d.geometry.TriangleMesh()
    scene.vertices = cloud.points
    scene.vertex_colors = cloud.colors if cloud.has_colors() else o3d.utility.Vector3dVector(
        np.full((len(cloud.points), 3), 0.6))
    o3d.io.write_triangle_mesh(out_path, scene + markers, write_ascii=False)
    print(f"wrote {out_path}: {len(cloud.points)} points and {len(markers.vertices)} marker vertices")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: open3d_grasps.py SCENE.pcd OUT.ply")
    main(sys.argv[1], sys.argv[2])
