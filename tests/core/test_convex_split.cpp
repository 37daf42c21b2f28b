// cluster.method = convex (core/convex_split.hpp) on rendered tabletop scenes
// with per-point truth: touching objects come apart, single objects stay whole.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "core/flat_split.hpp"
#include "core/step_split.hpp"
#include "geograsp/config.hpp"
#include "geograsp/pipeline.hpp"
#include "helpers.hpp"
#include "synth/objects.hpp"
#ifdef GEOGRASP_HAS_LCCP
#include "lccp/lccp.hpp"
#endif

using namespace geograsp;

namespace {

synth::Shape box_at(const Eigen::Vector3d& size, const Eigen::Vector3d& centre_on_table, double yaw = 0) {
  synth::Shape s = test::resting(synth::ShapeKind::box, size, 0, yaw);
  s.T_world_shape.translation() += Eigen::Vector3d(centre_on_table.x(), centre_on_table.y(), centre_on_table.z());
  return s;
}

// Per true shape (label 2 + k), the best IoU of a found object, and how many objects were found.
struct Found {
  std::size_t objects = 0;
  std::map<std::uint32_t, double> best_iou;
};

Found segment(const std::vector<synth::Shape>& shapes, const std::string& method, double elevation_rad = 0.6,
              const std::vector<std::string>& overrides = {}) {
  const synth::Camera cam = test::side_camera(elevation_rad);
  const synth::Table table;
  const Cloud cloud = synth::render(cam, shapes, &table);
  Settings s;
  s.grasp.method = "paper";
  apply_override(s, "cluster.method=" + method);
  for (const auto& o : overrides) apply_override(s, o);
#ifdef GEOGRASP_HAS_LCCP
  if (method == "lccp") register_lccp();
#endif
  const SceneResult r = compute_grasps(cloud, CameraFrame{}, s);
  Found f;
  f.objects = r.objects.size();
  f.best_iou = test::best_iou_per_label(cloud.labels, r.objects, 2);
  return f;
}

}  // namespace

TEST_CASE("convex split: two boxes touching side by side come apart, where Euclidean clusters keep them one", "[clusters]") {
  // A 6 x 6 x 12 cm box and a 6 x 6 x 8 cm one, side by side, touching, the second 2 cm further back,
  // left of the camera: the first one's right face meets the second one's front in a valley.
  const std::vector<synth::Shape> shapes = {box_at({0.06, 0.06, 0.12}, {-0.13, 0, 0}),
                                            box_at({0.06, 0.06, 0.08}, {-0.07, 0.02, 0})};
  const Found euclid = segment(shapes, "euclidean");
  CHECK(euclid.objects == 1);
  const Found convex = segment(shapes, "convex");
  CHECK(convex.objects == 2);
  for (const auto& [label, iou] : convex.best_iou) {
    INFO("shape " << label);
    CHECK(iou > 0.85);
  }
}

TEST_CASE("convex split: a box standing on a larger box, set back, comes apart", "[clusters]") {
  // The upper box's front is 2 cm behind the lower one's: the lower top face shows between them.
  const std::vector<synth::Shape> shapes = {box_at({0.12, 0.10, 0.05}, {0, 0, 0}),
                                            box_at({0.06, 0.05, 0.06}, {0, 0.02, 0.05})};
  const Found convex = segment(shapes, "convex");
  CHECK(convex.objects == 2);
  for (const auto& [label, iou] : convex.best_iou) {
    INFO("shape " << label);
    CHECK(iou > 0.8);
  }
  CHECK(segment(shapes, "euclidean").objects == 1);
}

