// The LCCP plugin (lib/lccp/plugin.cpp, target geograsp_lccp_plugin, geograsp-lccp.so): its
// one exported symbol returns lccp_clusters. Plugin and program are built together from this
// tree, so the types that cross are the same.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

using LccpFunction = std::vector<std::vector<std::uint32_t>> (*)(const std::vector<Vec3>& points,
                                                                 const std::vector<std::uint32_t>& above,
                                                                 const ClusterSettings& settings);
constexpr const char* kLccpEntryPoint = "geograsp_lccp_clusters";

/// Registers cluster.method = lccp from the first of `usual_paths` that exists, or from the file
/// the environment variable GEOGRASP_LCCP_PLUGIN names instead, when it is set (target
/// geograsp_lccp_loader, which needs no PCL: the CLI and the Python module load PCL only when lccp
/// is asked for, since linking it cost every start about 70 ms: plugin.cpp). Once per process;
/// throws ConfigError ("not in this build" when no path exists, or what dlopen said) then and on
/// every later call.
void load_lccp_plugin(const std::vector<std::string>& usual_paths);

}  // namespace geograsp
