// Closed-form inverse kinematics of the S-R-S arm with the arm angle psi.
//
// The wrist centre W fixes the elbow angle q4 (law of cosines). With q3 = 0 the
// shoulder, elbow and wrist lie in the vertical plane through the base axis: the
// reference posture R°_03. Every other posture turns the shoulder about the
// shoulder-wrist axis u by psi, R_03(psi) = Rot(u, psi) R°_03
// = A sin(psi) + B cos(psi) + C, and the wrist follows, R_47 = R_34^T R_03^T R_07.
// Every joint angle is then atan2 or acos of such sinusoids, so the arm angles
// where a joint meets a limit are roots of a sin + b cos + c = 0: the feasible
// psi intervals are exact, and the search samples only inside them.
#include "robot/arm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace geograsp {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kAlpha[7] = {-kPi / 2, kPi / 2, -kPi / 2, kPi / 2, -kPi / 2, kPi / 2, 0.0};

Matrix3d rot_z(double q) {
  return Eigen::AngleAxisd(q, Vector3d::UnitZ()).toRotationMatrix();
}
Matrix3d rot_x(double a) {
  return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix();
}
Matrix3d skew(const Vector3d& u) {
  Matrix3d m;
  m << 0, -u.z(), u.y(), u.z(), 0, -u.x(), -u.y(), u.x(), 0;
  return m;
}
double clamp1(double v) {
  return std::max(-1.0, std::min(1.0, v));
}
double wrap(double a) {  // into [-pi, pi)
  return a - 2 * kPi * std::floor((a + kPi) / (2 * kPi));
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(3);
  o << std::fixed << v;
  return o.str();
}

// One target and one sign of the elbow: the sinusoid matrices of R_03 and R_47.
struct Elbow {
  double q4 = 0;
  Matrix3d As, Bs, Cs, Aw, Bw, Cw;
};

struct Setup {
  std::string reason;  // non-empty: no solution at all
  Elbow elbow[2];      // q4 >= 0, q4 <= 0
};

Setup setup(const ArmModel& arm, const Eigen::Isometry3d& T) {
  Setup out;
  const Vector3d S(0, 0, arm.d_bs);
  const Vector3d W = T.translation() - arm.d_wt * T.linear().col(2);
  const Vector3d x_sw = W - S;
  const double L = x_sw.norm();
  if (L > arm.d_se + arm.d_ew - 1e-9) {
    out.reason = L > arm.d_se + arm.d_ew + 1e-9
                     ? "out of reach: the wrist centre is " + fmt(L) + " m from the shoulder, beyond d_se + d_ew = " +
                           fmt(arm.d_se + arm.d_ew) + " m"
                     : "singular: the arm would be fully stretched";
    return out;
  }
  if (L < std::abs(arm.d_se - arm.d_ew) + 1e-9) {
    out.reason = "out of reach: the wrist centre is " + fmt(L) + " m from the shoulder, nearer than |d_se - d_ew|";
    return out;
  }
  const double c4 = clamp1((L * L - arm.d_se * arm.d_se - arm.d_ew * arm.d_ew) / (2 * arm.d_se * arm.d_ew));
  const Vector3d u = x_sw / L;
  const double rho = std::hypot(x_sw.x(), x_sw.y());
  const double q1_ref = rho > 1e-9 ? std::atan2(x_sw.y(), x_sw.x()) : 0.0;  // wrist above the shoulder: base x-z plane
  const Matrix3d U = skew(u);
  for (int e = 0; e < 2; ++e) {
    Elbow& el = out.elbow[e];
    el.q4 = (e == 0 ? 1.0 : -1.0) * std::acos(c4);
    const double L1 = arm.d_se + arm.d_ew * std::cos(el.q4), L2 = arm.d_ew * std::sin(el.q4);
    const double q2_ref = std::atan2(rho, x_sw.z()) - std::atan2(L2, L1);
    const Matrix3d R03_ref = rot_z(q1_ref) * rot_x(kAlpha[0]) * rot_z(q2_ref) * rot_x(kAlpha[1]) * rot_x(kAlpha[2]);
    el.As = U * R03_ref;
    el.Bs = -U * U * R03_ref;
    el.Cs = u * u.transpose() * R03_ref;
    const Matrix3d R34t = (rot_z(el.q4) * rot_x(kAlpha[3])).transpose();
    const Matrix3d& R07 = T.linear();
    el.Aw = R34t * el.As.transpose() * R07;
    el.Bw = R34t * el.Bs.transpose() * R07;
    el.Cw = R34t * el.Cs.transpose() * R07;
  }
  return out;
}

