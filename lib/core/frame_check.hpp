// Is the cloud really in a camera frame? A cloud read as one (input.frame =
// camera, no VIEWPOINT) whose best plane is horizontal in the cloud's own frame,
// with the points above it and the origin in it or below it, was recorded in a
// robot's or table's z-up frame: no sensor at that origin could have seen it.
// The method then needs the camera pose (input.frame = zup, input.T_zup_camera).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"

namespace geograsp {

/// Empty, or why `plane` (the table stage's best plane, rejected) says that
/// points[candidates] are in a z-up frame and not seen from their origin:
/// - the plane holds at least a tenth of the points (and 50), and is within 15
///   degrees of horizontal (normal along the frame's z);
/// - at least 60% of the points off it lie above it (+z);
/// - the origin lies within 2 cm of it (a sensor there would see it edge on, not
///   as the largest surface), or below it, the plane at least 0.3 m across both
///   ways (a table, not an object's face seen head on), with half the rays to the
///   points above it crossing it within 2-4 cm of where it was seen (seen through it).
std::string zup_frame_evidence(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& candidates,
                               const Plane& plane, float threshold_m);

}  // namespace geograsp
