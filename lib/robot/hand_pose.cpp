#include "robot/hand_pose.hpp"

#include "robot/hand_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace geograsp {
namespace {

using Eigen::Vector3d;

// Allegro v4 grasp centre c(w) in the palm frame (right hand) at the pre-shape
// for tip-centre width w: the midpoint of the thumb tip and the index/middle tip
// midpoint (yayaneath/aurobot calibration, via ../shared/reference/robots.md).
struct CentreRow {
  double w, x, y, z;
};
constexpr CentreRow kAllegroCentre[] = {{0.041, 0.1054, 0.0363, 0.0009}, {0.075, 0.1058, 0.0370, 0.0096},
                                        {0.109, 0.1028, 0.0370, 0.0172}, {0.142, 0.0967, 0.0366, 0.0229},
                                        {0.174, 0.0880, 0.0356, 0.0263}, {0.202, 0.0772, 0.0342, 0.0269}};

// Pre-shape (same source): fixed joints, and the width-driven j1 (fingers) and j14 (thumb).
}  // namespace

double allegro_finger_j1(double w) {
  return ((-40.5300629773 * w + 10.205855059) * w - 8.0039323331) * w + 1.3418754138;
}
double allegro_thumb_j14(double w) {
  return ((-17.7363395438 * w + 4.4662678438) * w - 3.5024945072) * w + 0.4839644326;
}

namespace {
constexpr std::array<double, 4> kFingerLo = {-0.47, -0.196, -0.174, -0.227}, kFingerHi = {0.47, 1.61, 1.709, 1.618};
constexpr std::array<double, 4> kThumbLo = {0.263, -0.105, -0.189, -0.162}, kThumbHi = {1.396, 1.163, 1.644, 1.719};

bool within(const std::array<double, 4>& q, const std::array<double, 4>& lo, const std::array<double, 4>& hi) {
  for (int i = 0; i < 4; ++i)
    if (!(q[i] >= lo[i] - 1e-9 && q[i] <= hi[i] + 1e-9)) return false;
  return true;
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(3);
  o << std::fixed << v;
  return o.str();
}

Eigen::Isometry3d pose(const Eigen::Matrix3d& R, const Vector3d& origin) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = origin;
  return T;
}

}  // namespace

Vector3d allegro_grasp_centre(double w) {
  const auto* first = std::begin(kAllegroCentre);
  const auto* last = std::end(kAllegroCentre) - 1;
  if (w <= first->w) return {first->x, first->y, first->z};
  if (w >= last->w) return {last->x, last->y, last->z};
  const auto* hi = std::find_if(first, last + 1, [&](const CentreRow& r) { return r.w >= w; });
  const auto* lo = hi - 1;
  const double t = (w - lo->w) / (hi->w - lo->w);
  return {lo->x + t * (hi->x - lo->x), lo->y + t * (hi->y - lo->y), lo->z + t * (hi->z - lo->z)};
}

