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

/// The points a surface is estimated from, with their coordinates apart (one array each): a pool that
/// serves many queries (a grasping area's candidates) is read once.
class SurfacePool {
 public:
  SurfacePool(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& pool);
  /// Surface at q from the pool's points within `radius_m` of q.
  SurfacePoint estimate(const Vec3& q, float radius_m, const Vec3& viewpoint = Vec3::Zero()) const;

 private:
  const std::vector<Vec3>& points_;
  const std::vector<std::uint32_t>& pool_;
  std::vector<float> x_, y_, z_;
};

/// Surface at q from the points[pool[...]] within `radius_m` of q; `pool`
/// may be a superset (e.g. the points near a grasping area).
SurfacePoint estimate_surface(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& pool, const Vec3& q,
                              float radius_m, const Vec3& viewpoint = Vec3::Zero());

}  // namespace geograsp
