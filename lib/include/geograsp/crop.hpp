// Stage 1 (paper: "any point whose z-component fulfils p_z > 1.5 m is removed"),
// generalised to a pass-through box in the camera frame.
#pragma once

#include <cstdint>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

/// Indices of the finite points inside the box, in cloud order.
std::vector<std::uint32_t> crop(const std::vector<Vec3>& points_camera, const CropSettings& box);

}  // namespace geograsp