HandPose hand_pose(const std::array<Vec3, 2>& contacts, const Vec3& axis, const Vec3& table_normal,
                   const HandSettings& s, double max_opening_m, double roll_rad) {
  HandPose out;
  const Vector3d q1 = contacts[0].cast<double>(), q2 = contacts[1].cast<double>();
  const Vector3d m = 0.5 * (q1 + q2);
  const Vector3d n = table_normal.cast<double>().normalized();
  const double width = (q2 - q1).norm();

  // The palm frame. Z_H: thumb to finger(s). X_H: across the axis, towards the object.
  const Vector3d Z = width > 1e-9 ? Vector3d((q2 - q1) / width) : Vector3d(1, 0, 0);
  Vector3d X = Z.cross(axis.cast<double>());
  if (X.norm() < 1e-6) X = Z.cross(n);                    // contact line along the axis: approach across the table
  if (X.norm() < 1e-6) X = Z.cross(Vector3d::UnitX());    // and along the table normal too
  X.normalize();
  const Vector3d d = m.norm() > 1e-9 ? Vector3d(m.normalized()) : Vector3d::UnitZ();
  const double side = X.dot(d - n);
  if (side < 0 || (std::abs(side) < 1e-9 && X.dot(d) < 0)) X = -X;
  // Ours: the hand turned about the contact line (Z_H) by roll_rad; the contacts and closing stay.
  if (roll_rad != 0) X = (std::cos(roll_rad) * X + std::sin(roll_rad) * Z.cross(X)).normalized();
  const Vector3d Y = Z.cross(X);
  Eigen::Matrix3d R;
  R.col(0) = X, R.col(1) = Y, R.col(2) = Z;

  // Back off so that closing the hand places the tips on the contacts.
  const double mirror = s.left ? -1.0 : 1.0;  // the left hand mirrors y
  Vector3d origin;
  // The pre-shape opens hand.preshape_clearance_m beyond each contact, and the
  // palm stands where that pre-shape's tips (hand_model.hpp) lie on the contact
  // line, symmetric about the contacts: each starts as far outside its own.
  // (Placed for the touch instead, the pre-shape's thumb starts up to 5 mm nearer
  // its contact and the tips' closing paths dip towards the table: on the
  // bundled objects 0.782 held and cleared the scene against 0.813.)
  if (s.kind == "allegro") {
    out.closing_opening_m = width + 2 * s.tip_radius_m;
    out.opening_m = preshape_opening_m(out.closing_opening_m, s, max_opening_m);
    // The pre-shape's tips (forward kinematics): the thumb's and the index and
    // middle fingers' midpoint, as the calibration measures them. Their line
    // leans from Z_H towards -X_H (19 degrees at 0.142 m, and up to 2 degrees
    // across Y_H), so the palm frame turns by that much.
    const std::array<Vector3d, 4> tips = allegro_tips(out.opening_m);
    const Vector3d fingers = 0.5 * (tips[1] + tips[2]);  // the calibration's pair, with four fingers too
    Vector3d u = fingers - tips[0];
    u.y() *= mirror;
    R = R * Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), u).conjugate().toRotationMatrix();
    X = R.col(0);
    Vector3d c = 0.5 * (tips[0] + fingers);  // the calibration's c(w), to 0.5 mm
    c.y() *= mirror;
    origin = m - R * c;
    if (out.closing_opening_m < kAllegroCentre[0].w || out.closing_opening_m > std::end(kAllegroCentre)[-1].w)
      out.notes.push_back("tip-centre width " + fmt(out.closing_opening_m) +
                          " m is outside the calibrated pre-shape range 0.041-0.202 m; the back-off is clamped");
  } else {
    out.closing_opening_m = width;
    out.opening_m = preshape_opening_m(out.closing_opening_m, s, max_opening_m);
    origin = m - s.tool_offset_m * X;
  }
  out.T_camera_palm = pose(R, origin);
  out.T_camera_pregrasp = pose(R, origin - s.pregrasp_distance_m * X);
  out.T_camera_lift = pose(R, origin + s.lift_m * n);

  // Fingertip targets (Figure 4): thumb on q1; q2 held by one finger (two-finger
  // grippers, the Allegro's middle with four fingers) or wrapped by two.
  const Vector3d across = mirror * Y;  // towards the index finger's side of the hand
  if (s.kind != "allegro") {
    out.fingertips = {{"pad_1", q1}, {"pad_2", q2}};
    return out;
  }
  const double sp = s.finger_spacing_m;
  if (s.fingers == 4)
    out.fingertips = {{"thumb", q1}, {"index", q2 + sp * across}, {"middle", q2}, {"ring", q2 - sp * across}};
  else
    out.fingertips = {{"thumb", q1}, {"index", q2 + 0.5 * sp * across}, {"middle", q2 - 0.5 * sp * across}};

  // Pre-shape joints for the width; the spread j0 mirrors with the hand.
  const double w = out.opening_m, spread = 0.1446 * mirror;
  const std::array<double, 4> index = {spread, allegro_finger_j1(w), 0.6641, 0.5840};
  const std::array<double, 4> ring = {-spread, allegro_finger_j1(w), 0.6641, 0.5840};
  const std::array<double, 4> thumb = {1.3959, 0.07, allegro_thumb_j14(w), 0.7372};
  out.joints_rad = {{"thumb", thumb}, {"index", index}, {"middle", index}};
  if (s.fingers == 4) out.joints_rad.push_back({"ring", ring});
  for (const auto& [name, q] : out.joints_rad) {
    const bool ok = name == "thumb" ? within(q, kThumbLo, kThumbHi) : within(q, kFingerLo, kFingerHi);
    if (!ok) {
      out.joints_within_limits = false;
      out.notes.push_back("the " + name + "'s pre-shape for width " + fmt(w) + " m is outside its joint limits");
    }
  }
  return out;
}

double palm_height_m(const HandPose& pose, const Plane& table, const HandSettings& s) {
  const Vector3d centre(s.palm_box_centre_m[0], s.palm_box_centre_m[1], s.palm_box_centre_m[2]);
  const Vector3d size(s.palm_box_size_m[0], s.palm_box_size_m[1], s.palm_box_size_m[2]);
  double lowest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 8; ++k) {
    const Vector3d corner(k & 1 ? 0.5 : -0.5, k & 2 ? 0.5 : -0.5, k & 4 ? 0.5 : -0.5);
    const Vector3d p = pose.T_camera_palm * (centre + size.cwiseProduct(corner));
    lowest = std::min(lowest, double(table.signed_distance(p.cast<float>())));
  }
  return lowest;
}

}  // namespace geograsp
