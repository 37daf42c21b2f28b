// Hand poses: palm frames, fingertip targets, profiles; and the arm targets
// of real scenes checked by forward kinematics written out here.
#include <catch2/catch.hpp>
#include <random>

#include "robot/hand_model.hpp"
#include "robot/hand_pose.hpp"
#include "geograsp/json.hpp"
#include "robot/profiles.hpp"
#include "pipeline/settings_json.hpp"
#include "geograsp/io.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/pipeline.hpp"
#include "geograsp/errors.hpp"
#include "helpers.hpp"

using namespace geograsp;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

Settings with_profile(const std::string& name, const std::vector<std::string>& more = {}) {
  Settings s;
  apply_override(s, "hand.profile=" + name);
  for (const auto& o : more) apply_override(s, o);
  return s;
}

// The pre-shape's tip centres that face each other across the contact line:
// the thumb's (pad 1's), and the index and middle fingers' midpoint (pad 2's).
std::array<Vector3d, 2> preshape_tips(const HandPose& h, const HandSettings& s) {
  const HandSolid solid = hand_solid(h.T_camera_palm, h.opening_m, s);
  if (s.kind == "parallel") return {solid.fingers[0].tip, solid.fingers[1].tip};
  return {solid.fingers[0].tip, 0.5 * (solid.fingers[1].tip + solid.fingers[2].tip)};
}

}  // namespace

TEST_CASE("palm frames are right-handed and put the tips on the contacts", "[hand]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1, 1);
  for (const std::string& profile : hand_profile_names()) {
    for (const int fingers : {2, 3, 4}) {
      Settings s = with_profile(profile);
      if ((s.hand.kind == "parallel") != (fingers == 2)) continue;
      s.hand.fingers = fingers;
      for (int k = 0; k < 50; ++k) {
        const Vec3 centre(0.3f * u(rng), 0.2f * u(rng), 0.7f + 0.2f * u(rng));
        const Vec3 axis = Vec3(u(rng), u(rng), u(rng)).normalized();
        Vec3 across = axis.cross(Vec3(u(rng), u(rng), u(rng))).normalized();
        const double width = 0.02 + (s.grasp.max_amplitude_m - 0.02) * (k % 10) / 9.0;  // several widths
        const std::array<Vec3, 2> contacts = {centre - 0.5f * float(width) * across, centre + 0.5f * float(width) * across};
        const Vec3 normal = Vec3(0, -0.8f, -0.6f);
        const HandPose h = hand_pose(contacts, axis, normal, s.hand);
        const Eigen::Matrix3d R = h.T_camera_palm.linear();
        CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9);
        CHECK(R.determinant() == Approx(1.0).margin(1e-9));
        const Vector3d u = (contacts[1] - contacts[0]).cast<double>().normalized();
        // Z_H from q1 to q2 (the Allegro's turned about Y_H until its pre-shape's tips lie on that line);
        // X_H across the axis, from the camera's side and from above.
        // (The Allegro's turn is mostly about Y_H, up to 2 degrees about X_H.)
        const double turn = s.hand.kind == "parallel" ? 1e-6 : 0.035;
        CHECK(std::abs(R.col(1).dot(u)) < turn);
        const Vector3d X = R.col(1).cross(u).normalized();  // X_H before the Allegro's turn
        if (s.hand.kind == "parallel") CHECK((R.col(2) - u).norm() < 1e-6);
        CHECK(std::abs(X.dot(axis.cast<double>())) < std::max(1e-5, turn));
        const Vector3d view = 0.5 * (contacts[0] + contacts[1]).cast<double>().normalized();
        CHECK(X.dot(view.normalized() - normal.cast<double>().normalized()) >= -turn);  // camera side, from above
        // At the pre-shape the tips stand on the contact line, hand.preshape_clearance_m outside the contacts
        // (less where the hand cannot open that wide), the tip's radius further.
        const double r = s.hand.kind == "parallel" ? s.hand.link_radius_m : s.hand.tip_radius_m;
        const double out_by = 0.5 * (h.opening_m - h.closing_opening_m) + r;
        CHECK(h.opening_m >= h.closing_opening_m);
        CHECK(h.opening_m - h.closing_opening_m <= 2 * s.hand.preshape_clearance_m + 1e-9);
        // (Allegro: the calibration's joint polynomials open the tips to within 4 mm of the width asked.)
        const auto tips = preshape_tips(h, s.hand);
        INFO(profile << " fingers " << fingers << " width " << width);
        const double tolerance = s.hand.kind == "parallel" ? 1e-6 : 4.5e-3;
        CHECK((tips[0] - (contacts[0].cast<double>() - out_by * u)).norm() < tolerance);
        CHECK((tips[1] - (contacts[1].cast<double>() + out_by * u)).norm() < tolerance);
        CHECK((0.5 * (tips[0] + tips[1]) - 0.5 * (contacts[0] + contacts[1]).cast<double>()).norm() < 1e-4);
        // The reported targets: thumb (or pad 1) on q1, the finger(s) on or around q2.
        Vector3d around_q2 = Vector3d::Zero();
        int wrapping = 0;
        for (const auto& [name, p] : h.fingertips) {
          if (name == "thumb" || name == "pad_1") CHECK((p - contacts[0].cast<double>()).norm() < 1e-6);
          if (name == "pad_2" || (name == "middle" && fingers == 4)) CHECK((p - contacts[1].cast<double>()).norm() < 1e-6);
          if ((name == "index" || name == "middle") && fingers == 3) around_q2 += p, ++wrapping;
        }
        CHECK(h.fingertips.size() == std::size_t(fingers));
        if (fingers == 3) CHECK((around_q2 / wrapping - contacts[1].cast<double>()).norm() < 1e-6);
        // Pre-grasp 10 cm back along X_H, lift 15 cm up the table normal.
        CHECK((h.T_camera_pregrasp.translation() - (h.T_camera_palm.translation() - 0.10 * R.col(0))).norm() < 1e-9);
        CHECK((h.T_camera_lift.translation() - h.T_camera_palm.translation() - 0.15 * normal.cast<double>().normalized())
                  .norm() < 1e-6);
      }
    }
  }
}

