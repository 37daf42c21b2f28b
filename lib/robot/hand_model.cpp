#include "robot/hand_model.hpp"

#include <algorithm>
#include <cmath>

#include "robot/hand_pose.hpp"

namespace geograsp {
namespace {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
// The calibration's range of tip-centre openings (robots.md).
constexpr double kAllegroMinOpening = 0.041, kAllegroMaxOpening = 0.202;

Isometry3d translate(double x, double y, double z) {
  return Isometry3d(Eigen::Translation3d(x, y, z));
}
Isometry3d rotate(const Vector3d& axis, double angle) {
  return Isometry3d(AngleAxisd(angle, axis.normalized()));
}

// One Allegro finger, right hand, palm frame: the joint origins after the base
// and the tip centre (robots.md: bases, link lengths; the URDF's joint axes).
struct Chain {
  std::array<Vector3d, 4> joints;  // base, then each joint's origin along the chain
  Vector3d tip;
};

Chain index_like(const Vector3d& base, double roll_rad, const std::array<double, 4>& q) {
  Chain c;
  Isometry3d T = translate(base.x(), base.y(), base.z()) * rotate(Vector3d::UnitX(), roll_rad);
  c.joints[0] = T.translation();
  T = T * rotate(Vector3d::UnitZ(), q[0]) * translate(0, 0, 0.0164);
  c.joints[1] = T.translation();
  T = T * rotate(Vector3d::UnitY(), q[1]) * translate(0, 0, 0.054);
  c.joints[2] = T.translation();
  T = T * rotate(Vector3d::UnitY(), q[2]) * translate(0, 0, 0.0384);
  c.joints[3] = T.translation();
  c.tip = T * rotate(Vector3d::UnitY(), q[3]) * Vector3d(0, 0, 0.0267);  // 0.0387 to the tip's end, less its radius
  return c;
}

Chain thumb(const std::array<double, 4>& q) {
  Chain c;
  // Base at (-0.0182, 0.019333, -0.045987), rpy (0, -95, -90 degrees).
  Isometry3d T = translate(-0.0182, 0.019333, -0.045987) * rotate(Vector3d::UnitZ(), -kPi / 2) *
                 rotate(Vector3d::UnitY(), -95 * kPi / 180);
  c.joints[0] = T.translation();
  T = T * rotate(-Vector3d::UnitX(), q[0]) * translate(-0.027, 0.005, 0.0399);
  c.joints[1] = T.translation();
  T = T * rotate(Vector3d::UnitZ(), q[1]) * translate(0, 0, 0.0177);
  c.joints[2] = T.translation();
  T = T * rotate(Vector3d::UnitY(), q[2]) * translate(0, 0, 0.0514);
  c.joints[3] = T.translation();
  c.tip = T * rotate(Vector3d::UnitY(), q[3]) * Vector3d(0, 0, 0.0423);  // 0.0543 to the tip's end
  return c;
}

// The right hand's four chains at the pre-shape for a tip-centre opening.
std::array<Chain, 4> chains_at(double w) {
  const double spread = 0.1446;  // right hand; the left hand's -0.1446 mirrors it
  const std::array<double, 4> finger = {spread, allegro_finger_j1(w), 0.6641, 0.5840};
  const std::array<double, 4> ring = {-spread, finger[1], finger[2], finger[3]};
  const double roll = 5 * kPi / 180;
  return {thumb({1.3959, 0.07, allegro_thumb_j14(w), 0.7372}), index_like({0, 0.0435, -0.001542}, -roll, finger),
          index_like({0, 0, 0.0007}, 0, finger), index_like({0, -0.0435, -0.001542}, roll, ring)};
}

// The same, remembered for the last openings asked for on this thread: the clearance test asks for
// the same few (a grasp's pre-shape and the steps of its tips' closing paths) for each of its 16
// hands. The answers are the ones chains_at gives.
std::array<Chain, 4> allegro_chains(double opening_m) {
  const double w = std::clamp(opening_m, kAllegroMinOpening, kAllegroMaxOpening);
  struct Entry {
    double w = -1;
    std::array<Chain, 4> chains;
  };
  thread_local std::array<Entry, 8> recent;
  thread_local std::size_t next = 0;
  for (const Entry& e : recent)
    if (e.w == w) return e.chains;
  Entry& e = recent[next];
  next = (next + 1) % recent.size();
  e.w = w, e.chains = chains_at(w);
  return e.chains;
}

}  // namespace

std::array<Vector3d, 4> allegro_tips(double opening_m) {
  const std::array<Chain, 4> c = allegro_chains(opening_m);
  return {c[0].tip, c[1].tip, c[2].tip, c[3].tip};
}

std::array<Vector3d, 8> corners(const SolidBox& b) {
  std::array<Vector3d, 8> out;
  for (int k = 0; k < 8; ++k)
    out[std::size_t(k)] = b.T_camera_box * b.half_m.cwiseProduct(Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1));
  return out;
}

