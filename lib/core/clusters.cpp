#include "core/clusters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "kernels/disjoint_sets.hpp"
#include "kernels/parallel.hpp"
#include "kernels/spatial_grid.hpp"

namespace geograsp {
namespace {

constexpr std::size_t kCellsPerThread = 500;  // fewer: a thread costs more than it saves
using detail::DisjointSets;

}  // namespace

std::vector<std::vector<std::uint32_t>> euclidean_clusters(const std::vector<Vec3>& points,
                                                           const std::vector<std::uint32_t>& candidates,
                                                           const ClusterSettings& s, int threads,
                                                           std::uint32_t image_width) {
  std::vector<std::vector<std::uint32_t>> clusters;
  if (candidates.empty()) return clusters;
  const float tol = float(s.tolerance_m);
  const float tol2 = tol * tol;
  // Cells small enough that any two points of one cell are closer than the
  // tolerance: each cell is connected by itself, and two cells are joined as
  // soon as one pair of their points is.
  const float cell = tol / std::sqrt(3.0f) * 0.999f;
  const detail::SpatialGrid grid(points, candidates, cell);

  // Neighbour columns within reach (two cells per axis), one of each +/- pair,
  // each with the reach in z: the cells whose gap to a cell is below the tolerance.
  struct ColumnOffset {
    int dx, dy, dz_min, dz_max;
  };
  std::vector<ColumnOffset> offsets;
  for (int dx = 0; dx <= 2; ++dx)
    for (int dy = dx == 0 ? 0 : -2; dy <= 2; ++dy) {
      const float gx = float(std::max(dx - 1, 0)), gy = float(std::max(std::abs(dy) - 1, 0));
      int reach = -1;  // the largest |dz| within reach
      for (int dz = 0; dz <= 2; ++dz) {
        const float gz = float(std::max(dz - 1, 0));
        if ((gx * gx + gy * gy + gz * gz) * cell * cell < tol2) reach = dz;
      }
      if (reach < 0) continue;
      // The cell's own column: only the cells above it (the pair's other half is the cell below's).
      if (dx == 0 && dy == 0)
        offsets.push_back({0, 0, 1, reach});
      else
        offsets.push_back({dx, dy, -reach, reach});
    }

  // Bounds of each cell's points: cells whose points are too far apart are
  // skipped without comparing pairs (coincident points cost nothing).
  std::vector<std::pair<Vec3, Vec3>> bounds(grid.cell_count());
  for (std::size_t c = 0; c < grid.cell_count(); ++c) {
    Vec3 lo = grid.point(grid.begin(c)), hi = lo;
    for (std::uint32_t i = grid.begin(c); i < grid.end(c); ++i)
      lo = lo.cwiseMin(grid.point(i)), hi = hi.cwiseMax(grid.point(i));
    bounds[c] = {lo, hi};
  }
  auto box_gap2 = [&](std::size_t a, std::size_t b) {
    const Vec3 gap = (bounds[b].first - bounds[a].second).cwiseMax(bounds[a].first - bounds[b].second).cwiseMax(0.0f);
    return gap.squaredNorm();
  };

  // Join neighbouring cells with a pair of points within the tolerance; with
  // threads, each takes a contiguous share of the cells with its own sets, and
  // the shares' sets are merged: the components are the same.
  // The cells are visited column by column (the grid's column order), so each column's neighbour
  // columns are looked up once for all its cells.
  const auto join = [&](std::size_t first, std::size_t last, DisjointSets& sets) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> near(offsets.size());  // this column's neighbours
    std::int64_t at_x = std::numeric_limits<std::int64_t>::min(), at_y = 0;
    for (std::size_t k0 = first; k0 < last; ++k0) {
      const std::size_t a = grid.column_cell(std::uint32_t(k0));
      const auto& ca = grid.cell_coords(a);
      if (ca[0] != at_x || ca[1] != at_y) {
        at_x = ca[0], at_y = ca[1];
        for (std::size_t q = 0; q < offsets.size(); ++q) near[q] = grid.column(ca[0] + offsets[q].dx, ca[1] + offsets[q].dy);
      }
      for (std::size_t q = 0; q < offsets.size(); ++q) {
        const ColumnOffset& o = offsets[q];
        const auto [column_begin, column_end] = near[q];
        for (std::uint32_t k = column_begin; k < column_end; ++k) {  // the column's cells, in ascending z
          const std::uint32_t b = grid.column_cell(k);
          const std::int64_t dz = std::int64_t(grid.cell_coords(b)[2]) - ca[2];
          if (dz < o.dz_min) continue;
          if (dz > o.dz_max) break;
          if (sets.find(std::uint32_t(a)) == sets.find(b) || box_gap2(a, b) >= tol2) continue;
          bool joined = false;
          for (std::uint32_t i = grid.begin(a); i < grid.end(a) && !joined; ++i)
            for (std::uint32_t j = grid.begin(b); j < grid.end(b); ++j)
              if ((grid.point(i) - grid.point(j)).squaredNorm() < tol2) {
                joined = true;
                break;
              }
          if (joined) sets.unite(std::uint32_t(a), b);
        }
      }
    }
  };
  const std::size_t cells = grid.cell_count();
  // An organized cloud's neighbouring pixels closer than the tolerance join their cells first: each such
  // pair is one the search below would find, so the components are the same, and the search skips the
  // cell pairs already joined (most of them, on a surface) without comparing their points.
  DisjointSets seeded(cells);
  const bool in_order = std::is_sorted(candidates.begin(), candidates.end());
  if (image_width > 0 && points.size() % image_width == 0 && in_order) {
    const std::size_t n = candidates.size();
    const auto cell_of = [&](std::size_t m) { return grid.cell_of_member(m); };
    // Members in pixel order: the right neighbour is the next member, the one below found by a second
    // index moving forward with the first.
    std::size_t below = 0;
    for (std::size_t m = 0; m < n; ++m) {
      const std::uint32_t i = candidates[m];
      if (m + 1 < n && candidates[m + 1] == i + 1 && (i + 1) % image_width != 0 && cell_of(m + 1) != cell_of(m) &&
          (points[i] - points[i + 1]).squaredNorm() < tol2)
        seeded.unite(cell_of(m), cell_of(m + 1));
      const std::size_t down = std::size_t(i) + image_width;
      while (below < n && candidates[below] < down) ++below;
      if (below < n && candidates[below] == down && cell_of(below) != cell_of(m) &&
          (points[i] - points[down]).squaredNorm() < tol2)
        seeded.unite(cell_of(m), cell_of(below));
    }
  }
  const std::size_t shares = detail::share_count(cells, kCellsPerThread, threads);
  std::vector<DisjointSets> share_sets(shares, seeded);
  detail::parallel_for(shares, int(shares),
                       [&](std::size_t t) { join(cells * t / shares, cells * (t + 1) / shares, share_sets[t]); });
  DisjointSets& sets = share_sets[0];
  for (std::size_t t = 1; t < shares; ++t)
    for (std::size_t c = 0; c < cells; ++c) sets.unite(std::uint32_t(c), share_sets[t].find(std::uint32_t(c)));