int sign_bit(int branch, int bit) {
  return (branch >> bit) & 1 ? -1 : 1;
}

// Raw joint angles at psi (each in (-pi, pi]).
Joints joints_at(const Elbow& e, double psi, int branch) {
  const double s = std::sin(psi), c = std::cos(psi);
  const Matrix3d R03 = e.As * s + e.Bs * c + e.Cs;
  const Matrix3d R47 = e.Aw * s + e.Bw * c + e.Cw;
  const double g2 = sign_bit(branch, 0), g6 = sign_bit(branch, 2);
  return {std::atan2(-g2 * R03(1, 1), -g2 * R03(0, 1)), g2 * std::acos(clamp1(-R03(2, 1))),
          std::atan2(g2 * R03(2, 2), -g2 * R03(2, 0)),  e.q4,
          std::atan2(g6 * R47(1, 2), g6 * R47(0, 2)),   g6 * std::acos(clamp1(R47(2, 2))),
          std::atan2(g6 * R47(2, 1), -g6 * R47(2, 0))};
}

// Moves each joint by a turn where that brings it within its limits (nearest
// the reference); false when some joint cannot be.
bool fit_limits(const ArmModel& arm, const Joints& ref, Joints& q) {
  for (int i = 0; i < 7; ++i) {
    double best = std::numeric_limits<double>::quiet_NaN();
    for (int k = -1; k <= 1; ++k) {
      const double v = q[i] + 2 * kPi * k;
      if (v >= arm.lo[i] && v <= arm.hi[i] && (std::isnan(best) || std::abs(v - ref[i]) < std::abs(best - ref[i])))
        best = v;
    }
    if (std::isnan(best)) return false;
    q[i] = best;
  }
  return true;
}

double cost(const ArmModel& arm, const Joints& q, const IkOptions& o) {
  double d2 = 0, margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 7; ++i) {
    d2 += (q[i] - o.reference[i]) * (q[i] - o.reference[i]);
    margin = std::min({margin, q[i] - arm.lo[i], arm.hi[i] - q[i]});
  }
  return std::sqrt(d2) - o.margin_weight * margin;
}

// Roots in [-pi, pi) of a sin(x) + b cos(x) + c = 0.
void add_roots(double a, double b, double c, std::vector<double>& out) {
  const double r = std::hypot(a, b);
  if (r < 1e-12 || std::abs(c) > r) return;
  const double phi = std::atan2(b, a), x = std::asin(clamp1(-c / r));
  out.push_back(wrap(x - phi));
  out.push_back(wrap(kPi - x - phi));
}

