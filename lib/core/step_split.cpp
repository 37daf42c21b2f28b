#include "core/step_split.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>

#include "core/clusters.hpp"

namespace geograsp {
namespace {

constexpr std::size_t kMaxBands = 2048;  // 10 m: points higher still count for the pieces, not the outline
constexpr std::size_t kMaxOcclusionTests = 16;  // steps a cluster may test for what hides them: then no more cuts

// One band's outline: leftmost and rightmost across the view, nearest along it; each edge's point.
struct Outline {
  bool seen = false;
  std::array<float, 3> edge{};
  std::array<Vec3, 3> at{};
};

// A value and its point, ordered by value, then index.
struct Ranked {
  float value;
  std::uint32_t index;
  bool operator<(const Ranked& o) const { return value < o.value || (value == o.value && index < o.index); }
};

// The element of rank r (ascending) of v; v is reordered.
Ranked at_rank(std::vector<Ranked>& v, std::size_t r) {
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(r), v.end());
  return v[r];
}

struct Profile {
  std::vector<Outline> bands;
  std::vector<std::size_t> below;  // below[b]: the cluster's points in bands under b (all of them at the end)
};

// The cluster's bands; their outlines only when there are min_bands of them (a step needs two plateaus).
Profile profile(const std::vector<Vec3>& pts, const std::vector<std::uint32_t>& cluster, const Plane& table,
                const Vec3& across, const Vec3& along, std::size_t min_bands) {
  Profile pr;
  std::vector<std::uint32_t> band(cluster.size());
  std::size_t n_bands = 0;
  for (std::size_t i = 0; i < cluster.size(); ++i) {
    const double h = double(table.signed_distance(pts[cluster[i]]));
    const double b = std::floor(std::max(h, 0.0) / kStepBand_m);
    band[i] = b < double(kMaxBands) ? std::uint32_t(b) : std::uint32_t(kMaxBands);  // NaN: above every band
    if (band[i] < kMaxBands) n_bands = std::max<std::size_t>(n_bands, band[i] + 1);
  }
  std::vector<std::size_t> count(n_bands + 1, 0);
  for (std::uint32_t b : band) ++count[std::min<std::size_t>(b, n_bands)];
  pr.below.assign(n_bands + 1, 0);
  for (std::size_t b = 1; b <= n_bands; ++b) pr.below[b] = pr.below[b - 1] + count[b - 1];
  pr.bands.resize(n_bands);
  if (n_bands < min_bands) return pr;
  // The points band by band (a counting sort), then each band's percentiles (nearest rank; ties by index).
  std::vector<std::uint32_t> start(pr.below.begin(), pr.below.end()), order(pr.below.back());
  for (std::size_t i = 0; i < cluster.size(); ++i)
    if (band[i] < n_bands) order[start[band[i]]++] = cluster[i];
  std::vector<Ranked> v;
  for (std::size_t b = 0; b < n_bands; ++b) {
    if (count[b] < kStepBandPoints) continue;
    Outline& o = pr.bands[b];
    o.seen = true;
    const std::size_t lo = std::size_t(std::lround(0.02 * double(count[b] - 1)));
    const std::size_t hi = std::size_t(std::lround(0.98 * double(count[b] - 1)));
    for (int d = 0; d < 2; ++d) {  // across (edges 0 and 1), then along (edge 2)
      v.clear();
      for (std::size_t j = pr.below[b]; j < pr.below[b + 1]; ++j)
        v.push_back({pts[order[j]].dot(d == 0 ? across : along), order[j]});
      for (int k = d == 0 ? 0 : 2; k < (d == 0 ? 2 : 3); ++k) {
        const Ranked r = at_rank(v, k == 1 ? hi : lo);
        o.edge[std::size_t(k)] = r.value, o.at[std::size_t(k)] = pts[r.index];
      }
    }
  }
  return pr;
}

// The points above the table outside one cluster whose view directions come within `reach` (in x / z,
// y / z) of the cluster's own: whether something stands on the ray to a point near the cluster.
struct Occluders {
  std::vector<float> a, b, z;  // x / z, y / z, z
  Occluders(const std::vector<Vec3>& pts, const std::vector<std::uint32_t>& above,
            const std::vector<std::uint32_t>& cluster, float reach) {
    float a0 = INFINITY, a1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
    for (std::uint32_t i : cluster) {
      const Vec3& p = pts[i];
      if (!(p.z() > 0)) continue;
      a0 = std::min(a0, p.x() / p.z()), a1 = std::max(a1, p.x() / p.z());
      b0 = std::min(b0, p.y() / p.z()), b1 = std::max(b1, p.y() / p.z());
    }
    for (std::uint32_t i : above) {
      const Vec3& p = pts[i];
      if (!(p.z() > 0)) continue;
      const float pa = p.x() / p.z(), pb = p.y() / p.z();
      if (!(pa >= a0 - reach && pa <= a1 + reach && pb >= b0 - reach && pb <= b1 + reach)) continue;
      if (std::binary_search(cluster.begin(), cluster.end(), i)) continue;
      a.push_back(pa), b.push_back(pb), z.push_back(p.z());
    }
  }
  bool hide(const Vec3& q) const {
    if (!(q.z() > 0)) return false;
    const float qa = q.x() / q.z(), qb = q.y() / q.z(), r2 = float(kStepRayRadius_rad * kStepRayRadius_rad);
    const float nearer = q.z() + float(kStepOccluderMargin_m);
    int n = 0;
    for (std::size_t i = 0; i < z.size(); ++i)
      n += (a[i] - qa) * (a[i] - qa) + (b[i] - qb) * (b[i] - qb) <= r2 && z[i] < nearer;
    return n >= 2;
  }
};

struct Cutter {
  const Profile& pr;
  std::size_t plateau;
  float step_min, flatness;
  std::size_t min_points;
  std::array<Vec3, 3> direction;           // of each edge's coordinate
  std::function<bool(const Vec3&)> hidden;  // something else stands in front of this point
  std::vector<std::size_t> cuts{};          // bands cut through
  std::size_t tests_left = kMaxOcclusionTests;
  mutable std::vector<float> level_buffer{};

