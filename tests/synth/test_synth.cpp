// The bundled object set's generator: determinism, the sensor model, meshes,
// the ground truth, and the scorer's verdicts on constructed grasps.
#include <catch2/catch.hpp>
#include <filesystem>

#include "geograsp/pipeline.hpp"
#include "synth/objects.hpp"
#include "eval/truth.hpp"
#include "helpers.hpp"

using namespace geograsp;
using namespace geograsp::synth;
using Eigen::Vector3d;
namespace fs = std::filesystem;

TEST_CASE("synth: regenerating the bundled set gives byte-identical files", "[synth]") {
  test::TempDir tmp;
  fs::create_directory_symlink(test::source_path("data/samples/meshes"), tmp.file("meshes"));
  // Under the sanitizers (ten times slower) every 8th object cloud, each as the full run makes it.
  const int every = GEOGRASP_SYNTH_EVERY;
  for (const std::string set : {"objects", "scenes"}) {
    const std::string cmd = std::string(GEOGRASP_SYNTH) + " " + set + " " + tmp.file(set) + " --meshes " +
                            tmp.file("meshes") + (set == "objects" ? " --every " + std::to_string(every) : "") +
                            " > /dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::size_t files = 0, bundled = 0;
    for (const auto& e : fs::directory_iterator(test::source_path("data/samples/" + set))) {
      const std::string name = e.path().filename().string();
      ++bundled;
      if (!fs::exists(tmp.file(set + "/" + name)) && set == "objects" && every > 1) continue;
      INFO(set << "/" << name);
      CHECK(test::read_bytes(e.path().string()) == test::read_bytes(tmp.file(set + "/" + name)));
      ++files;
    }
    const long made = std::distance(fs::directory_iterator(tmp.file(set)), fs::directory_iterator{});
    CHECK(made == long(files));
    // Each cloud has its truth file: clouds made = ceil(bundled clouds / every).
    const std::size_t divisor = set == "objects" ? std::size_t(every) : 1;
    CHECK(files / 2 == (bundled / 2 + divisor - 1) / divisor);
  }
}

TEST_CASE("synth: the clutter set's first scenes regenerate byte for byte, its objects apart", "[synth][clutter]") {
  test::TempDir tmp;
  fs::create_directory_symlink(test::source_path("data/samples/meshes"), tmp.file("meshes"));
  // Under the sanitizers (ten times slower) the first scene only, and two seeds' placements.
  const bool quick = GEOGRASP_SYNTH_EVERY > 1;
  const std::string cmd = std::string(GEOGRASP_SYNTH) + " clutter " + tmp.file("clutter") + " --count " +
                          (quick ? "1" : "2") + " --meshes " + tmp.file("meshes") + " > /dev/null";
  REQUIRE(std::system(cmd.c_str()) == 0);
  for (const char* name : {"clutter_000.pcd", "clutter_000.truth.json", "clutter_001.pcd", "clutter_001.truth.json"}) {
    if (quick && std::string(name).find("001") != std::string::npos) continue;
    INFO(name);
    CHECK(test::read_bytes(test::source_path(std::string("data/samples/clutter/") + name)) ==
          test::read_bytes(tmp.file(std::string("clutter/") + name)));
  }
  // The placement: 3-6 objects, none overlapping another.
  const std::vector<ObjectModel> cat = catalogue(test::source_path("data/samples/meshes"));
  for (std::uint64_t seed = 1; seed < (quick ? 3u : 6u); ++seed) {
    const std::vector<Placed> placed = clutter_scene(cat, seed);
    CHECK(placed.size() >= 3);
    CHECK(placed.size() <= 6);
    for (std::size_t a = 0; a < placed.size(); ++a)
      for (std::size_t b = a + 1; b < placed.size(); ++b)
        CHECK(object_gap(placed[a], surface_samples(*placed[a].model), placed[b], surface_samples(*placed[b].model)) >
              0.001);
  }
}

TEST_CASE("synth: the shipped stacks' and piles' first scenes regenerate byte for byte", "[synth]") {
  test::TempDir tmp;
  fs::create_directory_symlink(test::source_path("data/samples/meshes"), tmp.file("meshes"));
  // Under the sanitizers the stacks only: a crowded pile takes seconds to place (the piles' own test places one).
  for (const std::string kind : {"stacks", "piles"}) {
    if (kind == "piles" && GEOGRASP_SYNTH_EVERY > 1) continue;
    const std::string cmd = std::string(GEOGRASP_SYNTH) + " " + kind + " " + tmp.file(kind) + " --count 1 --seed 1 --meshes " +
                            tmp.file("meshes") + " > /dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    for (const std::string name : {kind + "_000.pcd", kind + "_000.truth.json"}) {
      INFO(name);
      CHECK(test::read_bytes(test::source_path("data/samples/" + kind + "/" + name)) ==
            test::read_bytes(tmp.file(kind + "/" + name)));
    }
  }
}

