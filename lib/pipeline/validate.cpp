// The rules that involve several values (min <= max, rigid frames, a hand
// profile's name), checked by compute_grasps() on every call:
// settings edited in C++ are checked like a file's.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "geograsp/errors.hpp"
#include "geograsp/settings.hpp"
#include "robot/profiles.hpp"

namespace geograsp {

void validate(const Settings& s) {
  auto fail = [](const std::string& m) { throw ConfigError("config: " + m); };
  const auto& c = s.crop;
  if (c.min_x_m > c.max_x_m) fail("crop.min_x_m must not exceed crop.max_x_m");
  if (c.min_y_m > c.max_y_m) fail("crop.min_y_m must not exceed crop.max_y_m");
  if (c.min_z_m > c.max_z_m) fail("crop.min_z_m must not exceed crop.max_z_m");
  if (s.cluster.min_points > s.cluster.max_points) fail("cluster.min_points must not exceed cluster.max_points");
  const auto& n = s.table.fallback_normal;
  if (!(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) > 1e-9)) fail("table.fallback_normal must not be zero");
  auto rigid = [&](const Mat4& T, const char* key) {
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) R(r, k) = T[std::size_t(4 * r + k)];
    if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-4) || R.determinant() < 0 || T[12] != 0 ||
        T[13] != 0 || T[14] != 0 || T[15] != 1)
      fail(std::string(key) + " must be a rigid transform (orthonormal rotation, last row 0 0 0 1)");
  };
  const Mat4& T = s.input.T_zup_camera;
  rigid(T, "input.T_zup_camera");
  rigid(s.hand.T_flange_palm, "hand.T_flange_palm");
  rigid(s.arm.T_base_camera, "arm.T_base_camera");
  if (s.hand.profile != s.hand.applied_profile) {
    const auto names = hand_profile_names();
    if (std::find(names.begin(), names.end(), s.hand.profile) == names.end())
      fail("hand.profile " + s.hand.profile + " is not a hand profile");
  }
  if (s.hand.kind == "parallel" && s.hand.fingers != 2) fail("hand.fingers must be 2 for a parallel gripper");
  if (s.hand.kind == "allegro" && s.hand.fingers == 2) fail("hand.fingers must be 3 or 4 for an allegro hand");
  for (double d : s.arm.link_lengths_m)
    if (!(d > 0)) fail("arm.link_lengths_m must all be positive");
  for (std::size_t i = 0; i < 7; ++i)
    if (!(s.arm.joint_min_rad[i] < s.arm.joint_max_rad[i]))
      fail("arm.joint_min_rad[" + std::to_string(i) + "] must be below arm.joint_max_rad[" + std::to_string(i) + "]");
  if (s.input.frame == "zup" && T == kIdentity4)
    fail("input.T_zup_camera (the camera pose in the z-up frame) is required when input.frame is zup");
}

}  // namespace geograsp
