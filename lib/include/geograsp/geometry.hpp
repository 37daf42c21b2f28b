// Small geometric types shared by the stages.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geograsp/cloud.hpp"

namespace geograsp {

/// The plane normal . p + offset = 0, with a unit normal.
struct Plane {
  Vec3 normal = Vec3::UnitZ();
  float offset = 0.0f;
  /// normal . (x, y, z) + offset, added in one fixed order (Eigen's for a dot of three).
  float signed_distance(float x, float y, float z) const {
    return (normal.x() * x + (normal.y() * y + normal.z() * z)) + offset;
  }
  float signed_distance(const Vec3& p) const { return signed_distance(p.x(), p.y(), p.z()); }
};

/// Mean and covariance of a set of points, accumulated in double precision.
struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::size_t count = 0;
};

/// Moments of points[indices[...]] (all points when indices is null).
Moments moments(const std::vector<Vec3>& points, const std::vector<std::uint32_t>* indices = nullptr);

/// Eigen-decomposition of a covariance: eigenvalues ascending, eigenvectors as columns.
struct Eigen3 {
  Eigen::Vector3d values;
  Eigen::Matrix3d vectors;
};
Eigen3 eigen_decompose(const Eigen::Matrix3d& covariance);

}  // namespace geograsp
