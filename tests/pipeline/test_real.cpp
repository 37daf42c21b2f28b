// The method on real sensor clouds (data/samples/real, see its README).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "fuzz/targets.hpp"
#include "geograsp/json.hpp"
#include "geograsp/errors.hpp"
#include "helpers.hpp"

using namespace geograsp;

namespace {

// The mOSD ground truth: labels 1..9 table, 20..29 first object, ...; each
// label is one segment. Recall: the share of object segments that some
// object matches with IoU >= 0.5.
double segmentation_recall(const test::Run& r) {
  const auto best = test::best_iou_per_label(r.loaded.cloud.labels, r.result.objects, 20);
  std::size_t matched = 0;
  for (const auto& [label, iou] : best) matched += iou >= 0.5;
  return double(matched) / double(best.size());
}

// The contact is one of the object's own points.
bool on_object(const test::Run& r, const ObjectResult& o, const Vec3& p) {
  for (std::uint32_t i : o.indices)
    if (r.loaded.cloud.points[i] == p) return true;
  return false;
}

}  // namespace

TEST_CASE("osd_learn33: every object of the scene gets a grasp on its own points (paper)", "[real]") {
  const test::Run r = test::run_file(test::sample("osd_learn33.pcd"), {"grasp.method=paper"});
  CHECK(r.result.table_source == "ransac");
  std::size_t with_grasp = 0;
  for (const ObjectResult& o : r.result.objects) {
    if (o.status != ObjectStatus::ok) continue;
    ++with_grasp;
    const Grasp& g = o.grasps.at(0);
    CHECK(on_object(r, o, g.contacts[0]));
    CHECK(on_object(r, o, g.contacts[1]));
    CHECK(g.width_m > 0.005);
    CHECK(g.width_m <= 0.177);
    // Across the object: q1 on the p1 side, q2 on the p2 side of the search direction.
    CHECK(o.initial.direction.dot(g.contacts[1] - g.contacts[0]) > 0);
    CHECK((g.contacts[0] - o.initial_points[0]).norm() <= o.area_radius_m + 1e-6);
    CHECK((g.contacts[1] - o.initial_points[1]).norm() <= o.area_radius_m + 1e-6);
  }
  // 3 of the 8: the others are blocked, objects 6 and 7 (behind objects 3 and 4 as the camera sees them) because their
  // contact lines run on behind those (grasp.occlusion_reach_m; without it 6 has a grasp too).
  CHECK(with_grasp >= 3);
  CHECK(segmentation_recall(r) >= 0.8);
  // Nearest first, among the objects that wait for none (pick_order.hpp: resting on another, blocked).
  std::vector<const ObjectResult*> free;
  for (int id : r.result.pick_order) {
    const ObjectResult& o = r.result.objects[std::size_t(id)];
    bool below = false;
    for (const ObjectResult& other : r.result.objects)
      below = below || std::count(other.rests_on.begin(), other.rests_on.end(), id) > 0;
    if (!below && o.blocked_by.empty()) free.push_back(&o);
  }
  for (std::size_t i = 1; i < free.size(); ++i)
    CHECK(free[i - 1]->distance_to_camera_m <= free[i]->distance_to_camera_m);
}

TEST_CASE("the OSD scenes are segmented like their ground truth by the paper's method", "[real]") {
  // osd_learn20's boxes are stacked: touching objects are one Euclidean cluster by design.
  double sum = 0;
  for (const char* f : {"osd_learn0.pcd", "osd_learn28.pcd", "osd_learn33.pcd", "osd_learn40.pcd"}) {
    INFO(f);
    const test::Run r = test::run_file(test::sample(f), {}, "config/paper.json");
    const double recall = segmentation_recall(r);
    CHECK(recall >= 0.6);
    sum += recall;
    for (const ObjectResult& o : r.result.objects) CHECK(!o.grasps.empty());
  }
  CHECK(sum / 4 >= 0.8);
}

