// Ours: does the hand clear the scene? The observed scene as obstacles (every
// point above the table with the object it belongs to, the neighbours'
// mirrored hidden sides, and the table plane), in a grid of 2 cm cells, tested
// against the hand's solid (hand_model.hpp): the palm box and the finger
// capsules at the grasp, each tip along its closing path, and all of it at
// poses along the approach from the pre-grasp. GPD rejects every candidate
// whose hand model meets the cloud; here the next best grasp gets its turn.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geograsp/result.hpp"
#include "robot/hand_model.hpp"

namespace geograsp {

/// What a hand met first: part is "palm", "finger", "tip path" or "approach";
/// with: an object's id, kTable, or kUnsegmented (a point above the table in no object).
struct Collision {
  static constexpr int kNone = -3, kTable = -1, kUnsegmented = -2;
  int with = kNone;
  std::string part;
  explicit operator bool() const { return with != kNone; }
};

/// The observed scene: points with owners (an object's id, or kUnsegmented),
/// in cells of `cell_m`; the table plane when there is one.
class SceneObstacles {
 public:
  SceneObstacles(const std::vector<Vec3>& points, const std::vector<int>& owners, const std::optional<Plane>& table,
                 float cell_m = 0.02f);

  /// What the capsule (box) meets first, cell by cell: another's point (an
  /// object's id, or kUnsegmented) within margin_m of it, the lowest such owner
  /// of the cell; or, with `with_self`, `self` when a point of self lies within
  /// self_margin_m (at most margin_m) of it; kNone when neither is found.
  int capsule(const Capsule& c, double margin_m, int self, bool with_self, double self_margin_m = 0) const;
  int box(const SolidBox& b, double margin_m, int self, bool with_self, double self_margin_m = 0) const;
  /// Below the table plane (kTable), or kNone; no table: kNone.
  int below_table(const Capsule& c) const;
  int below_table(const SolidBox& b) const;

 private:
  struct Range {
    std::uint32_t begin, end;
  };
  float inv_cell_;
  std::optional<Plane> table_;
  std::vector<float> x_, y_, z_;  // the points, cell by cell
  std::vector<int> owner_;
  std::vector<std::pair<std::uint64_t, Range>> cells_;  // occupied cells by packed (x, y, z), ascending
  // The cells of column (x, y): cells_[column_[k] .. column_[k + 1]), k = (x - x0) * ny + (y - y0), over the
  // occupied columns' bounds (empty when those hold more than four entries a cell: then a search).
  std::int64_t column_x0_ = 0, column_y0_ = 0, column_nx_ = 0, column_ny_ = 0;
  std::vector<std::uint32_t> column_;
  /// The part of cells_ that holds column (x, y), or (with no column index) all of it.
  std::pair<std::size_t, std::size_t> column(std::int64_t x, std::int64_t y) const;
  /// excess(x, y, z): how far a point lies outside the solid (capsule: squared
  /// distance to its segment); another's point counts at most `grown`, self's at
  /// most `plain`; a cell whose centre's excess passes `reach` is skipped.
  template <class Excess>
  int scan(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float grown, float plain, float reach, int self,
           bool with_self, Excess excess) const;
};

/// Ours: what stands below a seen surface. Each object's points (owner >= 0) dropped onto the table in
/// square cells of cell_m (a cell of one point is none: a stray); in every cell on the rim of an
/// object's footprint (one of its 8 neighbours not the object's), points every step_m from below its
/// highest point down to the table, owned by
/// the object, are appended. A neighbour the target hides from the camera (or the target's own
/// underside) then stands as a solid down to the table, as objects on a table do; the footprint's
/// inside is left to the seen tops. Returns the number of points added.
std::size_t add_support_columns(std::vector<Vec3>& points, std::vector<int>& owners, const Plane& table,
                                float cell_m = 0.005f, float step_m = 0.01f);

/// How a hand approaches and closes: the pre-grasp's distance back along X_H,
/// the step between tested poses, the tip-centre openings at the pre-shape and
/// where the tips touch, the margin against points, and against the grasped
/// object's own points (the palm and the fingers at the pre-shape).
struct Approach {
  double pregrasp_distance_m = 0.10, step_m = 0.01;
  double preshape_opening_m = 0, closing_opening_m = 0;
  double margin_m = 0.004;
  double self_margin_m = 0;
};

/// The first collision of the hand at T_camera_palm (its grasp pose) with the
/// scene, `self` being the grasped object: the palm and the fingers at the
/// pre-shape, the tips along their closing paths, then the hand at the
/// pre-shape at poses back along X_H to the pre-grasp. The fingers at the
/// pre-shape, and the palm, must also clear `self`'s own points by
/// self_margin_m (with: self).
/// Tests are ordered cheap and likely first; the approach's palm is the box it
/// sweeps, its fingers poses every step_m.
Collision first_collision(const SceneObstacles& scene, const Eigen::Isometry3d& T_camera_palm, const Approach& approach,
                          const HandSettings& hand, int self);

/// What the tips that lie on the line through `contacts` (within 0.01 mm: the Allegro's thumb at its
/// pre-shape, a gripper's pads) meet at the grasp pose, as first_collision tests them. Turning the
/// hand about that line leaves them where they are: one test answers for every roll of this side.
Collision on_line_tips_collision(const SceneObstacles& scene, const Eigen::Isometry3d& T_camera_palm,
                                 const Approach& approach, const HandSettings& hand,
                                 const std::array<Vec3, 2>& contacts, int self);

}  // namespace geograsp
