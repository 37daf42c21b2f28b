// Stage 3, ours (cluster.flat_max_m, issue 36): flat things lying side by side. A card box against a
// notebook, a lid against a tray: where two meet, the taller one's edge shows a wall a few millimetres
// high, too little for the convex split's normals (averaged over 5 pixels) to fold at. But each top is a
// level face, and the two lie at different heights. A cluster is flat when all but 2% of its points lie
// within flat_max_m of the table. On the image grid its heights are smoothed (a 5 x 5 median over the
// cluster's pixels), and 4-neighbours whose smoothed heights differ by less than kFlatLevelTolerance_m
// are joined: regions of kFlatTopPoints pixels or more are level tops, each at its median height. Sorted
// by height, a gap of flat_step_m or more between two tops starts another thing. Every other pixel of
// the cluster (the walls, the rims) joins the thing of the top nearest it on the grid (breadth first,
// through the cluster's pixels; a pixel no top reaches stays with the lowest thing). No cut is made that
// leaves a piece under cluster.min_points. Organized clouds only: the grid is the camera's.
#pragma once

#include <cstdint>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/result.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

constexpr double kFlatLevelTolerance_m = 0.0006;  // neighbours on one level top differ by less (smoothed)
constexpr std::size_t kFlatTopPoints = 50;        // a region of fewer pixels is no top
constexpr int kFlatMedianRadius_px = 2;           // the smoothing window: (2 r + 1) pixels square

/// The levels (heights across `table`, its normal towards the camera) of the things a flat cluster is
/// cut into, each its lowest top's, ascending; empty when it is not cut (not flat, settings.flat_max_m
/// 0, its tops at one level, or a piece under min_points). The grid is width x height (points[v * width
/// + u]).
std::vector<double> flat_levels(const std::vector<Vec3>& points, std::uint32_t width, std::uint32_t height,
                                const std::vector<std::uint32_t>& cluster, const Plane& table,
                                const ClusterSettings& settings);

/// The clusters, each flat one cut into its things; in euclidean_clusters' order (largest first, ties
/// by first index, each ascending).
std::vector<std::vector<std::uint32_t>> split_flat_levels(const std::vector<Vec3>& points, std::uint32_t width,
                                                          std::uint32_t height,
                                                          std::vector<std::vector<std::uint32_t>> clusters,
                                                          const Plane& table, const ClusterSettings& settings);

}  // namespace geograsp
