// The closing-hand scorer on constructed grasps: the fingertips close along the
// contact line on the true shape, and the touch points and true normals decide.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval/truth.hpp"
#include "helpers.hpp"
#include "robot/hand_pose.hpp"

namespace {

using Eigen::Vector3d;
using geograsp::Closing;
using geograsp::ClosingHand;
using geograsp::TrueObject;
using geograsp::TruePlane;
using geograsp::synth::Shape;
using geograsp::synth::ShapeKind;

// One part centred at the origin; the table 5 cm below (z up in this frame).
TrueObject object(ShapeKind kind, const Vector3d& size_m) {
  TrueObject o;
  Shape s;
  s.kind = kind;
  s.size_m = size_m;
  o.parts.push_back(s);
  return o;
}
TruePlane table_below(double depth_m) {
  return {Vector3d(0, 0, 1), depth_m};
}

// A bundled cloud run with the overrides, and its truth verdict.
struct Scored {
  test::Run run;
  nlohmann::json truth;
};
Scored scored(const std::string& cloud, const std::vector<std::string>& overrides = {}) {
  Scored s{test::run_file(cloud, overrides), {}};
  s.truth =
      geograsp::score_against_truth(geograsp::truth_path_for(cloud), s.run.loaded.cloud, s.run.result, s.run.settings);
  return s;
}

Closing close(const TrueObject& o, const Vector3d& a, const Vector3d& b, const ClosingHand& hand = {},
              std::optional<Eigen::Isometry3d> palm = std::nullopt) {
  return geograsp::close_hand(o, table_below(0.05), {a, b}, palm, hand, 0.03);
}

}  // namespace

TEST_CASE("truth: across a box through its middle holds", "[truth]") {
  const TrueObject box = object(ShapeKind::box, {0.06, 0.08, 0.10});
  // The computed contacts need not be on the surface: only their line matters.
  const Closing c = close(box, {-0.01, 0, 0}, {0.02, 0, 0});
  CHECK(c.touched[0]);
  CHECK(c.touched[1]);
  CHECK(c.touch[0].x() == Approx(-0.03).margin(5e-4));
  CHECK(c.touch[1].x() == Approx(0.03).margin(5e-4));
  CHECK(c.normal[0].x() == Approx(-1).margin(1e-3));
  REQUIRE(c.min_mu);
  CHECK(*c.min_mu == Approx(0.1));
  CHECK(c.fits);
  CHECK(c.clear_of_table);
  CHECK(c.centred);
  CHECK(c.holds(0.5));
}

TEST_CASE("truth: along a box's front face fails", "[truth]") {
  const TrueObject box = object(ShapeKind::box, {0.06, 0.08, 0.10});
  // Both contacts on the visible front face (y = -0.04), as a single view gives them.
  const Closing c = close(box, {-0.02, -0.04, 0}, {0.02, -0.04, 0});
  CHECK_FALSE(c.centred);  // the line passes 4 cm from the centre of mass
  CHECK_FALSE(c.holds(0.5));
  CHECK_FALSE(c.holds(1.2));
}

TEST_CASE("truth: across a cylinder through its axis holds, 0.6 r in front needs more friction", "[truth]") {
  const TrueObject cyl = object(ShapeKind::cylinder, {0.08, 0.08, 0.10});  // r = 4 cm, standing
  const Closing through = close(cyl, {-0.04, 0, 0}, {0.04, 0, 0});
  REQUIRE(through.min_mu);
  CHECK(*through.min_mu == Approx(0.1));
  CHECK(through.holds(0.5));

  // 0.6 r in front of the axis: the tips (r 12 mm) touch where the normal is
  // asin(0.024 / 0.052) = 27.5 degrees off the line, outside mu = 0.5's 26.6.
  const Closing front = close(cyl, {-0.03, -0.024, 0}, {0.03, -0.024, 0});
  CHECK(front.angle_rad[0] == Approx(std::asin(0.024 / 0.052)).margin(0.01));
  CHECK_FALSE(front.holds(0.5));
  CHECK(front.holds(0.6));
  REQUIRE(front.min_mu);
  CHECK(*front.min_mu == Approx(0.6));

  SECTION("point contacts (pads of no size) meet the surface itself: asin(0.6) = 36.9 degrees") {
    ClosingHand pads;
    pads.tip_radius_m = 0;
    pads.pad_width_m = 1e-6;
    const Closing p = close(cyl, {-0.03, -0.024, 0}, {0.03, -0.024, 0}, pads);
    CHECK(p.angle_rad[0] == Approx(std::asin(0.6)).margin(0.01));
    REQUIRE(p.min_mu);
    CHECK(*p.min_mu == Approx(0.8));
  }
}