TEST_CASE("convex split: a ball on a ball (a snowman) is one object, a box on a box's top face two", "[clusters]") {
  // The upper ball sinks 1 cm into the lower one: the split cuts at the waist, and the upper piece
  // rests on a top with no face parallel to the table, so it joins. The box above rests on a face.
  synth::Shape lower = test::resting(synth::ShapeKind::ellipsoid, {0.08, 0.08, 0.08}, 0, 0);
  synth::Shape upper = test::resting(synth::ShapeKind::ellipsoid, {0.06, 0.06, 0.06}, 0, 0);
  upper.T_world_shape.translation().z() += 0.07;
  CHECK(segment({lower, upper}, "convex").objects == 1);
  CHECK(segment({lower, upper}, "convex", 0.6, {"cluster.top_face_share=0"}).objects == 2);
  const std::vector<synth::Shape> boxes = {box_at({0.12, 0.10, 0.05}, {0, 0, 0}),
                                           box_at({0.06, 0.05, 0.06}, {0, 0.02, 0.05})};
  CHECK(segment(boxes, "convex").objects == 2);
}

TEST_CASE("convex split: the bundled Olaf and Horn standing stay whole, and are cut at their waists without the face rule",
          "[clusters]") {
  for (const char* name : {"olaf_standing", "horn_standing"}) {
    INFO(name);
    const std::string file = test::source_path(std::string("data/samples/objects/") + name + ".pcd");
    const test::Run whole = test::run_file(file, {"grasp.method=paper", "cluster.method=convex"});
    REQUIRE(whole.result.objects.size() == 1);
    // As whole as the Euclidean cluster (both lose the band the table's threshold takes: 0.886 for the Horn).
    const test::Run euclid = test::run_file(file, {"grasp.method=paper"});
    CHECK(test::best_iou_per_label(whole.loaded.cloud.labels, whole.result.objects, 2).at(2) >=
          test::best_iou_per_label(euclid.loaded.cloud.labels, euclid.result.objects, 2).at(2) - 0.005);
    CHECK(test::run_file(file, {"grasp.method=paper", "cluster.method=convex", "cluster.top_face_share=0"})
              .result.objects.size() >= 2);
  }
}

TEST_CASE("convex split: a piece that meets no other joins the piece it floats above (the bundled Bunny's head)",
          "[clusters]") {
  // The Bunny's head hides where it meets its body (unseen pixels and 2.5 cm lie between them).
  const std::string file = test::source_path("data/samples/objects/bunny_standing.pcd");
  const test::Run whole = test::run_file(file, {"cluster.method=convex"});
  REQUIRE(whole.result.objects.size() == 1);
  CHECK(test::best_iou_per_label(whole.loaded.cloud.labels, whole.result.objects, 2).at(2) >= 0.9);
  CHECK(test::run_file(file, {"cluster.method=convex", "cluster.hang_lift_m=0"}).result.objects.size() >= 2);
}

TEST_CASE("convex split: a piece that rests on the table its own body hides does not hang (shipped clutter scenes)",
          "[clusters]") {
  // clutter_006: the master chef can lying beside the sponge; clutter_038: the chips can beside the
  // sugar box. Each one's lowest seen points lie above the other's, the table seen below its edge:
  // it would hang from its neighbour, but that table lies under itself. The price: the bundled
  // Creeper lying on its side, whose head rests on the table too, comes in parts.
  struct Case {
    const char* file;
    std::uint32_t a, b;  // the two labels
  };
  for (const Case& c : {Case{"clutter_006", 2, 4}, Case{"clutter_038", 4, 2}}) {
    INFO(c.file);
    const std::string file = test::source_path(std::string("data/samples/clutter/") + c.file + ".pcd");
    const test::Run apart = test::run_file(file, {});
    const auto iou = test::best_iou_per_label(apart.loaded.cloud.labels, apart.result.objects, 2);
    CHECK(iou.at(c.a) >= 0.9);
    CHECK(iou.at(c.b) >= 0.9);
    const test::Run joined = test::run_file(file, {"cluster.overhang_radius_m=0"});
    const auto merged = test::best_iou_per_label(joined.loaded.cloud.labels, joined.result.objects, 2);
    CHECK(std::min(merged.at(c.a), merged.at(c.b)) < 0.5);
  }
  const std::string creeper = test::source_path("data/samples/objects/creeper_lying_x.pcd");
  CHECK(test::run_file(creeper, {}).result.objects.size() >= 2);
  const test::Run whole = test::run_file(creeper, {"cluster.overhang_radius_m=0"});
  REQUIRE(whole.result.objects.size() == 1);
  CHECK(test::best_iou_per_label(whole.loaded.cloud.labels, whole.result.objects, 2).at(2) >= 0.9);
}

