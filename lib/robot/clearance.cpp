#include "robot/clearance.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <numeric>

namespace geograsp {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::Vector3f;

std::int64_t cell_index(float v, float inv_cell) {
  return std::int64_t(std::floor(double(v) * double(inv_cell)));
}

// 21 bits per coordinate: cells of 2 cm cover +-20 km.
std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  constexpr std::int64_t kBias = 1 << 20, kMask = (1 << 21) - 1;
  return (std::uint64_t((x + kBias) & kMask) << 42) | (std::uint64_t((y + kBias) & kMask) << 21) |
         std::uint64_t((z + kBias) & kMask);
}

Capsule transformed(const Isometry3d& T, const Capsule& c) {
  return {T * c.a, T * c.b, c.radius_m};
}

}  // namespace

SceneObstacles::SceneObstacles(const std::vector<Vec3>& points, const std::vector<int>& owners,
                               const std::optional<Plane>& table, float cell_m)
    : inv_cell_(1.0f / cell_m), table_(table) {
  // The finite points, sorted by cell (then by input order: the same grid on every run).
  std::vector<std::uint32_t> order;
  std::vector<std::uint64_t> keys(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!p.allFinite()) continue;
    keys[i] = pack(cell_index(p.x(), inv_cell_), cell_index(p.y(), inv_cell_), cell_index(p.z(), inv_cell_));
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  x_.reserve(order.size()), y_.reserve(order.size()), z_.reserve(order.size()), owner_.reserve(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::uint32_t i = order[k];
    if (k == 0 || keys[i] != keys[order[k - 1]]) cells_[keys[i]] = {std::uint32_t(k), std::uint32_t(k)};
    cells_[keys[i]].end = std::uint32_t(k + 1);
    x_.push_back(points[i].x()), y_.push_back(points[i].y()), z_.push_back(points[i].z());
    owner_.push_back(owners[i]);
  }
}

template <class Inside>
int SceneObstacles::scan(const Vector3f& lo, const Vector3f& hi, int self, bool only_self, Inside inside) const {
  int found = INT_MAX;
  const std::int64_t x0 = cell_index(lo.x(), inv_cell_), x1 = cell_index(hi.x(), inv_cell_);
  const std::int64_t y0 = cell_index(lo.y(), inv_cell_), y1 = cell_index(hi.y(), inv_cell_);
  const std::int64_t z0 = cell_index(lo.z(), inv_cell_), z1 = cell_index(hi.z(), inv_cell_);
  if ((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1) > 4096) return Collision::kNone;  // not a hand's size
  for (std::int64_t cx = x0; cx <= x1; ++cx)
    for (std::int64_t cy = y0; cy <= y1; ++cy)
      for (std::int64_t cz = z0; cz <= z1; ++cz) {
        const auto it = cells_.find(pack(cx, cy, cz));
        if (it == cells_.end()) continue;
        // Branch-free over the cell's points: the compiler vectorizes the test and the minimum.
        for (std::uint32_t i = it->second.begin; i < it->second.end; ++i) {
          const int o = owner_[i];
          const bool counts = only_self ? o == self : o != self;
          const bool hit = inside(x_[i], y_[i], z_[i]) & counts;
          found = hit && o < found ? o : found;
        }
      }
  return found == INT_MAX ? Collision::kNone : found;
}

int SceneObstacles::capsule(const Capsule& c, double margin_m, int self, bool only_self) const {
  const float r = float(c.radius_m + margin_m), r2 = r * r;
  const Vector3f a = c.a.cast<float>(), ab = (c.b - c.a).cast<float>();
  const float len2 = ab.squaredNorm(), inv_len2 = len2 > 0 ? 1.0f / len2 : 0.0f;
  const Vector3f lo = a.cwiseMin(a + ab) - Vector3f::Constant(r), hi = a.cwiseMax(a + ab) + Vector3f::Constant(r);
  return scan(lo, hi, self, only_self, [&](float x, float y, float z) {
    const float px = x - a.x(), py = y - a.y(), pz = z - a.z();
    float t = (px * ab.x() + py * ab.y() + pz * ab.z()) * inv_len2;
    t = std::min(1.0f, std::max(0.0f, t));
    const float dx = px - t * ab.x(), dy = py - t * ab.y(), dz = pz - t * ab.z();
    return dx * dx + dy * dy + dz * dz <= r2;
  });
}