TEST_CASE("truth: a line that misses the object fails", "[truth]") {
  const TrueObject box = object(ShapeKind::box, {0.06, 0.08, 0.10});
  const Closing c = close(box, {-0.03, 0.1, 0}, {0.03, 0.1, 0});
  CHECK_FALSE(c.touched[0]);
  CHECK_FALSE(c.touched[1]);
  CHECK_FALSE(c.min_mu);
  CHECK_FALSE(c.holds(1.2));
}

TEST_CASE("truth: an object wider than the hand's opening fails", "[truth]") {
  const TrueObject wide = object(ShapeKind::box, {0.25, 0.08, 0.10});
  const Closing c = close(wide, {-0.125, 0, 0}, {0.125, 0, 0});
  CHECK_FALSE(c.fits);
  CHECK_FALSE(c.holds(1.2));
  // The same box across its narrow side fits.
  CHECK(close(wide, {0, -0.04, 0}, {0, 0.04, 0}).holds(0.5));
}

TEST_CASE("truth: fingertips or palm into the table fail", "[truth]") {
  const TrueObject box = object(ShapeKind::box, {0.06, 0.08, 0.10});
  // 5 mm above the table: 12 mm tips reach 7 mm below it.
  const Closing low = close(box, {-0.03, 0, -0.045}, {0.03, 0, -0.045});
  CHECK(low.lowest_tip_m == Approx(-0.007).margin(1e-4));
  CHECK_FALSE(low.clear_of_table);
  CHECK_FALSE(low.holds(1.2));
  // Mid-height tips, but a palm pose whose box reaches under the table.
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  palm.translation() = Vector3d(0, -0.1, -0.03);
  const Closing sunk = close(box, {-0.03, 0, 0}, {0.03, 0, 0}, {}, palm);
  REQUIRE(sunk.lowest_palm_m);
  CHECK(*sunk.lowest_palm_m == Approx(0.05 - 0.03 - 0.0475 - 0.0475).margin(1e-6));
  CHECK_FALSE(sunk.clear_of_table);
  palm.translation() = Vector3d(0, -0.1, 0.08);
  CHECK(close(box, {-0.03, 0, 0}, {0.03, 0, 0}, {}, palm).holds(0.5));
}

TEST_CASE("completed: the mirrored object's centre lies nearer the true one than the view's", "[truth][method]") {
  // Bundled standing and lying cylinders and boxes: the visible centroid is biased
  // towards the camera and the top; the completed one must be nearer the truth.
  for (const std::string name : {"coke_standing", "coke_lying_x", "juice_standing", "sponge_on_side"}) {
    const std::string cloud = test::source_path("data/samples/objects/" + name + ".pcd");
    std::ifstream in(test::source_path("data/samples/objects/" + name + ".truth.json"));
    const auto truth = nlohmann::json::parse(in);
    const auto& c = truth["objects"][0]["centre_of_mass"];
    const Eigen::Vector3f com(c[0].get<float>(), c[1].get<float>(), c[2].get<float>());
    const test::Run paper = test::run_file(cloud, {"grasp.method=paper"});
    const test::Run ours = test::run_file(cloud, {"grasp.method=completed"});
    INFO(name);
    REQUIRE(paper.result.objects.size() == 1);
    REQUIRE(ours.result.objects.size() == 1);
    const auto& o = ours.result.objects[0];
    REQUIRE(o.completion);
    CHECK(o.completion->mirrored);
    CHECK_FALSE(paper.result.objects[0].completion);
    const float before = (paper.result.objects[0].axis.centroid - com).norm();
    const float after = (o.axis.centroid - com).norm();
    CHECK(after < 0.6f * before);
    // The pick order still uses the visible centroid's distance (of the points as seen, after this method's
    // outlier removal, whose threshold has a floor: within a millimetre of the paper's).
    CHECK(o.distance_to_camera_m == Approx(paper.result.objects[0].distance_to_camera_m).margin(0.001));
  }
}

