// Stages 4c-7 (paper, "Grasping areas" and the start of "Grasping points
// ranking"): the cutting plane gamma and cutting cloud D, the two geometric
// rules that pick the initial points p1, p2, the spherical grasping areas Q1,
// Q2 around them, and their voxelization.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"

namespace geograsp {

/// gamma: through the centroid c, normal n_gamma parallel to the main axis v.
Plane cutting_plane(const Vec3& centroid, const Vec3& axis);

/// D: positions of the points within `distance_m` of gamma.
std::vector<std::uint32_t> cutting_cloud(const std::vector<Vec3>& points, const Plane& gamma, float distance_m);



/// The paper's rules 1 and 2, and the original implementation's top view
/// (table normal within acos(top_view_cos) of the optical axis). `cut` must not be empty.
InitialPoints initial_points(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& cut, const Vec3& axis,
                             const Vec3& table_normal, float top_view_cos);

/// p1, p2 = the points of `cut` with the smallest and largest coordinate along ip.direction.
void take_extremes(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& cut, InitialPoints& ip);

/// r = area_radius_factor x fingertip width, or shrink x w_obj / 2 when w_obj <= 2r.
float area_radius(float object_width_m, float fingertip_width_m, float radius_factor, float shrink);

/// Q = S(center, radius) intersected with the object cloud: positions, in cloud order.
std::vector<std::uint32_t> sphere_points(const std::vector<Vec3>& points, const Vec3& center, float radius);

/// One representative per voxel of edge `leaf_m` (grid aligned to the origin,
/// like PCL's VoxelGrid): the member nearest the voxel's centroid, so that
/// every candidate contact is a measured point. Voxels in order of first member.
std::vector<std::uint32_t> voxel_representatives(const std::vector<Vec3>& points,
                                                 const std::vector<std::uint32_t>& members, float leaf_m);

}  // namespace geograsp
