// Scoring against ground truth: when CLOUD.truth.json (written by
// geograsp-synth) sits beside a cloud, each object is matched to a true object
// by label overlap, and the hand is closed on the true shape along its best
// grasp's contact line (close_hand): the touch points and the true normals
// there decide, not the computed contacts.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "shapes/raycast.hpp"

#include "geograsp/cloud.hpp"
#include "geograsp/pipeline.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

/// A true object: its parts in its own frame, its pose and centre of mass (camera frame).
struct TrueObject {
  std::uint32_t label = 0;
  std::string name, category;
  Eigen::Isometry3d T_camera_object = Eigen::Isometry3d::Identity();
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  std::vector<synth::Shape> parts;  ///< T_world_shape = T_object_part
};

/// The table plane (camera frame): height(p) = normal . p + offset, normal up.
struct TruePlane {
  Eigen::Vector3d normal = Eigen::Vector3d(0, -1, 0);
  double offset = 0;
  double height(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
};

/// The friction coefficients of the success-versus-mu curve (graspnetAPI's grid).
inline constexpr std::array<double, 12> kMuGrid = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2};

/// What closing the hand along a grasp line on the true shape gave.
struct Closing {
  std::array<bool, 2> touched{false, false};  ///< each finger met the object before the fingers met
  std::array<Eigen::Vector3d, 2> touch{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};   ///< touch points
  std::array<Eigen::Vector3d, 2> normal{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< true outward normals
  std::array<double, 2> angle_rad{0, 0};  ///< between each finger's push and the inward normal
  double true_extent_m = 0;               ///< the object's length along the line
  double com_distance_m = 0;              ///< true centre of mass to the line through the touch points
  double lowest_tip_m = 0;                ///< lowest point of the fingertips' paths above the table
  std::optional<double> lowest_palm_m;    ///< lowest palm-box corner above the table (with a palm pose)
  std::optional<double> min_mu;           ///< smallest mu of kMuGrid with force closure; none above 1.2
  bool fits = false, clear_of_table = false, centred = false;
  bool force_closure(double mu) const { return min_mu && *min_mu <= mu + 1e-9; }
  bool holds(double mu) const;            ///< every criterion, force closure at mu
};

/// The hand as the scorer closes it: spherical tips (tip_radius_m > 0) or square
/// pads of side pad_width_m, starting max_opening_m apart (between their surfaces).
struct ClosingHand {
  double tip_radius_m = 0.012;
  double pad_width_m = 0.030;
  double max_opening_m = 0.177;
  Eigen::Vector3d palm_centre_m = Eigen::Vector3d(-0.0093, 0, -0.0475);  ///< palm box, palm frame
  Eigen::Vector3d palm_size_m = Eigen::Vector3d(0.0408, 0.113, 0.095);
  static ClosingHand from(const Settings& s);
};

/// Closes the hand on `object` along the line through `contacts` (camera frame):
/// the fingertips start outside on the line, symmetric about the contacts'
/// midpoint, and move in until each touches the true shape. `T_camera_palm`
/// places the palm box for the table check (skipped without it).
Closing close_hand(const TrueObject& object, const TruePlane& table, const std::array<Eigen::Vector3d, 2>& contacts,
                   const std::optional<Eigen::Isometry3d>& T_camera_palm, const ClosingHand& hand,
                   double com_max_distance_m, double table_clearance_m = 0.0);

/// What the hand met in the true scene (scene_collision): part is "palm",
/// "finger", "tip path" or "approach"; with is "table", "target" (the grasped
/// object: the palm and the fingers at the pre-shape must stay outside it) or "object".
struct SceneCollision {
  bool hit = false;
  std::string part, with;
  std::uint32_t label = 0;  ///< with = object: its truth label
  std::string name;
};

/// The hand of `pose` (hand_model.hpp: palm box, finger capsules, tip spheres
/// at the pre-shape) against the true shapes of every object but
/// objects[target] and the table (height below table_clearance_m): at the
/// grasp pose, each tip along its closing path, then at poses every 5 mm
/// back to the pre-grasp; the palm, and the fingers at the pre-shape, also against the target.
SceneCollision scene_collision(const std::vector<TrueObject>& objects, std::size_t target, const TruePlane& table,
                               const HandPose& pose, const HandSettings& hand, double table_clearance_m);

/// scene.pcd -> scene.truth.json (same folder).
std::string truth_path_for(const std::string& cloud_path);

/// The truth block of a cloud's document: {"file", "objects": [per true object:
/// label, name, category, matched_object, iou, recalled, success], "recall",
/// "success_rate", "per_object": [per found object: the details of its best
/// grasp]}. Throws InputError when the truth file cannot be used.
nlohmann::json score_against_truth(const std::string& truth_path, const Cloud& cloud, const SceneResult& result,
                                   const Settings& settings);

}  // namespace geograsp
