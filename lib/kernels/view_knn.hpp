// Exact k-nearest-neighbour distance sums for camera-frame clouds, on a grid over
// the image plane (x/z, y/z). A 3D ball of radius d around q projects into a disc
// of radius f d sqrt(1 + (x/z)^2 + (y/z)^2) / (z - d) around q's projection, so
// the points within d of q are all in the cells that disc touches. Surfaces seen
// by a camera fill this grid evenly, so each query reads about a hundred points,
// wherever they are.
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/ball_scan.hpp"
#include "geograsp/cloud.hpp"

namespace geograsp::detail {

/// Sums of distances that do not depend on the order of their terms: each
/// distance is rounded to a multiple of 1/scale (scale a power of two fitted to
/// the cloud's extent, finer than a float's resolution there) and the integers
/// are added, so the grid and the k-d tree give the same sum bit for bit
/// whatever order they find the neighbours in.
class RootSum {
 public:
  RootSum(const std::vector<Vec3>& points, std::size_t terms);
  /// The sum of sqrt(a[i]) over i < na and of sqrt(b[i]) over i < nb (na + nb <= terms).
  double operator()(const double* a, std::size_t na, const double* b = nullptr, std::size_t nb = 0) const;

 private:
  double scale_ = 1;
};

class ViewGrid {
 public:
  /// Usable when every point is finite and at least 5 cm in front of the camera.
  static bool usable(const std::vector<Vec3>& points);
  explicit ViewGrid(const std::vector<Vec3>& points);

  /// For every point i: the sum of the distances to its k + 1 nearest points
  /// (itself among them, at distance 0); answered[i] is false where the grid
  /// could not bound the query (its ball reaches the camera, or cells crowded
  /// with coincident points). Visits the points cell by cell and starts each
  /// query from its neighbour's k-th distance: about 1.2 k candidates each.
  /// threads > 1 splits the queries (objects of a few thousand points and more);
  /// simd = false keeps to the scalar distance scan (the same results).
  void neighbour_distance_sums(std::size_t k, const RootSum& sum, std::vector<double>& sums,
                               std::vector<char>& answered, int threads = 1, bool simd = true) const;

 private:
  const std::vector<Vec3>& pts_;
  double f_ = 1, fx_ = 1, u0_ = 0, v0_ = 0;  // rows, columns per unit of y/z, x/z
  int w_ = 1, h_ = 1;
  std::vector<std::uint32_t> start_, order_;  // points of cell c: order_[start_[c] .. start_[c+1])
  void cell_of(double x, double y, double z, double& u, double& v) const;  // image-plane position, in cells
  void answer_queries(std::uint32_t first, std::uint32_t last, std::size_t k, const RootSum& sum,
                      const ScanPoints& coords, BallScan scan, std::vector<double>& sums,
                      std::vector<char>& answered) const;
};

}  // namespace geograsp::detail
