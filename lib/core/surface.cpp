#include "core/surface.hpp"

#include <algorithm>

#include "core/geometry.hpp"

namespace geograsp {

SurfacePool::SurfacePool(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& pool)
    : points_(points), pool_(pool), x_(pool.size()), y_(pool.size()), z_(pool.size()) {
  for (std::size_t k = 0; k < pool.size(); ++k) {
    const Vec3& p = points[pool[k]];
    x_[k] = p.x(), y_[k] = p.y(), z_[k] = p.z();
  }
}

SurfacePoint SurfacePool::estimate(const Vec3& q, float radius_m, const Vec3& viewpoint) const {
  SurfacePoint s;
  const float r2 = radius_m * radius_m;
  // The neighbours in pool order, kept by counting (no branch). The squared distance adds its terms
  // as Eigen's (p - q).squaredNorm() does, x^2 + (y^2 + z^2), so the same points are kept.
  std::vector<std::uint32_t> near(pool_.size());
  std::size_t count = 0;
  const float qx = q.x(), qy = q.y(), qz = q.z();
  for (std::size_t k = 0; k < pool_.size(); ++k) {
    const float dx = x_[k] - qx, dy = y_[k] - qy, dz = z_[k] - qz;
    near[count] = pool_[k];
    count += dx * dx + (dy * dy + dz * dz) <= r2;
  }
  near.resize(count);
  s.neighbours = std::uint32_t(count);
  if (count < 3) return s;
  const Moments m = moments(points_, &near);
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

SurfacePoint estimate_surface(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& pool, const Vec3& q,
                              float radius_m, const Vec3& viewpoint) {
  return SurfacePool(points, pool).estimate(q, radius_m, viewpoint);
}

}  // namespace geograsp
