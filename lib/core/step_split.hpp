// Stage 3, ours (cluster.step_min_m, issue 36): objects stacked flush. Where one object's bottom
// rests on the top of the one below, the camera sees no fold the convex split could cut at (two cans
// of one radius, a box on a can), but the stack's outline changes there. In level bands of
// kStepBand_m up from the table, a prism's outline stays put: its leftmost and rightmost points
// across the view and its nearest point along it (2nd and 98th percentiles of the band's points, the
// view's directions laid onto the table). A cluster is cut at the band where one of the three steps by
// step_min_m or more between two plateaus, the band below and the band above it each step_plateau_m
// tall, every band in it seen (kStepBandPoints points or more) and varying by at most
// step_flatness_m; the largest step first, then each part again. A piece below cluster.min_points is
// no cut. A figure whose head is wider than its body is cut too: the grasp on its piece is judged
// against the whole true object.
#pragma once

#include <cstdint>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/result.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

constexpr double kStepBand_m = 0.005;      // the bands' height
constexpr std::size_t kStepBandPoints = 15;  // a band with fewer points is unseen: no plateau holds it
constexpr double kStepRayRadius_rad = 0.004;   // a ray's width, for what stands in front of a point
constexpr double kStepOccluderMargin_m = 0.01;  // ... nearer the camera by this much

/// Each cluster's heights (across `table`, its normal towards the camera) at which its outline steps,
/// ascending; none when settings.step_min_m is 0.
std::vector<double> step_heights(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& cluster,
                                 const Plane& table, const std::vector<std::uint32_t>& above,
                                 const ClusterSettings& settings);

/// The clusters, each cut at its step_heights into level pieces; in euclidean_clusters' order
/// (largest first, ties by first index, each ascending).
std::vector<std::vector<std::uint32_t>> split_at_steps(const std::vector<Vec3>& points,
                                                       std::vector<std::vector<std::uint32_t>> clusters,
                                                       const Plane& table, const std::vector<std::uint32_t>& above,
                                 const ClusterSettings& settings);

}  // namespace geograsp