TEST_CASE("an object split by an occluder gives two segments, as OSD labels it, with every method", "[clusters]") {
  // A cylinder lying across the view behind a tall box: the box hides the cylinder's middle, and its
  // two visible ends are two objects (OSD labels the visible parts of an occluded object apart).
  const synth::Shape box = box_at({0.05, 0.04, 0.16}, {0, -0.04, 0});  // label 2
  synth::Shape cylinder = test::resting(synth::ShapeKind::cylinder, {0.06, 0.06, 0.25}, M_PI / 2, M_PI / 2);
  cylinder.T_world_shape.translation().y() += 0.08;  // label 3, behind
  const synth::Table table;
  const Cloud cloud = synth::render(test::side_camera(0.6), {box, cylinder}, &table);
  for (const char* method : {"euclidean", "convex"})
    for (const char* grasp : {"paper", "completed"}) {  // completed joins clusters by their shadows first
      INFO(method << ", " << grasp);
      Settings s;
      apply_override(s, std::string("cluster.method=") + method);
      apply_override(s, std::string("grasp.method=") + grasp);
      const SceneResult r = compute_grasps(cloud, CameraFrame{}, s);
      REQUIRE(r.objects.size() == 3);
      std::map<std::uint32_t, int> objects_of;  // shape label -> objects it is most of
      for (const ObjectResult& o : r.objects) {
        std::map<std::uint32_t, std::size_t> count;
        for (std::uint32_t i : o.indices) ++count[cloud.labels[i]];
        const auto most = std::max_element(count.begin(), count.end(),
                                           [](const auto& x, const auto& y) { return x.second < y.second; });
        CHECK(double(most->second) >= 0.95 * double(o.indices.size()));
        ++objects_of[most->first];
      }
      CHECK(objects_of[2] == 1);
      CHECK(objects_of[3] == 2);
    }
}

TEST_CASE("convex split: single convex objects stay whole", "[clusters]") {
  for (const auto& [name, shape] :
       {std::pair{"box", box_at({0.08, 0.05, 0.12}, {0, 0, 0}, 0.4)},
        std::pair{"cylinder", test::resting(synth::ShapeKind::cylinder, {0.07, 0.07, 0.12}, 0, 0)},
        std::pair{"lying cylinder", test::resting(synth::ShapeKind::cylinder, {0.07, 0.07, 0.16}, M_PI / 2, 0.3)},
        std::pair{"ellipsoid", test::resting(synth::ShapeKind::ellipsoid, {0.08, 0.06, 0.10}, 0, 0)}}) {
    INFO(name);
    const Found f = segment({shape}, "convex");
    CHECK(f.objects == 1);
    // As whole as the Euclidean cluster (both lose the band the table's threshold takes).
    CHECK(f.best_iou.begin()->second > segment({shape}, "euclidean").best_iou.begin()->second - 0.005);
  }
}

TEST_CASE("convex split: an unorganized cloud is projected onto an image grid and split as the organized one", "[clusters]") {
  const synth::Camera cam = test::side_camera(0.6);
  const synth::Table table;
  const Cloud organized = synth::render(
      cam, {box_at({0.06, 0.06, 0.12}, {-0.13, 0, 0}), box_at({0.06, 0.06, 0.08}, {-0.07, 0.02, 0})}, &table);
  // The same points without the grid and without the empty pixels, as a z-up or merged cloud would come.
  const Cloud flat = test::without_grid(organized);
  Settings s;
  s.grasp.method = "paper";
  apply_override(s, "cluster.method=euclidean");
  const SceneResult euclid = compute_grasps(flat, CameraFrame{}, s);
  CHECK(euclid.objects.size() == 1);
  apply_override(s, "cluster.method=convex");
  const SceneResult convex = compute_grasps(flat, CameraFrame{}, s);
  REQUIRE(convex.objects.size() == 2);
  const auto best = test::best_iou_per_label(flat.labels, convex.objects, 2);
  REQUIRE(best.size() == 2);
  for (const auto& [label, iou] : best) {
    INFO("shape " << label);
    CHECK(iou > 0.85);
  }
  // Every point of the cluster is in one of the pieces (each follows its cell).
  CHECK(convex.objects[0].indices.size() + convex.objects[1].indices.size() == euclid.objects[0].indices.size());
}

