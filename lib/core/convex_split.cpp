#include "core/convex_split.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "kernels/disjoint_sets.hpp"

namespace geograsp {

using detail::DisjointSets;

using Step = std::array<int, 2>;  // (du, dv) on the image grid
constexpr std::array<Step, 4> kFourNeighbours = {Step{1, 0}, Step{-1, 0}, Step{0, 1}, Step{0, -1}};
constexpr std::array<Step, 2> kForward = {Step{1, 0}, Step{0, 1}};  // each 4-neighbour pair once
constexpr std::array<Step, 4> kAcross = {Step{1, 0}, Step{0, 1}, Step{1, 1}, Step{1, -1}};  // boundary directions

std::vector<std::vector<std::uint32_t>> split_concave(const std::vector<Vec3>& pts, std::uint32_t width,
                                                      std::uint32_t height,
                                                      const std::vector<std::vector<std::uint32_t>>& clusters,
                                                      const ClusterSettings& s) {
  const std::size_t n = pts.size();
  if (height <= 1 || std::size_t(width) * height != n || clusters.empty()) return clusters;
  const int W = int(width), H = int(height);
  constexpr std::int32_t kNone = -1;
  std::vector<std::int32_t> owner(n, kNone);
  for (std::size_t c = 0; c < clusters.size(); ++c)
    for (std::uint32_t i : clusters[c]) owner[i] = std::int32_t(c);
  // The pixel (u, v) of the same cluster, or -1.
  auto same = [&](std::uint32_t i, int du, int dv) -> std::int64_t {
    const int u = int(i % width) + du, v = int(i / width) + dv;
    if (u < 0 || v < 0 || u >= W || v >= H) return -1;
    const std::size_t j = std::size_t(v) * width + std::size_t(u);
    return owner[j] == owner[i] ? std::int64_t(j) : -1;
  };

  // Normals: central differences across one pixel, averaged over a window.
  const int h = 1, r = int(s.normal_window_px) / 2;
  std::vector<Vec3> raw(n, Vec3::Zero()), normal(n, Vec3::Zero());
  for (const auto& c : clusters)
    for (std::uint32_t i : c) {
      const std::int64_t a = same(i, h, 0), b = same(i, -h, 0), d = same(i, 0, h), e = same(i, 0, -h);
      const Vec3 dx = (a >= 0 ? pts[std::size_t(a)] : pts[i]) - (b >= 0 ? pts[std::size_t(b)] : pts[i]);
      const Vec3 dy = (d >= 0 ? pts[std::size_t(d)] : pts[i]) - (e >= 0 ? pts[std::size_t(e)] : pts[i]);
      if ((a < 0 && b < 0) || (d < 0 && e < 0)) continue;
      Vec3 m = dx.cross(dy);
      if (!(m.squaredNorm() > 0)) continue;
      m.normalize();
      raw[i] = m.dot(pts[i]) > 0 ? Vec3(-m) : m;  // towards the camera
    }
  for (const auto& c : clusters)
    for (std::uint32_t i : c) {
      Vec3 sum = Vec3::Zero();
      for (int dv = -r; dv <= r; ++dv)
        for (int du = -r; du <= r; ++du) {
          const std::int64_t j = same(i, du, dv);
          if (j >= 0) sum += raw[std::size_t(j)];
        }
      if (sum.squaredNorm() > 0) normal[i] = sum.normalized();
    }

  // Boundary pixels: the normals k pixels before and after turn towards each other by more than the tolerance.
  const int k = int(s.normal_step_px);
  const float cos_max = float(std::cos(s.concavity_rad));
  std::vector<char> boundary(n, 0);
  for (const auto& c : clusters)
    for (std::uint32_t i : c) {
      for (const auto& dir : kAcross) {
        const std::int64_t a = same(i, -k * dir[0], -k * dir[1]), b = same(i, k * dir[0], k * dir[1]);
        if (a < 0 || b < 0) continue;
        const Vec3 &na = normal[std::size_t(a)], &nb = normal[std::size_t(b)];
        if (na.isZero() || nb.isZero() || na.dot(nb) >= cos_max) continue;
        if ((na - nb).dot(pts[std::size_t(a)] - pts[std::size_t(b)]) < 0) {
          boundary[i] = 1;
          break;
        }
      }
    }

  // Regions: 4-connected, depth-continuous pixels off the boundary.
  const float tol2 = float(s.tolerance_m * s.tolerance_m);
  auto joined = [&](std::uint32_t i, std::int64_t j) {
    return j >= 0 && (pts[i] - pts[std::size_t(j)]).squaredNorm() <= tol2;
  };
  DisjointSets sets(n);
  for (const auto& c : clusters)
    for (std::uint32_t i : c) {
      if (boundary[i]) continue;
      for (const auto& dir : kForward) {
        const std::int64_t j = same(i, dir[0], dir[1]);
        if (joined(i, j) && !boundary[std::size_t(j)]) sets.unite(i, std::uint32_t(j));
      }
    }
  // Boundary pixels join the region next to them, growing out from the regions.
  std::vector<std::uint32_t> frontier, next;
  std::vector<char> placed(n, 0);
  for (const auto& c : clusters)
    for (std::uint32_t i : c)
      if (!boundary[i]) placed[i] = 1, frontier.push_back(i);
  while (!frontier.empty()) {
    next.clear();
    for (std::uint32_t i : frontier)
      for (const auto& dir : kFourNeighbours) {
        const std::int64_t j = same(i, dir[0], dir[1]);
        if (!joined(i, j) || placed[std::size_t(j)]) continue;
        placed[std::size_t(j)] = 1;
        sets.unite(sets.find(i), std::uint32_t(j));
        next.push_back(std::uint32_t(j));
      }
    std::sort(next.begin(), next.end());  // the same growth whatever the order of the clusters
    frontier.swap(next);
  }
  // Small regions join the neighbour they touch most (same cluster, depth-continuous), smallest first.
  const std::size_t min_points = std::size_t(std::max<std::int64_t>(1, s.min_points));
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<std::uint32_t> size(n, 0);
    for (const auto& c : clusters)
      for (std::uint32_t i : c) ++size[sets.find(i)];
    std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts;  // (small region, neighbour region)
    for (const auto& c : clusters)
      for (std::uint32_t i : c) {
        const std::uint32_t ri = sets.find(i);
        if (size[ri] >= min_points) continue;
        for (const auto& dir : kFourNeighbours) {
          const std::int64_t j = same(i, dir[0], dir[1]);
          if (!joined(i, j)) continue;
          const std::uint32_t rj = sets.find(std::uint32_t(j));
          if (rj != ri) contacts.emplace_back(ri, rj);
        }
      }
    if (contacts.empty()) break;
    std::sort(contacts.begin(), contacts.end());
    // For each small region (ascending by root), the neighbour with the most contacts (ties: the larger, then the lower root).
    for (std::size_t a = 0; a < contacts.size();) {
      std::size_t b = a;
      std::uint32_t best = contacts[a].second, best_count = 0;
      while (b < contacts.size() && contacts[b].first == contacts[a].first) {
        std::size_t e = b;
        while (e < contacts.size() && contacts[e] == contacts[b]) ++e;
        const std::uint32_t count = std::uint32_t(e - b), rj = contacts[b].second;
        if (count > best_count || (count == best_count && size[rj] > size[best])) best = rj, best_count = count;
        b = e;
      }
      sets.unite(contacts[a].first, best);
      a = b;
    }
  }

  // Regions as clusters, sizes as euclidean_clusters', largest first, ties by first index.
  std::vector<std::vector<std::uint32_t>> out;
  std::vector<std::int64_t> slot(n, -1);
  std::vector<std::uint32_t> all;
  for (const auto& c : clusters) all.insert(all.end(), c.begin(), c.end());
  std::sort(all.begin(), all.end());
  for (std::uint32_t i : all) {
    const std::uint32_t root = sets.find(i);
    if (slot[root] < 0) slot[root] = std::int64_t(out.size()), out.emplace_back();
    out[std::size_t(slot[root])].push_back(i);
  }
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](const std::vector<std::uint32_t>& c) {
                             return std::int64_t(c.size()) < s.min_points || std::int64_t(c.size()) > s.max_points;
                           }),
            out.end());
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return out;
}

}  // namespace geograsp