TEST_CASE("the Allegro pre-shape stays within the joint limits across the aperture", "[hand]") {
  const Settings s;
  for (double width = 0.02; width <= s.grasp.max_amplitude_m + 1e-9; width += 0.005) {
    const HandPose h = hand_pose({Vec3(0, 0, 0.7f), Vec3(float(width), 0, 0.7f)}, Vec3(0, -1, 0), Vec3(0, -1, 0), s.hand);
    INFO("width " << width);
    CHECK(h.joints_within_limits);
    REQUIRE(h.joints_rad.size() == 3);
    CHECK(h.joints_rad[1].second[0] == Approx(-0.1446));  // left hand: the spread of the paper's calibration
  }
  // Narrower than the calibration: clamped, and said so.
  const HandPose tiny = hand_pose({Vec3(0, 0, 0.7f), Vec3(0.005f, 0, 0.7f)}, Vec3(0, -1, 0), Vec3(0, -1, 0), s.hand);
  REQUIRE(tiny.notes.size() == 1);
  CHECK_THAT(tiny.notes[0], Catch::Contains("calibrated pre-shape range"));
}

TEST_CASE("hand profiles: the shipped files are the built-in presets", "[hand][config]") {
  std::vector<std::string> choices;
  const Settings defaults;
  for_each_param(defaults, [&](const char* key, const auto&, const ParamSpec& spec) {
    if (std::string(key) == "hand.profile") choices = spec.choices;
  });
  auto sorted = [](std::vector<std::string> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  CHECK(sorted(choices) == sorted(hand_profile_names()));
  for (const std::string& name : hand_profile_names()) {
    const std::string path = test::source_path("config/hands/" + name + ".json");
    const nlohmann::json file = nlohmann::json::parse(test::read_bytes(path), nullptr, false);
    INFO(path);
    CHECK(file == hand_profile(name));
    // Selecting the profile by name or by file gives the same settings.
    Settings by_name = with_profile(name), by_file;
    apply_config_file(by_file, path);
    by_file.hand.profile = name;
    CHECK(to_json(by_name) == to_json(by_file));
  }
  // The default is the paper's hand, unchanged by selecting it again.
  CHECK(to_json(with_profile("allegro-left")) == to_json(Settings{}));
  CHECK(with_profile("robotiq-2f-85").grasp.max_amplitude_m == 0.085);
  // A profile first, then the document's other values, whatever the order.
  Settings s;
  apply_config(s, nlohmann::json::parse(R"({"grasp": {"max_amplitude_m": 0.05}, "hand": {"profile": "franka-hand"}})"));
  CHECK(s.grasp.max_amplitude_m == 0.05);
  CHECK(s.hand.tool_offset_m == 0.1034);
  CHECK_THROWS_WITH(apply_override(s, "hand.profile=shadow-hand"), Catch::Contains("allegro-left"));
  CHECK_THROWS_WITH(apply_override(s, "hand.fingers=3"), Catch::Contains("parallel"));
  // Naming a profile in C++ applies it when computing, as --set does.
  Settings named;
  named.hand.profile = "franka-hand";
  CHECK_NOTHROW(validate(named));
  const std::optional<Settings> applied = detail::with_named_hand_profile(named);
  REQUIRE(applied);
  CHECK(to_json(*applied) == to_json(with_profile("franka-hand")));
  CHECK_FALSE(detail::with_named_hand_profile(*applied));  // once is enough
  {
    const LoadedCloud loaded = read_cloud(test::source_path("data/samples/objects/juice_standing.pcd"));
    const CameraFrame frame = camera_frame(loaded, named.input);
    const SceneResult by_name = compute_grasps(loaded.cloud, frame, named);
    const SceneResult by_set = compute_grasps(loaded.cloud, frame, with_profile("franka-hand"));
    REQUIRE(by_name.objects.size() == 1);
    REQUIRE(by_name.objects[0].grasps.size() == 1);
    REQUIRE(by_set.objects[0].grasps.size() == 1);
    const Grasp &a = by_name.objects[0].grasps[0], &b = by_set.objects[0].grasps[0];
    REQUIRE(a.hand);
    REQUIRE(b.hand);
    CHECK(a.hand->T_camera_palm.isApprox(b.hand->T_camera_palm, 1e-12));
    // Not the Allegro's palm: the gripper's pads sit 0.1034 m ahead of its palm.
    const SceneResult allegro = compute_grasps(loaded.cloud, frame, Settings{});
    REQUIRE(allegro.objects[0].grasps[0].hand);
    CHECK_FALSE(a.hand->T_camera_palm.isApprox(allegro.objects[0].grasps[0].hand->T_camera_palm, 1e-3));
  }
  // A profile value changed by hand as well: which was meant is unknown, so compute_grasps says so.
  named.hand.tip_radius_m = 0.02;
  CHECK_THROWS_WITH(compute_grasps(Cloud{}, CameraFrame{}, named),
                    Catch::Contains("hand.tip_radius_m") && Catch::Contains("select the profile first"));
  // A profile file applied, then its name given: nothing more to apply.
  Settings by_file;
  apply_config_file(by_file, test::source_path("config/hands/robotiq-2f-85.json"));
  by_file.hand.profile = "robotiq-2f-85";
  CHECK_FALSE(detail::with_named_hand_profile(by_file));
  // An unknown name.
  Settings unknown;
  unknown.hand.profile = "shadow-hand";
  CHECK_THROWS_AS(validate(unknown), ConfigError);
  CHECK_THROWS_AS(compute_grasps(Cloud{}, CameraFrame{}, unknown), ConfigError);
  CHECK_NOTHROW(validate(with_profile("allegro-right")));
  CHECK_NOTHROW(validate(with_profile("franka-hand")));
}

namespace {

Eigen::Matrix4d rows(const nlohmann::json& m) {
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = m[r][c].get<double>();
  return T;
}

// The independent forward kinematics of tests/helpers.hpp, on the JSON's numbers.
Eigen::Matrix4d fk(const nlohmann::json& lengths, const nlohmann::json& q) {
  return test::pa10_forward(lengths.get<std::array<double, 4>>(), q.get<std::array<double, 7>>());
}

}  // namespace

TEST_CASE("real scenes: every grasp's arm solution reproduces its palm pose", "[hand][arm][real]") {
  const std::vector<std::pair<std::string, std::string>> scenes = {
      {"osd_learn27_quarter.pcd", ""}, {"osd_learn20.pcd", ""}, {"osd_learn28.pcd", ""}, {"osd_learn33.pcd", ""},
      {"osd_learn40.pcd", ""}, {"milk.pcd", ""}, {"gpd_table_mug.pcd", ""}, {"table_scene_mug_stereo_textured.pcd", ""},
      {"haf_table1_zup.pcd", "config/haf-zup.json"}, {"haf_object1_zup.pcd", "config/haf-object-zup.json"}};
  int all_reachable = 0, all_grasps = 0;
  for (const auto& [name, config] : scenes) {
    const test::Run run = test::run_file(test::sample(name), {"output.timings=false"}, config);
    const nlohmann::json doc = scene_json(run.loaded, run.result, run.settings);
    const Eigen::Matrix4d T_base_camera = rows(doc["transforms"]["T_base_camera"]);
    const Eigen::Matrix4d T_flange_palm = rows(doc["transforms"]["T_flange_palm"]);
    int reachable = 0, grasps = 0;
    for (const auto& object : doc["objects"]) {
      for (const auto& g : object["grasps"]) {
        ++grasps;
        const auto& hand = g["hand"];
        REQUIRE(hand["fingertips"].contains("thumb"));
        for (const char* target : {"pregrasp", "grasp", "lift"}) {
          const auto& arm = g["arm"][target];
          const Eigen::Matrix4d T_camera_palm =
              rows(std::string(target) == "grasp" ? hand["T_camera_palm"] : hand[target]["T_camera_palm"]);
          INFO(name << " object " << object["id"] << " " << target << ": " << arm.dump());
          if (!arm["reachable"].get<bool>()) {
            CHECK(!arm["reason"].get<std::string>().empty());
            continue;
          }
          reachable += std::string(target) == "grasp";
          const Eigen::Matrix4d want = T_base_camera * T_camera_palm;
          const Eigen::Matrix4d got = fk(doc["arm_model"]["link_lengths_m"], arm["joints_rad"]) * T_flange_palm;
          CHECK((got.block<3, 1>(0, 3) - want.block<3, 1>(0, 3)).norm() < 1e-3);
          const Eigen::Matrix3d dR = got.block<3, 3>(0, 0).transpose() * want.block<3, 3>(0, 0);
          CHECK(Eigen::AngleAxisd(dR).angle() * 180 / M_PI < 0.1);
          for (std::size_t i = 0; i < 7; ++i) {
            CHECK(arm["joints_rad"][i].get<double>() >= doc["arm_model"]["joint_limits_rad"][i][0].get<double>());
            CHECK(arm["joints_rad"][i].get<double>() <= doc["arm_model"]["joint_limits_rad"][i][1].get<double>());
          }
        }
      }
    }
    INFO(name << ": " << reachable << " of " << grasps << " grasps reachable");
    CHECK(grasps > 0);
    all_reachable += reachable, all_grasps += grasps;
  }
  // The default camera pose puts the shipped scenes within reach, but for grasps whose palm would bend
  // the elbow past its limit (osd_learn33's and osd_learn40's, 2 of 43 with the default segmentation).
  INFO(all_reachable << " of " << all_grasps << " grasps reachable");
  CHECK(all_grasps - all_reachable <= 2);
}

TEST_CASE("hand model: the Allegro's forward kinematics reproduces its pre-shape calibration", "[hand]") {
  // robots.md's table: tip-centre width w -> grasp centre c(w), right hand. The URDF's chains at the
  // calibration's joints for w put the thumb's tip and the index/middle tips' midpoint w apart, c(w) between.
  const double table[][4] = {{0.202, 0.0772, 0.0342, 0.0269}, {0.174, 0.0880, 0.0356, 0.0263},
                             {0.142, 0.0967, 0.0366, 0.0229}, {0.109, 0.1028, 0.0370, 0.0172},
                             {0.075, 0.1058, 0.0370, 0.0096}, {0.041, 0.1054, 0.0363, 0.0009}};
  for (const auto& row : table) {
    const auto tips = allegro_tips(row[0]);
    const Vector3d fingers = 0.5 * (tips[1] + tips[2]);
    INFO("w " << row[0]);
    CHECK((fingers - tips[0]).norm() == Approx(row[0]).margin(5e-4));
    CHECK((0.5 * (fingers + tips[0]) - Vector3d(row[1], row[2], row[3])).norm() < 5e-4);
  }
  // The solid: four links a finger, base to tip, ending at the tip; the left hand mirrors y.
  HandSettings right;
  right.left = false;
  const HandSolid r = hand_solid(Isometry3d::Identity(), 0.142, right);
  const HandSolid l = hand_solid(Isometry3d::Identity(), 0.142, HandSettings{});
  REQUIRE(r.fingers.size() == 3);
  for (std::size_t f = 0; f < 3; ++f) {
    REQUIRE(r.fingers[f].links.size() == 4);
    CHECK((r.fingers[f].links.back().b - r.fingers[f].tip).norm() < 1e-12);
    CHECK((l.fingers[f].tip - Vector3d(r.fingers[f].tip.x(), -r.fingers[f].tip.y(), r.fingers[f].tip.z())).norm() < 1e-12);
  }
}

TEST_CASE("hand model: the lowest object a hand closes on is twice its tip's radius", "[hand]") {
  CHECK(min_object_height_m(Settings{}.hand) == Approx(0.024));
  CHECK(min_object_height_m(with_profile("franka-hand").hand) == Approx(0.0175));  // pads: twice hand.link_radius_m
}