#ifdef GEOGRASP_HAS_LCCP  // a build with PCL's segmentation module, not the sanitizers'
TEST_CASE("lccp (PCL's LCCP, the reference): touching boxes come apart, single objects stay whole", "[clusters]") {
  const std::vector<synth::Shape> touching = {box_at({0.06, 0.06, 0.12}, {-0.13, 0, 0}),
                                              box_at({0.06, 0.06, 0.08}, {-0.07, 0.02, 0})};
  // LCCP cuts the smaller box in two (3 objects here); the larger box comes out whole.
  const Found lccp = segment(touching, "lccp");
  CHECK(lccp.objects >= 2);
  CHECK(lccp.best_iou.at(2) > 0.8);
  CHECK(lccp.best_iou.at(3) > 0.5);
  CHECK(segment(touching, "euclidean").objects == 1);
  for (const auto& [name, shape] :
       {std::pair{"box", box_at({0.08, 0.05, 0.12}, {0, 0, 0}, 0.4)},
        std::pair{"cylinder", test::resting(synth::ShapeKind::cylinder, {0.07, 0.07, 0.12}, 0, 0)}}) {
    INFO(name);
    const Found f = segment({shape}, "lccp");
    CHECK(f.objects == 1);
    CHECK(f.best_iou.begin()->second > 0.9);
  }
}
#endif

TEST_CASE("Eigen adds three floats as x0 y0 + (x1 y1 + x2 y2), in dot and squaredNorm alike", "[convex]") {
  // The split's vectorized boundary test (boundary_row) and the surface pool's scan (SurfacePool)
  // write the products out in this order to take the same decisions as Vec3::dot and squaredNorm; an
  // Eigen that added them otherwise would change boundary pixels and neighbourhoods.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1, 1);
  std::size_t differ = 0;
  for (int i = 0; i < 200000; ++i) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    differ += a.dot(b) != a.x() * b.x() + (a.y() * b.y() + a.z() * b.z());
    const float dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
    differ += (a - b).squaredNorm() != dx * dx + (dy * dy + dz * dz);
  }
  CHECK(differ == 0);
}

TEST_CASE("convex split: a box on a box with a 2 cm ledge all round comes apart, seen from 23 to 46 degrees",
          "[clusters]") {
  // 10 x 8 x 6 cm, and a box 6 cm tall on it, 2 cm in from every edge: the lower top shows as a ledge
  // all round. (A ledge of 1 cm is cut and joined again by the face rule, and a flush stack has no fold
  // to cut: docs/experiments.md.)
  const std::vector<synth::Shape> boxes = {box_at({0.10, 0.08, 0.06}, {0, 0, 0}),
                                           box_at({0.06, 0.04, 0.06}, {0, 0, 0.06})};
  for (double elevation_rad : {0.4, 0.6, 0.8}) {
    INFO("camera " << elevation_rad << " rad above the table");
    const Found convex = segment(boxes, "convex", elevation_rad);
    CHECK(convex.objects == 2);
    for (const auto& [label, iou] : convex.best_iou) {
      INFO("shape " << label);
      CHECK(iou > 0.9);
    }
    CHECK(segment(boxes, "euclidean", elevation_rad).objects == 1);
  }
}

