#include "core/object_axis.hpp"

#include <cmath>
#include <limits>

#include "core/geometry.hpp"

namespace geograsp {

ObjectAxis object_axis(const std::vector<Vec3>& points, const Vec3& table_normal) {
  ObjectAxis out;
  const Moments m = moments(points);
  out.centroid = m.mean.cast<float>();
  const Eigen3 e = eigen_decompose(m.covariance);
  out.eigenvalues = Eigen::Vector3d(e.values(2), e.values(1), e.values(0));
  out.degenerate = !(e.values(2) > 0.0);

  Vec3 v = e.vectors.col(2).cast<float>().normalized();
  Vec3 middle = e.vectors.col(1).cast<float>().normalized();
  if (out.degenerate) v = Vec3::UnitX(), middle = Vec3::UnitY();
  const float along_normal = v.dot(table_normal);
  const bool standing = std::abs(along_normal) >= std::sqrt(std::max(0.0f, 1.0f - along_normal * along_normal));
  float sign_ref;
  if (standing)
    sign_ref = along_normal;
  else
    sign_ref = std::abs(v.x()) >= std::abs(v.z()) ? v.x() : v.z();
  if (sign_ref < 0) v = -v;
  out.axis = v;

  // Oriented box in the PCA frame: major = v, then middle, minor = v x middle.
  Eigen::Matrix3f axes;
  axes.col(0) = v;
  axes.col(1) = (middle - middle.dot(v) * v).normalized();
  axes.col(2) = v.cross(axes.col(1));
  Vec3 lo = Vec3::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const Vec3& p : points) {
    const Vec3 local = axes.transpose() * (p - out.centroid);
    lo = lo.cwiseMin(local), hi = hi.cwiseMax(local);
  }
  if (points.empty()) lo = hi = Vec3::Zero();
  out.box.axes = axes;
  out.box.size_m = hi - lo;
  out.box.center = out.centroid + axes * (0.5f * (lo + hi));
  return out;
}

}  // namespace geograsp