TEST_CASE("the OSD scenes with cluster.method = convex: the stacked and touching objects come apart", "[real]") {
  // osd_learn20: two stacked boxes, one Euclidean cluster; osd_learn33: two of its eight objects touch.
  for (const char* f : {"osd_learn20.pcd", "osd_learn33.pcd"}) {
    INFO(f);
    const test::Run euclid = test::run_file(test::sample(f), {}, "config/paper.json");
    const test::Run convex = test::run_file(test::sample(f), {"grasp.method=paper", "cluster.method=convex"});
    CHECK(segmentation_recall(euclid) < 1.0);
    CHECK(segmentation_recall(convex) == 1.0);
    CHECK(convex.result.objects.size() > euclid.result.objects.size());
  }
  // osd_learn20 as an unorganized cloud (its valid points only): the projected split finds both boxes too.
  {
    const Cloud flat = test::without_grid(test::run_file(test::sample("osd_learn20.pcd")).loaded.cloud);
    Settings s;
    s.cluster.method = "convex";
    const SceneResult r = compute_grasps(flat, CameraFrame{}, s);
    CHECK(r.objects.size() == 2);
    for (const auto& [label, iou] : test::best_iou_per_label(flat.labels, r.objects, 20)) {
      INFO("OSD object " << label);
      CHECK(iou >= 0.5);
    }
  }
  // And no scene does worse.
  for (const char* f : {"osd_learn0.pcd", "osd_learn28.pcd", "osd_learn40.pcd"}) {
    INFO(f);
    CHECK(segmentation_recall(test::run_file(test::sample(f), {"grasp.method=paper", "cluster.method=convex"})) >=
          segmentation_recall(test::run_file(test::sample(f), {}, "config/paper.json")));
  }
}

TEST_CASE("a small object of 200-350 points is kept by every method: the split never loses an object", "[real]") {
  // osd_learn27 at a quarter of its resolution (every 4th row and column, 160 x 120): the left part of
  // the box half hidden behind the other (OSD label 30) keeps 245 points, 235 of them above the table.
  // The split cuts it into pieces each below cluster.min_points, which the split used to drop, losing
  // the object; a cluster whose pieces are all too small now stays whole. (The hidden box's right part,
  // label 31, 49 points, is below min_points for every method.)
  for (const char* method : {"euclidean", "convex"}) {
    INFO(method);
    const test::Run r = test::run_file(test::sample("osd_learn27_quarter.pcd"), {std::string("cluster.method=") + method});
    const auto& labels = r.loaded.cloud.labels;
    std::map<std::uint32_t, std::size_t> size;
    for (std::uint32_t l : labels) size[l] += l >= 20;
    REQUIRE(size.at(30) >= 200);
    REQUIRE(size.at(30) <= 350);
    const auto best = test::best_iou_per_label(labels, r.result.objects, 20);
    for (const auto& [label, iou] : best) {
      if (size.at(label) < 200) continue;
      INFO("OSD object " << label << ", " << size.at(label) << " points");
      CHECK(iou >= 0.5);
    }
    CHECK(r.result.objects.size() == 2);
  }
}

namespace {

// The share of the largest Euclidean object's points that the convex object holding most of them holds.
double kept_whole(const test::Run& euclid, const test::Run& convex) {
  const auto& whole = euclid.result.objects.at(0).indices;  // largest first
  std::vector<std::uint32_t> in_whole(euclid.loaded.cloud.size(), 0);
  for (std::uint32_t i : whole) in_whole[i] = 1;
  std::size_t best = 0;
  for (const ObjectResult& o : convex.result.objects) {
    std::size_t n = 0;
    for (std::uint32_t i : o.indices) n += in_whole[i];
    best = std::max(best, n);
  }
  return double(best) / double(whole.size());
}

}  // namespace