TEST_CASE("step cut: boxes resting flush on boxes come apart, seen from 23 to 46 degrees, and not without the cut",
          "[clusters]") {
  // An 8 x 5 x 10 cm box flush (0.5 mm) on a 5 x 4 x 12 cm one, and a 7 x 7 x 10 cm box on another turned
  // 34 degrees from it: where they meet the camera sees no fold (the lower top is hidden), only the
  // outline's step.
  const std::vector<std::vector<synth::Shape>> stacks = {
      {box_at({0.05, 0.04, 0.12}, {0, 0, 0}, 0.3), box_at({0.08, 0.05, 0.10}, {0, 0, 0.1205}, 0.3)},
      {box_at({0.07, 0.07, 0.10}, {0, 0, 0}), box_at({0.07, 0.07, 0.10}, {0, 0, 0.1005}, 0.6)}};
  for (const auto& stack : stacks)
    for (double elevation_rad : {0.4, 0.6, 0.8}) {
      INFO("stack " << (&stack - stacks.data()) << ", camera " << elevation_rad << " rad above the table");
      const Found cut = segment(stack, "convex", elevation_rad);
      CHECK(cut.objects == 2);
      for (const auto& [label, iou] : cut.best_iou) {
        INFO("shape " << label);
        CHECK(iou > 0.85);
      }
      CHECK(segment(stack, "convex", elevation_rad, {"cluster.step_min_m=0"}).objects == 1);
    }
  // Each box alone, and a tall can, stay whole. Two cans of 6.8 and 7.4 cm, one on the other, stay one:
  // the outline steps 3 mm, below cluster.step_min_m.
  CHECK(segment({box_at({0.05, 0.04, 0.22}, {0, 0, 0}, 0.3)}, "convex").objects == 1);
  CHECK(segment({test::resting(synth::ShapeKind::cylinder, {0.07, 0.07, 0.22}, 0, 0)}, "convex").objects == 1);
  synth::Shape upper = test::resting(synth::ShapeKind::cylinder, {0.068, 0.068, 0.10}, 0, 0);
  upper.T_world_shape.translation().z() += 0.1205;
  CHECK(segment({test::resting(synth::ShapeKind::cylinder, {0.074, 0.074, 0.12}, 0, 0), upper}, "convex").objects == 1);
}

TEST_CASE("step cut: an outline step that a nearer object makes is not cut", "[clusters]") {
  // A 6 x 6 x 20 cm box, and 1.5 cm in front of it a box 8 cm tall that hides the lower half of its left
  // edge: the outline the camera sees steps 3 cm, but the view cannot tell what is behind the box in front.
  const std::vector<synth::Shape> shapes = {box_at({0.06, 0.06, 0.20}, {0, 0, 0}),
                                            box_at({0.10, 0.03, 0.08}, {-0.05, -0.06, 0})};
  const synth::Camera cam = test::side_camera(0.6);
  const synth::Table table;
  const Cloud cloud = synth::render(cam, shapes, &table);
  Settings s;
  s.grasp.method = "paper";
  const SceneResult r = compute_grasps(cloud, CameraFrame{}, s);
  const auto best = test::best_iou_per_label(cloud.labels, r.objects, 2);
  CHECK(r.objects.size() == 2);
  CHECK(best.at(2) > 0.9);
  // The tall box's own points, with no other object to hide anything: its outline steps.
  const auto tall = std::max_element(r.objects.begin(), r.objects.end(), [&](const ObjectResult& a, const ObjectResult& b) {
    const auto on = [&](const ObjectResult& o) {
      return std::count_if(o.indices.begin(), o.indices.end(), [&](std::uint32_t i) { return cloud.labels[i] == 2; });
    };
    return on(a) < on(b);
  });
  REQUIRE(tall != r.objects.end());
  CHECK(step_heights(cloud.points, tall->indices, r.table.plane, tall->indices, s.cluster).size() == 1);
  std::vector<std::uint32_t> above;
  for (std::uint32_t i = 0; i < cloud.labels.size(); ++i)
    if (cloud.labels[i] >= 2) above.push_back(i);
  CHECK(step_heights(cloud.points, tall->indices, r.table.plane, above, s.cluster).empty());
}

