// Small geometric types shared by the stages.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/result.hpp"

namespace geograsp {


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