int SceneObstacles::box(const SolidBox& b, double margin_m, int self, bool only_self) const {
  const Eigen::Matrix3f R = b.T_camera_box.linear().cast<float>();
  const Vector3f c = b.T_camera_box.translation().cast<float>();
  const Vector3f h = (b.half_m.array() + margin_m).matrix().cast<float>();
  const Vector3f extent = R.cwiseAbs() * h;
  return scan(c - extent, c + extent, self, only_self, [&](float x, float y, float z) {
    const float px = x - c.x(), py = y - c.y(), pz = z - c.z();
    const float u = R(0, 0) * px + R(1, 0) * py + R(2, 0) * pz;
    const float v = R(0, 1) * px + R(1, 1) * py + R(2, 1) * pz;
    const float w = R(0, 2) * px + R(1, 2) * py + R(2, 2) * pz;
    return (std::abs(u) <= h.x()) & (std::abs(v) <= h.y()) & (std::abs(w) <= h.z());
  });
}

int SceneObstacles::below_table(const Capsule& c) const {
  if (!table_) return Collision::kNone;
  const double low = std::min(table_->signed_distance(c.a.cast<float>()), table_->signed_distance(c.b.cast<float>()));
  return low - c.radius_m < 0 ? Collision::kTable : Collision::kNone;
}

int SceneObstacles::below_table(const SolidBox& b) const {
  if (!table_) return Collision::kNone;
  for (int k = 0; k < 8; ++k) {
    const Vector3d corner(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
    if (table_->signed_distance((b.T_camera_box * b.half_m.cwiseProduct(corner)).cast<float>()) < 0)
      return Collision::kTable;
  }
  return Collision::kNone;
}

Collision first_collision(const SceneObstacles& scene, const Isometry3d& T_camera_palm, const Approach& a,
                          const HandSettings& hand, int self) {
  const HandSolid at_grasp = hand_solid(T_camera_palm, a.preshape_opening_m, hand);
  auto solid_hit = [&](const HandSolid& h, const Isometry3d& move, const char* palm_part,
                       const char* finger_part) -> Collision {
    SolidBox palm = h.palm;
    palm.T_camera_box = move * palm.T_camera_box;
    int with = scene.below_table(palm);
    if (with == Collision::kNone) with = scene.box(palm, a.margin_m, self);
    if (with == Collision::kNone) with = scene.box(palm, 0.0, self, true);  // nor into the grasped object
    if (with != Collision::kNone) return {with, palm_part};
    for (const FingerSolid& f : h.fingers) {
      std::vector<Capsule> parts = f.links;
      parts.push_back({f.tip, f.tip, h.tip_radius_m});
      for (const Capsule& local : parts) {
        const Capsule c = transformed(move, local);
        with = scene.below_table(c);
        if (with == Collision::kNone) with = scene.capsule(c, a.margin_m, self);
        // The fingers at the pre-shape stand outside the grasped object too.
        if (with == Collision::kNone) with = scene.capsule(c, 0.0, self, true);
        if (with != Collision::kNone) return {with, finger_part};
      }
    }
    return {};
  };
  if (Collision c = solid_hit(at_grasp, Isometry3d::Identity(), "palm", "finger")) return c;

  // Each tip along its closing path, the pre-shape's opening down to the touch (the grasped object excluded: the
  // tips are meant to meet it).
  constexpr int kPathSteps = 4;
  std::vector<HandSolid> path;
  for (int k = 1; k <= kPathSteps; ++k) {
    const double w = a.preshape_opening_m + (a.closing_opening_m - a.preshape_opening_m) * k / kPathSteps;
    path.push_back(hand_solid(T_camera_palm, w, hand));
  }
  for (std::size_t f = 0; f < at_grasp.fingers.size(); ++f) {
    Vector3d from = at_grasp.fingers[f].tip;
    for (const HandSolid& h : path) {
      const Capsule swept{from, h.fingers[f].tip, h.tip_radius_m};
      int with = scene.below_table(swept);
      if (with == Collision::kNone) with = scene.capsule(swept, a.margin_m, self);
      if (with != Collision::kNone) return {with, "tip path"};
      from = h.fingers[f].tip;
    }
  }

  // The approach: the hand at the pre-shape, moved back along X_H to the pre-grasp.
  const Vector3d back = -T_camera_palm.linear().col(0);
  const int steps = int(std::ceil(a.pregrasp_distance_m / std::max(a.step_m, 1e-3)));
  for (int k = 1; k <= steps; ++k) {
    const Isometry3d move(Eigen::Translation3d(back * (a.pregrasp_distance_m * k / steps)));
    if (Collision c = solid_hit(at_grasp, move, "approach", "approach")) return c;
  }
  return {};
}

}  // namespace geograsp