TEST_CASE("cluster.method = convex keeps a mug with its handle one object: the pieces that hang rejoin", "[real]") {
  // PCL's mug scene (organized) and gpd's (unorganized: projected onto a grid), with the default
  // segmentation (convex, 6 mm table threshold). The split cuts the handle (and gpd's mug's inside) off
  // along concave folds; the cut pieces hang beside the body, the table seen below them, and join it
  // again.
  for (const char* f : {"table_scene_mug_stereo_textured.pcd", "gpd_table_mug.pcd"}) {
    INFO(f);
    const test::Run euclid = test::run_file(test::sample(f), {"grasp.method=paper", "cluster.method=euclidean"});
    const test::Run convex = test::run_file(test::sample(f), {"grasp.method=paper"});
    const test::Run cut = test::run_file(test::sample(f), {"grasp.method=paper", "cluster.hang_lift_m=0"});
    CHECK(kept_whole(euclid, convex) >= 0.97);
    CHECK(kept_whole(euclid, cut) < 0.96);
  }
}

TEST_CASE("osd scenes, completed (the default): a grasp across each object, or too wide for the hand", "[real]") {
  for (const char* f : {"osd_learn0.pcd", "osd_learn28.pcd", "osd_learn33.pcd", "osd_learn40.pcd"}) {
    INFO(f);
    const test::Run r = test::run_file(test::sample(f));
    std::size_t with_grasp = 0, flat = 0;
    for (const ObjectResult& o : r.result.objects) {
      INFO("object " << o.id << " " << to_string(o.status) << " " << o.message);
      // Flat things lying on the table (osd_learn40's, 4-11 mm tall, their edges' strays up to 2 cm)
      // leave nothing to grasp above the fingertips' clearance: no line fits, and no pair passes the
      // completed method's filters (no_valid_pair; its grasp is the paper's initial points).
      float height_m = 0;
      for (std::uint32_t i : o.indices)
        height_m = std::max(height_m, r.result.table.plane.signed_distance(r.result.points_camera[i]));
      INFO("height " << height_m);
      if (o.status != ObjectStatus::ok && o.status != ObjectStatus::too_wide && height_m < 0.025f) {
        ++flat;
        continue;
      }
      // Or blocked: no grasp's hand clears its neighbours and the table (these boxes touch).
      CHECK((o.status == ObjectStatus::ok || o.status == ObjectStatus::too_wide || o.status == ObjectStatus::blocked));
      if (o.status == ObjectStatus::blocked) CHECK(o.grasps_rejected > 0);
      if (o.grasps.empty()) continue;
      ++with_grasp;
      const Grasp& g = o.grasps[0];
      CHECK(g.width_m <= 0.177);
      // The line passes near the object's completed centre, across the main axis; or (grasp.level_lines,
      // when no hand across it clears the scene) in a level slice through the centre.
      const Vec3 u = (g.contacts[1] - g.contacts[0]).normalized();
      const Vec3 r_c = o.axis.centroid - g.contacts[0];
      CHECK((r_c - r_c.dot(u) * u).norm() < 0.03f);
      CHECK((std::abs(u.dot(o.axis.axis)) < 0.05f || std::abs(u.dot(r.result.table.plane.normal)) < 1e-3f));
      // Level with the table (grasp.line_max_tilt_rad), the tips above it.
      CHECK(std::abs(u.dot(r.result.table.plane.normal)) <= std::sin(0.175f) + 1e-4f);
      for (const Vec3& p : g.contacts) CHECK(r.result.table.plane.signed_distance(p) > 0.012f);
    }
    std::size_t blocked = 0;
    for (const ObjectResult& o : r.result.objects) blocked += o.status == ObjectStatus::blocked;
    CHECK(with_grasp + blocked + 1 + flat >= r.result.objects.size());
  }
}

TEST_CASE("labels: 1 on the table, 2 + k on object k", "[real]") {
  const test::Run r = test::run_file(test::sample("osd_learn0.pcd"));
  std::size_t table = 0, agree = 0;
  for (std::uint32_t i = 0; i < r.loaded.cloud.size(); ++i) {
    if (r.result.labels[i] != 1) continue;
    ++table;
    agree += r.loaded.cloud.labels[i] >= 1 && r.loaded.cloud.labels[i] <= 9;
  }
  CHECK(table > 50000);
  CHECK(double(agree) / double(table) > 0.95);
  for (const ObjectResult& o : r.result.objects)
    for (std::uint32_t i : o.indices) REQUIRE(r.result.labels[i] == std::uint32_t(2 + o.id));
}

