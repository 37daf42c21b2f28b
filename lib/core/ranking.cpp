#include "core/ranking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace geograsp {

PairScore score(const std::array<double, 2>& d, const std::array<double, 2>& lambda,
                const std::array<double, 2>& cos_alpha, double cos_beta, double w1, double w2) {
  PairScore s;
  s.plane_distance_scaled = d;
  s.curvature_scaled = lambda;
  s.cos_alpha = cos_alpha;
  s.cos_beta = cos_beta;
  s.r1 = (1.0 - d[0]) + (1.0 - d[1]) - (cos_beta - 0.2) * 10.0;
  s.r2 = (1.0 - lambda[0]) + (1.0 - lambda[1]) + cos_alpha[0] + cos_alpha[1] - std::abs(cos_alpha[0] - cos_alpha[1]);
  s.rank = w1 * s.r1 + w2 * s.r2;
  return s;
}

AreaScale AreaScale::of(const std::vector<Candidate>& area, const Plane& gamma) {
  AreaScale a;
  bool first = true;
  for (const Candidate& c : area) {
    if (!c.surface.valid) continue;
    const double d = std::abs(double(gamma.signed_distance(c.point)));
    const double k = c.surface.curvature;
    if (first) {
      a.dist_min = a.dist_max = d;
      a.curv_min = a.curv_max = k;
      first = false;
    }
    a.dist_min = std::min(a.dist_min, d), a.dist_max = std::max(a.dist_max, d);
    a.curv_min = std::min(a.curv_min, k), a.curv_max = std::max(a.curv_max, k);
  }
  return a;
}

namespace {
double scale01(double v, double lo, double hi) {
  if (!(hi > lo)) return 0.0;
  return std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
}
// grasp.method = completed: force closure on the estimated normals (unoriented,
// as the paper's |cos|), the line near the centroid, the contacts above the table.
// min_cos = cos(o.closure_max_angle_rad), computed once per ranking.
bool holds(const Candidate& a, const Candidate& b, const RankingOptions& o, float min_cos) {
  const Vec3 u = (b.point - a.point).normalized();
  if (o.closure_max_angle_rad > 0 &&
      (std::abs(u.dot(a.surface.normal)) < min_cos || std::abs(u.dot(b.surface.normal)) < min_cos))
    return false;
  if (o.centre_max_distance_m > 0) {
    const Vec3 r = o.centroid - a.point;
    if ((r - r.dot(u) * u).norm() > o.centre_max_distance_m) return false;
  }
  if (o.table && (o.table->signed_distance(a.point) < o.min_contact_height_m ||
                  o.table->signed_distance(b.point) < o.min_contact_height_m))
    return false;
  return true;
}

}  // namespace

double AreaScale::dist(double d) const {
  return scale01(d, dist_min, dist_max);
}
double AreaScale::curv(double c) const {
  return scale01(c, curv_min, curv_max);
}

PairScore score_pair(const Candidate& q1, const Candidate& q2, const Plane& gamma, const AreaScale& s1,
                     const AreaScale& s2, double w1, double w2) {
  const Eigen::Vector3d w = (q2.point - q1.point).cast<double>().normalized();
  const auto cos_with = [&](const Vec3& n) { return std::abs(w.dot(n.cast<double>())); };
  return score({s1.dist(std::abs(double(gamma.signed_distance(q1.point)))),
                s2.dist(std::abs(double(gamma.signed_distance(q2.point))))},
               {s1.curv(q1.surface.curvature), s2.curv(q2.surface.curvature)},
               {cos_with(q1.surface.normal), cos_with(q2.surface.normal)}, cos_with(gamma.normal), w1, w2);
}

Ranking rank_pairs(const std::vector<Candidate>& q1, const std::vector<Candidate>& q2, const Plane& gamma,
                   const RankingOptions& o) {
  Ranking r;
  const AreaScale s1 = AreaScale::of(q1, gamma), s2 = AreaScale::of(q2, gamma);
  double narrowest = std::numeric_limits<double>::infinity();
  const float initial_width = (o.p2 - o.p1).norm();
  const float min_centroid1 = (o.p1 - o.centroid).norm(), min_centroid2 = (o.p2 - o.centroid).norm();
  const bool checks = o.closure_max_angle_rad > 0 || o.centre_max_distance_m > 0 || o.table.has_value();
  const float min_cos = float(std::cos(o.closure_max_angle_rad));
  for (std::uint32_t i = 0; i < q1.size(); ++i) {
    const Vec3& a = q1[i].point;
    if (o.original_filters && ((a - o.centroid).norm() < min_centroid1 || (a - o.p2).norm() < initial_width)) {
      r.filtered += q2.size();
      continue;
    }
    for (std::uint32_t j = 0; j < q2.size(); ++j) {
      const Vec3& b = q2[j].point;
      const double width = double((b - a).norm());
      if (!q1[i].surface.valid || !q2[j].surface.valid || !(width > 1e-9)) {
        ++r.unusable;
        continue;
      }
      narrowest = std::min(narrowest, width);
      if (width > o.max_amplitude_m) {
        ++r.too_wide;
        continue;
      }
      if (o.original_filters && ((b - o.centroid).norm() < 0.98f * min_centroid2 || width < 0.98 * initial_width ||
                                 (b - o.p1).norm() < 0.98f * initial_width)) {
        ++r.filtered;
        continue;
      }
      if (checks && !holds(q1[i], q2[j], o, min_cos)) {
        ++r.filtered;
        continue;
      }
      RankedPair p{i, j, width, score_pair(q1[i], q2[j], gamma, s1, s2, o.w1, o.w2)};
      if (o.original_filters && (p.score.r1 < 1.0 || p.score.r2 < 1.0)) {
        ++r.filtered;
        continue;
      }
      ++r.evaluated;
      // Insert after every pair ranked at least as high: ties keep the first found.
      auto pos =
          std::find_if(r.best.begin(), r.best.end(), [&](const RankedPair& b) { return b.score.rank < p.score.rank; });
      if (std::size_t(pos - r.best.begin()) >= o.top_k) continue;
      r.best.insert(pos, p);
      if (r.best.size() > o.top_k) r.best.pop_back();
    }
  }
  r.narrowest_m = std::isfinite(narrowest) ? narrowest : 0.0;
  return r;
}

}  // namespace geograsp
