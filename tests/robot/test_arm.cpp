// The PA-10's kinematics: forward kinematics against DH products written out
// here, and the closed-form inverse kinematics against forward kinematics.
#include <catch2/catch.hpp>
#include <random>

#include "robot/arm.hpp"
#include "geograsp/config.hpp"
#include "helpers.hpp"

using namespace geograsp;
using Eigen::Isometry3d;

namespace {

ArmModel preset(const std::string& name) {
  Settings s;
  apply_override(s, "arm.model=" + name);
  return ArmModel::from(s.arm);
}

Joints random_joints(const ArmModel& arm, std::mt19937& rng) {
  Joints q;
  for (int i = 0; i < 7; ++i) q[i] = std::uniform_real_distribution<double>(arm.lo[i], arm.hi[i])(rng);
  return q;
}

double rotation_error(const Isometry3d& a, const Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

}  // namespace

TEST_CASE("forward kinematics of both presets matches the DH table", "[arm]") {
  for (const std::string name : {"pa10-7c", "pa10-mhi"}) {
    Settings s;
    apply_override(s, "arm.model=" + name);
    const ArmModel arm = ArmModel::from(s.arm);
    // Straight up at q = 0: the flange at the sum of the lengths.
    const Isometry3d zero = forward_kinematics(arm, Joints{});
    double sum = 0;
    for (double d : s.arm.link_lengths_m) sum += d;
    CHECK((zero.translation() - Eigen::Vector3d(0, 0, sum)).norm() < 1e-12);
    std::mt19937 rng(7);
    for (int k = 0; k < 1000; ++k) {
      const Joints q = random_joints(arm, rng);
      CHECK((forward_kinematics(arm, q).matrix() - test::pa10_forward(s.arm.link_lengths_m, q)).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
  CHECK(preset("pa10-mhi").d_ew == 0.500);
  CHECK(preset("pa10-7c").d_ew == 0.480);
}

TEST_CASE("inverse kinematics reproduces 10,000 random reachable postures", "[arm]") {
  for (const std::string name : {"pa10-7c", "pa10-mhi"}) {
    const ArmModel arm = preset(name);
    IkOptions options;
    options.reference = Settings{}.arm.rest_rad;
    std::mt19937 rng(name == "pa10-7c" ? 1 : 2);
    int solved = 0, own_branch = 0;
    const int n = name == "pa10-7c" ? 10000 : 2000;
    double worst_m = 0, worst_rad = 0;
    for (int k = 0; k < n; ++k) {
      const Joints q = random_joints(arm, rng);
      const Isometry3d target = forward_kinematics(arm, q);
      const IkSolution sol = solve_ik(arm, target, options);
      if (!sol.reachable) {
        FAIL_CHECK("posture " << k << " reported unreachable: " << sol.reason);
        continue;
      }
      ++solved;
      REQUIRE(arm.within_limits(sol.q));
      const Isometry3d reached = forward_kinematics(arm, sol.q);
      worst_m = std::max(worst_m, (reached.translation() - target.translation()).norm());
      worst_rad = std::max(worst_rad, rotation_error(reached, target));
      CHECK(sol.residual_m == Approx((reached.translation() - target.translation()).norm()).margin(1e-12));
      // The posture's own branch (signs of q2, q4, q6) has a solution too.
      const int branch = (q[1] < 0 ? 1 : 0) | (q[3] < 0 ? 2 : 0) | (q[5] < 0 ? 4 : 0);
      own_branch += solve_ik(arm, target, options, branch).reachable;
    }
    INFO(name << ": worst position error " << worst_m << " m, orientation " << worst_rad << " rad");
    CHECK(solved == n);
    CHECK(own_branch == n);
    CHECK(worst_m < 1e-6);
    CHECK(worst_rad < 1e-6);
  }
}

TEST_CASE("unreachable targets are reported with a reason, never thrown", "[arm]") {
  const ArmModel arm = preset("pa10-7c");
  IkOptions options;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int far = 0, limits = 0, reached = 0;
  for (int k = 0; k < 2000; ++k) {
    Isometry3d T = Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const double r = k % 2 ? 1.2 + std::abs(u(rng)) : 0.9 * std::abs(u(rng));  // half surely beyond reach
    T.translation() = Eigen::Vector3d(0, 0, arm.d_bs) + r * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    IkSolution sol;
    REQUIRE_NOTHROW(sol = solve_ik(arm, T, options));
    if (sol.reachable) {
      ++reached;
      CHECK(arm.within_limits(sol.q));
      CHECK(sol.residual_m < 1e-6);
      continue;
    }
    CHECK(!sol.reason.empty());
    for (double v : sol.q) CHECK(v == 0.0);
    if (sol.reason.rfind("out of reach", 0) == 0) ++far;
    if (sol.reason.rfind("joint limits", 0) == 0) ++limits;
    if (k % 2) CHECK(sol.reason.rfind("out of reach", 0) == 0);
  }
  CHECK(far >= 1000);
  CHECK(reached > 0);
  CHECK(far + limits + reached == 2000);
}

TEST_CASE("pre-grasp, grasp and lift share one branch with small motion", "[arm]") {
  const ArmModel arm = preset("pa10-7c");
  IkOptions options;
  options.reference = Settings{}.arm.rest_rad;
  std::mt19937 rng(5);
  int planned = 0;
  for (int k = 0; k < 200; ++k) {
    const Joints q = random_joints(arm, rng);
    const Isometry3d grasp = forward_kinematics(arm, q);
    Isometry3d pre = grasp, lift = grasp;
    pre.translation() -= 0.10 * grasp.linear().col(2);  // back along the approach
    lift.translation() += Eigen::Vector3d(0, 0, 0.15);
    const ArmPlan plan = plan_arm(arm, {pre, grasp, lift}, options);
    REQUIRE(plan.grasp.reachable);
    if (!plan.pregrasp.reachable || !plan.lift.reachable) continue;
    ++planned;
    CHECK(plan.pregrasp.branch == plan.grasp.branch);
    CHECK(plan.lift.branch == plan.grasp.branch);
    // A 10-15 cm move should not swing any joint by more than a turn.
    for (int i = 0; i < 7; ++i) {
      CHECK(std::abs(plan.pregrasp.q[i] - plan.grasp.q[i]) < M_PI);
      CHECK(std::abs(plan.lift.q[i] - plan.grasp.q[i]) < M_PI);
    }
  }
  CHECK(planned > 100);
}
