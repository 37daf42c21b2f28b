// Arm targets: forward and closed-form inverse kinematics of a 7-DoF S-R-S arm
// (Mitsubishi PA-10) with the arm angle psi (Shimizu et al., IEEE T-RO 2008).
//
// Standard DH, T_i = Rz(q_i) Tz(d_i) Rx(alpha_i), all a_i = 0:
// alpha = (-pi/2, pi/2, -pi/2, pi/2, -pi/2, pi/2, 0), d = (d_bs, 0, d_se, 0, d_ew, 0, d_wt).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "geograsp/result.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {


struct ArmModel {
  double d_bs = 0.317, d_se = 0.450, d_ew = 0.480, d_wt = 0.070;
  Joints lo{}, hi{};
  static ArmModel from(const ArmSettings& s);
  bool within_limits(const Joints& q) const;
};

/// T_base_flange for joint angles q.
Eigen::Isometry3d forward_kinematics(const ArmModel& arm, const Joints& q);

struct IkOptions {
  Joints reference{};           ///< the solution nearest this posture wins
  double psi_step_rad = 0.0873;  ///< sampling step of the arm angle inside each feasible interval
  double margin_weight = 1.0;    ///< cost = |q - reference| - margin_weight x smallest limit margin
};


/// The best solution for T_base_flange on one branch (0..7), or on any branch (branch = -1).
IkSolution solve_ik(const ArmModel& arm, const Eigen::Isometry3d& T_base_flange, const IkOptions& options,
                    int branch = -1);

ArmPlan plan_arm(const ArmModel& arm, const std::array<Eigen::Isometry3d, 3>& T_base_flange_pre_grasp_lift,
                 const IkOptions& options);

}  // namespace geograsp
