// Stage 1 (paper: "any point whose z-component fulfils p_z > 1.5 m is removed"),
// generalised to a pass-through box in the camera frame.
#pragma once

#include <cstdint>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

/// No depth sensor measures a point this far away (m); such values are junk,
/// and their squares would overflow the later stages' float arithmetic.
inline constexpr float kMaxRange_m = 1000.0f;

/// Indices of the finite points inside the box (and within kMaxRange_m on every
/// axis), in cloud order.
std::vector<std::uint32_t> crop(const std::vector<Vec3>& points_camera, const CropSettings& box);

}  // namespace geograsp