// Arm angles where some joint meets a limit, on either branch of this elbow.
std::vector<double> limit_crossings(const ArmModel& arm, const Elbow& e) {
  std::vector<double> roots;
  struct Element {
    const Matrix3d *A, *B, *C;
    int r, c;
    double sign;
  };
  auto coef = [](const Element& el, int which) {
    const Matrix3d& M = which == 0 ? *el.A : which == 1 ? *el.B : *el.C;
    return el.sign * M(el.r, el.c);
  };
  auto tan_joint = [&](int joint, Element n, Element d) {
    if (arm.hi[joint] - arm.lo[joint] >= 2 * kPi) return;  // every angle has a turn within the limits
    for (double lim : {arm.lo[joint], arm.hi[joint]}) {
      const double cl = std::cos(lim), sl = std::sin(lim);
      add_roots(coef(n, 0) * cl - coef(d, 0) * sl, coef(n, 1) * cl - coef(d, 1) * sl, coef(n, 2) * cl - coef(d, 2) * sl,
                roots);
    }
  };
  auto cos_joint = [&](int joint, Element c) {
    for (double lim : {arm.lo[joint], arm.hi[joint]})
      add_roots(coef(c, 0), coef(c, 1), coef(c, 2) - std::cos(lim), roots);
  };
  const Matrix3d *As = &e.As, *Bs = &e.Bs, *Cs = &e.Cs, *Aw = &e.Aw, *Bw = &e.Bw, *Cw = &e.Cw;
  tan_joint(0, {As, Bs, Cs, 1, 1, -1}, {As, Bs, Cs, 0, 1, -1});
  cos_joint(1, {As, Bs, Cs, 2, 1, -1});
  tan_joint(2, {As, Bs, Cs, 2, 2, 1}, {As, Bs, Cs, 2, 0, -1});
  tan_joint(4, {Aw, Bw, Cw, 1, 2, 1}, {Aw, Bw, Cw, 0, 2, 1});
  cos_joint(5, {Aw, Bw, Cw, 2, 2, 1});
  tan_joint(6, {Aw, Bw, Cw, 2, 1, 1}, {Aw, Bw, Cw, 2, 0, -1});
  return roots;
}

struct Candidate {
  bool ok = false;
  Joints q{};
  double psi = 0, cost = std::numeric_limits<double>::infinity();
};

Candidate evaluate(const ArmModel& arm, const Elbow& e, double psi, int branch, const IkOptions& o) {
  Candidate c;
  c.q = joints_at(e, psi, branch);
  if (!fit_limits(arm, o.reference, c.q)) return c;
  c.ok = true;
  c.psi = psi;
  c.cost = cost(arm, c.q, o);
  return c;
}

// The lowest-cost posture of one branch: sampled inside each feasible interval,
// then refined by golden-section search around the best sample.
Candidate best_on_branch(const ArmModel& arm, const Elbow& e, int branch, const IkOptions& o) {
  std::vector<double> cuts = limit_crossings(arm, e);
  cuts.push_back(-kPi);
  cuts.push_back(kPi);
  std::sort(cuts.begin(), cuts.end());
  Candidate best;
  double lo_best = 0, hi_best = 0;
  const double step = std::max(o.psi_step_rad, 1e-3);
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    if (b - a < 1e-12 || !evaluate(arm, e, 0.5 * (a + b), branch, o).ok) continue;
    const int n = std::max(1, int(std::ceil((b - a) / step)));
    const double h = (b - a) / n;
    for (int i = 0; i < n; ++i) {
      const Candidate c = evaluate(arm, e, a + (i + 0.5) * h, branch, o);
      if (c.ok && c.cost < best.cost) best = c, lo_best = std::max(a, c.psi - h), hi_best = std::min(b, c.psi + h);
    }
  }
  if (!best.ok) return best;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi_best - g * (hi_best - lo_best), x2 = lo_best + g * (hi_best - lo_best);
  Candidate c1 = evaluate(arm, e, x1, branch, o), c2 = evaluate(arm, e, x2, branch, o);
  for (int it = 0; it < 30; ++it) {
    if (c1.cost < c2.cost) {
      hi_best = x2, x2 = x1, c2 = c1;
      x1 = hi_best - g * (hi_best - lo_best), c1 = evaluate(arm, e, x1, branch, o);
    } else {
      lo_best = x1, x1 = x2, c1 = c2;
      x2 = lo_best + g * (hi_best - lo_best), c2 = evaluate(arm, e, x2, branch, o);
    }
  }
  for (const Candidate& c : {c1, c2})
    if (c.ok && c.cost < best.cost) best = c;
  return best;
}

}  // namespace