TEST_CASE("synth: stacks rest flush on one another, none overlapping, within 0.35 m", "[synth]") {
  const std::vector<ObjectModel> cat = catalogue(test::source_path("data/samples/meshes"));
  std::size_t on_another = 0;
  for (std::uint64_t seed = 1; seed < 6; ++seed) {
    const std::vector<Placed> placed = stack_scene(cat, seed);
    REQUIRE(placed.size() >= 2);
    CHECK(placed.size() == stack_scene(cat, seed).size());  // deterministic
    for (std::size_t a = 0; a < placed.size(); ++a) {
      double low = 1e9, high = -1e9;
      for (const Vector3d& s : surface_samples(*placed[a].model)) {
        const double z = (placed[a].T_world_object * s).z();
        low = std::min(low, z), high = std::max(high, z);
      }
      CHECK(high <= 0.3501);
      CHECK(low >= -1e-6);
      bool rests = low < 1e-3;  // on the table, or 0.5 mm above the top of another
      for (std::size_t b = 0; b < placed.size(); ++b) {
        if (b == a) continue;
        CHECK(object_gap(placed[a], surface_samples(*placed[a].model), placed[b], surface_samples(*placed[b].model)) >
              0.0002);
        double top = -1e9;
        for (const Vector3d& s : surface_samples(*placed[b].model)) top = std::max(top, (placed[b].T_world_object * s).z());
        if (low > 1e-3 && std::abs(low - top - 0.0005) < 1e-4) rests = true, ++on_another;
      }
      CHECK(rests);
    }
  }
  CHECK(on_another >= 5);
}

TEST_CASE("synth: piles hold 10-20 objects, 2-4 of them flat, none overlapping, most touching", "[synth]") {
  // The primitives only: a mesh's surface distance makes a crowded pile slow to place.
  const std::vector<ObjectModel> cat = catalogue(""), flats = flat_things();
  std::size_t objects = 0, touching = 0;
  // Under the sanitizers (ten times slower) one pile; a crowded one takes seconds to place.
  const std::uint64_t seeds = GEOGRASP_SYNTH_EVERY > 1 ? 1 : 2;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const std::vector<Placed> placed = pile_scene(cat, flats, seed);
    CHECK(placed.size() >= 8);  // 10-20 drawn; a crowded table may leave a few out
    CHECK(placed.size() <= 20);
    std::vector<std::vector<Vector3d>> samples;
    for (const Placed& p : placed) samples.push_back(surface_samples(*p.model));
    std::vector<double> nearest(placed.size(), 1e9);
    for (std::size_t a = 0; a < placed.size(); ++a)
      for (std::size_t b = a + 1; b < placed.size(); ++b) {
        const double gap = object_gap(placed[a], samples[a], placed[b], samples[b]);
        nearest[a] = std::min(nearest[a], gap), nearest[b] = std::min(nearest[b], gap);
      }
    std::size_t flat = 0;
    for (std::size_t a = 0; a < placed.size(); ++a) {
      flat += std::any_of(flats.begin(), flats.end(), [&](const ObjectModel& f) { return f.name == placed[a].model->name; });
      CHECK(nearest[a] > 0.001);
      touching += nearest[a] < 0.0065;
    }
    CHECK(flat >= 2);
    CHECK(flat <= 4);
    objects += placed.size();
  }
  CHECK(touching * 2 > objects);
}