namespace {

// Flat things (synth::flat_things: lid, notebook, tray, card box) resting at (x, y) on the table, seen
// as the piles are (0.85 m away, `elevation_deg` above the table, the sensor's noise and quantization).
struct FlatScene {
  Cloud cloud;
  SceneResult result;
};
struct Thing {
  std::string name;
  double x, y, yaw_rad;
};
FlatScene flat_scene(const std::vector<Thing>& things, double elevation_deg,
                     const std::vector<std::string>& overrides = {}) {
  static const std::vector<synth::ObjectModel> models = synth::flat_things();
  std::vector<synth::Placed> placed;
  for (const Thing& t : things) {
    const auto m =
        std::find_if(models.begin(), models.end(), [&](const synth::ObjectModel& o) { return o.name == t.name; });
    REQUIRE(m != models.end());
    const Eigen::Matrix3d R = Eigen::AngleAxisd(t.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    placed.push_back({&*m, synth::rest(*m, R, t.x, t.y), "standing"});
  }
  const synth::Camera cam = synth::side_camera({0, 0.02, 0.04}, 0.85, elevation_deg * M_PI / 180);
  FlatScene f;
  f.cloud = synth::render_scene(cam, placed, synth::Table{}, synth::Sensor{});
  Settings s;
  s.grasp.method = "paper";
  for (const auto& o : overrides) apply_override(s, o);
  f.result = compute_grasps(f.cloud, CameraFrame{}, s);
  return f;
}

}  // namespace

TEST_CASE("flat cut: flat things side by side at different heights come apart, and not without the cut", "[clusters]") {
  // A card box (10 mm) against a notebook (12 mm), and another against a tray (15 mm), as rendered
  // piles_008 (seed 1) places them, 2-6 mm apart: where they meet, the taller one shows a wall of 2 to
  // 5 mm, no fold the convex split sees. From 35 to 55 degrees above the table.
  const std::vector<std::vector<Thing>> scenes = {
      {{"notebook", -0.0297, -0.0647, 0.167}, {"card_box", -0.0991, 0.0391, -0.963}},
      {{"tray", -0.1331, -0.1822, 0.949}, {"card_box", -0.2010, -0.1089, -2.821}}};
  // The convex split alone keeps the tray's pair one from every height, the notebook's from 35 degrees.
  for (const auto& scene : scenes)
    for (double elevation_deg : {35.0, 45.0, 55.0}) {
      INFO("scene " << (&scene - scenes.data()) << ", camera " << elevation_deg << " degrees above the table");
      const FlatScene cut = flat_scene(scene, elevation_deg);
      CHECK(cut.result.objects.size() == 2);
      for (const auto& [label, iou] : test::best_iou_per_label(cut.cloud.labels, cut.result.objects, 2)) {
        INFO("thing " << label);
        CHECK(iou > 0.85);
      }
      if (scene[0].name == "notebook" && elevation_deg > 40) continue;
      const FlatScene whole = flat_scene(scene, elevation_deg, {"cluster.flat_max_m=0"});
      REQUIRE(whole.result.objects.size() == 1);
      // The merged cluster's two levels: the card box's top, then the other's.
      Settings s;
      const std::vector<double> levels =
          flat_levels(whole.cloud.points, whole.cloud.width, whole.cloud.height, whole.result.objects[0].indices,
                      whole.result.table.plane, s.cluster);
      REQUIRE(levels.size() == 2);
      CHECK(levels[0] == Approx(0.010).margin(0.0015));
      CHECK(levels[1] == Approx(scene[0].name == "tray" ? 0.015 : 0.012).margin(0.0015));
      s.cluster.flat_step_m = 0.006;  // tops closer than this are one thing
      CHECK(flat_levels(whole.cloud.points, whole.cloud.width, whole.cloud.height, whole.result.objects[0].indices,
                        whole.result.table.plane, s.cluster)
                .empty());
    }
}

TEST_CASE("flat cut: one notebook, two side by side at one height, a lid and a box stay as they are", "[clusters]") {
  for (double elevation_deg : {35.0, 55.0}) {
    INFO("camera " << elevation_deg << " degrees above the table");
    CHECK(flat_scene({{"notebook", 0, 0, 0.3}}, elevation_deg).result.objects.size() == 1);
    CHECK(flat_scene({{"lid", 0, 0, 0}}, elevation_deg).result.objects.size() == 1);
    const std::vector<Thing> twins_at = {{"notebook", -0.0765, 0, 0}, {"notebook", 0.0765, 0, 0}};
    const FlatScene twins = flat_scene(twins_at, elevation_deg);
    const FlatScene twins_whole = flat_scene(twins_at, elevation_deg, {"cluster.flat_max_m=0"});
    CHECK(twins.result.objects.size() == twins_whole.result.objects.size());
  }
  // A box (not flat): no levels.
  Settings s;
  s.grasp.method = "paper";
  const synth::Table table;
  const Cloud on_table = synth::render(test::side_camera(0.6), {box_at({0.08, 0.06, 0.12}, {0, 0, 0})}, &table);
  const SceneResult r = compute_grasps(on_table, CameraFrame{}, s);
  REQUIRE(r.objects.size() == 1);
  CHECK(flat_levels(on_table.points, on_table.width, on_table.height, r.objects[0].indices, r.table.plane, s.cluster)
            .empty());
}

TEST_CASE("step cut: the shipped stacks (data/samples/stacks) come apart", "[clusters][samples]") {
  // stacks_006: a tomato soup can on a juice box on another, flush; stacks_009: a sugar box on a salt can.
  for (const char* name : {"stacks_006", "stacks_009"}) {
    INFO(name);
    const std::string file = test::source_path(std::string("data/samples/stacks/") + name + ".pcd");
    const test::Run cut = test::run_file(file, {});
    const auto best = test::best_iou_per_label(cut.loaded.cloud.labels, cut.result.objects, 2);
    std::size_t matched = 0, matched_without = 0;
    for (const auto& [label, iou] : best) matched += iou >= 0.5;
    const test::Run whole = test::run_file(file, {"cluster.step_min_m=0"});
    for (const auto& [label, iou] : test::best_iou_per_label(whole.loaded.cloud.labels, whole.result.objects, 2))
      matched_without += iou >= 0.5;
    CHECK(matched == best.size());
    CHECK(matched_without < matched);
  }
}

TEST_CASE("flat cut: the shipped pile's card boxes come apart from the notebook and the tray they touch",
          "[clusters][samples]") {
  // piles_008: a card box (10 mm) 2-6 mm from a notebook (12 mm), another from a tray (15 mm). Without
  // the cut each pair is one object, and neither card box is matched.
  const std::string file = test::source_path("data/samples/piles/piles_008.pcd");
  const nlohmann::json truth =
      nlohmann::json::parse(test::read_bytes(test::source_path("data/samples/piles/piles_008.truth.json")));
  std::vector<std::uint32_t> card_boxes;
  for (const nlohmann::json& o : truth.at("objects"))
    if (o.at("name") == "card_box") card_boxes.push_back(o.at("label").get<std::uint32_t>());
  REQUIRE(card_boxes.size() == 2);
  const test::Run cut = test::run_file(file, {});
  const test::Run whole = test::run_file(file, {"cluster.flat_max_m=0"});
  const auto best = test::best_iou_per_label(cut.loaded.cloud.labels, cut.result.objects, 2);
  const auto best_whole = test::best_iou_per_label(whole.loaded.cloud.labels, whole.result.objects, 2);
  for (std::uint32_t label : card_boxes) {
    INFO("card box " << label);
    CHECK(best.at(label) > 0.8);
    CHECK(best_whole.at(label) < 0.5);
  }
  std::size_t matched = 0, matched_whole = 0;
  for (const auto& [label, iou] : best) matched += iou >= 0.5;
  for (const auto& [label, iou] : best_whole) matched_whole += iou >= 0.5;
  CHECK(matched == matched_whole + 2);
}

TEST_CASE("low flat cut: the shipped pile's lid comes apart from the Mini drill it lies against",
          "[clusters][samples]") {
  // piles_000: a lid (8 mm tall, label 2) touches the Mini drill's part, which reaches higher: one cluster
  // the convex split keeps whole, not flat. The lid's level top, low above the table, is cut off with
  // its rim; without the cut the lid is matched only as the larger part of a merged object.
  const std::string file = test::source_path("data/samples/piles/piles_000.pcd");
  const nlohmann::json truth =
      nlohmann::json::parse(test::read_bytes(test::source_path("data/samples/piles/piles_000.truth.json")));
  REQUIRE(truth.at("objects").at(0).at("label") == 2);
  REQUIRE(truth.at("objects").at(0).at("name") == "lid");
  const test::Run cut = test::run_file(file, {});
  const test::Run whole = test::run_file(file, {"cluster.low_flat_max_m=0"});
  const auto best = test::best_iou_per_label(cut.loaded.cloud.labels, cut.result.objects, 2);
  const auto best_whole = test::best_iou_per_label(whole.loaded.cloud.labels, whole.result.objects, 2);
  CHECK(best.at(2) > 0.8);
  CHECK(best_whole.at(2) < 0.7);
  CHECK(best.at(2) > best_whole.at(2) + 0.1);
  CHECK(cut.result.objects.size() == whole.result.objects.size() + 1);
  // Every other object as it was: the cut takes nothing from them.
  for (const auto& [label, iou] : best_whole) {
    INFO("object " << label);
    if (label != 2) CHECK(best.at(label) >= iou - 1e-9);
  }
  // A shipped bowl (osd_learn33) and the shipped stacks keep their objects: their low bands are walls,
  // not level tops.
  for (const char* other : {"data/samples/real/osd_learn33.pcd", "data/samples/stacks/stacks_006.pcd"}) {
    INFO(other);
    CHECK(test::run_file(test::source_path(other), {}).result.objects.size() ==
          test::run_file(test::source_path(other), {"cluster.low_flat_max_m=0"}).result.objects.size());
  }
}

TEST_CASE("convex split: the shipped piles (data/samples/piles) come apart, their flat things found", "[clusters][samples]") {
  // Two piles of 15 and 12 objects, most touching a neighbour, seven of them flat things 8-15 mm tall
  // (one lid, 8 mm tall, is lost: most of its points lie within the table's 6 mm threshold).
  std::size_t objects = 0, matched = 0, euclid = 0, flat = 0, flat_matched = 0;
  for (const char* name : {"piles_000", "piles_001"}) {
    const std::string file = test::source_path(std::string("data/samples/piles/") + name + ".pcd");
    const test::Run convex = test::run_file(file, {});
    const test::Run paper = test::run_file(file, {"cluster.method=euclidean"});
    const nlohmann::json truth =
        nlohmann::json::parse(test::read_bytes(test::source_path(std::string("data/samples/piles/") + name + ".truth.json")));
    std::map<std::uint32_t, std::string> named;
    for (const nlohmann::json& o : truth.at("objects")) named[o.at("label").get<std::uint32_t>()] = o.at("name");
    const auto best = test::best_iou_per_label(convex.loaded.cloud.labels, convex.result.objects, 2);
    for (const auto& [label, iou] : best) {
      ++objects, matched += iou >= 0.5;
      const std::string& what = named.at(label);
      if (what == "lid" || what == "notebook" || what == "tray" || what == "card_box") ++flat, flat_matched += iou >= 0.5;
    }
    for (const auto& [label, iou] : test::best_iou_per_label(paper.loaded.cloud.labels, paper.result.objects, 2))
      euclid += iou >= 0.5;
  }
  CHECK(objects == 27);
  CHECK(flat == 7);
  CHECK(matched >= 25);
  CHECK(flat_matched >= 6);
  CHECK(euclid < 20);
}
