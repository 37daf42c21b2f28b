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

  // Cells sized so that the 27 cells around a point of a surface hold a few
  // times k points: a first grid measures the occupancy, the second is sized from it.
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const float extent = (hi - lo).maxCoeff();
  float cell = extent > 0 && std::isfinite(extent) ? extent / 32.0f : 1e-3f;
  {
    const detail::SpatialGrid probe(points, all, cell);
    const float per_cell = float(n) / float(probe.cell_count());
    cell *= std::sqrt(float(k) / 2.0f / per_cell);  // occupancy grows with the square of the edge on a surface
    if (!(cell > 0) || !std::isfinite(cell)) cell = 1e-3f;
  }
  const detail::SpatialGrid grid(points, all, cell);

  // Cell by cell: the candidates of every point of a cell are the points of
  // the surrounding block, gathered once; the block grows until the k-th
  // nearest neighbour is provably inside it.
  std::vector<double> mean_distance(n);
  std::vector<Vec3> block;
  std::vector<float> d2;
  for (std::size_t c = 0; c < grid.cell_count(); ++c) {
    const auto& cc = grid.cell_coords(c);
    for (std::int32_t ring = 1;; ++ring) {
      block.clear();
      const double block_cells = std::pow(2.0 * ring + 1.0, 3);
      if (ring > 1 && block_cells > 27.0 * double(grid.cell_count())) {
        block = points;  // sparse, far-flung points: cheaper to take them all
      } else {
        for (std::int32_t dx = -ring; dx <= ring; ++dx)
          for (std::int32_t dy = -ring; dy <= ring; ++dy)
            for (std::int32_t dz = -ring; dz <= ring; ++dz) {
              const std::int64_t b = grid.find({cc[0] + dx, cc[1] + dy, cc[2] + dz});
              if (b < 0) continue;
              for (std::uint32_t sl = grid.begin(std::size_t(b)); sl < grid.end(std::size_t(b)); ++sl)
                block.push_back(grid.point(sl));
            }
      }
      // Points outside the block are farther than `reach` from any point of cell c.
      const float reach = float(ring) * cell;
      // n >= k + 1, so a block holding every point always completes.
      bool complete = block.size() >= k + 1;
      if (complete) {
        for (std::uint32_t sl = grid.begin(c); sl < grid.end(c); ++sl) {
          const Vec3& q = grid.point(sl);
          d2.resize(block.size());
          for (std::size_t j = 0; j < block.size(); ++j) d2[j] = (block[j] - q).squaredNorm();
          std::nth_element(d2.begin(), d2.begin() + std::ptrdiff_t(k), d2.end());
          if (d2[k] > reach * reach && block.size() < n) {
            complete = false;
            break;
          }
          // The k + 1 smallest include the point itself (distance 0).
          std::sort(d2.begin(), d2.begin() + std::ptrdiff_t(k) + 1);
          double sum = 0.0;
          for (std::size_t j = 1; j <= k; ++j) sum += std::sqrt(double(d2[j]));
          mean_distance[grid.member(sl)] = sum / double(k);
        }
      }
      if (complete) break;
    }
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
