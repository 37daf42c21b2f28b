// The LCCP plugin's entry point (lib/lccp/plugin.cpp, target geograsp_lccp_plugin): the
// plugin's one exported symbol returns lccp_clusters. Plugin and program are built
// together from this tree, so the types that cross are the same.
#pragma once

#include <cstdint>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

using LccpFunction = std::vector<std::vector<std::uint32_t>> (*)(const std::vector<Vec3>& points,
                                                                 const std::vector<std::uint32_t>& above,
                                                                 const ClusterSettings& settings);
constexpr const char* kLccpEntryPoint = "geograsp_lccp_clusters";

}  // namespace geograsp
