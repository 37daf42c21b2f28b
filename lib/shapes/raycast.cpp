#include "shapes/raycast.hpp"

#include <algorithm>

#include <cmath>
#include <limits>

namespace geograsp::synth {
namespace {

constexpr double kMiss = -1.0;

// Smallest positive root of a t^2 + b t + c = 0, or kMiss.
double smallest_root(double a, double b, double c) {
  const double disc = b * b - 4 * a * c;
  if (disc < 0 || a == 0) return kMiss;
  const double s = std::sqrt(disc);
  const double t0 = (-b - s) / (2 * a), t1 = (-b + s) / (2 * a);
  if (t0 > 1e-9) return t0;
  if (t1 > 1e-9) return t1;
  return kMiss;
}

double hit_box(const Eigen::Vector3d& half, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t_near = -std::numeric_limits<double>::infinity(), t_far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (std::abs(o[a]) > half[a]) return kMiss;
      continue;
    }
    double t0 = (-half[a] - o[a]) / d[a], t1 = (half[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far || t_far < 1e-9) return kMiss;
  return t_near > 1e-9 ? t_near : t_far;
}

double hit_cylinder(const Eigen::Vector3d& size, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double a = size.x() / 2, b = size.y() / 2, h = size.z() / 2;
  double best = kMiss;
  // Side: x^2/a^2 + y^2/b^2 = 1 with |z| <= h.
  const double A = d.x() * d.x() / (a * a) + d.y() * d.y() / (b * b);
  const double B = 2 * (o.x() * d.x() / (a * a) + o.y() * d.y() / (b * b));
  const double C = o.x() * o.x() / (a * a) + o.y() * o.y() / (b * b) - 1;
  const double disc = B * B - 4 * A * C;
  if (A > 0 && disc >= 0) {
    for (double t : {(-B - std::sqrt(disc)) / (2 * A), (-B + std::sqrt(disc)) / (2 * A)}) {
      if (t > 1e-9 && std::abs(o.z() + t * d.z()) <= h && (best < 0 || t < best)) best = t;
    }
  }
  // Caps.
  if (std::abs(d.z()) > 1e-15) {
    for (double zc : {-h, h}) {
      const double t = (zc - o.z()) / d.z();
      const Eigen::Vector3d p = o + t * d;
      if (t > 1e-9 && p.x() * p.x() / (a * a) + p.y() * p.y() / (b * b) <= 1 && (best < 0 || t < best)) best = t;
    }
  }
  return best;
}

double hit_ellipsoid(const Eigen::Vector3d& size, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d inv = (size / 2).cwiseInverse();
  const Eigen::Vector3d os = o.cwiseProduct(inv), ds = d.cwiseProduct(inv);
  return smallest_root(ds.squaredNorm(), 2 * os.dot(ds), os.squaredNorm() - 1);
}

}  // namespace

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

double intersect(const Shape& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d* normal) {
  double t = kMiss;
  switch (s.kind) {
    case ShapeKind::box: t = hit_box(s.size_m / 2, o, d); break;
    case ShapeKind::cylinder: t = hit_cylinder(s.size_m, o, d); break;
    case ShapeKind::ellipsoid: t = hit_ellipsoid(s.size_m, o, d); break;
    case ShapeKind::mesh: {
      Eigen::Vector3d n;
      t = s.mesh ? s.mesh->intersect(o, d, n) : kMiss;
      if (t > 0 && normal) *normal = n;
      return t;
    }
  }
  if (t > 0 && normal) surface_distance(s, o + t * d, normal);
  return t;
}

double surface_distance(const Shape& s, const Eigen::Vector3d& p, Eigen::Vector3d* normal) {
  const Eigen::Vector3d h = s.size_m / 2;
  auto sdf = [&](const Eigen::Vector3d& q) -> double {
    switch (s.kind) {
      case ShapeKind::box: {
        const Eigen::Vector3d e = q.cwiseAbs() - h;
        const double outside = e.cwiseMax(0.0).norm();
        return outside > 0 ? outside : e.maxCoeff();
      }
      case ShapeKind::cylinder: {
        const double r = std::hypot(q.x() / h.x(), q.y() / h.y());
        const double radial = (r - 1.0) * std::min(h.x(), h.y());
        const double axial = std::abs(q.z()) - h.z();
        if (radial > 0 || axial > 0) return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
        return std::max(radial, axial);
      }
      case ShapeKind::ellipsoid: {
        const double k0 = q.cwiseQuotient(h).norm(), k1 = q.cwiseQuotient(h.cwiseProduct(h)).norm();
        return k1 > 0 ? k0 * (k0 - 1.0) / k1 : -h.minCoeff();
      }
      case ShapeKind::mesh: break;
    }
    return 0.0;
  };
  if (s.kind == ShapeKind::mesh) {
    Eigen::Vector3d n(0, 0, 1);
    const double d = s.mesh ? s.mesh->distance(p, n) : std::numeric_limits<double>::infinity();
    if (normal) *normal = n;
    return d;
  }
  const double d = sdf(p);
  if (normal) {
    const double e = 1e-5;
    Eigen::Vector3d g;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d dp = Eigen::Vector3d::Zero();
      dp[a] = e;
      g[a] = sdf(p + dp) - sdf(p - dp);
    }
    *normal = g.norm() > 0 ? Eigen::Vector3d(g.normalized()) : Eigen::Vector3d(0, 0, 1);
  }
  return d;
}

Cloud render(const Camera& cam, const std::vector<Shape>& shapes, const Table* table) {
  Cloud cloud;
  cloud.width = std::uint32_t(cam.width);
  cloud.height = std::uint32_t(cam.height);
  const std::size_t n = std::size_t(cam.width) * std::size_t(cam.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.points.assign(n, Vec3(nan, nan, nan));
  cloud.labels.assign(n, 0);
  // Each shape's pose as seen from the camera.
  std::vector<Eigen::Isometry3d> T_shape_camera;
  for (const Shape& s : shapes) T_shape_camera.push_back(s.T_world_shape.inverse() * cam.T_world_camera);
  const Eigen::Isometry3d& T_world_camera = cam.T_world_camera;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      double best = -1;
      std::uint32_t label = 0;
      for (std::size_t k = 0; k < shapes.size(); ++k) {
        const Eigen::Vector3d o = T_shape_camera[k].translation();
        const Eigen::Vector3d d = T_shape_camera[k].linear() * ray;
        const double t = intersect(shapes[k], o, d);
        if (t > 0 && (best < 0 || t < best)) best = t, label = std::uint32_t(2 + k);
      }
      if (table) {
        const Eigen::Vector3d o = T_world_camera.translation(), d = T_world_camera.linear() * ray;
        if (std::abs(d.z()) > 1e-12) {
          const double t = -o.z() / d.z();
          const Eigen::Vector3d p = o + t * d;
          if (t > 0 && std::abs(p.x()) <= table->size_x_m / 2 && std::abs(p.y()) <= table->size_y_m / 2 &&
              (best < 0 || t < best))
            best = t, label = 1;
        }
      }
      if (best < 0) continue;
      const Eigen::Vector3d p = best * ray;  // ray has z = 1: t is the depth
      if (p.z() < cam.min_range_m || p.z() > cam.max_range_m) continue;
      const std::size_t i = std::size_t(v) * std::size_t(cam.width) + std::size_t(u);
      cloud.points[i] = p.cast<float>();
      cloud.labels[i] = label;
    }
  }
  return cloud;
}

}  // namespace geograsp::synth