TEST_CASE("completed (the default) holds where the paper's method does not, on bundled objects", "[truth][method]") {
  // One of each basic kind and pose family; scored by closing the hand on the true shape.
  std::size_t paper_holds = 0, ours_holds = 0, ours_clear = 0, ours_given = 0, n = 0;
  for (const std::string name : {"coke_standing", "coke_lying_z", "chips_lying_x", "milk_on_side_yaw45",
                                 "cracker_box_standing_yaw90", "juice_on_back", "pink_ball_standing",
                                 "sugar_box_standing", "tomato_soup_can_lying_yaw45", "mustard_bottle_standing"}) {
    const std::string cloud = test::source_path("data/samples/objects/" + name + ".pcd");
    const std::string truth = geograsp::truth_path_for(cloud);
    const test::Run paper = test::run_file(cloud, {"grasp.method=paper"});
    const test::Run ours = test::run_file(cloud);
    REQUIRE(ours.settings.grasp.method == "completed");
    const auto p = geograsp::score_against_truth(truth, paper.loaded.cloud, paper.result, paper.settings);
    const auto o = geograsp::score_against_truth(truth, ours.loaded.cloud, ours.result, ours.settings);
    INFO(name << ": " << o["per_object"].dump());
    // Each grasp given holds; an object may instead be blocked, its hand meeting the object itself.
    const bool given = o["objects"][0]["grasp_given"].get<bool>();
    if (given)
      CHECK(o["objects"][0]["success_without_collisions"].get<bool>());
    else
      CHECK(ours.result.objects[0].status == geograsp::ObjectStatus::blocked);
    paper_holds += p["objects"][0]["success_without_collisions"].get<bool>();
    ours_holds += o["objects"][0]["success_without_collisions"].get<bool>();
    ours_clear += o["objects"][0]["success"].get<bool>();
    ours_given += given;
    ++n;
  }
  CHECK(ours_holds == ours_given);
  CHECK(paper_holds <= n / 2);
  // The cracker box standing turned 90 degrees is grasped across its 6 cm, and its completed back lies 3 mm
  // short of the true one: until grasp.clearance_self_margin_m it was given a grasp whose fingertip at the
  // pre-shape touched its true back; with the 2 mm margin it is blocked instead. Every other one holds and
  // clears the scene.
  CHECK(ours_given >= n - 1);
  CHECK(ours_clear == ours_given);
}

TEST_CASE("completed: on the Horn standing, the line moves down to the shoulder it touches, and holds", "[truth][method]") {
  // The centre's plane is 4 mm above the step from the Horn's middle to its neck; the cutting slab's hull is
  // the middle's, and a 12 mm fingertip closing in that plane meets the step's edge (30 degrees off).
  for (const std::string name : {"horn_standing", "horn_standing_yaw90", "horn_standing_yaw225"}) {
    INFO(name);
    const std::string cloud = test::source_path("data/samples/objects/" + name + ".pcd");
    const Scored in_plane = scored(cloud, {"grasp.line_support_radius_m=0"}), carried = scored(cloud);
    INFO(carried.truth["per_object"].dump());
    CHECK_FALSE(in_plane.truth["objects"][0]["success"].get<bool>());
    CHECK(carried.truth["objects"][0]["success"].get<bool>());
  }
}

TEST_CASE("completed: the Mini drill standing, its body over the grip it hides, is grasped across the body",
          "[truth][method]") {
  // Half way up its top lies under the body, beside the grip the camera cannot see: the line there
  // misses the drill. grasp.overhang_centre puts the centre at the seen volume's height, in the body.
  for (const std::string name : {"mini_drill_standing", "mini_drill_standing_yaw90", "mini_drill_standing_yaw225"}) {
    INFO(name);
    const std::string cloud = test::source_path("data/samples/objects/" + name + ".pcd");
    const Scored half_way = scored(cloud, {"grasp.overhang_centre=false"}), held = scored(cloud);
    INFO(held.truth["per_object"].dump());
    CHECK_FALSE(half_way.truth["objects"][0]["success"].get<bool>());
    CHECK(held.truth["objects"][0]["success"].get<bool>());
    // the centre rose into the body: more than 2 cm above half way up
    const geograsp::Plane& t = held.run.result.table.plane;
    CHECK(t.signed_distance(held.run.result.objects[0].axis.centroid) >
          t.signed_distance(half_way.run.result.objects[0].axis.centroid) + 0.02f);
  }
}

