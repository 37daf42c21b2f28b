// Stages 4-9 on one object (the per-object half of compute_grasps), for the
// pipeline and the tests.
#pragma once

#include <optional>
#include <vector>

#include "core/completion.hpp"
#include "geograsp/pipeline.hpp"

namespace geograsp {

/// What grasp.method = completed needs of the scene around an object: what the
/// camera measured (every point of the cloud, camera frame) and the table plane.
struct SceneView {
  const ViewDepth* view = nullptr;
  std::optional<Plane> table;
  double tip_radius_m = 0.012;  ///< hand.tip_radius_m: the fingertips that must stay above the table
  double min_height_m = 0;      ///< objects lower than this above the table are too_flat (min_object_height_m)
};

/// Stages 4-9 on one object's points (camera frame). threads > 1 shares the
/// outlier filter's searches on large objects; the result does not change.
ObjectResult grasp_object(const std::vector<Vec3>& points, const Vec3& table_normal, const GraspSettings& settings,
                          int threads = 1, const SceneView& scene = {});

}  // namespace geograsp
