// Stage 3, cluster.method = convex: Euclidean clusters, each split where its
// surface folds inwards (after Stein et al., "Object partitioning using local
// convexity", CVPR 2014, whose LCCP judges the edges between supervoxels; here
// the image grid of an organized cloud gives the neighbours). Two objects that
// touch meet in a valley: the surface normals on either side turn towards each
// other. A pixel is on such a boundary when the normals `normal_step_px` pixels
// before and after it, along a row or a column, differ by more than
// `concavity_rad`, and by more than `roughness_factor` times the cluster's
// median turn (a rough or noisy surface folds a little everywhere), and turn
// towards each other; boundary pixels split the
// cluster's pixels into regions (4-connected, depth-continuous), and join the
// region next to them afterwards. Regions below min_points join the neighbour
// they touch most; a cluster whose pieces all stay below it is kept whole (the
// split never loses an object the clusters found). Given the table (`Support`), pieces that cannot stand alone
// join a piece they touch again (up to three passes): one resting on a piece
// whose top is no face parallel to the table (cluster.top_face_rad,
// top_face_share: a figure's head on its body; objects stand on faces), and
// one that hangs beside a piece reaching lower, the camera seeing the table
// below it (cluster.hang_lift_m: a mug's handle) and not under itself
// (cluster.overhang_radius_m: a lying can rests on the table its body hides), or that touches no piece on
// the grid and floats above the nearest (a bunny's head in front of its body,
// its own farther surface below it counting as the table). An unorganized cloud (in the
// camera frame) is projected onto an image grid of cluster.convex_cell_rad
// cells first, the nearest point of each cell standing for it, the rest of the
// cloud filling the cells no cluster holds (on OSD's learn split with only the
// valid points, unorganized: the same objects as the organized clouds).
#pragma once

#include <cstdint>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/result.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

/// What holds objects up, for the split's rejoining of pieces that hang: the table plane (normal
/// towards the camera) and the height above it within which a point is the table's.
struct Support {
  Plane table;
  double table_threshold_m = 0.0;
};

/// The clusters, each split along its concave boundaries (organized clouds:
/// width x height == points.size()); largest first, ties by first index, each
/// ascending, sizes within min_points..max_points as euclidean_clusters'. The clusters are split on up
/// to `threads` threads (0: one per core), with the same result for any count.
std::vector<std::vector<std::uint32_t>> split_concave(const std::vector<Vec3>& points, std::uint32_t width,
                                                      std::uint32_t height,
                                                      const std::vector<std::vector<std::uint32_t>>& clusters,
                                                      const ClusterSettings& settings,
                                                      const Support* support = nullptr, int threads = 1);

/// split_concave for an unorganized cloud in the camera frame: its clusters' points projected onto an
/// image grid of settings.convex_cell_rad cells, the nearest point of each cell standing for it; each
/// point then follows its cell's region. The same order and size limits.
std::vector<std::vector<std::uint32_t>> split_concave_projected(const std::vector<Vec3>& points,
                                                                const std::vector<std::vector<std::uint32_t>>& clusters,
                                                                const ClusterSettings& settings,
                                                                const Support* support = nullptr, int threads = 1);

}  // namespace geograsp
