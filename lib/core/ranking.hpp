// Stage 9 (paper, "Grasping points ranking", equation (1)):
//   rank(q1, q2) = w1 r1 + w2 r2
//   r1 = (1 - dist(gamma, q1)) + (1 - dist(gamma, q2)) - (cos(beta) - 0.2) x 10
//   r2 = (1 - lambda_q1) + (1 - lambda_q2) + cos(alpha_q1) + cos(alpha_q2) - |cos(alpha_q1) - cos(alpha_q2)|
// with distances and curvatures min-max scaled to [0, 1] within each grasping
// area, alpha_qi the angle between the normal at qi and the line w joining the
// contacts, beta the angle between w and the cutting plane's normal.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/geometry.hpp"
#include "core/surface.hpp"

namespace geograsp {

/// A candidate contact: a voxel representative of a grasping area with its surface.
struct Candidate {
  Vec3 point = Vec3::Zero();
  SurfacePoint surface;
};


/// Equation (1) from its scaled terms.
PairScore score(const std::array<double, 2>& plane_distance_scaled, const std::array<double, 2>& curvature_scaled,
                const std::array<double, 2>& cos_alpha, double cos_beta, double w1, double w2);

struct RankedPair {
  std::uint32_t first = 0, second = 0;  ///< positions in the two candidate lists
  double width_m = 0.0;
  PairScore score;
};

struct RankingOptions {
  double w1 = 1.5;
  double w2 = 1.0;
  double max_amplitude_m = 0.177;  ///< grasperMaxAmplitude
  std::size_t top_k = 1;
  /// The original implementation's extra filters, which the paper does not
  /// describe: candidates no nearer the centroid than their area's initial
  /// point, pairs no narrower than the initial points (2% slack on the second
  /// contact), and r1 >= 1 and r2 >= 1.
  bool original_filters = false;
  /// grasp.method = completed: pairs must be in force closure on their estimated
  /// normals (both within this angle of the line; 0: off), pass near the centroid
  /// (0: off) and lie above the table (none: off).
  double closure_max_angle_rad = 0;
  double centre_max_distance_m = 0;
  std::optional<Plane> table;
  double min_contact_height_m = 0;
  Vec3 centroid = Vec3::Zero();
  Vec3 p1 = Vec3::Zero(), p2 = Vec3::Zero();  ///< the initial points
};

struct Ranking {
  std::vector<RankedPair> best;  ///< at most top_k, best first; ties keep the first pair found
  std::size_t evaluated = 0;     ///< pairs scored
  std::size_t too_wide = 0;      ///< pairs discarded for width > max amplitude
  std::size_t unusable = 0;      ///< pairs with a contact without a normal, or coincident contacts
  std::size_t filtered = 0;      ///< pairs removed by the original implementation's filters
  double narrowest_m = 0.0;      ///< smallest width among the pairs considered
};

/// Min-max scaling context of one grasping area (over its valid candidates).
struct AreaScale {
  double dist_min = 0, dist_max = 0, curv_min = 0, curv_max = 0;
  static AreaScale of(const std::vector<Candidate>& area, const Plane& gamma);
  double dist(double d) const;  ///< scaled to [0, 1]; 0 when the area has a single value
  double curv(double c) const;
};

/// Scores one pair against the areas' scaling (values outside an area's range are clamped).
PairScore score_pair(const Candidate& q1, const Candidate& q2, const Plane& gamma, const AreaScale& s1,
                     const AreaScale& s2, double w1, double w2);

/// Every pair (q1 in Q1, q2 in Q2), in order, ranked with equation (1).
Ranking rank_pairs(const std::vector<Candidate>& q1, const std::vector<Candidate>& q2, const Plane& gamma,
                   const RankingOptions& options);

}  // namespace geograsp
