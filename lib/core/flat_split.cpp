#include "core/flat_split.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "core/clusters.hpp"

namespace geograsp {
namespace {

// A flat cluster's things: each point's (by its place in the cluster) and each thing's level.
struct Things {
  std::vector<double> levels;
  std::vector<std::uint32_t> owner;
};

float median_of(std::vector<float>& v) {
  const std::size_t m = v.size() / 2;
  if (v.size() % 2 && v.size() <= 25) {  // a window's: the value of rank m, by counting (no branch inside)
    for (std::size_t i = 0; i < v.size(); ++i) {
      std::size_t below = 0, up_to = 0;
      for (std::size_t j = 0; j < v.size(); ++j) below += v[j] < v[i], up_to += v[j] <= v[i];
      if (below <= m && m < up_to) return v[i];
    }
  }
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(m), v.end());
  if (v.size() % 2) return v[m];
  return 0.5f * (*std::max_element(v.begin(), v.begin() + std::ptrdiff_t(m)) + v[m]);
}

Things things_of(const std::vector<Vec3>& pts, std::uint32_t width, std::uint32_t height,
                 const std::vector<std::uint32_t>& cluster, const Plane& table, const ClusterSettings& s) {
  const std::size_t n = cluster.size();
  if (!(s.flat_max_m > 0) || width == 0 || std::size_t(width) * height != pts.size() ||
      std::int64_t(n) < 2 * std::max<std::int64_t>(1, s.min_points))
    return {};
  std::vector<float> h(n);
  std::size_t high = 0;
  for (std::size_t k = 0; k < n; ++k) {
    h[k] = table.signed_distance(pts[cluster[k]]);
    high += !(h[k] <= float(s.flat_max_m));  // NaN counts as high
  }
  if (50 * high > n) return {};  // more than 2% above flat_max_m: not flat

  // The cluster's pixels in its bounding box on the grid.
  std::uint32_t u0 = width, u1 = 0, v0 = height, v1 = 0;
  for (std::uint32_t i : cluster) {
    const std::uint32_t u = i % width, v = i / width;
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  const int bw = int(u1 - u0 + 1), bh = int(v1 - v0 + 1);
  std::vector<int> slot(std::size_t(bw) * std::size_t(bh), -1);
  std::vector<int> x(n), y(n);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = int(cluster[k] % width - u0), y[k] = int(cluster[k] / width - v0);
    slot[std::size_t(y[k]) * std::size_t(bw) + std::size_t(x[k])] = int(k);
  }
  auto at = [&](int xx, int yy) {  // the cluster's point at a pixel of the box, or -1
    return xx < 0 || yy < 0 || xx >= bw || yy >= bh ? -1 : slot[std::size_t(yy) * std::size_t(bw) + std::size_t(xx)];
  };

  // Smoothed heights: the median over the window's pixels of the cluster.
  std::vector<float> smooth(n), window;
  const int r = kFlatMedianRadius_px;
  for (std::size_t k = 0; k < n; ++k) {
    window.clear();
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (const int j = at(x[k] + dx, y[k] + dy); j >= 0) window.push_back(h[std::size_t(j)]);
    smooth[k] = median_of(window);
  }

  // Level regions: 4-neighbours within the tolerance, breadth first from each unvisited pixel in order.
  constexpr int kDx[4] = {1, -1, 0, 0}, kDy[4] = {0, 0, 1, -1};
  std::vector<int> region(n, -1);
  struct Top {
    double level;
    int region;
  };
  std::vector<Top> tops;
  std::vector<std::vector<std::size_t>> members;
  std::deque<std::size_t> queue;
  for (std::size_t k0 = 0; k0 < n; ++k0) {
    if (region[k0] >= 0) continue;
    const int id = int(members.size());
    members.emplace_back();
    region[k0] = id;
    queue.push_back(k0);
    while (!queue.empty()) {
      const std::size_t k = queue.front();
      queue.pop_front();
      members.back().push_back(k);
      for (int d = 0; d < 4; ++d) {
        const int j = at(x[k] + kDx[d], y[k] + kDy[d]);
        if (j < 0 || region[std::size_t(j)] >= 0) continue;
        if (!(std::abs(smooth[std::size_t(j)] - smooth[k]) < float(kFlatLevelTolerance_m))) continue;
        region[std::size_t(j)] = id;
        queue.push_back(std::size_t(j));
      }
    }
    if (members.back().size() >= kFlatTopPoints) {
      window.clear();
      for (std::size_t k : members.back()) window.push_back(smooth[k]);
      tops.push_back({double(median_of(window)), id});
    } else {
      members.back().clear();  // no top: its pixels are only filled
    }
  }
  if (tops.size() < 2) return {};
  std::stable_sort(tops.begin(), tops.end(), [](const Top& a, const Top& b) { return a.level < b.level; });

  // Things: a gap of flat_step_m between tops (by level) starts the next.
  Things t;
  std::vector<int> thing_of_region(members.size(), -1);
  for (std::size_t q = 0; q < tops.size(); ++q) {
    if (q == 0 || tops[q].level - tops[q - 1].level >= s.flat_step_m) t.levels.push_back(tops[q].level);
    thing_of_region[std::size_t(tops[q].region)] = int(t.levels.size()) - 1;
  }
  if (t.levels.size() < 2) return {};

  // The other pixels: the thing of the nearest top on the grid (breadth first from every top's pixels,
  // the things in order, each top's pixels in the cluster's order); those none reaches, the lowest.
  std::vector<int> owner(n, -1);
  for (std::size_t q = 0; q < tops.size(); ++q)
    for (std::size_t k : members[std::size_t(tops[q].region)]) owner[k] = thing_of_region[std::size_t(tops[q].region)];
  for (int g = 0; g < int(t.levels.size()); ++g)
    for (std::size_t k = 0; k < n; ++k)
      if (owner[k] == g) queue.push_back(k);
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    for (int d = 0; d < 4; ++d) {
      const int j = at(x[k] + kDx[d], y[k] + kDy[d]);
      if (j < 0 || owner[std::size_t(j)] >= 0) continue;
      owner[std::size_t(j)] = owner[k];
      queue.push_back(std::size_t(j));
    }
  }
  std::vector<std::size_t> count(t.levels.size(), 0);
  t.owner.resize(n);
  for (std::size_t k = 0; k < n; ++k) t.owner[k] = std::uint32_t(std::max(owner[k], 0)), ++count[t.owner[k]];
  for (std::size_t c : count)
    if (!within_size_limits(c, s)) return {};
  return t;
}

}  // namespace

std::vector<double> flat_levels(const std::vector<Vec3>& pts, std::uint32_t width, std::uint32_t height,
                                const std::vector<std::uint32_t>& cluster, const Plane& table,
                                const ClusterSettings& s) {
  return things_of(pts, width, height, cluster, table, s).levels;
}

std::vector<std::vector<std::uint32_t>> split_flat_levels(const std::vector<Vec3>& pts, std::uint32_t width,
                                                          std::uint32_t height,
                                                          std::vector<std::vector<std::uint32_t>> clusters,
                                                          const Plane& table, const ClusterSettings& s) {
  std::vector<std::vector<std::uint32_t>> out;
  for (std::vector<std::uint32_t>& c : clusters) {
    const Things t = things_of(pts, width, height, c, table, s);
    if (t.levels.empty()) {
      out.push_back(std::move(c));
      continue;
    }
    std::vector<std::vector<std::uint32_t>> pieces(t.levels.size());
    for (std::size_t k = 0; k < c.size(); ++k) pieces[t.owner[k]].push_back(c[k]);
    for (auto& p : pieces) out.push_back(std::move(p));
  }
  order_largest_first(out);
  return out;
}

}  // namespace geograsp
