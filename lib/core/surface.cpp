#include "core/surface.hpp"

#include <algorithm>

#include "core/geometry.hpp"

namespace geograsp {

SurfacePoint estimate_surface(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& pool, const Vec3& q,
                              float radius_m, const Vec3& viewpoint) {
  SurfacePoint s;
  const float r2 = radius_m * radius_m;
  std::vector<std::uint32_t> near;
  for (std::uint32_t i : pool)
    if ((points[i] - q).squaredNorm() <= r2) near.push_back(i);
  s.neighbours = std::uint32_t(near.size());
  if (near.size() < 3) return s;
  const Moments m = moments(points, &near);
  const Eigen3 e = eigen_decompose(m.covariance);
  const double total = e.values.sum();
  if (!(e.values(1) > 0.0) || !(total > 0.0)) return s;  // collinear or repeated points: no plane
  Vec3 n = e.vectors.col(0).cast<float>().normalized();
  if (n.dot(viewpoint - q) < 0) n = -n;
  s.valid = true;
  s.normal = n;
  s.curvature = float(std::max(0.0, e.values(0)) / total);
  return s;
}

}  // namespace geograsp