  // Members by root cell, in candidate order.
  std::vector<std::int64_t> cluster_of(grid.cell_count(), -1);
  std::vector<std::size_t> sizes;
  for (std::size_t c = 0; c < grid.cell_count(); ++c) {
    const std::uint32_t root = sets.find(std::uint32_t(c));
    if (cluster_of[root] < 0) cluster_of[root] = std::int64_t(sizes.size()), sizes.push_back(0);
    cluster_of[c] = cluster_of[root];
    sizes[std::size_t(cluster_of[c])] += grid.end(c) - grid.begin(c);
  }
  std::vector<std::int64_t> kept(sizes.size(), -1);
  for (std::size_t k = 0; k < sizes.size(); ++k)
    if (within_size_limits(sizes[k], s)) {
      kept[k] = std::int64_t(clusters.size());
      clusters.emplace_back().reserve(sizes[k]);
    }
  for (std::size_t m = 0; m < candidates.size(); ++m) {
    const std::int64_t k = kept[std::size_t(cluster_of[grid.cell_of_member(m)])];
    if (k >= 0) clusters[std::size_t(k)].push_back(candidates[m]);
  }
  if (!in_order)
    for (auto& members : clusters) std::sort(members.begin(), members.end());
  order_largest_first(clusters);
  return clusters;
}

void order_largest_first(std::vector<std::vector<std::uint32_t>>& clusters) {
  std::sort(clusters.begin(), clusters.end(), [](const auto& x, const auto& y) {
    return x.size() != y.size() ? x.size() > y.size() : x.front() < y.front();
  });
}

}  // namespace geograsp
