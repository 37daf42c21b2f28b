// Stage 4b: centroid c and main axis v of one object by principal component
// analysis (paper, "Grasping areas"), and its oriented bounding box (the
// collision box of the paper's planning scene).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geograsp/cloud.hpp"

namespace geograsp {

struct OrientedBox {
  Vec3 center = Vec3::Zero();
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();  ///< columns: major (= v), middle, minor; right-handed
  Vec3 size_m = Vec3::Zero();                          ///< full extent along each axis
};

struct ObjectAxis {
  Vec3 centroid = Vec3::Zero();
  Vec3 axis = Vec3::UnitX();                              ///< v, unit length, sign by the rule below
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  ///< of the covariance, descending (m^2)
  OrientedBox box;
  bool degenerate = false;  ///< no spread along any direction (all points equal)
};

/// PCA of the object's points. The sign of v is fixed so that output is stable:
/// standing objects (v closer to the table normal than to the table plane)
/// point v up, along the table normal; lying objects point v along +X_C, or
/// along +Z_C when v is nearer Z_C than X_C.
ObjectAxis object_axis(const std::vector<Vec3>& points, const Vec3& table_normal);

}  // namespace geograsp