  // The median of edge k over bands [b, b + plateau) when they are all seen and vary by at most
  // flatness; else NaN.
  float plateau_level(std::size_t b, int k) const {
    std::vector<float>& v = level_buffer;
    v.clear();
    for (std::size_t j = b; j < b + plateau; ++j) {
      if (!pr.bands[j].seen) return NAN;
      v.push_back(pr.bands[j].edge[std::size_t(k)]);
    }
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    if (!(*hi - *lo <= flatness)) return NAN;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5f * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  }

  // Whether the step of edge k at band b is the view's: the plateau whose edge lies inside the other's
  // has, half way out to the other's edge, something else in front in half or more of its bands (an
  // object nearer the camera hides what may go on there).
  bool occluded(std::size_t b, int k, float under, float over) const {
    // Edge 0 (the leftmost) and 2 (the nearest) lie inside at the larger value, edge 1 at the smaller.
    const bool lower_inside = k == 1 ? under < over : under > over;
    const std::size_t first = lower_inside ? b - plateau : b + 1;
    const float shift = 0.5f * (lower_inside ? over - under : under - over);
    std::size_t n = 0;
    for (std::size_t j = first; j < first + plateau; ++j)
      n += hidden(pr.bands[j].at[std::size_t(k)] + shift * direction[std::size_t(k)]);
    return 2 * n >= plateau;
  }

  // Cuts bands [lo, hi): the largest step the view does not explain (ties: the lowest band), then
  // either side again.
  void cut(std::size_t lo, std::size_t hi) {
    if (hi - lo < 2 * plateau + 1) return;
    struct Step {
      float size;
      std::size_t band;
      int k;
      float under, over;
    };
    std::vector<Step> steps;
    for (std::size_t b = lo + plateau; b + plateau < hi; ++b) {
      // Both pieces within [lo, hi) keep min_points.
      if (pr.below[b] - pr.below[lo] < min_points || pr.below[hi] - pr.below[b + 1] < min_points) continue;
      for (int k = 0; k < 3; ++k) {
        const float under = plateau_level(b - plateau, k), over = plateau_level(b + 1, k);
        if (std::abs(over - under) >= step_min) steps.push_back({std::abs(over - under), b, k, under, over});
      }
    }
    std::stable_sort(steps.begin(), steps.end(), [](const Step& x, const Step& y) { return x.size > y.size; });
    for (const Step& st : steps) {
      if (tests_left == 0) return;
      --tests_left;
      if (occluded(st.band, st.k, st.under, st.over)) continue;
      cut(lo, st.band);
      cuts.push_back(st.band);
      cut(st.band + 1, hi);
      return;
    }
  }
};

}  // namespace

