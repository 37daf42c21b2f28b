#include "robot/clearance.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <numeric>

#include "kernels/radix_sort.hpp"

namespace geograsp {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::Vector3f;

std::int64_t cell_index(float v, float inv_cell) {
  return std::int64_t(std::floor(double(v) * double(inv_cell)));
}

// 21 bits per coordinate, biased by 2^20: cells of 2 cm cover +-20 km. x is the highest, z the lowest.
constexpr std::int64_t kPackMask = (1 << 21) - 1;
constexpr int kShiftX = 42, kShiftY = 21;
std::int64_t packed(std::int64_t v) {
  return (v + (1 << 20)) & kPackMask;
}
std::int64_t unpacked(std::uint64_t key, int shift) {
  return std::int64_t(key >> shift) & kPackMask;
}
std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (std::uint64_t(packed(x)) << kShiftX) | (std::uint64_t(packed(y)) << kShiftY) | std::uint64_t(packed(z));
}

Capsule transformed(const Isometry3d& T, const Capsule& c) {
  return {T * c.a, T * c.b, c.radius_m};
}

// A finger's capsule (a link, or its tip as a sphere) at the pre-shape: below the table, another's point within
// the margin, or a point of the grasped object within its own margin (the fingers start outside it).
int finger_hit(const SceneObstacles& scene, const Capsule& c, const Approach& a, int self) {
  const int with = scene.below_table(c);
  return with != Collision::kNone ? with : scene.capsule(c, a.margin_m, self, true, a.self_margin_m);
}

}  // namespace

SceneObstacles::SceneObstacles(const std::vector<Vec3>& points, const std::vector<int>& owners,
                               const std::optional<Plane>& table, float cell_m)
    : inv_cell_(1.0f / cell_m), table_(table) {
  // The finite points, sorted by cell (then by input order: the same grid on every run).
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> index;
  keys.reserve(points.size()), index.reserve(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!p.allFinite()) continue;
    keys.push_back(pack(cell_index(p.x(), inv_cell_), cell_index(p.y(), inv_cell_), cell_index(p.z(), inv_cell_)));
    index.push_back(i);
  }
  detail::radix_sort(keys, index);
  std::size_t first = 0;  // of the current cell
  const std::size_t n = keys.size();
  x_.reserve(n), y_.reserve(n), z_.reserve(n), owner_.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = index[k];
    if (k == 0 || keys[k] != keys[k - 1]) {
      if (k > 0) cells_.push_back({keys[k - 1], {std::uint32_t(first), std::uint32_t(k)}});
      first = k;
    }
    x_.push_back(points[i].x()), y_.push_back(points[i].y()), z_.push_back(points[i].z());
    owner_.push_back(owners[i]);
  }
  if (n > 0) cells_.push_back({keys.back(), {std::uint32_t(first), std::uint32_t(n)}});
  // The column index: cells_ is in (x, y) order, so each column's cells are one run.
  if (cells_.empty()) return;
  std::int64_t x0 = INT64_MAX, x1 = INT64_MIN, y0 = INT64_MAX, y1 = INT64_MIN;
  for (const auto& [key, range] : cells_) {
    const std::int64_t x = unpacked(key, kShiftX), y = unpacked(key, kShiftY);
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  const std::int64_t nx = x1 - x0 + 1, ny = y1 - y0 + 1;
  if (nx * ny > 4 * std::int64_t(cells_.size()) + 1024) return;
  column_x0_ = x0, column_y0_ = y0, column_nx_ = nx, column_ny_ = ny;
  column_.assign(std::size_t(nx * ny) + 1, 0);
  for (const auto& [key, range] : cells_)
    ++column_[std::size_t((unpacked(key, kShiftX) - x0) * ny + (unpacked(key, kShiftY) - y0)) + 1];
  for (std::size_t k = 1; k < column_.size(); ++k) column_[k] += column_[k - 1];
}

std::pair<std::size_t, std::size_t> SceneObstacles::column(std::int64_t x, std::int64_t y) const {
  if (column_.empty()) return {0, cells_.size()};
  const std::int64_t u = packed(x) - column_x0_, v = packed(y) - column_y0_;  // the index holds packed coordinates
  if (u < 0 || v < 0 || u >= column_nx_ || v >= column_ny_) return {0, 0};
  const std::size_t k = std::size_t(u * column_ny_ + v);
  return {column_[k], column_[k + 1]};
}