TEST_CASE("point_label: cropped, none, table, object k", "[real]") {
  // A crop that keeps the nearer half: the farther points are cropped, not merely unlabelled.
  const test::Run r = test::run_file(test::sample("osd_learn0.pcd"), {"crop.max_z_m=1.0"});
  std::size_t counts[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < r.result.labels.size(); ++i) {
    const PointLabel p = point_label(r.result, i);
    ++counts[p.kind];
    const Vec3& q = r.result.points_camera[i];
    if (p.kind == PointLabel::cropped) CHECK((!is_finite(q) || q.z() > 1.0f));
    if (p.kind == PointLabel::none) CHECK(r.result.labels[i] == 0);
    if (p.kind == PointLabel::table) CHECK(r.result.labels[i] == 1);
    if (p.kind == PointLabel::object) CHECK(r.result.labels[i] == std::uint32_t(2 + p.object_id));
  }
  for (std::size_t k = 0; k < 4; ++k) CHECK(counts[k] > 0);
  CHECK(counts[PointLabel::cropped] + counts[PointLabel::none] ==
        std::size_t(std::count(r.result.labels.begin(), r.result.labels.end(), 0u)));
  CHECK_THROWS_AS(point_label(r.result, r.result.labels.size()), Error);
}

TEST_CASE("isolated objects: no table, the whole cloud is one object", "[real]") {
  const test::Run milk = test::run_file(test::sample("milk.pcd"));
  CHECK(milk.result.table_source == "fallback");
  REQUIRE(milk.result.objects.size() == 1);
  CHECK(milk.result.objects[0].status == ObjectStatus::ok);
  CHECK(milk.result.table_normal == Vec3(0, -1, 0));
  const test::Run off = test::run_file(test::sample("milk.pcd"), {"table.enabled=false"});
  CHECK(off.result.table_source == "disabled");
  CHECK(off.result.objects.size() == 1);
  // A z-up cloud with its camera pose: the table normal is the frame's +z.
  const test::Run haf = test::run_file(test::sample("haf_object1_zup.pcd"), {}, "config/haf-object-zup.json");
  CHECK(haf.result.table_source == "fallback");
  REQUIRE(haf.result.objects.size() == 1);
  CHECK(haf.result.objects[0].status == ObjectStatus::ok);
  CHECK(haf.result.table_normal.isApprox(haf.result.frame.up_camera->normalized()));
}

TEST_CASE("z-up robot-frame scene with a camera pose", "[real]") {
  const test::Run r = test::run_file(test::sample("haf_table1_zup.pcd"), {}, "config/haf-zup.json");
  CHECK(r.result.table_source == "ransac");
  // The table normal, mapped back to the z-up frame, is +z.
  const Eigen::Vector3d up = r.result.frame.T_camera_cloud.linear().transpose() * r.result.table_normal.cast<double>();
  CHECK(up.z() > 0.99);
  CHECK(r.result.objects.size() >= 6);
}

TEST_CASE("completed: the cutting plane meets every object (its mirror plane stays within what is seen of it)",
          "[real]") {
  // A mirror plane behind the seen points along its normal put the copy apart from them, and the
  // completed centre in the gap between: 3 of haf_table1_zup's 13 objects and one of clear_7's had
  // no point near the cutting plane (and 20 of the 140 objects found in OSD's learn split).
  const std::vector<test::Run> runs = {
      test::run_file(test::sample("haf_table1_zup.pcd"), {}, "config/haf-zup.json"),
      test::run_file(test::source_path("data/samples/scenes/clear_7.pcd"))};
  for (const test::Run& r : runs) {
    INFO(r.loaded.path);
    CHECK(r.result.objects.size() >= 7);
    for (const ObjectResult& o : r.result.objects) {
      INFO("object " << o.id << " " << to_string(o.status) << " " << o.message);
      CHECK(o.cutting_points > 0);
      // A grasp, or none whose hand clears the scene (grasp.clearance; the cut is what this test is about).
      CHECK((o.status == ObjectStatus::ok || o.status == ObjectStatus::blocked));
    }
  }
}

