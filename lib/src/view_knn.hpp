// Exact k-nearest-neighbour distance sums for camera-frame clouds, on a grid over
// the image plane (x/z, y/z). A 3D ball of radius d around p projects into a
// window of at most f d (1 + max(|x|,|y|)/z) / (z - d) cells around p's cell, so
// once the k-th distance found in a window is small enough for that window to
// hold its ball, the answer is exact. Surfaces seen by a camera fill this grid
// evenly, so each query reads about a hundred points, wherever they are.
#pragma once

#include <cstdint>
#include <vector>

#include "geograsp/cloud.hpp"

namespace geograsp::detail {

class ViewGrid {
 public:
  /// Usable when every point is finite and at least 5 cm in front of the camera.
  static bool usable(const std::vector<Vec3>& points);
  explicit ViewGrid(const std::vector<Vec3>& points);

  /// For every point i: the sum of the square roots of its k + 1 smallest
  /// squared distances but the first (itself), summed in ascending order, as
  /// remove_statistical_outliers does with the k-d tree; answered[i] is false
  /// where the grid could not bound the query. Visits the points cell by cell
  /// and starts each query from its neighbour's radius: a few comparisons per
  /// candidate.
  void neighbour_distance_sums(std::size_t k, std::vector<double>& sums, std::vector<char>& answered) const;

 private:
  const std::vector<Vec3>& pts_;
  double f_ = 1, u0_ = 0, v0_ = 0;
  int w_ = 1, h_ = 1;
  std::vector<std::uint32_t> start_, order_;  // points of cell c: order_[start_[c] .. start_[c+1])
  void cell_of(const Vec3& p, double& u, double& v) const;
};

}  // namespace geograsp::detail
