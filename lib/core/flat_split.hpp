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
//
// Ours (cluster.low_flat_max_m, issue 36): a flat thing under or beside a taller one. A coaster under a
// cup, a card against a can: one cluster, and where the flat thing's wall, a centimetre high, meets the
// taller one, the convex split's normals may see no fold. Its top is a level face low above the table.
// In a cluster with a taller part (more than 2% of its points above flat_max_m, and above low_flat_max_m
// and flat_step_m), the level regions (as above, but over a 3 x 3 median: a 5 x 5 one costs 0.4 ms more
// on osd_learn33 and matches the same objects) among the pixels whose smoothed height is at most
// low_flat_max_m are its candidate tops: 2 x cluster.min_points pixels or more, a face (half of them or
// more with the pixel above or below in the region, not a row along a wall), and flat_step_m or more
// above the table. A top's thing is the top and every pixel of the cluster reached from it no higher than
// its level and flat_step_m. The largest top's thing is cut off, when both pieces keep cluster.min_points.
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
constexpr int kLowFlatMedianRadius_px = 1;        // a low flat thing's smoothing window: 3 pixels square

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

/// The clusters, each that is not flat cut once where a flat thing lies under or beside a taller one
/// (settings.low_flat_max_m; 0: off); in euclidean_clusters' order.
std::vector<std::vector<std::uint32_t>> split_low_flats(const std::vector<Vec3>& points, std::uint32_t width,
                                                        std::uint32_t height,
                                                        std::vector<std::vector<std::uint32_t>> clusters,
                                                        const Plane& table, const ClusterSettings& settings);

}  // namespace geograsp
