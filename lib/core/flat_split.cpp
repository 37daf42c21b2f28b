#include "core/flat_split.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "core/clusters.hpp"

namespace geograsp {
namespace {

// The things a cluster is cut into: each point's (by its place in the cluster) and each thing's level.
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

// Pixels of a cluster (or of a part of one) in their bounding box on the image grid.
struct ClusterGrid {
  std::uint32_t u0, v0;
  int w = 0, h = 0;
  std::vector<int> slot;  // the point at each pixel of the box (its place in `cluster`), or -1
  std::vector<int> x, y;  // each point's pixel in the box
  ClusterGrid(const std::vector<std::uint32_t>& cluster, std::uint32_t width, std::uint32_t height)
      : u0(width), v0(height), x(cluster.size()), y(cluster.size()) {
    std::uint32_t u1 = 0, v1 = 0;
    for (std::uint32_t i : cluster) {
      const std::uint32_t u = i % width, v = i / width;
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    w = int(u1 - u0 + 1), h = int(v1 - v0 + 1);
    slot.assign(std::size_t(w) * std::size_t(h), -1);
    for (std::size_t k = 0; k < cluster.size(); ++k) {
      x[k] = int(cluster[k] % width - u0), y[k] = int(cluster[k] / width - v0);
      slot[std::size_t(y[k]) * std::size_t(w) + std::size_t(x[k])] = int(k);
    }
  }
  int at(int xx, int yy) const {  // the cluster's point at a pixel of the box, or -1
    return xx < 0 || yy < 0 || xx >= w || yy >= h ? -1 : slot[std::size_t(yy) * std::size_t(w) + std::size_t(xx)];
  }
};

constexpr int kDx[4] = {1, -1, 0, 0}, kDy[4] = {0, 0, 1, -1};

// Each point's height smoothed: the median over its window ((2 r + 1) pixels square) of the cluster's
// pixels; only for the points no higher than `cap`, the others +infinity.
std::vector<float> smoothed_heights(const ClusterGrid& g, const std::vector<float>& h, float cap, int r) {
  std::vector<float> smooth(h.size(), std::numeric_limits<float>::infinity()), window;
  for (std::size_t k = 0; k < h.size(); ++k) {
    if (!(h[k] <= cap)) continue;
    window.clear();
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (const int j = g.at(g.x[k] + dx, g.y[k] + dy); j >= 0) window.push_back(h[std::size_t(j)]);
    smooth[k] = median_of(window);
  }
  return smooth;
}

// Level regions among the points whose smoothed height is finite: 4-neighbours within
// kFlatLevelTolerance_m, breadth first from each unvisited point in order; region(id, members) is called
// for each, and `region_of` holds each point's id (-1: none).
template <class OnRegion>
void level_regions(const ClusterGrid& g, const std::vector<float>& smooth, std::vector<int>& region_of,
                   OnRegion&& region) {
  const std::size_t n = smooth.size();
  region_of.assign(n, -1);
  std::vector<std::size_t> members;
  std::deque<std::size_t> queue;
  int id = 0;
  for (std::size_t k0 = 0; k0 < n; ++k0) {
    if (region_of[k0] >= 0 || !std::isfinite(smooth[k0])) continue;
    members.clear();
    region_of[k0] = id;
    queue.push_back(k0);
    while (!queue.empty()) {
      const std::size_t k = queue.front();
      queue.pop_front();
      members.push_back(k);
      for (int d = 0; d < 4; ++d) {
        const int j = g.at(g.x[k] + kDx[d], g.y[k] + kDy[d]);
        if (j < 0 || region_of[std::size_t(j)] >= 0 || !std::isfinite(smooth[std::size_t(j)])) continue;
        if (!(std::abs(smooth[std::size_t(j)] - smooth[k]) < float(kFlatLevelTolerance_m))) continue;
        region_of[std::size_t(j)] = id;
        queue.push_back(std::size_t(j));
      }
    }
    region(id++, members);
  }
}

// The median of the smoothed heights of `members`.
double level_of(const std::vector<float>& smooth, const std::vector<std::size_t>& members) {
  std::vector<float> v;
  v.reserve(members.size());
  for (std::size_t k : members) v.push_back(smooth[k]);
  return double(median_of(v));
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

  const ClusterGrid g(cluster, width, height);
  const std::vector<float> smooth = smoothed_heights(g, h, std::numeric_limits<float>::max(), kFlatMedianRadius_px);

  // Level tops: the regions of kFlatTopPoints pixels or more.
  struct Top {
    double level;
    int region;
  };
  std::vector<Top> tops;
  std::vector<std::vector<std::size_t>> members;
  std::vector<int> region;
  level_regions(g, smooth, region, [&](int id, const std::vector<std::size_t>& m) {
    members.emplace_back();
    if (m.size() < kFlatTopPoints) return;  // no top: its pixels are only filled
    members.back() = m;
    tops.push_back({level_of(smooth, m), id});
  });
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
  std::deque<std::size_t> queue;
  for (int th = 0; th < int(t.levels.size()); ++th)
    for (std::size_t k = 0; k < n; ++k)
      if (owner[k] == th) queue.push_back(k);
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    for (int d = 0; d < 4; ++d) {
      const int j = g.at(g.x[k] + kDx[d], g.y[k] + kDy[d]);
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

// split_low_flats for one cluster: two things, the low flat one (owner 0, at its top's level) and the
// rest (owner 1, level +infinity); none when it is not cut.
Things low_flat_of(const std::vector<Vec3>& pts, std::uint32_t width, std::uint32_t height,
                   const std::vector<std::uint32_t>& cluster, const Plane& table, const ClusterSettings& s) {
  const std::size_t n_all = cluster.size();
  const std::size_t min_top = std::size_t(2 * std::max<std::int64_t>(1, s.min_points));  // also the least cluster
  if (!(s.low_flat_max_m > 0) || width == 0 || std::size_t(width) * height != pts.size() || n_all < min_top) return {};
  // The cluster's heights; and the box of the pixels a thing may hold (no higher than low_flat_max_m and
  // a step), kLowFlatMedianRadius_px + 1 wider on each side: every pixel a thing, its smoothing and its
  // growth look at lies in it.
  std::vector<float> h_all(n_all);
  std::size_t high = 0, low = 0;
  const float reach = float(s.low_flat_max_m + s.flat_step_m);
  const float tall = std::max(float(s.flat_max_m), reach);  // a taller one: beyond the flat cut's and the thing's
  std::int64_t u0 = width, u1 = -1, v0 = height, v1 = -1;
  for (std::size_t k = 0; k < n_all; ++k) {
    const float hk = h_all[k] = table.signed_distance(pts[cluster[k]]);
    high += !(hk <= tall);
    low += hk <= float(s.low_flat_max_m);
    if (!(hk <= reach)) continue;
    const std::int64_t u = cluster[k] % width, v = cluster[k] / width;
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  if (50 * high <= n_all || low < min_top) return {};  // flat (nothing taller), or no top this low
  const std::int64_t margin = kLowFlatMedianRadius_px + 1;
  u0 -= margin, u1 += margin, v0 -= margin, v1 += margin;
  std::vector<std::uint32_t> pixels;  // the cluster's in the box
  std::vector<std::size_t> place;     // their places in the cluster
  std::vector<float> h;
  for (std::size_t k = 0; k < n_all; ++k) {
    const std::int64_t u = cluster[k] % width, v = cluster[k] / width;
    if (u < u0 || u > u1 || v < v0 || v > v1) continue;
    pixels.push_back(cluster[k]), place.push_back(k), h.push_back(h_all[k]);
  }
  const std::size_t n = pixels.size();
  const ClusterGrid g(pixels, width, height);
  const std::vector<float> smooth = smoothed_heights(g, h, float(s.low_flat_max_m), kLowFlatMedianRadius_px);
  std::vector<int> region;
  std::vector<char> best, grown(n);
  std::size_t best_top = 0;
  double best_level = 0;
  std::deque<std::size_t> queue;
  level_regions(g, smooth, region, [&](int id, const std::vector<std::size_t>& top) {
    if (top.size() < min_top || top.size() <= best_top) return;
    // A face, not a row along a wall: half of its pixels or more have the one above or below in it.
    std::size_t stacked = 0;
    for (std::size_t k : top) {
      const int up = g.at(g.x[k], g.y[k] - 1), down = g.at(g.x[k], g.y[k] + 1);
      stacked += (up >= 0 && region[std::size_t(up)] == id) || (down >= 0 && region[std::size_t(down)] == id);
    }
    if (2 * stacked < top.size()) return;
    const double level = level_of(smooth, top);
    if (level < s.flat_step_m) return;
    // The thing: the top, and the cluster's pixels reached from it no higher than its level and a step.
    std::fill(grown.begin(), grown.end(), 0);
    std::size_t size = top.size();
    for (std::size_t k : top) grown[k] = 1, queue.push_back(k);
    const float limit = float(level + s.flat_step_m);
    while (!queue.empty()) {
      const std::size_t k = queue.front();
      queue.pop_front();
      for (int d = 0; d < 4; ++d) {
        const int j = g.at(g.x[k] + kDx[d], g.y[k] + kDy[d]);
        if (j < 0 || grown[std::size_t(j)] || !(h[std::size_t(j)] <= limit)) continue;
        grown[std::size_t(j)] = 1, ++size;
        queue.push_back(std::size_t(j));
      }
    }
    if (!within_size_limits(size, s) || !within_size_limits(n_all - size, s)) return;
    best = grown, best_top = top.size(), best_level = level;
  });
  if (best.empty()) return {};
  Things t;
  t.levels = {best_level, std::numeric_limits<double>::infinity()};
  t.owner.assign(n_all, 1);
  for (std::size_t k = 0; k < n; ++k)
    if (best[k]) t.owner[place[k]] = 0;
  return t;
}

}  // namespace

std::vector<double> flat_levels(const std::vector<Vec3>& pts, std::uint32_t width, std::uint32_t height,
                                const std::vector<std::uint32_t>& cluster, const Plane& table,
                                const ClusterSettings& s) {
  return things_of(pts, width, height, cluster, table, s).levels;
}

namespace {

// Each cluster cut into the things cut(cluster) finds (whole when none), largest first.
template <class Cut>
std::vector<std::vector<std::uint32_t>> split_each(std::vector<std::vector<std::uint32_t>> clusters, Cut&& cut) {
  std::vector<std::vector<std::uint32_t>> out;
  for (std::vector<std::uint32_t>& c : clusters) {
    const Things t = cut(c);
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

}  // namespace

std::vector<std::vector<std::uint32_t>> split_flat_levels(const std::vector<Vec3>& pts, std::uint32_t width,
                                                          std::uint32_t height,
                                                          std::vector<std::vector<std::uint32_t>> clusters,
                                                          const Plane& table, const ClusterSettings& s) {
  return split_each(std::move(clusters),
                    [&](const std::vector<std::uint32_t>& c) { return things_of(pts, width, height, c, table, s); });
}

std::vector<std::vector<std::uint32_t>> split_low_flats(const std::vector<Vec3>& pts, std::uint32_t width,
                                                        std::uint32_t height,
                                                        std::vector<std::vector<std::uint32_t>> clusters,
                                                        const Plane& table, const ClusterSettings& s) {
  return split_each(std::move(clusters),
                    [&](const std::vector<std::uint32_t>& c) { return low_flat_of(pts, width, height, c, table, s); });
}

}  // namespace geograsp
