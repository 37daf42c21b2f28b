// The hand as a solid, for collision tests: the palm box, each finger's links
// as capsules and its tip as a sphere, placed by forward kinematics at a
// pre-shape. The method tests it against the observed scene (clearance.hpp),
// the truth scorer against the true shapes (eval/truth.cpp).
//
// Allegro v4: finger bases, link lengths and joint axes of its URDF
// (../shared/reference/robots.md), right-handed and mirrored in y for the left
// hand; the pre-shape joints of the aurobot calibration for a tip-centre
// opening w. With them the forward kinematics reproduces the calibration's
// grasp centre c(w) and opening w to 0.5 mm (tests/robot/test_hand.cpp),
// so the solid and the palm pose agree. Parallel grippers: each pad a sphere
// of hand.link_radius_m behind its contact, its finger a capsule from there
// back along X_H to the palm frame.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "geograsp/settings.hpp"

namespace geograsp {

/// A segment swept by a sphere (a = b: a sphere), camera frame.
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double radius_m = 0;
};

/// An oriented box: T_camera_box maps box coordinates (centred) into the camera frame.
struct SolidBox {
  Eigen::Isometry3d T_camera_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_m = Eigen::Vector3d::Zero();
};

/// A list of at most N, in place (the collision tests build many hands: no allocation).
template <class T, std::size_t N>
class Few {
 public:
  void push_back(const T& v) { items_.at(size_++) = v; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T& operator[](std::size_t i) const { return items_[i]; }
  const T& back() const { return items_[size_ - 1]; }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + size_; }

 private:
  std::array<T, N> items_{};
  std::size_t size_ = 0;
};

/// One finger: its links (base to tip) and its tip sphere's centre.
struct FingerSolid {
  const char* name = "";        ///< thumb, index, middle, ring; pad_1, pad_2
  Few<Capsule, 4> links;        ///< the links, base first (the tip sphere excluded)
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
};

struct HandSolid {
  SolidBox palm;
  Few<FingerSolid, 4> fingers;
  double tip_radius_m = 0;  ///< radius of every tip sphere (pads: half their width)
};

/// The hand at palm pose T_camera_palm with its fingers pre-shaped for the
/// tip-centre opening `opening_m` (Allegro: the calibration's joints for that
/// opening, clamped to its 0.041-0.202 m range; parallel: pads that far apart
/// between their surfaces, closing along Z_H).
HandSolid hand_solid(const Eigen::Isometry3d& T_camera_palm, double opening_m, const HandSettings& hand);

/// The box's corners (camera frame).
std::array<Eigen::Vector3d, 8> corners(const SolidBox& box);

/// Each tip's closing path from the pre-shape's opening down to the closing
/// one, with the palm at T_camera_palm, as capsules of the tip's radius between
/// `steps` + 1 openings evenly apart: step by step, finger by finger.
std::vector<Capsule> tip_paths(const Eigen::Isometry3d& T_camera_palm, double preshape_opening_m,
                               double closing_opening_m, const HandSettings& hand, int steps);

/// The Allegro's tip centres in the palm frame (right hand) at the pre-shape
/// for `opening_m`: thumb, index, middle, ring.
std::array<Eigen::Vector3d, 4> allegro_tips(double opening_m);

/// The lowest object the hand closes on without its tips meeting the table:
/// twice the tip radius (the tips close at half the object's height), pads
/// twice hand.link_radius_m.
double min_object_height_m(const HandSettings& hand);

/// Tip-centre opening at the pre-shape: the closing opening plus
/// hand.preshape_clearance_m on each side (wanted_preshape_opening_m), at most
/// the hand's widest (Allegro: the calibration's 0.202 m; parallel: grasp max amplitude).
double preshape_opening_m(double closing_opening_m, const HandSettings& hand, double max_amplitude_m);
double wanted_preshape_opening_m(double closing_opening_m, const HandSettings& hand);

}  // namespace geograsp
