// Stage 8 (paper, "Curvature of the point"): normal and curvature of the
// surface at a point from the covariance of its neighbours within a sphere,
// curvature = lambda0 / (lambda0 + lambda1 + lambda2) (Pauly et al.).
#pragma once

#include <cstdint>
#include <vector>

#include "geograsp/cloud.hpp"

namespace geograsp {

struct SurfacePoint {
  bool valid = false;          ///< at least 3 neighbours spanning a plane
  Vec3 normal = Vec3::Zero();  ///< unit, pointing towards the viewpoint
  float curvature = 0.0f;      ///< lambda0 / (lambda0 + lambda1 + lambda2), in [0, 1/3]
  std::uint32_t neighbours = 0;
};

/// Surface at q from the points[pool[...]] within `radius_m` of q; `pool`
/// may be a superset (e.g. the points near a grasping area).
SurfacePoint estimate_surface(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& pool, const Vec3& q,
                              float radius_m, const Vec3& viewpoint = Vec3::Zero());

}  // namespace geograsp