TEST_CASE("synth: flush pairs are boxes in one pose, a level face 0.5-1 mm from the other's", "[synth]") {
  const std::vector<ObjectModel> cat = catalogue(test::source_path("data/samples/meshes"));
  std::size_t pairs = 0;
  for (std::uint64_t seed = 1; seed < 6; ++seed) {
    const std::vector<Placed> placed = pair_scene(cat, seed);
    REQUIRE(placed.size() >= 2);
    for (std::size_t a = 0; a < placed.size(); ++a) {
      CHECK(placed[a].model->category == "box");
      for (std::size_t b = a + 1; b < placed.size(); ++b) {
        const double gap = object_gap(placed[a], surface_samples(*placed[a].model), placed[b],
                                      surface_samples(*placed[b].model));
        if (gap < 0.005) {
          ++pairs;
          CHECK(gap > 0.0003);
          CHECK(gap < 0.0012);
          CHECK(placed[a].T_world_object.linear().isApprox(placed[b].T_world_object.linear(), 1e-9));
          // The truth's group: twin when it is the same box twice.
          CHECK(placed[a].group == placed[b].group);
          CHECK(placed[a].group == (placed[a].model == placed[b].model ? "twin" : "different"));
        } else {
          CHECK(gap > 0.01);  // pairs and singles stand apart
        }
      }
    }
  }
  CHECK(pairs >= 5);
  // A box alone is "alone", and the truth file carries the groups.
  const std::vector<Placed> placed = pair_scene(cat, 1);
  const nlohmann::json truth = truth_json(Camera{}, placed, Table{}, Sensor{}, "meshes");
  REQUIRE(truth.at("objects").size() == placed.size());
  for (std::size_t k = 0; k < placed.size(); ++k) {
    CHECK((placed[k].group == "twin" || placed[k].group == "different" || placed[k].group == "alone"));
    CHECK(truth.at("objects")[k].at("group") == placed[k].group);
  }
}

TEST_CASE("synth: the sensor model's noise, quantization and dropouts", "[synth]") {
  // A wall 0.8 m in front of the camera, then tilted 85 degrees.
  ObjectModel wall{"wall", "box", Vector3d(2, 0.01, 2), {}, "", 1};
  Shape s;
  s.kind = ShapeKind::box;
  s.size_m = Vector3d(2, 0.01, 2);
  wall.parts = {s};
  Camera cam;  // looks along world +z from the origin
  Table none;
  none.size_x_m = none.size_y_m = 0;
  Placed p{&wall, Eigen::Isometry3d::Identity(), ""};
  p.T_world_object.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()).toRotationMatrix();
  p.T_world_object.translation() = Vector3d(0, 0, 0.805);  // front face at 0.8 m
  Sensor sensor;
  const Cloud cloud = render_scene(cam, {p}, none, sensor);
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (const Vec3& q : cloud.points) {
    if (!is_finite(q)) continue;
    const double e = double(q.z()) - 0.8;
    sum += e, sum2 += e * e, ++n;
    const double disparity = 1.0 / double(q.z()) / sensor.quantization_m_per_m2;  // on the disparity grid
    if (std::abs(disparity - std::round(disparity)) > 1e-3) FAIL_CHECK("depth " << q.z() << " off the grid");
  }
  REQUIRE(n > 250000);
  const double sigma = std::sqrt(sum2 / double(n) - std::pow(sum / double(n), 2));
  CHECK(sigma == Approx(sensor.noise_m_per_m2 * 0.64).epsilon(0.1));
  // Another seed, other noise; the same seed, the same cloud.
  Sensor other = sensor;
  other.seed = 2;
  CHECK(render_scene(cam, {p}, none, other).points != cloud.points);
  CHECK(render_scene(cam, {p}, none, sensor).points == cloud.points);
  // Grazing: tilted 75 degrees, the wall meets many rays at more than 80 degrees: no returns there.
  p.T_world_object.linear() = Eigen::AngleAxisd(M_PI / 2 + 75 * M_PI / 180, Vector3d::UnitX()).toRotationMatrix();
  const Vector3d normal = p.T_world_object.linear() * Vector3d::UnitY();
  Sensor exact = sensor;
  exact.enabled = false;
  const Cloud all = render_scene(cam, {p}, none, exact), kept = render_scene(cam, {p}, none, sensor);
  std::size_t grazing = 0, returned = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!is_finite(all.points[i])) continue;
    const double angle = std::acos(std::abs(all.points[i].cast<double>().normalized().dot(normal)));
    if (angle > sensor.grazing_max_rad + 0.01) grazing++, returned += is_finite(kept.points[i]);
  }
  CHECK(grazing > 5000);
  CHECK(returned == 0);
}

