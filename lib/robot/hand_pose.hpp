// Hand pose (paper, "Estimation of hand pose"): the palm frame O_H from the two
// contacts and the object's axis, backed off so that closing the hand puts the
// tips on the contacts; the fingertip targets of Figure 4; the pre-grasp and lift.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "geograsp/cloud.hpp"
#include "core/geometry.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {


/// Z_H from q1 (thumb) to q2, X_H = Z_H x v (v: the object's main axis), Y_H = Z_H x X_H.
/// X_H's sign is chosen so that the palm approaches from the camera's side and
/// from above: it maximises X_H . (d - n), d the unit ray from the camera to the
/// grasp centre, n the table normal (towards the camera).
HandPose hand_pose(const std::array<Vec3, 2>& contacts, const Vec3& axis, const Vec3& table_normal,
                   const HandSettings& hand);

/// Height above `table` of the palm box's lowest corner (hand.palm_box_*) at T_camera_palm.
double palm_height_m(const HandPose& pose, const Plane& table, const HandSettings& hand);

/// Where the Allegro's grasp centre sits in the palm frame for a tip-centre
/// width w (the calibration table in the README), right hand.
Eigen::Vector3d allegro_grasp_centre(double tip_centre_width_m);

}  // namespace geograsp
