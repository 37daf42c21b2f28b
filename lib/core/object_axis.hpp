// Stage 4b: centroid c and main axis v of one object by principal component
// analysis (paper, "Grasping areas"), and its oriented bounding box (the
// collision box of the paper's planning scene).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/result.hpp"

namespace geograsp {



/// PCA of the object's points. The sign of v is fixed so that output is stable:
/// standing objects (v closer to the table normal than to the table plane)
/// point v up, along the table normal; lying objects point v along +X_C, or
/// along +Z_C when v is nearer Z_C than X_C.
ObjectAxis object_axis(const std::vector<Vec3>& points, const Vec3& table_normal);

}  // namespace geograsp
