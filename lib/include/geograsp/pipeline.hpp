// The method, stage by stage: compute_grasps() segments the scene and runs
// grasp_object() on every object. Read it top to bottom next to the paper.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/result.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

enum class ObjectStatus {
  ok,                   ///< at least one ranked pair within the grasper's amplitude
  no_valid_pair,        ///< no usable pair; the grasp is the initial points, ranked (fallback = true)
  too_wide,             ///< every pair is wider than grasp.max_amplitude_m
  too_few_points,       ///< fewer than grasp.min_object_points after outlier removal
  empty_cutting_cloud,  ///< no point within grasp.cutting_plane_distance_m of the cutting plane
  degenerate,           ///< no extent to grasp across (all points equal, or p1 = p2)
  blocked,              ///< grasp.clearance: no grasp's hand clears the scene (blocked_by: the objects in the way)
  too_flat,             ///< lower above the table than the hand can close on without its tips meeting the table
};
const char* to_string(ObjectStatus status);

struct Grasp {
  std::array<Vec3, 2> contacts{};      ///< q1 (thumb side: minimum along the rule's axis), q2
  std::array<Vec3, 2> normals{};       ///< unit, towards the camera; zero when unknown
  std::array<double, 2> curvatures{};  ///< Pauly curvature, unscaled
  double width_m = 0.0;
  PairScore score;
  bool fallback = false;  ///< the initial points p1, p2 (status no_valid_pair)
  std::optional<HandPose> hand;  ///< hand.enabled
  std::optional<ArmPlan> arm;    ///< hand.enabled and arm.enabled
};

struct ObjectResult {
  int id = 0;
  std::vector<std::uint32_t> indices;  ///< input-cloud indices of the cluster
  std::size_t filtered_points = 0;     ///< after outlier removal
  ObjectAxis axis;
  double distance_to_camera_m = 0.0;  ///< of the centroid
  /// grasp.method = completed: whether the object was mirrored, the plane's offset
  /// behind the visible centroid, and the share of mirrored points the view contradicts.
  struct Completed {
    bool mirrored = false;
    double offset_m = 0.0, violations = 0.0;
  };
  std::optional<Completed> completion;
  InitialPoints initial;
  bool has_initial = false;
  std::array<Vec3, 2> initial_points{};
  double object_width_m = 0.0;  ///< w_obj = |p1 - p2|
  double area_radius_m = 0.0;   ///< r
  std::size_t cutting_points = 0;
  std::array<std::size_t, 2> area_points{}, candidates{};
  std::size_t pairs_evaluated = 0, pairs_too_wide = 0;
  ObjectStatus status = ObjectStatus::ok;
  std::string message;
  std::vector<Grasp> grasps;
  double time_ms = 0.0;  ///< grasping areas and ranking (the paper's Table 3 measure)
  double height_m = 0.0;  ///< highest point above the table (0 without one)
  /// grasp.method = completed: the mirrored hidden side (camera frame), which the
  /// other objects' hands must clear too.
  std::vector<Vec3> hidden_points;
  /// grasp.clearance: grasps whose hand met the scene before the kept one (or all
  /// tried, when blocked), and the objects they met (ids, ascending).
  std::size_t grasps_rejected = 0;
  std::vector<int> blocked_by;
  bool blocked_by_table = false;  ///< a rejected grasp's hand met the table
  std::vector<int> rests_on;  ///< objects this one stands on (shadows overlap, lifted above their bottom)
};

struct StageTimes {
  double frame_ms = 0, crop_ms = 0, table_ms = 0, clusters_ms = 0, objects_ms = 0, targets_ms = 0, total_ms = 0;
};

struct SceneResult {
  CameraFrame frame;
  std::size_t points = 0, finite_points = 0;
  std::string table_source;            ///< "ransac", "fallback" (no table found) or "disabled"
  TableFit table;                      ///< the RANSAC result (when run)
  Vec3 table_normal = Vec3(0, -1, 0);  ///< camera frame, towards the camera: the one the rules used
  std::vector<ObjectResult> objects;
  /// Ids of the objects to pick, in order (pick_order.hpp): real grasps nearest
  /// the camera first, an object resting on another before it, a blocked one after
  /// the objects in its way; objects with no grasp or only a fallback are left out.
  std::vector<int> pick_order;
  /// The objects left out of pick_order, each with why.
  std::vector<std::pair<int, std::string>> not_picked;
  std::vector<Vec3> points_camera;     ///< the input in the camera frame (NaNs kept), as the stages saw it
  std::vector<std::uint32_t> cropped;  ///< input indices inside the crop box (stage 1), ascending
  std::vector<std::uint32_t> labels;   ///< per input point: 0 none/removed, 1 table, 2 + k object k (point_label)
  StageTimes times;
  std::vector<std::string> warnings;
};

/// A segmentation method from outside the core library, for cluster.method =
/// its name (geograsp_lccp's "lccp", PCL's LCCP): camera-frame points and the
/// indices of those above the table -> one index list per object (any order;
/// compute_grasps sorts each, drops those outside cluster.min_points..max_points
/// and puts the largest first).
using ClusterMethod = std::function<std::vector<std::vector<std::uint32_t>>(
    const std::vector<Vec3>& points, const std::vector<std::uint32_t>& above, const ClusterSettings& settings)>;
/// Makes `method` the one cluster.method = name runs (thread safe; a later call
/// replaces it). The names the settings accept are fixed (settings.hpp); a
/// known name without a registered method is a ConfigError when it is used.
void register_cluster_method(const std::string& name, ClusterMethod method);

/// What became of one input point: `labels` (0, 1 table, 2 + k object k) with
/// the crop's verdict added, so that label 0 splits into the points the z-cut
/// removed (or that are not finite) and those it kept that are neither table nor
/// object (above the table in no cluster, or below it).
struct PointLabel {
  enum Kind { cropped, none, table, object } kind = cropped;
  int object_id = -1;  ///< the object's id when kind is object
};
PointLabel point_label(const SceneResult& result, std::size_t index);

/// The whole method on one cloud (in its own frame; `frame` maps it to the camera).
SceneResult compute_grasps(const Cloud& cloud, const CameraFrame& frame, const Settings& settings);
/// The same on points held elsewhere (a numpy array's buffer): read once,
/// into the result's camera-frame copy; they must not change meanwhile.
SceneResult compute_grasps(const PointsView& points, const CameraFrame& frame, const Settings& settings);

}  // namespace geograsp
