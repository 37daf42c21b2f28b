// Completing the hidden side of an object from symmetry (grasp.method =
// completed; after Bohg et al., "Mind the gap - robotic grasping under
// incomplete observation", ICRA 2011). A single view sees the front of an
// object; its centroid lies in front of the true centre and the contacts the
// paper's method picks sit on the visible face. The object is mirrored about a
// plane perpendicular to the table, searched over angles about the table normal
// and offsets away from the camera; a hypothesis is plausible while the
// mirrored points stay hidden, i.e. behind what the camera measured along their
// rays (a mirrored point in front of a measured surface, or where nothing was
// measured, contradicts the view).
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry.hpp"

namespace geograsp {

/// What the camera measured along each direction: the nearest depth (z) per
/// cell of a grid over the image plane (x / z, y / z), built once per scene.
class ViewDepth {
 public:
  ViewDepth() = default;
  ViewDepth(const std::vector<Vec3>& points_camera, float cell_rad);
  bool empty() const { return cells_.empty(); }
  /// For each of count points (camera frame, coordinates apart), the nearest measured z along the ray
  /// through it, or a negative value: nothing measured.
  void nearest_z(const float* x, const float* y, const float* z, std::size_t count, float* out) const;
  float nearest_z(const Vec3& p) const {
    float out;
    nearest_z(&p.x(), &p.y(), &p.z(), 1, &out);
    return out;
  }

 private:
  float cell_ = 0.003f, u0_ = 0, v0_ = 0;
  int width_ = 0, height_ = 0;
  std::vector<float> cells_;
};

struct SymmetrySettings {
  double max_angle_rad = 1.05;   ///< plane normals searched within this of the horizontal view direction
  double angle_step_rad = 0.175;
  double max_offset_m = 0.15;    ///< plane offsets searched from the visible centroid away from the camera
  double tolerance_m = 0.01;     ///< a mirrored point this far in front of the measured depth contradicts it
  double max_violations = 0.10;  ///< share of mirrored points allowed to contradict the view
};

struct Completion {
  bool mirrored = false;          ///< false: the object is kept as seen (a top view, or no plausible plane)
  Plane plane;                    ///< the mirror plane (camera frame)
  double offset_m = 0;            ///< from the visible centroid along the plane normal
  double violations = 0;          ///< share of mirrored points that contradict the view
  std::vector<Vec3> points;       ///< the points as seen, then their mirror images
};

/// Mirrors `points` (camera frame) about the most plausible vertical plane:
/// among the hypotheses whose mirrored points contradict `view` at most
/// max_violations of the time, the least contradicted. `centroid` is the
/// points' own (ObjectAxis::centroid): the planes are offset from it, away
/// from the camera, up to max_offset_m and no further than the farthest of
/// `points` along the plane's normal (the copy meets what was seen).
Completion complete_by_symmetry(const std::vector<Vec3>& points, const Vec3& centroid, const Vec3& table_normal,
                                const ViewDepth& view, const SymmetrySettings& settings);

/// The centre of an object standing on `table`: half way up its top (the
/// camera sees the top, not the bottom), and across the table the centroid of
/// its volume, taken as a stack of slices `slice_m` thick, each the convex hull
/// of the shadow of everything above it (what stands on the table rests on
/// what is below). Closer to the centre of mass than the points' centroid,
/// which the visible side and the points' density pull. `fallback` when the
/// points have no height above the table.
/// Ours, with `view` (the first `seen` of `points` are those the camera saw): where no
/// point lies in the 2 cm above half way up, and nothing stands in front of points
/// 2 cm below the lowest seen ones (the camera sees past them by 1 cm, or sees a
/// surface at most 2 cm in front of them: what the object rests on), what the camera
/// sees is held over a part of the object it hides (a drill's body over its grip) or
/// over another object (a box on a can): half way up lies in the air or in the other
/// object, and the centre's height is instead the centroid's of the seen volume, each
/// slice the hull of the points within 2 cm above it. A neighbour that hides the
/// object's lower half stands further in front of those probes: the centre stays half
/// way up.
Vec3 supported_centre(const std::vector<Vec3>& points, const Plane& table, double slice_m, const Vec3& fallback,
                      const ViewDepth* view = nullptr, std::size_t seen = 0);

}  // namespace geograsp
