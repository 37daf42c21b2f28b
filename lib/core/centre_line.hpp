// Stages 5-9, grasp.method = completed: the grasp is the most antipodal line
// through the completed object's centre. The paper takes p1, p2 as the
// extremes of the cutting cloud along one camera axis; on a box or a lying
// cylinder those are corners or edges, and the line between them passes
// centimetres from the centre of mass. Here the cross-section (the cutting
// cloud in the cutting plane, and each of its points dropped onto the table:
// the object rests on it, and the camera never sees its bottom) is wrapped in
// its convex hull, and lines through the centre c inside the cutting plane are
// searched every 180 / directions degrees, starting at the paper's direction.
// A line's contacts are where it leaves the hull, their normals the hull's
// (averaged over normal_window_m of its perimeter). Kept: the line whose
// larger angle to a normal is smallest (plus width_weight x width, so that of
// two equally antipodal lines the narrower wins), among those that fit the hand
// (max_width_m), are at most max_tilt_rad steep, whose fingertips, opened
// fully and closing along the line, stay above the table, and (ours,
// contact_patch_m) where no hull edge within that much perimeter of either
// contact turns further than contact_max_angle_rad from the line: at a box's
// vertical edge the averaged normal is the corner's bisector, antipodal enough
// to a diagonal line, and a fingertip there slides off either face. The kept
// line then moves along the axis to the mean height of the cutting cloud's
// points that carry its contacts (support_radius_m): the cutting cloud is a slab, and
// where the cross-section steps inside it (a neck above a shoulder) its hull
// is the wider one, whose surface lies beside the plane.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/geometry.hpp"

namespace geograsp {

struct CentreLineSettings {
  std::int64_t directions = 18;         ///< lines searched over 180 degrees of the cutting plane
  double normal_window_m = 0.02;        ///< hull edges this near a contact (along the perimeter) give its normal
  double contact_patch_m = 0;  ///< hull edges this near a contact (along the perimeter) are its patch (0: no test)
  double contact_max_angle_rad = 0.5236;  ///< a line with a patch's edge normal further than this from it is not kept
  double tip_radius_m = 0.012;          ///< fingertips of this radius must stay above the table
  double max_width_m = 0.177;           ///< wider lines do not fit the hand (and the opening of the fingertips)
  double max_tilt_rad = 0.175;          ///< lines at most this steep to the table (when there is one)
  double width_weight_rad_per_m = 1.0;  ///< cost = worst angle + this x width: narrower wins near-ties
  std::int64_t planes = 3;              ///< best_line_near: cutting planes, the centre's, then +-1, +-2 ... steps along the axis
  double plane_step_m = 0.01;           ///< best_line_near: between two cutting planes
  double offset_weight_rad_per_m = 5.0; ///< best_line_near: cost added per metre of a plane's offset from the centre
  double support_radius_m = 0.005;      ///< the kept line moves along the axis to its contacts' points this near (0: stays)
  std::int64_t keep = 1;                ///< centre_lines, lines_near: the lowest-cost lines returned, at most
};

struct CentreLine {
  bool found = false;
  Vec3 direction = Vec3::UnitX();          ///< from the first contact to the second
  std::array<Vec3, 2> contacts{Vec3::Zero(), Vec3::Zero()};  ///< on the line, at the cross-section's extent along it
  std::array<Vec3, 2> normals{Vec3::Zero(), Vec3::Zero()};   ///< outward unit normals of the cross-section's hull there
  double worst_angle_rad = 0;              ///< the larger angle between the line and a normal
  double narrowest_m = 0;                  ///< the narrowest line not too steep, kept or not (0: none)
  double cost = 0;                         ///< worst angle + width_weight x width (+ offset_weight x offset)
  double offset_m = 0;                     ///< best_line_near: of its cutting plane from the centre, along the axis
  double support_shift_m = 0;              ///< along the axis, from its cutting plane to the points carrying its contacts
};

/// The most antipodal line through `centre` inside the cutting plane (normal
/// `axis`); `cut` is the cutting cloud. The search starts at `first_direction`
/// (the paper's rule), which wins ties. Without a table, the cross-section is
/// the cutting cloud alone and nothing limits the tilt.
/// The `keep` lowest-cost lines best_centre_line considers that pass its tests,
/// lowest first (ties: the earlier direction), each moved to its support; the
/// narrowest line not too steep into `narrowest_m`.
std::vector<CentreLine> centre_lines(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& cut,
                                     const Vec3& centre, const Vec3& axis, const Vec3& first_direction,
                                     const std::optional<Plane>& table, const CentreLineSettings& settings,
                                     double* narrowest_m = nullptr);
CentreLine best_centre_line(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& cut,
                            const Vec3& centre, const Vec3& axis, const Vec3& first_direction,
                            const std::optional<Plane>& table, const CentreLineSettings& settings);

/// best_centre_line in `planes` cutting planes perpendicular to the axis, at
/// 0, +-plane_step_m, +-2 plane_step_m ... from `centre` (each with its own
/// cutting cloud, the points within cutting_distance_m): the lowest cost, a
/// plane's offset costing offset_weight_rad_per_m per metre. Near a slope
/// (the shoulder of a bottle) or a feature, a neighbouring plane can hold.
/// The `keep` lowest-cost lines of every plane best_line_near considers,
/// lowest first (ties: the centre's plane, then the earlier direction).
std::vector<CentreLine> lines_near(const std::vector<Vec3>& points, const Vec3& centre, const Vec3& axis,
                                   const Vec3& first_direction, const std::optional<Plane>& table,
                                   float cutting_distance_m, const CentreLineSettings& settings,
                                   double* narrowest_m = nullptr);
CentreLine best_line_near(const std::vector<Vec3>& points, const Vec3& centre, const Vec3& axis,
                          const Vec3& first_direction, const std::optional<Plane>& table, float cutting_distance_m,
                          const CentreLineSettings& settings);

}  // namespace geograsp
