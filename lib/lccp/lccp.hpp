// cluster.method = lccp: PCL's LCCPSegmentation (Stein et al., "Object
// partitioning using local convexity", CVPR 2014) on its SupervoxelClustering,
// as the reference to compare geograsp's own segmentation with. Built only when
// PCL's segmentation module is found (target geograsp_lccp); the core library
// needs no PCL. The CLI and the Python module load it as a plugin (plugin.hpp)
// when cluster.method = lccp is asked for; the tests link it.
#pragma once

#include <cstdint>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

/// Objects among points[above] (camera frame): supervoxels of cluster.lccp_voxel_m
/// and cluster.lccp_seed_m (colour importance 0, spatial 1, normal 4), merged by
/// LCCP with the concavity tolerance cluster.lccp_concavity_rad, the smoothness
/// check (threshold 0.1), extended convexity (k = 1), the sanity criterion and a
/// minimum segment of 3 supervoxels. Points no supervoxel holds belong to none.
std::vector<std::vector<std::uint32_t>> lccp_clusters(const std::vector<Vec3>& points,
                                                      const std::vector<std::uint32_t>& above,
                                                      const ClusterSettings& settings);

/// register_cluster_method("lccp", lccp_clusters).
void register_lccp();

}  // namespace geograsp
