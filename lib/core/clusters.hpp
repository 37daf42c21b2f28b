// Stage 3: Euclidean cluster extraction (paper: "an Euclidean Cluster
// Extraction process from the Point Cloud Library is run to detect each of the
// K objects' clouds C_k"). Same definition as PCL's: the connected components
// of the graph that joins points closer than the tolerance.
#pragma once

#include <cstdint>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

/// Clusters of points[candidates] with min_points <= size <= max_points, as
/// cloud indices in ascending order; largest cluster first, ties by first index.
/// threads > 1 shares the search between threads; the clusters are the same.
/// image_width > 0 (an organized cloud: points[v * width + u] is pixel (u, v))
/// first joins the neighbouring pixels closer than the tolerance, which the
/// search then need not find again: the same clusters, sooner.
std::vector<std::vector<std::uint32_t>> euclidean_clusters(const std::vector<Vec3>& points,
                                                           const std::vector<std::uint32_t>& candidates,
                                                           const ClusterSettings& settings, int threads = 1,
                                                           std::uint32_t image_width = 0);

/// Clusters (each non-empty) in euclidean_clusters' order: largest first, ties
/// by first index. Every segmentation step returns its clusters so.
void order_largest_first(std::vector<std::vector<std::uint32_t>>& clusters);

/// Whether a cluster of `size` points is an object: min_points <= size <= max_points. Every
/// segmentation step keeps its clusters so.
inline bool within_size_limits(std::size_t size, const ClusterSettings& s) {
  return std::int64_t(size) >= s.min_points && std::int64_t(size) <= s.max_points;
}

}  // namespace geograsp
