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
/// The same for points[indices[0 .. count)].
Moments moments(const std::vector<Vec3>& points, const std::uint32_t* indices, std::size_t count);

/// Eigen-decomposition of a covariance: eigenvalues ascending, eigenvectors as columns.
struct Eigen3 {
  Eigen::Vector3d values;
  Eigen::Matrix3d vectors;
};
Eigen3 eigen_decompose(const Eigen::Matrix3d& covariance);

/// Convex hull of points in a plane, counter-clockwise, without repeating the
/// first vertex (Andrew's monotone chain); fewer than 3 points come back as given.
std::vector<Eigen::Vector2f> convex_hull(std::vector<Eigen::Vector2f> points);
/// The same for points already sorted by x, then y.
std::vector<Eigen::Vector2f> convex_hull_of_sorted(const std::vector<Eigen::Vector2f>& points);

/// Area and centroid of a simple polygon (counter-clockwise: positive area).
struct PolygonMoments {
  double area = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};
PolygonMoments polygon_moments(const std::vector<Eigen::Vector2f>& polygon);

}  // namespace geograsp