std::vector<Capsule> tip_paths(const Isometry3d& T_camera_palm, double preshape_opening_m, double closing_opening_m,
                               const HandSettings& hand, int steps) {
  const HandSolid start = hand_solid(T_camera_palm, preshape_opening_m, hand);
  std::vector<Vector3d> from;
  for (const FingerSolid& f : start.fingers) from.push_back(f.tip);
  std::vector<Capsule> out;
  for (int k = 1; k <= steps; ++k) {
    const double w = preshape_opening_m + (closing_opening_m - preshape_opening_m) * k / steps;
    const HandSolid h = hand_solid(T_camera_palm, w, hand);
    for (std::size_t f = 0; f < h.fingers.size(); ++f) {
      out.push_back({from[f], h.fingers[f].tip, h.tip_radius_m});
      from[f] = h.fingers[f].tip;
    }
  }
  return out;
}

double min_object_height_m(const HandSettings& hand) {
  return 2 * (hand.kind == "allegro" ? hand.tip_radius_m : hand.link_radius_m);
}

double wanted_preshape_opening_m(double closing_opening_m, const HandSettings& hand) {
  return closing_opening_m + 2 * hand.preshape_clearance_m;
}

double preshape_opening_m(double closing_opening_m, const HandSettings& hand, double max_amplitude_m) {
  const double widest = hand.kind == "allegro" ? kAllegroMaxOpening : max_amplitude_m;
  return std::max(closing_opening_m, std::min(wanted_preshape_opening_m(closing_opening_m, hand), widest));
}

HandSolid hand_solid(const Isometry3d& T_camera_palm, double opening_m, const HandSettings& s) {
  HandSolid h;
  h.palm.T_camera_box = T_camera_palm * translate(s.palm_box_centre_m[0], s.palm_box_centre_m[1], s.palm_box_centre_m[2]);
  h.palm.half_m = 0.5 * Vector3d(s.palm_box_size_m[0], s.palm_box_size_m[1], s.palm_box_size_m[2]);
  if (s.kind != "allegro") {
    // Pads facing each other across Z_H, their surfaces `opening_m` apart about the grasp centre, each a
    // sphere of hand.link_radius_m behind its surface; the fingers run back along X_H to the palm frame.
    const double r = s.link_radius_m;
    h.tip_radius_m = r;
    const Vector3d centre = T_camera_palm * Vector3d(s.tool_offset_m, 0, 0);
    const Vector3d Z = T_camera_palm.linear().col(2), X = T_camera_palm.linear().col(0);
    for (int k = 0; k < 2; ++k) {
      FingerSolid pad;
      pad.name = k == 0 ? "pad_1" : "pad_2";
      pad.tip = centre + (k == 0 ? -1.0 : 1.0) * (0.5 * opening_m + r) * Z;
      pad.links.push_back({pad.tip - s.tool_offset_m * X, pad.tip, r});
      h.fingers.push_back(pad);
    }
    return h;
  }
  h.tip_radius_m = s.tip_radius_m;
  const std::array<Chain, 4> chains = allegro_chains(opening_m);
  const char* names[4] = {"thumb", "index", "middle", "ring"};
  const double mirror = s.left ? -1.0 : 1.0;
  auto place = [&](Vector3d p) {
    p.y() *= mirror;
    return T_camera_palm * p;
  };
  const int fingers = s.fingers >= 4 ? 4 : 3;  // thumb, index, middle (the paper's), ring
  for (int f = 0; f < fingers; ++f) {
    FingerSolid finger;
    finger.name = names[f];
    const Chain& c = chains[std::size_t(f)];
    for (std::size_t j = 0; j + 1 < c.joints.size(); ++j)
      finger.links.push_back({place(c.joints[j]), place(c.joints[j + 1]), s.link_radius_m});
    finger.links.push_back({place(c.joints.back()), place(c.tip), s.link_radius_m});
    finger.tip = place(c.tip);
    h.fingers.push_back(finger);
  }
  return h;
}

}  // namespace geograsp