template <class Excess>
int SceneObstacles::scan(const Vector3f& lo, const Vector3f& hi, float grown, float plain, float reach, int self,
                         bool with_self, Excess excess) const {
  bool self_hit = false;
  auto scan_cell = [&](const Range& r) {
    // Branch-free over the cell's points: the compiler vectorizes the test and the minimum.
    int found = INT_MAX;
    bool own = false;
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      const int o = owner_[i];
      const float e = excess(x_[i], y_[i], z_[i]);
      const bool other = (e <= grown) & (o != self);
      found = other && o < found ? o : found;
      own = own | ((e <= plain) & (o == self));
    }
    self_hit = self_hit || (with_self && own);
    return found;
  };
  const std::int64_t x0 = cell_index(lo.x(), inv_cell_), x1 = cell_index(hi.x(), inv_cell_);
  const std::int64_t y0 = cell_index(lo.y(), inv_cell_), y1 = cell_index(hi.y(), inv_cell_);
  const std::int64_t z0 = cell_index(lo.z(), inv_cell_), z1 = cell_index(hi.z(), inv_cell_);
  if ((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1) > std::int64_t(cells_.size())) {
    // Larger than the scene: every cell (in the grid's order), the first that holds another's point (or, with
    // with_self, self's) decides.
    for (const auto& [key, range] : cells_) {
      if (const int found = scan_cell(range); found != INT_MAX) return found;
      if (self_hit) return self;
    }
  } else {
    // Column by column: the cells of (x, y) from z0 to z1 lie in a run of the sorted cells (z the lowest bits).
    const float size = 1.0f / inv_cell_;
    for (std::int64_t cx = x0; cx <= x1; ++cx)
      for (std::int64_t cy = y0; cy <= y1; ++cy) {
        const std::uint64_t first = pack(cx, cy, z0), last = pack(cx, cy, z1);
        const auto [begin, end] = column(cx, cy);
        const auto stop = cells_.begin() + std::ptrdiff_t(end);
        auto it =
            std::lower_bound(cells_.begin() + std::ptrdiff_t(begin), stop, first,
                             [](const std::pair<std::uint64_t, Range>& c, std::uint64_t key) { return c.first < key; });
        for (; it != stop && it->first <= last; ++it) {
          // A cell whose centre lies farther than `reach` (in the excess's units) holds no point that counts.
          const std::int64_t cz = z0 + std::int64_t(it->first - first);
          if (excess((float(cx) + 0.5f) * size, (float(cy) + 0.5f) * size, (float(cz) + 0.5f) * size) > reach) continue;
          if (const int found = scan_cell(it->second); found != INT_MAX) return found;
          if (self_hit) return self;
        }
      }
  }
  return Collision::kNone;  // a cell with self's point has returned already
}

int SceneObstacles::capsule(const Capsule& c, double margin_m, int self, bool with_self, double self_margin_m) const {
  const float r = float(c.radius_m + margin_m), r0 = float(c.radius_m + std::min(self_margin_m, margin_m));
  const Vector3f a = c.a.cast<float>(), ab = (c.b - c.a).cast<float>();
  const float len2 = ab.squaredNorm(), inv_len2 = len2 > 0 ? 1.0f / len2 : 0.0f;
  const Vector3f lo = a.cwiseMin(a + ab) - Vector3f::Constant(r), hi = a.cwiseMax(a + ab) + Vector3f::Constant(r);
  const float reach = r + 0.8661f / inv_cell_;  // the grown capsule, and half a cell's diagonal
  return scan(lo, hi, r * r, r0 * r0, reach * reach, self, with_self, [&](float x, float y, float z) {
    const float px = x - a.x(), py = y - a.y(), pz = z - a.z();
    float t = (px * ab.x() + py * ab.y() + pz * ab.z()) * inv_len2;
    t = std::min(1.0f, std::max(0.0f, t));
    const float dx = px - t * ab.x(), dy = py - t * ab.y(), dz = pz - t * ab.z();
    return dx * dx + dy * dy + dz * dz;  // squared distance to the segment
  });
}

int SceneObstacles::box(const SolidBox& b, double margin_m, int self, bool with_self, double self_margin_m) const {
  const Eigen::Matrix3f R = b.T_camera_box.linear().cast<float>();
  const Vector3f c = b.T_camera_box.translation().cast<float>();
  const Vector3f h = b.half_m.cast<float>();
  const Vector3f extent = R.cwiseAbs() * (h.array() + float(margin_m)).matrix();
  return scan(c - extent, c + extent, float(margin_m), float(std::min(self_margin_m, margin_m)),
              float(margin_m) + 0.8661f / inv_cell_, self, with_self, [&](float x, float y, float z) {
                const float px = x - c.x(), py = y - c.y(), pz = z - c.z();
                const float u = R(0, 0) * px + R(1, 0) * py + R(2, 0) * pz;
                const float v = R(0, 1) * px + R(1, 1) * py + R(2, 1) * pz;
                const float w = R(0, 2) * px + R(1, 2) * py + R(2, 2) * pz;
                return std::max(std::max(std::abs(u) - h.x(), std::abs(v) - h.y()),
                                std::abs(w) - h.z());  // beyond the faces
              });
}