ArmModel ArmModel::from(const ArmSettings& s) {
  ArmModel m;
  m.d_bs = s.link_lengths_m[0], m.d_se = s.link_lengths_m[1], m.d_ew = s.link_lengths_m[2];
  m.d_wt = s.link_lengths_m[3];
  m.lo = s.joint_min_rad, m.hi = s.joint_max_rad;
  return m;
}

bool ArmModel::within_limits(const Joints& q) const {
  for (int i = 0; i < 7; ++i)
    if (!(q[i] >= lo[i] && q[i] <= hi[i])) return false;
  return true;
}

Eigen::Isometry3d forward_kinematics(const ArmModel& arm, const Joints& q) {
  const double d[7] = {arm.d_bs, 0, arm.d_se, 0, arm.d_ew, 0, arm.d_wt};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    Eigen::Isometry3d Ti = Eigen::Isometry3d::Identity();
    Ti.linear() = rot_z(q[i]) * rot_x(kAlpha[i]);
    Ti.translation() = Vector3d(0, 0, d[i]);
    T = T * Ti;
  }
  return T;
}

IkSolution solve_ik(const ArmModel& arm, const Eigen::Isometry3d& T, const IkOptions& o, int branch) {
  IkSolution out;
  const Setup st = setup(arm, T);
  if (!st.reason.empty()) {
    out.reason = st.reason;
    return out;
  }
  Candidate best;
  for (int b = 0; b < 8; ++b) {
    if (branch >= 0 && b != branch) continue;
    const Elbow& e = st.elbow[sign_bit(b, 1) > 0 ? 0 : 1];
    if (!(e.q4 >= arm.lo[3] && e.q4 <= arm.hi[3])) continue;
    const Candidate c = best_on_branch(arm, e, b, o);
    if (c.ok && c.cost < best.cost) best = c, out.branch = b;
  }
  if (!best.ok) {
    out.reason = std::abs(st.elbow[0].q4) > std::max(-arm.lo[3], arm.hi[3])
                     ? "joint limits: the elbow would need |q4| = " + fmt(std::abs(st.elbow[0].q4)) + " rad"
                     : "joint limits: no arm angle keeps every joint within its limits";
    if (branch >= 0) out.reason += " on branch " + std::to_string(branch);
    out.branch = -1;
    return out;
  }
  out.reachable = true;
  out.q = best.q;
  out.psi_rad = best.psi;
  out.cost = best.cost;
  const Eigen::Isometry3d F = forward_kinematics(arm, best.q);
  out.residual_m = (F.translation() - T.translation()).norm();
  out.residual_rad = Eigen::AngleAxisd(F.linear().transpose() * T.linear()).angle();
  return out;
}

ArmPlan plan_arm(const ArmModel& arm, const std::array<Eigen::Isometry3d, 3>& T, const IkOptions& o) {
  ArmPlan best;
  int best_reached = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int b = 0; b < 8; ++b) {
    ArmPlan p;
    p.grasp = solve_ik(arm, T[1], o, b);
    if (!p.grasp.reachable) continue;
    IkOptions near_grasp = o;
    near_grasp.reference = p.grasp.q;
    p.pregrasp = solve_ik(arm, T[0], near_grasp, b);
    p.lift = solve_ik(arm, T[2], near_grasp, b);
    const int reached = 1 + p.pregrasp.reachable + p.lift.reachable;
    const double c = p.grasp.cost + (p.pregrasp.reachable ? p.pregrasp.cost : 0) + (p.lift.reachable ? p.lift.cost : 0);
    if (reached > best_reached || (reached == best_reached && c < best_cost)) best = p, best_reached = reached, best_cost = c;
  }
  if (best_reached < 0) {  // the grasp itself is out of reach: say why for each target
    best.grasp = solve_ik(arm, T[1], o);
    best.pregrasp = solve_ik(arm, T[0], o);
    best.lift = solve_ik(arm, T[2], o);
  }
  return best;
}

}  // namespace geograsp
