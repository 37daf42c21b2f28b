// What compute_grasps() returns, stage by stage: the types of the result
// (pipeline.hpp holds the result itself). The stages that produce them are
// internal (lib/core, lib/robot); these are what a consumer reads.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "geograsp/cloud.hpp"

namespace geograsp {

/// The plane normal . p + offset = 0, with a unit normal.
struct Plane {
  Vec3 normal = Vec3::UnitZ();
  float offset = 0.0f;
  /// normal . (x, y, z) + offset, added in one fixed order (Eigen's for a dot of three).
  float signed_distance(float x, float y, float z) const {
    return (normal.x() * x + (normal.y() * y + normal.z() * z)) + offset;
  }
  float signed_distance(const Vec3& p) const { return signed_distance(p.x(), p.y(), p.z()); }
};

/// Stage 4: the object's oriented bounding box (the collision box of the paper's planning scene).
struct OrientedBox {
  Vec3 center = Vec3::Zero();
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();  ///< columns: major (= v), middle, minor; right-handed
  Vec3 size_m = Vec3::Zero();                          ///< full extent along each axis
};

/// Stage 4: centroid c and main axis v of one object, by principal component analysis.
struct ObjectAxis {
  Vec3 centroid = Vec3::Zero();
  Vec3 axis = Vec3::UnitX();                              ///< v, unit length, sign by the rule below
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  ///< of the covariance, descending (m^2)
  OrientedBox box;
  bool degenerate = false;  ///< no spread along any direction (all points equal)
};

/// Stage 5: the geometric rule that chose the initial points.
enum class GraspRule {
  lying_along_x,        ///< side view, v parallel to the table and to X_C: extremes of D in Z_C
  standing_or_along_z,  ///< side view otherwise: extremes of D in X_C
  top_view_along_x,     ///< top view, v along X_C: extremes of D in Y_C
  top_view_other,       ///< top view otherwise: extremes of D in X_C
};
const char* to_string(GraspRule rule);

/// Stage 5: the initial points p1, p2 and the direction they were taken along.
struct InitialPoints {
  GraspRule rule = GraspRule::standing_or_along_z;
  bool top_view = false;
  Vec3 direction = Vec3::UnitX();       ///< the camera axis along which p1 (minimum) and p2 (maximum) are taken
  std::uint32_t first = 0, second = 0;  ///< positions of p1, p2 in the object cloud
};

/// The scaled inputs of equation (1) for one pair, and its value.
struct PairScore {
  std::array<double, 2> plane_distance_scaled{};  ///< dist(gamma, q_i) in [0, 1]
  std::array<double, 2> curvature_scaled{};       ///< lambda_q_i in [0, 1]
  std::array<double, 2> cos_alpha{};
  double cos_beta = 0.0;
  double r1 = 0.0, r2 = 0.0, rank = 0.0;
};

/// Stage 2: the table plane T by RANSAC.
struct TableFit {
  bool found = false;                  ///< a plane that passes as a table
  Plane plane;                         ///< the best plane (also when rejected), normal towards the camera
  std::vector<std::uint32_t> inliers;  ///< cloud indices within the distance threshold
  std::size_t below = 0;               ///< candidates farther than the threshold beneath the plane
  std::size_t iterations = 0;
  std::string reason;  ///< why no table, when !found
};

/// Stage 10: the palm frame O_H with its pre-grasp and lift, and the fingertip targets.
struct HandPose {
  Eigen::Isometry3d T_camera_palm, T_camera_pregrasp, T_camera_lift;  ///< palm poses (camera frame)
  double opening_m = 0;  ///< at the pre-shape: allegro between tip centres, parallel between pads
  double closing_opening_m = 0;  ///< the same where the fingers touch the contacts
  std::vector<std::pair<std::string, Eigen::Vector3d>> fingertips;      ///< contact targets, camera frame
  std::vector<std::pair<std::string, std::array<double, 4>>> joints_rad;  ///< Allegro pre-shape per finger
  bool joints_within_limits = true;
  std::vector<std::string> notes;  ///< e.g. a width outside the calibrated range
};

/// Stage 10: PA-10 joint angles (rad).
using Joints = std::array<double, 7>;

/// Stage 10: one inverse-kinematics solution of the arm.
struct IkSolution {
  bool reachable = false;
  std::string reason;  ///< why not, when unreachable
  Joints q{};
  double psi_rad = 0.0;  ///< arm angle: 0 with the elbow in the vertical plane through shoulder and wrist
  int branch = -1;       ///< 0..7: bits are the signs of q2, q4, q6 (set = negative)
  double cost = 0.0;
  double residual_m = 0.0, residual_rad = 0.0;  ///< |FK(q) - target|
};

/// Pre-grasp, grasp and lift on one branch: the grasp nearest the rest posture,
/// the other two with the smallest joint motion from it.
struct ArmPlan {
  IkSolution pregrasp, grasp, lift;
};

}  // namespace geograsp