TEST_CASE("synth: meshes ray-cast like the primitive they approximate", "[synth]") {
  // A box as 12 triangles against the analytic box.
  Mesh m;
  const double hx = 0.05, hy = 0.03, hz = 0.08;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? hx : -hx, i & 2 ? hy : -hy, i & 4 ? hz : -hz});
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  m.build();
  double volume = 0;
  CHECK(m.volume_centroid(&volume).norm() < 1e-12);
  CHECK(volume == Approx(8 * hx * hy * hz));
  Shape mesh, box;
  mesh.kind = ShapeKind::mesh, mesh.mesh = std::make_shared<Mesh>(m);
  box.kind = ShapeKind::box, box.size_m = Vector3d(2 * hx, 2 * hy, 2 * hz);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 500; ++k) {
    const Vector3d o = 0.5 * Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Vector3d d = (Vector3d(0.04 * u(rng), 0.02 * u(rng), 0.06 * u(rng)) - o).normalized();
    Vector3d n1, n2;
    const double t1 = intersect(mesh, o, d, &n1), t2 = intersect(box, o, d, &n2);
    REQUIRE(t2 > 0);
    CHECK(t1 == Approx(t2).margin(1e-9));
    CHECK((n1 - n2).norm() < 1e-6);
    const Vector3d p = o + 0.5 * t2 * d;  // outside, on the way in
    CHECK(surface_distance(mesh, p) == Approx(surface_distance(box, p)).margin(1e-9));
  }
  // The shipped YCB meshes read, close, and have their centre of mass inside.
  for (const ObjectModel& o : catalogue(test::source_path("data/samples/meshes"))) {
    if (o.category != "mesh") continue;
    double v = 0;
    const Vector3d c = o.parts[0].mesh->volume_centroid(&v);
    INFO(o.name);
    CHECK(v > 0.2 * o.size_m.prod());
    CHECK((c.cwiseAbs().array() < (o.size_m / 2).array()).all());
  }
}

TEST_CASE("synth: the catalogue follows the paper's Table 1", "[synth]") {
  const std::vector<ObjectModel> cat = catalogue("");
  REQUIRE(cat.size() == 27);
  std::map<std::string, int> poses;
  for (const ObjectModel& o : cat) {
    poses[o.category] += int(resting_poses(o).size());
    // At rest on the table, above it.
    for (const Pose& p : resting_poses(o)) CHECK(p.T_world_object.translation().z() > 0);
  }
  CHECK(poses["box"] == 6 * 8);
  CHECK(poses["sphere"] == 2 * 2);
  CHECK(poses["complex"] == 13 * 6);
  const ObjectModel& soap = cat[7];
  CHECK(soap.name == "soap");
  CHECK(soap.parts[0].size_m.x() == Approx(0.087));  // elliptic: 87 x 60
  CHECK(soap.parts[0].size_m.y() == Approx(0.060));
  // The mug's centre of mass leans towards its handle; a box's is its centre.
  const ObjectModel& mug = *std::find_if(cat.begin(), cat.end(), [](const ObjectModel& o) { return o.name == "mug"; });
  CHECK(centre_of_mass(mug).x() > -0.006);
  CHECK(centre_of_mass(cat[0]).norm() < 1e-3);
}

namespace {

// A 6 x 8 x 10 cm box standing on the table, its truth file, and an object
// whose best grasp is `q1`, `q2` (world coordinates, then into the camera frame).
nlohmann::json verdict(const Vector3d& q1_world, const Vector3d& q2_world, double max_amplitude_m = 0.177) {
  test::TempDir tmp;
  ObjectModel box{"block", "box", Vector3d(0.06, 0.08, 0.10), {}, "", 1};
  Shape s;
  s.kind = ShapeKind::box, s.size_m = box.size_m;
  box.parts = {s};
  const Camera cam = side_camera({0, 0, 0.05}, 0.8, 0.7);
  const std::vector<Placed> placed = {{&box, rest(box, Eigen::Matrix3d::Identity()), "standing"}};
  Table table;
  test::write_bytes(tmp.file("c.truth.json"), truth_json(cam, placed, table, Sensor{}, "").dump());
  Cloud cloud;
  cloud.points.assign(100, Vec3(0, 0, 1));
  cloud.labels.assign(100, 2);
  cloud.width = 100, cloud.height = 1;
  SceneResult r;
  ObjectResult o;
  for (std::uint32_t i = 0; i < 100; ++i) o.indices.push_back(i);
  const Eigen::Isometry3d T_camera_world = cam.T_world_camera.inverse();
  Grasp g;
  g.contacts = {(T_camera_world * q1_world).cast<float>(), (T_camera_world * q2_world).cast<float>()};
  g.width_m = (q2_world - q1_world).norm();
  o.grasps = {g};
  r.objects = {o};
  Settings settings;
  settings.grasp.max_amplitude_m = max_amplitude_m;
  const nlohmann::json t = score_against_truth(tmp.file("c.truth.json"), cloud, r, settings);
  CHECK(t["objects"][0]["iou"] == 1.0);
  return t["per_object"][0]["grasp"];
}

}  // namespace