int SceneObstacles::below_table(const Capsule& c) const {
  if (!table_) return Collision::kNone;
  const double low = std::min(table_->signed_distance(c.a.cast<float>()), table_->signed_distance(c.b.cast<float>()));
  return low - c.radius_m < 0 ? Collision::kTable : Collision::kNone;
}

int SceneObstacles::below_table(const SolidBox& b) const {
  if (!table_) return Collision::kNone;
  for (const Vector3d& corner : corners(b))
    if (table_->signed_distance(corner.cast<float>()) < 0) return Collision::kTable;
  return Collision::kNone;
}

std::size_t add_support_columns(std::vector<Vec3>& points, std::vector<int>& owners, const Plane& table,
                                float cell_m, float step_m) {
  // Each object's footprint: a grid over its points' bounds on the table (cells of cell_m, a border of
  // one free), holding each cell's highest point above the table (0: none) and how many it holds.
  const Vec3 n = table.normal, e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  const float inv = 1.0f / cell_m;
  struct Footprint {
    std::int64_t u0 = INT64_MAX, u1 = INT64_MIN, v0 = INT64_MAX, v1 = INT64_MIN;
    std::size_t first = 0;  // into heights
    std::int64_t width() const { return v1 - v0 + 3; }
    std::size_t at(std::int64_t u, std::int64_t v) const { return first + std::size_t((u - u0 + 1) * width() + (v - v0 + 1)); }
  };
  std::vector<Footprint> objects;
  const std::size_t count = points.size();
  // (Points beyond 10 km, and footprints of more than 2^22 cells (10 x 10 m), stand no columns: no
  // table scene has them, and a hostile cloud gets no huge grid.)
  auto counts = [&](std::size_t i) { return owners[i] >= 0 && points[i].allFinite() && points[i].cwiseAbs().maxCoeff() < 1e4f; };
  for (std::size_t i = 0; i < count; ++i) {
    if (!counts(i)) continue;
    if (std::size_t(owners[i]) >= objects.size()) objects.resize(std::size_t(owners[i]) + 1);
    Footprint& f = objects[std::size_t(owners[i])];
    const std::int64_t u = cell_index(points[i].dot(e1), inv), v = cell_index(points[i].dot(e2), inv);
    f.u0 = std::min(f.u0, u), f.u1 = std::max(f.u1, u), f.v0 = std::min(f.v0, v), f.v1 = std::max(f.v1, v);
  }
  std::size_t cells = 0;
  constexpr std::int64_t kMaxCells = std::int64_t(1) << 22;
  for (Footprint& f : objects) {
    if (f.u0 > f.u1) continue;
    if ((f.u1 - f.u0 + 3) * f.width() > kMaxCells) f.u0 = INT64_MAX, f.u1 = INT64_MIN;  // none
    else f.first = cells, cells += std::size_t((f.u1 - f.u0 + 3) * f.width());
  }
  std::vector<float> height(cells, 0.0f);
  std::vector<std::uint8_t> hits(cells, 0);
  for (std::size_t i = 0; i < count; ++i) {
    if (!counts(i) || objects[std::size_t(owners[i])].u0 > objects[std::size_t(owners[i])].u1) continue;
    const Footprint& f = objects[std::size_t(owners[i])];
    const std::size_t k = f.at(cell_index(points[i].dot(e1), inv), cell_index(points[i].dot(e2), inv));
    height[k] = std::max(height[k], table.signed_distance(points[i]));
    hits[k] = std::uint8_t(std::min(2, hits[k] + 1));
  }
  // A cell of one point is no footprint: a real sensor's stray points (a flying pixel at an edge) would
  // otherwise stand columns in front of objects (osd_learn0's front box: blocked by its own).
  for (std::size_t k = 0; k < cells; ++k)
    if (hits[k] < 2) height[k] = 0;
  // On the rim (a neighbour cell empty): points every step_m below the highest, down to the table; at
  // most 8 per point given (tables hold about one per point; a hostile cloud's towers stop there).
  const Vec3 on_table = -table.offset * n;  // the plane's point nearest the origin
  const std::size_t most = count + 8 * count;
  for (std::size_t o = 0; o < objects.size() && points.size() < most; ++o) {
    const Footprint& f = objects[o];
    for (std::int64_t u = f.u0; u <= f.u1; ++u)
      for (std::int64_t v = f.v0; v <= f.v1; ++v) {
        const float top = height[f.at(u, v)];
        if (!(top > step_m)) continue;
        bool rim = false;
        for (int du = -1; du <= 1; ++du)
          for (int dv = -1; dv <= 1; ++dv) rim = rim || !(height[f.at(u + du, v + dv)] > 0.0f);
        if (!rim) continue;
        const Vec3 foot = on_table + (float(u) + 0.5f) * cell_m * e1 + (float(v) + 0.5f) * cell_m * e2;
        for (float z = top - step_m; z > 0.5f * step_m && points.size() < most; z -= step_m)
          points.push_back(foot + z * n), owners.push_back(int(o));
      }
  }
  return points.size() - count;
}

