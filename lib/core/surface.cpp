#include "core/surface.hpp"

#include <algorithm>
#include <memory>

#include "core/geometry.hpp"
#include "kernels/runs.hpp"
#include "kernels/simd.hpp"

namespace geograsp {

namespace {

// in[i] = 1 where (x[i], y[i], z[i]) lies within r2 of q, its squared distance added as Eigen's
// (p - q).squaredNorm() does, x^2 + (y^2 + z^2), so that the same points are kept; without a branch,
// in a loop that vectorizes (for AVX2 too).
GEOGRASP_AVX2_CLONES void within(const float* __restrict x, const float* __restrict y, const float* __restrict z,
                                 std::size_t count, float qx, float qy, float qz, float r2,
                                 std::uint32_t* __restrict in) {
  for (std::size_t i = 0; i < count; ++i) {
    const float dx = x[i] - qx, dy = y[i] - qy, dz = z[i] - qz;
    in[i] = std::uint32_t(dx * dx + (dy * dy + dz * dz) <= r2);
  }
}

}  // namespace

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
  // The neighbours in pool order: a run at a time, the test vectorized (within), then the kept ones.
  // Not zeroed first: only the kept entries are written (a pool is often the whole object, tens of
  // thousands of points, and the neighbours a few hundred).
  const std::unique_ptr<std::uint32_t[]> near(new std::uint32_t[pool_.size()]);
  std::size_t count = 0;
  std::uint32_t in[detail::kRun];
  for (std::size_t b = 0; b < pool_.size(); b += detail::kRun) {
    const std::size_t run = std::min(detail::kRun, pool_.size() - b);
    within(x_.data() + b, y_.data() + b, z_.data() + b, run, q.x(), q.y(), q.z(), r2, in);
    count += detail::kept_items(in, run, pool_.data() + b, near.get() + count);
  }
  s.neighbours = std::uint32_t(count);
  if (count < 3) return s;
  const Moments m = moments(points_, near.get(), count);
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