TEST_CASE("truth: the scorer's verdicts through a truth file and a camera pose", "[synth][truth]") {
  // Box: x in [-0.03, 0.03], y in [-0.04, 0.04], z in [0, 0.10]; centre of mass (0, 0, 0.05).
  const auto good = verdict({-0.03, 0, 0.05}, {0.03, 0, 0.05});
  CHECK(good["success"] == true);
  CHECK(good["contact_distance_m"][0].get<double>() < 1e-6);
  CHECK(good["true_extent_m"].get<double>() == Approx(0.06).margin(1e-6));

  CHECK(good["min_mu"] == 0.1);
  CHECK(good["touch_points"][0][0].is_number());

  const auto one_face = verdict({-0.01, -0.04, 0.05}, {0.01, -0.04, 0.05});  // both on the front face
  CHECK(one_face["criteria"]["centre_of_mass"] == false);
  CHECK(one_face["success"] == false);

  const auto too_wide = verdict({-0.03, 0, 0.05}, {0.03, 0, 0.05}, 0.05);
  CHECK(too_wide["criteria"]["fits"] == false);
  CHECK(too_wide["criteria"]["force_closure"] == true);

  const auto off_centre = verdict({-0.03, 0.035, 0.08}, {0.03, 0.035, 0.08});  // near a top corner, 4.4 cm off
  CHECK(off_centre["criteria"]["centre_of_mass"] == false);
  CHECK(off_centre["criteria"]["force_closure"] == true);

  const auto on_table = verdict({-0.03, 0, 0.002}, {0.03, 0, 0.002});
  CHECK(on_table["criteria"]["clear_of_table"] == false);
  CHECK(on_table["criteria"]["force_closure"] == true);
  CHECK(on_table["success"] == false);
}

TEST_CASE("completed: a box seen from low down keeps its sparse top, which shows how deep it is", "[synth][truth][method]") {
  // The milk carton standing, turned 90 degrees (97 mm deep along the view), 0.68 m away and 28 degrees
  // above the table, as in the second set: its top, seen at 75 degrees, is sampled 3-5 times more sparsely
  // than its front, and the paper's relative outlier threshold removes all of it. Without it, the object
  // looks 5 mm deep, the mirror cannot move back, and the grasp runs along the view from the front face.
  const std::vector<ObjectModel> models = catalogue("");
  const ObjectModel* milk = nullptr;
  for (const ObjectModel& m : models)
    if (m.name == "milk") milk = &m;
  REQUIRE(milk);
  const std::vector<Placed> placed = {
      {milk, rest(*milk, Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix()), "standing_yaw90"}};
  const Camera cam = side_camera({0, 0, 0.0975}, 0.68, 28.0 * M_PI / 180);
  const Table table;
  Sensor sensor;
  sensor.seed = 7;
  test::TempDir tmp;
  test::write_bytes(tmp.file("milk.truth.json"), truth_json(cam, placed, table, sensor, "").dump());
  const Cloud cloud = render_scene(cam, placed, table, sensor);
  for (const double floor_m : {0.0, 0.008}) {
    INFO("grasp.outlier_min_threshold_m = " << floor_m);
    Settings s;
    s.grasp.outlier_min_threshold_m = floor_m;
    const SceneResult r = compute_grasps(cloud, CameraFrame{}, s);
    REQUIRE(r.objects.size() == 1);
    const ObjectResult& o = r.objects[0];
    REQUIRE(o.completion);
    const Vector3d true_centre = cam.T_world_camera.inverse() * Vector3d(0, 0, 0.0975);
    const double centre_error_m = (o.axis.centroid.cast<double>() - true_centre).norm();
    const nlohmann::json t = score_against_truth(tmp.file("milk.truth.json"), cloud, r, s);
    INFO(t["per_object"].dump());
    if (floor_m == 0) {
      CHECK(double(o.filtered_points) < 0.9 * double(o.indices.size()));  // the top is gone
      CHECK(o.completion->offset_m < 0.01);
      CHECK(centre_error_m > 0.04);  // at the front face, 48.5 mm before the centre
      CHECK_FALSE(t["objects"][0]["success"].get<bool>());
    } else {
      CHECK(double(o.filtered_points) > 0.97 * double(o.indices.size()));
      CHECK(centre_error_m < 0.01);
      CHECK(t["objects"][0]["success"].get<bool>());
    }
  }
}
