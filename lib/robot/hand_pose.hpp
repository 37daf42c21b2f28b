// Hand pose (paper, "Estimation of hand pose"): the palm frame O_H from the two
// contacts and the object's axis, backed off so that closing the hand puts the
// tips on the contacts; the fingertip targets of Figure 4; the pre-grasp and lift.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <limits>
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
/// The pre-shape opens hand.preshape_clearance_m beyond each contact, at most
/// `max_opening_m` (parallel grippers: grasp.max_amplitude_m) or the Allegro's widest.
/// The Allegro's frame then turns (8-28 degrees, about Y_H mostly) so that its
/// pre-shape's tips (hand_model.hpp) lie on the contact line, symmetric about
/// the contacts: its Z_H leans from q1 -> q2 by that much.
/// Ours: `roll_rad` turns the hand about the contact line (Z_H) from that X_H,
/// so that it approaches from another side (pi: from the far side).
HandPose hand_pose(const std::array<Vec3, 2>& contacts, const Vec3& axis, const Vec3& table_normal,
                   const HandSettings& hand, double max_opening_m = 1.0, double roll_rad = 0.0);

/// Height above `table` of the palm box's lowest corner (hand.palm_box_*) at T_camera_palm.
double palm_height_m(const HandPose& pose, const Plane& table, const HandSettings& hand);

/// Where the Allegro's grasp centre sits in the palm frame for a tip-centre
/// width w (the calibration table in the README), right hand.
Eigen::Vector3d allegro_grasp_centre(double tip_centre_width_m);

/// The Allegro pre-shape's width-driven joints for a tip-centre width w (aurobot
/// calibration): j1 of the index, middle and ring fingers, j14 of the thumb (rad).
double allegro_finger_j1(double tip_centre_width_m);
double allegro_thumb_j14(double tip_centre_width_m);

}  // namespace geograsp
