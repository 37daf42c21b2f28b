// grasp.occlusion_reach_m (robot/occlusion.hpp): contact lines that run on behind a neighbour.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "robot/occlusion.hpp"

using namespace geograsp;

namespace {

// A wall of points of `owner` at depth z, x and y in [lo, hi] (camera frame), 2 mm apart.
void wall(std::vector<Vec3>& pts, std::vector<int>& owners, float lo, float hi, float z, int owner) {
  for (float x = lo; x <= hi; x += 0.002f)
    for (float y = -0.05f; y <= 0.05f; y += 0.002f) pts.emplace_back(x, y, z), owners.push_back(owner);
}

}  // namespace

TEST_CASE("occlusion: a line continued behind another object's seen surface is hidden by it", "[clearance]") {
  std::vector<Vec3> pts;
  std::vector<int> owners;
  wall(pts, owners, 0.00f, 0.10f, 0.80f, 0);   // object 0, the one grasped, at 80 cm
  wall(pts, owners, 0.11f, 0.20f, 0.70f, 1);   // object 1, a neighbour 10 cm nearer, to its right
  wall(pts, owners, -0.20f, -0.11f, 0.90f, 2);  // object 2, 10 cm farther, to its left
  const ViewOwners view(pts, owners, 0.003f);
  // Behind the neighbour, in front of the farther one, nothing: the nearest seen point decides.
  CHECK(view.in_front_of({0.15f, 0.0f, 0.80f}, 0.01f) == 1);
  CHECK(view.in_front_of({0.15f, 0.0f, 0.65f}, 0.01f) == -1);  // in front of it
  CHECK(view.in_front_of({-0.15f, 0.0f, 0.80f}, 0.01f) == -1);
  CHECK(view.in_front_of({0.0f, 0.5f, 0.80f}, 0.01f) == -1);   // nothing seen there
  // A line across object 0 whose right contact is at its seen edge runs on behind object 1.
  const std::array<Vec3, 2> to_right = {Vec3(0.02f, 0.0f, 0.80f), Vec3(0.10f, 0.0f, 0.80f)};
  CHECK(hidden_behind(view, to_right, 0, 0.03, 0.01, 0.01) == 1);
  CHECK(hidden_behind(view, to_right, 0, 0.0, 0.01, 0.01) == -1);   // reach 0: off
  CHECK(hidden_behind(view, to_right, 1, 0.03, 0.01, 0.01) == -1);  // its own surface does not count
  // One that ends 5 cm from the neighbour is not hidden within 3 cm; behind its own surface does not count.
  const std::array<Vec3, 2> short_line = {Vec3(0.02f, 0.0f, 0.80f), Vec3(0.06f, 0.0f, 0.80f)};
  CHECK(hidden_behind(view, short_line, 0, 0.03, 0.01, 0.01) == -1);
  const std::array<Vec3, 2> depth_line = {Vec3(0.05f, 0.0f, 0.81f), Vec3(0.05f, 0.0f, 0.86f)};
  CHECK(hidden_behind(view, depth_line, 0, 0.03, 0.01, 0.01) == -1);
}

TEST_CASE("occlusion: points of no object, not finite or far off the view do no harm", "[clearance][robustness]") {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<Vec3> pts = {Vec3(nan, 0, 1), Vec3(0, 0, inf), Vec3(1e30f, -1e30f, 1), Vec3(0, 0, -1),
                                 Vec3(0.0f, 0.0f, 0.5f), Vec3(0.0f, 0.0f, 0.4f)};
  const std::vector<int> owners = {3, 3, 3, 3, -1, 2};
  const ViewOwners view(pts, owners, 0.003f);
  CHECK(view.in_front_of({0.0f, 0.0f, 0.6f}, 0.01f) == 2);  // the nearest owned point; -1 owners are none
  CHECK(view.in_front_of({nan, 0.0f, 0.6f}, 0.01f) == -1);
  CHECK(view.in_front_of({0.0f, 0.0f, -1.0f}, 0.01f) == -1);
  // Far off the view: the clamped edge cell, where the huge point (object 3) lies.
  CHECK(view.in_front_of({1e9f, -1e9f, 2.0f}, 0.01f) == 3);
  const std::array<Vec3, 2> same = {Vec3(0, 0, 0.6f), Vec3(0, 0, 0.6f)};
  CHECK(hidden_behind(view, same, 0, 0.03, 0.01, 0.01) == -1);  // no line
  const std::array<Vec3, 2> line = {Vec3(-0.01f, 0, 0.6f), Vec3(0.01f, 0, 0.6f)};
  CHECK(hidden_behind(view, line, 0, 1e9, 1e-9, 0.01) == -1);  // at most 1000 steps
}