std::vector<double> step_heights(const std::vector<Vec3>& pts, const std::vector<std::uint32_t>& cluster,
                                 const Plane& table, const std::vector<std::uint32_t>& above,
                                 const ClusterSettings& s) {
  if (!(s.step_min_m > 0) || cluster.empty()) return {};
  const Vec3 up = table.normal.normalized();
  Vec3 across = Vec3::UnitX() - up.x() * up, along = Vec3::UnitZ() - up.z() * up;
  if (!(across.norm() > 1e-3f) || !(along.norm() > 1e-3f)) return {};
  across.normalize(), along.normalize();
  const std::size_t plateau = std::max<std::size_t>(1, std::size_t(std::lround(s.step_plateau_m / kStepBand_m)));
  const Profile pr = profile(pts, cluster, table, across, along, 2 * plateau + 1);
  // A probe lies within half the cluster's widest step of one of its points; seen from at least 5 cm,
  // that moves its view direction by at most reach.
  float nearest = INFINITY, widest = 0, steepest = 0;
  for (std::uint32_t i : cluster) {
    const Vec3& p = pts[i];
    if (!(p.z() > 0)) continue;
    nearest = std::min(nearest, p.z());
    steepest = std::max({steepest, std::abs(p.x() / p.z()), std::abs(p.y() / p.z())});
  }
  for (int k = 0; k < 3; ++k) {
    float least = INFINITY, most = -INFINITY;
    for (const Outline& o : pr.bands)
      if (o.seen) least = std::min(least, o.edge[std::size_t(k)]), most = std::max(most, o.edge[std::size_t(k)]);
    if (most >= least) widest = std::max(widest, most - least);
  }
  const float shift = 0.5f * widest, reach = float(kStepRayRadius_rad) +
                                               shift * (1 + steepest) / std::max(nearest - shift, 0.05f);
  std::optional<Occluders> others;  // made at the first step that needs them
  const auto hidden = [&](const Vec3& q) {
    if (!others) others.emplace(pts, above, cluster, reach);
    return others->hide(q);
  };
  Cutter cutter{pr,
                plateau,
                float(s.step_min_m),
                float(s.step_flatness_m),
                std::size_t(std::max<std::int64_t>(1, s.min_points)),
                {across, across, along},
                hidden};
  cutter.cut(0, pr.bands.size());
  std::vector<double> heights;
  for (std::size_t b : cutter.cuts) heights.push_back((double(b) + 0.5) * kStepBand_m);
  return heights;
}

std::vector<std::vector<std::uint32_t>> split_at_steps(const std::vector<Vec3>& pts,
                                                       std::vector<std::vector<std::uint32_t>> clusters,
                                                       const Plane& table, const std::vector<std::uint32_t>& above,
                                                       const ClusterSettings& s) {
  std::vector<std::vector<std::uint32_t>> out;
  for (std::vector<std::uint32_t>& c : clusters) {
    const std::vector<double> cuts = step_heights(pts, c, table, above, s);
    if (cuts.empty()) {
      out.push_back(std::move(c));
      continue;
    }
    std::vector<std::vector<std::uint32_t>> pieces(cuts.size() + 1);
    for (std::uint32_t i : c) {
      const double h = double(table.signed_distance(pts[i]));
      // A NaN height compares below no cut: the top piece.
      pieces[std::size_t(std::upper_bound(cuts.begin(), cuts.end(), h) - cuts.begin())].push_back(i);
    }
    for (auto& p : pieces) out.push_back(std::move(p));
  }
  order_largest_first(out);
  return out;
}

}  // namespace geograsp