Collision first_collision(const SceneObstacles& scene, const Isometry3d& T_camera_palm, const Approach& a,
                          const HandSettings& hand, int self) {
  const HandSolid at_grasp = hand_solid(T_camera_palm, a.preshape_opening_m, hand);
  // The fingers at the pre-shape, moved by `move`, each capsule as finger_hit tests it.
  auto fingers_hit = [&](const Isometry3d& move, const char* part) -> Collision {
    for (const FingerSolid& f : at_grasp.fingers) {
      for (std::size_t k = 0; k <= f.links.size(); ++k) {
        const Capsule c = transformed(move, k < f.links.size() ? f.links[k] : Capsule{f.tip, f.tip, at_grasp.tip_radius_m});
        if (const int with = finger_hit(scene, c, a, self); with != Collision::kNone) return {with, part};
      }
    }
    return {};
  };
  auto palm_hit = [&](const SolidBox& palm, const char* part) -> Collision {
    int with = scene.below_table(palm);
    if (with == Collision::kNone)
      with = scene.box(palm, a.margin_m, self, true, a.self_margin_m);  // nor into its object
    return {with, with == Collision::kNone ? "" : part};
  };
  if (Collision c = palm_hit(at_grasp.palm, "palm")) return c;
  if (Collision c = fingers_hit(Isometry3d::Identity(), "finger")) return c;

  // Each tip along its closing path, the pre-shape's opening down to the touch (the grasped object excluded: the
  // tips are meant to meet it).
  for (const Capsule& swept : tip_paths(T_camera_palm, a.preshape_opening_m, a.closing_opening_m, hand, 4)) {
    int with = scene.below_table(swept);
    if (with == Collision::kNone) with = scene.capsule(swept, a.margin_m, self, false);
    if (with != Collision::kNone) return {with, "tip path"};
  }

  // The approach back along X_H to the pre-grasp: the palm box as the box it sweeps (it moves along its own
  // x), then the fingers at the pre-shape at poses every step_m.
  SolidBox swept = at_grasp.palm;
  swept.half_m.x() += 0.5 * a.pregrasp_distance_m;
  swept.T_camera_box = swept.T_camera_box * Eigen::Translation3d(-0.5 * a.pregrasp_distance_m, 0, 0);
  if (Collision c = palm_hit(swept, "approach")) return c;
  const Vector3d back = -T_camera_palm.linear().col(0);
  const int steps = int(std::ceil(a.pregrasp_distance_m / std::max(a.step_m, 1e-3)));
  for (int k = 1; k <= steps; ++k) {
    const Isometry3d move(Eigen::Translation3d(back * (a.pregrasp_distance_m * k / steps)));
    if (Collision c = fingers_hit(move, "approach")) return c;
  }
  return {};
}

Collision on_line_tips_collision(const SceneObstacles& scene, const Isometry3d& T_camera_palm, const Approach& a,
                                 const HandSettings& hand, const std::array<Vec3, 2>& contacts, int self) {
  const HandSolid at_grasp = hand_solid(T_camera_palm, a.preshape_opening_m, hand);
  const Vector3d p = contacts[0].cast<double>(), u = (contacts[1] - contacts[0]).cast<double>().normalized();
  for (const FingerSolid& f : at_grasp.fingers) {
    const Vector3d q = f.tip - p;
    if ((q - q.dot(u) * u).norm() > 1e-5) continue;  // off the line: it turns with the hand
    const int with = finger_hit(scene, {f.tip, f.tip, at_grasp.tip_radius_m}, a, self);
    if (with != Collision::kNone) return {with, "finger"};
  }
  return {};
}

}  // namespace geograsp
