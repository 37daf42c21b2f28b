// Stage 10 (paper, "Estimation of hand pose"), and ours around it: for every
// object, its grasps (best first) become palm frames, pre-shapes and arm
// targets; with grasp.clearance, only the first grasp.top_k whose hand clears
// the observed scene (clearance.hpp) are kept, the thumb on either contact and
// the arm's reach deciding between two that do; an object none of whose grasps
// clears is blocked, with the objects in the way.
#pragma once

#include <cstdint>
#include <vector>

#include "geograsp/pipeline.hpp"
#include "robot/occlusion.hpp"

namespace geograsp::detail {

/// The objects' seen points (labels 2 + id) by view direction, for grasp.occlusion_reach_m.
ViewOwners objects_by_view(const SceneResult& result, float cell_rad);

/// `above`: the points above the table (indices into result.points_camera),
/// the scene the hands must clear besides the table and the objects' hidden
/// sides; `width`: an organized cloud's (its every other row and column is enough), else 0.
void hand_and_arm_targets(SceneResult& result, const Settings& settings, const std::vector<std::uint32_t>& above,
                          std::uint32_t width);

}  // namespace geograsp::detail