TEST_CASE("VIEWPOINT: a viewer convention is ignored, a real pose is honoured", "[real]") {
  const test::Run mug = test::run_file(test::sample("table_scene_mug_stereo_textured.pcd"));
  CHECK(mug.result.frame.source == "viewpoint_ignored");
  CHECK_FALSE(mug.result.warnings.empty());
  CHECK_FALSE(mug.result.objects.empty());
  const test::Run forced =
      test::run_file(test::sample("table_scene_mug_stereo_textured.pcd"), {"input.viewpoint=honour"});
  CHECK(forced.result.frame.source == "viewpoint");
  CHECK(forced.result.cropped.empty());  // everything behind the camera

  // A cloud written in a rotated frame with its true sensor pose in VIEWPOINT
  // gives the same grasps as the camera-frame original.
  LoadedCloud rotated = read_cloud(test::sample("osd_learn0.pcd"));
  const Eigen::Isometry3d T_cloud_sensor(Eigen::Translation3d(0.1, -0.2, 0.3) *
                                         Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  for (Vec3& p : rotated.cloud.points) p = (T_cloud_sensor * p.cast<double>()).cast<float>();
  rotated.T_cloud_sensor = T_cloud_sensor;
  rotated.has_viewpoint = true;
  Settings s;
  const SceneResult a = compute_grasps(rotated.cloud, camera_frame(rotated, s.input), s);
  const test::Run b = test::run_file(test::sample("osd_learn0.pcd"));
  CHECK(a.frame.source == "viewpoint");
  REQUIRE(a.objects.size() == b.result.objects.size());
  for (std::size_t k = 0; k < a.objects.size(); ++k) {
    const double na = double(a.objects[k].indices.size()), nb = double(b.result.objects[k].indices.size());
    CHECK(std::abs(na - nb) <= 0.01 * nb);
    CHECK(a.objects[k].status == b.result.objects[k].status);
    REQUIRE(a.objects[k].grasps.size() == b.result.objects[k].grasps.size());
    if (!a.objects[k].grasps.empty())
      CHECK((a.objects[k].grasps[0].contacts[0] - b.result.objects[k].grasps[0].contacts[0]).norm() < 0.005f);
  }
}

TEST_CASE("same input, same output", "[real][determinism]") {
  for (const char* f : {"osd_learn33.pcd", "gpd_table_mug.pcd"}) {
    const test::Run a = test::run_file(test::sample(f), {"output.timings=false"});
    const test::Run b = test::run_file(test::sample(f), {"output.timings=false"});
    CHECK(scene_json(a.loaded, a.result, a.settings).dump() == scene_json(b.loaded, b.result, b.settings).dump());
  }
}

TEST_CASE("degenerate clouds give a status, never a crash", "[real][bad-input]") {
  Settings s;
  auto one_object = [&](const std::vector<Vec3>& pts) {
    Cloud c;
    c.points = pts;
    c.width = std::uint32_t(pts.size());
    return compute_grasps(c, CameraFrame{}, s);
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Non-finite only.
  SceneResult r = one_object(std::vector<Vec3>(100, Vec3(nan, nan, nan)));
  CHECK(r.objects.empty());
  CHECK(r.warnings.at(0).find("no finite point") != std::string::npos);
  // A single point.
  r = one_object({Vec3(0, 0, 1)});
  REQUIRE(r.objects.size() == 1);
  CHECK(r.objects[0].status == ObjectStatus::too_few_points);
  // Two points, repeated points, a line.
  r = one_object({Vec3(0, 0, 1), Vec3(0.01f, 0, 1)});
  CHECK(r.objects.at(0).status == ObjectStatus::too_few_points);
  r = one_object(std::vector<Vec3>(500, Vec3(0.1f, 0.1f, 1)));
  CHECK(r.objects.at(0).status == ObjectStatus::degenerate);
  std::vector<Vec3> line;
  for (int i = 0; i < 500; ++i) line.push_back(Vec3(0.001f * i, 0, 1));
  r = one_object(line);
  REQUIRE(r.objects.size() == 1);
  CHECK(r.objects[0].status != ObjectStatus::ok);
  CHECK_FALSE(r.objects[0].message.empty());
  // A table and nothing on it.
  {
    const synth::Camera cam = test::side_camera(0.5);
    const synth::Table table;
    const SceneResult empty = compute_grasps(synth::render(cam, {}, &table), CameraFrame{}, s);
    CHECK(empty.table_source == "ransac");
    CHECK(empty.objects.empty());
    CHECK(empty.pick_order.empty());
    CHECK(empty.warnings.at(0).find("no object") != std::string::npos);
  }
  // Out of range: millimetres instead of metres.
  std::vector<Vec3> mm;
  for (int i = 0; i < 500; ++i) mm.push_back(Vec3(float(i), 0, 800));
  r = one_object(mm);
  CHECK(r.objects.empty());
  CHECK(r.warnings.at(0).find("metres") != std::string::npos);
}

// Issue "hostile input": shapes with nothing sensible to grasp give a status and
// a message, and no NaN anywhere in the grasps or the JSON.
TEST_CASE("degenerate geometry: a status and a message, never NaN", "[real][bad-input]") {
  using geograsp::synth::ShapeKind;
  const geograsp::synth::Table table;
  Settings s;
  s.output.timings = false;
  auto run = [&](const Cloud& cloud, const Settings& settings) {
    LoadedCloud loaded;
    loaded.cloud = cloud;
    const SceneResult r = compute_grasps(loaded.cloud, CameraFrame{}, settings);
    CHECK_NOTHROW(fuzz::check_scene(r, scene_json(loaded, r, settings)));
    for (const auto& o : r.objects)
      if (o.status != ObjectStatus::ok) CHECK_FALSE(o.message.empty());
    return r;
  };
  const synth::Camera cam = test::side_camera(0.5);

  SECTION("a flat card standing on the table, facing the camera: one plane") {
    const SceneResult r = run(synth::render(cam, {test::resting(ShapeKind::box, {0.10, 0.001, 0.08}, 0, 0)}, &table), s);
    REQUIRE(r.objects.size() == 1);
    CHECK(r.objects[0].grasps.size() >= 1);
  }
  SECTION("the card alone, no table: every point in one plane") {
    Cloud card;
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 30; ++j) card.points.push_back(Vec3(-0.05f + 0.0025f * i, -0.04f + 0.0025f * j, 0.6f));
    card.width = std::uint32_t(card.points.size());
    Settings no_table = s;
    no_table.table.enabled = false;
    const SceneResult r = run(card, no_table);
    REQUIRE(r.objects.size() == 1);
  }
  SECTION("a pencil lying on the table: nearly a line") {
    const SceneResult r = run(
        synth::render(cam, {test::resting(ShapeKind::cylinder, {0.006, 0.006, 0.17}, M_PI / 2, 0.3)}, &table), s);
    for (const auto& o : r.objects) CHECK(o.status != ObjectStatus::degenerate);
  }
  SECTION("two points and nothing else") {
    Cloud two;
    two.points = {Vec3(0, 0, 0.6f), Vec3(0.02f, 0, 0.6f)};
    two.width = 2;
    Settings tiny = s;
    tiny.cluster.min_points = 1;
    tiny.grasp.min_object_points = 1;
    tiny.grasp.outlier_neighbours = 1;
    tiny.table.enabled = false;
    const SceneResult r = run(two, tiny);
    REQUIRE(r.objects.size() == 1);
    CHECK(r.objects[0].status != ObjectStatus::ok);
  }
  SECTION("a box wider than the hand opens") {
    Settings no_table = s;  // a pre-segmented object: a box this big hides most of the table
    no_table.table.enabled = false;
    const SceneResult r =
        run(synth::render(cam, {test::resting(ShapeKind::box, {0.36, 0.36, 0.36}, 0, 0)}, nullptr), no_table);
    REQUIRE(r.objects.size() == 1);
    CHECK(r.objects[0].status == ObjectStatus::too_wide);
    CHECK(r.objects[0].message.find("wider than 0.177 m") != std::string::npos);
    CHECK(r.objects[0].grasps.empty());
  }
  SECTION("an object cut by the image border") {
    synth::Camera narrow = cam;
    narrow.width = 330;  // the image ends at the middle of the object
    const SceneResult r =
        run(synth::render(narrow, {test::resting(ShapeKind::cylinder, {0.07, 0.07, 0.12}, 0, 0)}, &table), s);
    REQUIRE(r.objects.size() == 1);
    CHECK(r.objects[0].grasps.size() >= 1);
  }
}

TEST_CASE("points held elsewhere (PointsView, packed or padded) give the cloud's result", "[real]") {
  const LoadedCloud in = read_cloud(test::sample("osd_learn33.pcd"));
  const Settings s;
  const SceneResult from_cloud = compute_grasps(in.cloud, camera_frame(in, s.input), s);
  // Padded as PCL's PointXYZ: four floats per point, the fourth not a coordinate.
  std::vector<float> padded(4 * in.cloud.size(), 7.0f);
  for (std::size_t i = 0; i < in.cloud.size(); ++i)
    for (int k = 0; k < 3; ++k) padded[4 * i + std::size_t(k)] = in.cloud.points[i][k];
  const PointsView views[] = {view_of(in.cloud),
                              PointsView{padded.data(), in.cloud.size(), 4, in.cloud.width, in.cloud.height}};
  for (const PointsView& view : views) {
    INFO("stride " << view.stride);
    const SceneResult r = compute_grasps(view, camera_frame(view, std::nullopt, s.input), s);
    // Bit for bit (NaN pixels included, which == would call different).
    REQUIRE(r.points_camera.size() == from_cloud.points_camera.size());
    CHECK(std::memcmp(r.points_camera.data(), from_cloud.points_camera.data(), r.points_camera.size() * sizeof(Vec3)) == 0);
    CHECK(r.labels == from_cloud.labels);
    REQUIRE(r.objects.size() == from_cloud.objects.size());
    for (std::size_t k = 0; k < r.objects.size(); ++k) {
      CHECK(r.objects[k].status == from_cloud.objects[k].status);
      REQUIRE(r.objects[k].grasps.size() == from_cloud.objects[k].grasps.size());
      for (std::size_t g = 0; g < r.objects[k].grasps.size(); ++g)
        CHECK(r.objects[k].grasps[g].contacts == from_cloud.objects[k].grasps[g].contacts);
    }
  }
}

TEST_CASE("convex on a rough scene: a boundary must turn by more than its cluster's own roughness",
          "[real][clusters]") {
  // haf_table1_zup's lumpy objects: their normals turn by a median of 13-22 degrees between pixels 4
  // apart (OSD's objects 8-12), and at the pixel's scale alone the split cuts a ring-shaped one into five
  // pieces and a standing one into two. PCL's LCCP gives 12 objects; Euclidean clusters 11, merging
  // two pairs of touching objects.
  const std::string haf = test::sample("haf_table1_zup.pcd");
  const test::Run whole = test::run_file(haf, {}, "config/haf-zup.json");
  const test::Run pixel = test::run_file(haf, {"cluster.roughness_factor=0"}, "config/haf-zup.json");
  CHECK(whole.result.objects.size() >= 12);
  CHECK(whole.result.objects.size() <= 13);
  CHECK(pixel.result.objects.size() >= whole.result.objects.size() + 4);
  // A rendered bunny lying on its side, one object by its truth: whole, where the pixel's scale cuts it.
  const std::string bunny = test::source_path("data/samples/objects/bunny_lying_x.pcd");
  CHECK(test::run_file(bunny).result.objects.size() == 1);
  CHECK(test::run_file(bunny, {"cluster.roughness_factor=0"}).result.objects.size() == 2);
}
