// Stage 2: the table plane T by RANSAC (paper, "Scene segmentation"), its
// normal oriented towards the camera, and the points above it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {


/// RANSAC over points[candidates] (camera frame). Deterministic for a given seed.
/// `up` (camera frame), when known, is the direction the table normal must be near.
TableFit find_table(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& candidates,
                    const TableSettings& settings, const std::optional<Vec3>& up = std::nullopt);

/// Candidates more than `min_height_m` above the plane (on the camera's side).
std::vector<std::uint32_t> above_plane(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& candidates,
                                       const Plane& plane, float min_height_m);

}  // namespace geograsp
