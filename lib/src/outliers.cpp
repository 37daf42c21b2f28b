#include "geograsp/outliers.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "spatial_grid.hpp"

namespace geograsp {

std::vector<std::uint32_t> remove_statistical_outliers(const std::vector<Vec3>& points, std::size_t k,
                                                       double stddev_mult) {
  const std::size_t n = points.size();
  std::vector<std::uint32_t> all(n);
  std::iota(all.begin(), all.end(), 0u);
  if (k == 0 || n < k + 1) return all;

  // Cell edge from the cloud's extent, aiming at about k points in the 3x3
  // cells around a point of a surface.
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 ext = (hi - lo).cwiseMax(1e-6f);
  // Surface area of the box, as if the points covered its faces evenly.
  const float area = 2.0f * (ext.x() * ext.y() + ext.y() * ext.z() + ext.x() * ext.z());
  const float spacing2 = area / float(n);
  float cell = std::sqrt(spacing2 * float(k) / 9.0f);
  if (!(cell > 1e-6f) || !std::isfinite(cell)) cell = 1e-3f;
  const detail::SpatialGrid grid(points, all, cell);

  std::vector<double> mean_distance(n);
  std::vector<std::pair<float, std::uint32_t>> nn;
  for (std::size_t i = 0; i < n; ++i) {
    grid.nearest(points[i], k + 1, nn);  // the point itself comes first, at distance 0
    double sum = 0.0;
    for (std::size_t j = 1; j < nn.size(); ++j) sum += std::sqrt(double(nn[j].first));
    mean_distance[i] = sum / double(k);
  }
  double sum = 0.0, sum2 = 0.0;
  for (double d : mean_distance) sum += d, sum2 += d * d;
  const double mean = sum / double(n);
  const double variance = std::max(0.0, (sum2 - sum * sum / double(n)) / double(n - 1));
  const double threshold = mean + stddev_mult * std::sqrt(variance);

  std::vector<std::uint32_t> kept;
  kept.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (mean_distance[i] <= threshold) kept.push_back(std::uint32_t(i));
  return kept;
}

}  // namespace geograsp