TEST_CASE("completed: an object resting on another, on the shipped stacks, is grasped at its own height",
          "[truth][method]") {
  // Half way up its top lies in the object below: the cutting plane there met none of its points
  // (empty_cutting_cloud). Nothing stands in front below it (the camera sees the object it rests on right
  // there, or past it): grasp.overhang_centre puts the centre at the seen volume's height.
  const std::pair<const char*, int> resting[] = {{"stacks_001", 6}, {"stacks_005", 3}, {"stacks_006", 4}};
  for (const auto& [name, label] : resting) {
    INFO(name << " label " << label);
    const std::string cloud = test::source_path(std::string("data/samples/stacks/") + name + ".pcd");
    const Scored half_way = scored(cloud, {"grasp.overhang_centre=false"}), own = scored(cloud);
    auto of_label = [&](const nlohmann::json& t) {
      for (const auto& o : t["objects"])
        if (o["label"].get<int>() == label) return o;
      return nlohmann::json();
    };
    const nlohmann::json before = of_label(half_way.truth), after = of_label(own.truth);
    REQUIRE(before.is_object());
    REQUIRE(after.is_object());
    const int k = before["matched_object"].get<int>();
    CHECK(half_way.run.result.objects[std::size_t(k)].status == geograsp::ObjectStatus::empty_cutting_cloud);
    CHECK_FALSE(before["success"].get<bool>());
    CHECK(after["success"].get<bool>());
  }
}

TEST_CASE("truth: the hand in the true scene meets a neighbour, the table and its own object", "[truth][clearance]") {
  // A 6 x 8 x 20 cm box standing on a table 10 cm below its centre (z up), grasped across x at its centre;
  // the hand as the method places it (the thumb on the side that keeps the palm higher).
  const geograsp::Settings s;
  std::vector<TrueObject> scene = {object(ShapeKind::box, {0.06, 0.08, 0.20})};
  scene[0].label = 2, scene[0].name = "box";
  const TruePlane table = table_below(0.10);
  const std::array<geograsp::Vec3, 2> contacts = {geograsp::Vec3(-0.03f, 0, 0), geograsp::Vec3(0.03f, 0, 0)};
  const geograsp::HandPose h =
      geograsp::hand_pose(contacts, geograsp::Vec3(0, 0, 1), geograsp::Vec3(0, 0, 1), s.hand, s.grasp.max_amplitude_m);
  CHECK_FALSE(geograsp::scene_collision(scene, 0, table, h, s.hand, 0.0).hit);
  // A neighbour 5 mm beside the thumb's contact: the thumb's tip (24 mm) cannot go down there.
  TrueObject neighbour = object(ShapeKind::box, {0.06, 0.08, 0.20});
  neighbour.label = 3, neighbour.name = "neighbour";
  neighbour.T_camera_object.translation() = Vector3d(-0.065, 0, 0);
  scene.push_back(neighbour);
  const geograsp::SceneCollision c = geograsp::scene_collision(scene, 0, table, h, s.hand, 0.0);
  REQUIRE(c.hit);
  CHECK(c.with == "object");
  CHECK(c.label == 3);
  CHECK(c.name == "neighbour");
  // 10 cm further away it is out of the way.
  scene[1].T_camera_object.translation() = Vector3d(-0.165, 0, 0);
  CHECK_FALSE(geograsp::scene_collision(scene, 0, table, h, s.hand, 0.0).hit);
  // The table 2 cm below the contacts: under the palm or a finger.
  const geograsp::SceneCollision low = geograsp::scene_collision(scene, 0, table_below(0.02), h, s.hand, 0.0);
  REQUIRE(low.hit);
  CHECK(low.with == "table");
  // Contacts 3 cm inside the box: the fingers at the pre-shape start inside it.
  const std::array<geograsp::Vec3, 2> inside = {geograsp::Vec3(-0.005f, 0, 0), geograsp::Vec3(0.005f, 0, 0)};
  const geograsp::HandPose tight =
      geograsp::hand_pose(inside, geograsp::Vec3(0, 0, 1), geograsp::Vec3(0, 0, 1), s.hand, s.grasp.max_amplitude_m);
  const geograsp::SceneCollision own = geograsp::scene_collision(scene, 0, table, tight, s.hand, 0.0);
  REQUIRE(own.hit);
  CHECK(own.with == "target");
}
