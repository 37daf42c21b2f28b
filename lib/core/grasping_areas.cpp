#include "core/grasping_areas.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace geograsp {
namespace {

// The paper's tests on the angle between unit vectors a and b: cos > sin
// (below 45 degrees) and cos < sin (above).
bool more_parallel(const Vec3& a, const Vec3& b) {
  const float c = std::abs(a.dot(b));
  return c > std::sqrt(std::max(0.0f, 1.0f - c * c));
}
bool more_perpendicular(const Vec3& a, const Vec3& b) {
  const float c = std::abs(a.dot(b));
  return c < std::sqrt(std::max(0.0f, 1.0f - c * c));
}

}  // namespace

Plane cutting_plane(const Vec3& centroid, const Vec3& axis) {
  Plane g;
  g.normal = axis.normalized();
  g.offset = -g.normal.dot(centroid);
  return g;
}

std::vector<std::uint32_t> cutting_cloud(const std::vector<Vec3>& points, const Plane& gamma, float distance_m) {
  std::vector<std::uint32_t> cut;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (std::abs(gamma.signed_distance(points[i])) <= distance_m) cut.push_back(std::uint32_t(i));
  return cut;
}

const char* to_string(GraspRule rule) {
  switch (rule) {
    case GraspRule::lying_along_x: return "lying_along_x";
    case GraspRule::standing_or_along_z: return "standing_or_along_z";
    case GraspRule::top_view_along_x: return "top_view_along_x";
    case GraspRule::top_view_other: return "top_view_other";
  }
  return "unknown";
}

InitialPoints initial_points(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& cut, const Vec3& axis,
                             const Vec3& table_normal, float top_view_cos) {
  InitialPoints ip;
  ip.top_view = std::abs(table_normal.z()) > top_view_cos;
  const bool along_x = more_parallel(axis, Vec3::UnitX());
  if (!ip.top_view) {
    // Rule 1: "v more parallel than perpendicular to the plane T of the table and to the X_C axis":
    // cos(v, n_T) < sin(v, n_T) and cos(v, X_C) > sin(v, X_C).
    if (more_perpendicular(axis, table_normal) && along_x) {
      ip.rule = GraspRule::lying_along_x;
      ip.direction = Vec3::UnitZ();
    } else {
      ip.rule = GraspRule::standing_or_along_z;  // rule 2
      ip.direction = Vec3::UnitX();
    }
  } else if (along_x) {
    ip.rule = GraspRule::top_view_along_x;
    ip.direction = Vec3::UnitY();
  } else {
    ip.rule = GraspRule::top_view_other;
    ip.direction = Vec3::UnitX();
  }
  take_extremes(points, cut, ip);
  return ip;
}

void take_extremes(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& cut, InitialPoints& ip) {
  float lo = points[cut[0]].dot(ip.direction), hi = lo;
  ip.first = ip.second = cut[0];
  for (std::uint32_t i : cut) {
    const float t = points[i].dot(ip.direction);
    if (t < lo) lo = t, ip.first = i;  // strict: the first extreme found wins
    if (t > hi) hi = t, ip.second = i;
  }
}

float area_radius(float object_width_m, float fingertip_width_m, float radius_factor, float shrink) {
  const float r = radius_factor * fingertip_width_m;
  return object_width_m <= 2.0f * r ? shrink * object_width_m / 2.0f : r;
}

std::vector<std::uint32_t> sphere_points(const std::vector<Vec3>& points, const Vec3& center, float radius) {
  std::vector<std::uint32_t> q;
  const float r2 = radius * radius;
  for (std::size_t i = 0; i < points.size(); ++i)
    if ((points[i] - center).squaredNorm() <= r2) q.push_back(std::uint32_t(i));
  return q;
}

std::vector<std::uint32_t> voxel_representatives(const std::vector<Vec3>& points,
                                                 const std::vector<std::uint32_t>& members, float leaf_m) {
  struct Voxel {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::vector<std::uint32_t> members;
  };
  std::vector<Voxel> voxels;
  std::unordered_map<std::uint64_t, std::size_t> index;
  const float inv = 1.0f / leaf_m;
  for (std::uint32_t i : members) {
    const Vec3& p = points[i];
    const auto key = [&](float v) { return std::uint64_t(std::int64_t(std::floor(v * inv)) & 0x1FFFFF); };
    const std::uint64_t k = (key(p.x()) << 42) | (key(p.y()) << 21) | key(p.z());
    auto [it, inserted] = index.emplace(k, voxels.size());
    if (inserted) voxels.emplace_back();
    Voxel& v = voxels[it->second];
    v.sum += p.cast<double>();
    v.members.push_back(i);
  }
  std::vector<std::uint32_t> reps;
  reps.reserve(voxels.size());
  for (const Voxel& v : voxels) {
    const Vec3 c = (v.sum / double(v.members.size())).cast<float>();
    std::uint32_t best = v.members[0];
    float best_d = (points[best] - c).squaredNorm();
    for (std::uint32_t i : v.members) {
      const float d = (points[i] - c).squaredNorm();
      if (d < best_d) best_d = d, best = i;
    }
    reps.push_back(best);
  }
  return reps;
}

}  // namespace geograsp
