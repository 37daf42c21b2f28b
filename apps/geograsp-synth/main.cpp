// geograsp-synth: the bundled object set and scenes, rendered by a virtual
// depth camera with their ground truth (README, "Bundled object set").
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <algorithm>
#include <nlohmann/json.hpp>

#include "geograsp/errors.hpp"
#include "geograsp/io.hpp"
#include "synth/objects.hpp"

namespace {

namespace fs = std::filesystem;
using namespace geograsp::synth;
using Eigen::Vector3d;
using geograsp::Cloud;

constexpr double kPi = 3.14159265358979323846;

struct Options {
  std::string out, meshes;
  std::uint64_t seed = 1;
  bool no_noise = false;
  int count = 500;
  std::uint64_t camera_seed = 0;  ///< objects: 0 = the bundled poses; otherwise random distances and elevations
  int every = 1;                  ///< objects: only every n-th cloud (the others' seeds are skipped, not reused)
};

const ObjectModel& find(const std::vector<ObjectModel>& cat, const std::string& name) {
  for (const ObjectModel& o : cat)
    if (o.name == name) return o;
  throw geograsp::Error("no object named " + name);
}

void write(const std::string& dir, const std::string& name, const Camera& cam, const Cloud& cloud,
           const std::vector<Placed>& objects, const Table& table, const Sensor& sensor, const std::string& meshes) {
  fs::create_directories(dir);
  geograsp::write_labelled_pcd(dir + "/" + name + ".pcd", cloud, cloud.labels);
  // Lexically, so that the same layout anywhere (or through a symlink) gives the same file.
  const std::string rel =
      meshes.empty()
          ? ""
          : fs::absolute(meshes).lexically_normal().lexically_relative(fs::absolute(dir).lexically_normal()).string();
  geograsp::write_output(dir + "/" + name + ".truth.json",
                                  truth_json(cam, objects, table, sensor, rel).dump(1) + "\n");
}

Sensor sensor_of(const Options& o, std::uint64_t salt) {
  Sensor s;
  s.enabled = !o.no_noise;
  s.seed = o.seed * 1000003u + salt;
  return s;
}

// The 27 objects of Table 1 (and the meshes) in their resting poses, seen from
// beside the robot about 1 m away, 40 degrees above the table.
int objects(const Options& o) {
  const std::vector<ObjectModel> cat = catalogue(o.meshes);
  const Table table;
  std::uint64_t salt = 0;
  int n = 0;
  std::mt19937_64 rng(o.camera_seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const ObjectModel& m : cat)
    for (const Pose& p : resting_poses(m)) {
      // A second set (--camera-seed): 0.6-1.0 m away, 25-50 degrees above the table.
      const double distance = o.camera_seed ? 0.6 + 0.4 * u(rng) : 1.1;
      const double elevation_deg = o.camera_seed ? 25 + 25 * u(rng) : 40;
      Camera cam = side_camera({0, 0, 0.04}, distance, elevation_deg * kPi / 180);
      const std::vector<Placed> placed = {{&m, p.T_world_object, p.name}};
      const Sensor sensor = sensor_of(o, ++salt);
      if ((salt - 1) % std::uint64_t(o.every) != 0) continue;  // the same clouds as a full run, fewer of them
      const Cloud full = render_scene(cam, placed, table, sensor);
      const Cloud cloud = crop_to_objects(full, cam, 64, 12);  // a table ring of 2 cm or more
      write(o.out, m.name + "_" + p.name, cam, cloud, placed, table, sensor, o.meshes);
      ++n;
    }
  std::printf("%d clouds in %s\n", n, o.out.c_str());
  return 0;
}

struct Item {
  const char* name;
  const char* pose;
  double x, y, yaw_deg;
};

// Clear-the-table scenes like the paper's Table 2, and a 10-object scene.
int scenes(const Options& o) {
  const std::vector<ObjectModel> cat = catalogue(o.meshes);
  const Table table;
  struct Spec {
    const char* name;
    std::vector<Item> items;
    double distance, elevation_deg;
    bool top;
  };
  const std::vector<Spec> specs = {
      {"clear_5",
       {{"milk", "standing", -0.16, 0.04, 30}, {"coke", "standing", -0.02, -0.06, 0}, {"apple", "standing", 0.12, 0.08, 0},
        {"sponge", "on_back", 0.17, -0.07, 10}, {"mug", "standing", -0.04, 0.13, 60}},
       0.85, 45, false},
      {"clear_6_touching",  // the juice touches the chips, the salt touches the wardrobe
       {{"chips", "lying_x", -0.08, 0.0, 0}, {"juice", "standing", -0.08, 0.0615, 0}, {"pink_ball", "standing", 0.16, -0.06, 0},
        {"wardrobe", "standing", 0.08, 0.12, 0}, {"salt", "standing", 0.1525, 0.12, 0}, {"horn", "standing", -0.2, 0.14, 20}},
       0.85, 45, false},
      {"clear_7",
       {{"cracker_box", "standing", -0.2, 0.08, 15}, {"tomato_soup_can", "standing", -0.05, -0.08, 0},
        {"mustard_bottle", "standing", 0.08, 0.1, -20}, {"toothpaste", "on_back", 0.15, -0.08, 5},
        {"bunny", "standing", -0.02, 0.06, 40}, {"twisted", "lying_x", 0.22, 0.06, 90}, {"football", "standing", -0.2, -0.1, 0}},
       0.85, 45, false},
      {"clear_5_top",
       {{"milk", "standing", -0.16, 0.04, 30}, {"coke", "standing", -0.02, -0.06, 0}, {"apple", "standing", 0.12, 0.08, 0},
        {"sponge", "on_back", 0.17, -0.07, 10}, {"mug", "standing", -0.04, 0.13, 60}},
       0.8, 90, true},
      {"ten_objects",
       {{"milk", "standing", -0.2, 0.1, 20}, {"coke", "standing", -0.08, 0.14, 0}, {"apple", "standing", 0.04, 0.13, 0},
        {"sponge", "on_back", 0.17, 0.12, 10}, {"mug", "standing", -0.2, -0.05, 60}, {"salt", "standing", -0.07, -0.02, 0},
        {"juice", "on_side", 0.06, 0.0, 20}, {"pink_ball", "standing", 0.2, -0.02, 0},
        {"master_chef_can", "standing", -0.12, -0.14, 0}, {"pencil_holder", "standing", 0.08, -0.13, 30}},
       0.8, 50, false},
  };
  std::uint64_t salt = 1000;
  for (const Spec& spec : specs) {
    std::vector<Placed> placed;
    for (const Item& it : spec.items) {
      const ObjectModel& m = find(cat, it.name);
      for (const Pose& p : resting_poses(m)) {
        if (p.name != it.pose) continue;
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(it.yaw_deg * kPi / 180, Vector3d::UnitZ()).toRotationMatrix() * p.T_world_object.linear();
        placed.push_back({&m, rest(m, R, it.x, it.y), it.pose});
      }
    }
    Camera cam = spec.top ? top_camera({0, 0, 0.0}, spec.distance)
                          : side_camera({0, 0.02, 0.04}, spec.distance, spec.elevation_deg * kPi / 180);
    const Sensor sensor = sensor_of(o, ++salt);
    const Cloud full = render_scene(cam, placed, table, sensor);
    const Cloud cloud = crop_to_objects(full, cam, 30, 25);
    write(o.out, spec.name, cam, cloud, placed, table, sensor, o.meshes);
  }
  std::printf("%zu scenes in %s\n", specs.size(), o.out.c_str());
  return 0;
}

// Cluttered tables (issue 34): 3-6 objects in random resting poses and yaws,
// about 40% of them touching a neighbour with a 2-6 mm gap, seen as the
// bundled scenes are (0.85 m away, 45 degrees above the table).
Camera clutter_camera() {
  return side_camera({0, 0.02, 0.04}, 0.85, 45 * kPi / 180);
}

// Scene i of a rendered tabletop set (clutter, stacks): seen as the clutter set
// is, cropped to its objects, written as PREFIX_iii with its truth file.
void write_tabletop(const Options& o, const char* prefix, int i, const std::vector<Placed>& placed,
                    std::uint64_t sensor_salt) {
  const Table table;
  Camera cam = clutter_camera();
  const Sensor sensor = sensor_of(o, sensor_salt);
  const Cloud cloud = crop_to_objects(render_scene(cam, placed, table, sensor), cam, 30, 25);
  char name[48];
  std::snprintf(name, sizeof name, "%s_%03d", prefix, i);
  write(o.out, name, cam, cloud, placed, table, sensor, o.meshes);
}

int clutter(const Options& o) {
  const std::vector<ObjectModel> cat = catalogue(o.meshes);
  int touching = 0, objects_n = 0;
  for (int i = 0; i < o.count; ++i) {
    const std::vector<Placed> placed = clutter_scene(cat, o.seed * 1000003u + std::uint64_t(i));
    write_tabletop(o, "clutter", i, placed, 5000 + std::uint64_t(i));
    objects_n += int(placed.size());
    for (std::size_t a = 0; a < placed.size(); ++a) {
      bool near = false;
      const std::vector<Vector3d> as = surface_samples(*placed[a].model);
      for (std::size_t b = 0; b < placed.size() && !near; ++b)
        near = b != a && object_gap(placed[a], as, placed[b], surface_samples(*placed[b].model)) < 0.0065;
      touching += near;
    }
  }
  std::printf("%d scenes in %s: %d objects, %d within 6.5 mm of a neighbour\n", o.count, o.out.c_str(), objects_n,
              touching);
  return 0;
}

// Stacks (issue 36): 1-2 stacks of 2-4 objects resting flush on one another,
// and 0-2 objects alone, seen as the clutter set is; each object its own label.
int stacks(const Options& o) {
  const std::vector<ObjectModel> cat = catalogue(o.meshes);
  int objects_n = 0, stacked = 0;
  for (int i = 0; i < o.count; ++i) {
    const std::vector<Placed> placed = stack_scene(cat, o.seed * 1000003u + std::uint64_t(i));
    write_tabletop(o, "stacks", i, placed, 7000 + std::uint64_t(i));
    objects_n += int(placed.size());
    for (const Placed& p : placed) {  // lifted off the table: resting on another
      double low = 1e9;
      for (const Vector3d& s : surface_samples(*p.model)) low = std::min(low, (p.T_world_object * s).z());
      stacked += low > 0.001;
    }
  }
  std::printf("%d scenes in %s: %d objects, %d of them on another\n", o.count, o.out.c_str(), objects_n, stacked);
  return 0;
}

// A set of rendered tabletop scenes: scene i placed by `scene` from its seed, written as PREFIX_iii.
template <typename Scene>
int tabletop_set(const Options& o, const char* prefix, std::uint64_t sensor_salt, const Scene& scene) {
  int objects_n = 0;
  for (int i = 0; i < o.count; ++i) {
    const std::vector<Placed> placed = scene(o.seed * 1000003u + std::uint64_t(i));
    write_tabletop(o, prefix, i, placed, sensor_salt + std::uint64_t(i));
    objects_n += int(placed.size());
  }
  std::printf("%d scenes in %s: %d objects\n", o.count, o.out.c_str(), objects_n);
  return 0;
}

// Piles (issue 36): 10-20 objects, 2-4 of them flat things lying on the table, most touching a neighbour.
int piles(const Options& o) {
  const std::vector<ObjectModel> cat = catalogue(o.meshes), flats = flat_things();
  return tabletop_set(o, "piles", 9000, [&](std::uint64_t seed) { return pile_scene(cat, flats, seed); });
}

// Flush pairs (issue 36): 1-3 pairs of boxes face to face 0.5-1 mm apart, and 0-1 box alone.
int pairs(const Options& o) {
  const std::vector<ObjectModel> cat = catalogue(o.meshes);
  return tabletop_set(o, "pairs", 11000, [&](std::uint64_t seed) { return pair_scene(cat, seed); });
}

// A scene again without some of its objects (the clearing trials): the truth
// file's camera, sensor and objects, less those whose labels are given,
// rendered and cropped as the clutter set is. The objects keep their order
// (labels 2, 3, ... anew); the new truth file lists each one's former label.
int rerender(const Options& o, const std::string& truth_path, const std::vector<std::uint32_t>& without) {
  std::ifstream in(truth_path);
  if (!in) throw geograsp::InputError(truth_path, "cannot open the truth file");
  const nlohmann::json t = nlohmann::json::parse(in, nullptr, false);
  if (t.is_discarded() || t.value("schema", "") != "geograsp-truth/1")
    throw geograsp::InputError(truth_path, "not a geograsp-truth/1 document");
  std::vector<ObjectModel> cat = catalogue(o.meshes);  // and the piles' flat things
  for (ObjectModel& f : flat_things()) cat.push_back(std::move(f));
  auto matrix = [](const nlohmann::json& rows) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T.matrix()(r, c) = rows.at(r).at(c).get<double>();
    return T;
  };
  try {
    const nlohmann::json& c = t.at("camera");
    Camera cam;
    cam.width = c.at("width"), cam.height = c.at("height");
    cam.fx = c.at("fx"), cam.fy = c.at("fy"), cam.cx = c.at("cx"), cam.cy = c.at("cy");
    cam.min_range_m = 0.2, cam.max_range_m = 1.5;
    cam.T_world_camera = matrix(c.at("T_world_camera"));
    std::vector<Placed> placed;
    std::vector<std::uint32_t> former;
    for (const nlohmann::json& obj : t.at("objects")) {
      const std::uint32_t label = obj.at("label");
      if (std::count(without.begin(), without.end(), label)) continue;
      placed.push_back({&find(cat, obj.at("name")), cam.T_world_camera * matrix(obj.at("T_camera_object")),
                        obj.at("pose"), obj.value("group", "")});
      former.push_back(obj.value("former_label", label));
    }
    Sensor sensor = sensor_of(o, 0);
    sensor.seed = t.at("sensor").at("seed").get<std::uint64_t>() + 7919u * std::uint64_t(without.size());
    const Table table;
    const Cloud full = render_scene(cam, placed, table, sensor);
    const Cloud cloud = crop_to_objects(full, cam, 30, 25);
    const fs::path out(o.out);
    write(out.parent_path().empty() ? "." : out.parent_path().string(), out.stem().string(), cam, cloud, placed, table,
          sensor, o.meshes);
    // The former labels, for whoever follows an object from scene to scene.
    const std::string truth_out = (out.parent_path() / (out.stem().string() + ".truth.json")).string();
    std::ifstream written(truth_out);
    nlohmann::json doc = nlohmann::json::parse(written);
    for (std::size_t k = 0; k < former.size(); ++k) doc["objects"][k]["former_label"] = former[k];
    geograsp::write_output(truth_out, doc.dump(1) + "\n");
  } catch (const nlohmann::json::exception& e) {
    throw geograsp::InputError(truth_path, std::string("malformed truth: ") + e.what());
  }
  return 0;
}

// Isolated objects without the table (as recorded datasets store them):
// OUT/<name>/<number>/cloud.pcd, for batch benchmarks.
int dataset(const Options& o) {
  const std::vector<ObjectModel> cat = catalogue(o.meshes);
  const Table table;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < o.count; ++i) {
    // Redrawn until the object has 2,000-5,000 points (the paper's object sizes).
    const ObjectModel* model = nullptr;
    Cloud object;
    for (int attempt = 0; attempt < 50; ++attempt) {
      const ObjectModel& m = cat[std::size_t(rng() % cat.size())];
      const std::vector<Pose> poses = resting_poses(m);
      const Pose& p = poses[std::size_t(rng() % poses.size())];
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(2 * kPi * u(rng), Vector3d::UnitZ()).toRotationMatrix() * p.T_world_object.linear();
      const std::vector<Placed> placed = {{&m, rest(m, R), p.name}};
      Camera cam = side_camera({0, 0, 0.04}, 0.6 + 0.6 * u(rng), (30 + 30 * u(rng)) * kPi / 180);
      const Cloud full = render_scene(cam, placed, table, sensor_of(o, std::uint64_t(i)));
      object = Cloud{};
      for (std::size_t k = 0; k < full.size(); ++k)
        if (full.labels[k] >= 2) object.points.push_back(full.points[k]), object.labels.push_back(full.labels[k]);
      model = &m;
      if (object.points.size() >= 2000 && object.points.size() <= 5000) break;
    }
    const ObjectModel& m = *model;
    object.width = std::uint32_t(object.points.size()), object.height = 1;
    char folder[32];
    std::snprintf(folder, sizeof folder, "%06d", i);
    const std::string dir = o.out + "/" + m.name + "/" + folder;
    fs::create_directories(dir);
    geograsp::write_labelled_pcd(dir + "/cloud.pcd", object, object.labels);
  }
  std::printf("%d clouds in %s\n", o.count, o.out.c_str());
  return 0;
}

// geograsp-cli bench --scaling's workload: the Table 1 objects in rows on a
// table, 0.9 m away; 10 objects at 160-640 px wide, and 1-20 objects at 640 px.
int scaling(const Options& o) {
  const std::vector<ObjectModel> cat = catalogue("");
  auto scene = [&](int objects, int width) {
    std::vector<Placed> placed;
    for (int k = 0; k < objects; ++k) {
      const ObjectModel& m = cat[std::size_t(k) % cat.size()];
      const double x = -0.25 + 0.125 * (k % 5), y = -0.15 + 0.1 * (k / 5);
      placed.push_back({&m, rest(m, resting_poses(m)[0].T_world_object.linear(), x, y), "standing"});
    }
    Camera cam = side_camera({0, 0.05, 0.04}, 0.9, 0.8);
    const double scale = double(width) / 640.0;
    cam.width = width, cam.height = width * 3 / 4;
    cam.fx *= scale, cam.fy *= scale, cam.cx = (cam.width - 1) / 2.0, cam.cy = (cam.height - 1) / 2.0;
    Table table;
    table.size_x_m = 1.6, table.size_y_m = 1.2;
    return render_scene(cam, placed, table, Sensor{});
  };
  fs::create_directories(o.out);
  char name[64];
  int written = 0;
  for (int width : {160, 320, 480, 640}) {
    std::snprintf(name, sizeof name, "/size-%04d-px-10-objects.pcd", width);
    const Cloud c = scene(10, width);
    geograsp::write_labelled_pcd(o.out + name, c, c.labels), ++written;
  }
  for (int objects : {1, 5, 10, 20}) {
    std::snprintf(name, sizeof name, "/objects-%02d-640-px.pcd", objects);
    const Cloud c = scene(objects, 640);
    geograsp::write_labelled_pcd(o.out + name, c, c.labels), ++written;
  }
  std::printf("%d scaling clouds in %s\n", written, o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"geograsp-synth: the bundled object set, rendered with ground truth", "geograsp-synth"};
  app.require_subcommand(1);
  Options o;
  auto add = [&](CLI::App* c) {
    c->add_option("OUTDIR", o.out, "Output folder")->required();
    c->add_option("--meshes", o.meshes, "Folder of the YCB meshes (data/samples/meshes); none: primitives only");
    c->add_option("--seed", o.seed, "Noise seed (and object choice for dataset)");
    c->add_flag("--no-noise", o.no_noise, "Exact depths: no noise, quantization or dropouts");
  };
  CLI::App* obj = app.add_subcommand("objects", "The 27 objects of the paper's Table 1 (+ meshes) in their poses");
  CLI::App* sc = app.add_subcommand("scenes", "Clear-the-table scenes and the 10-object scene");
  CLI::App* ds = app.add_subcommand("dataset", "Isolated objects without table, OUT/<name>/<n>/cloud.pcd");
  CLI::App* cl = app.add_subcommand("clutter", "Cluttered tables: 3-6 objects, about 40% touching a neighbour");
  CLI::App* st = app.add_subcommand("stacks", "Stacks: 1-2 columns of 2-4 objects resting flush on one another");
  CLI::App* pi = app.add_subcommand("piles", "Piles: 10-20 objects, 2-4 of them flat, most touching a neighbour");
  CLI::App* pa = app.add_subcommand("pairs", "Flush pairs: 1-3 pairs of boxes face to face, 0.5-1 mm apart");
  CLI::App* rr = app.add_subcommand("rerender", "A rendered scene again without some of its objects (clearing trials)");
  std::string truth_in;
  std::vector<std::uint32_t> without;
  rr->add_option("TRUTH", truth_in, "The scene's truth file")->required();
  rr->add_option("OUT", o.out, "The new cloud (OUT.pcd; its truth file beside it)")->required();
  rr->add_option("--without", without, "Labels of the objects to leave out")->delimiter(',');
  rr->add_option("--meshes", o.meshes, "Folder of the YCB meshes (data/samples/meshes)");
  CLI::App* scl = app.add_subcommand("scaling", "geograsp-cli bench --scaling's clouds: 10 objects at 160-640 px, 1-20 at 640");
  scl->add_option("OUTDIR", o.out, "Output folder")->required();
  add(obj), add(sc), add(ds), add(cl), add(st), add(pi), add(pa);
  for (CLI::App* c : {cl, st, pi, pa}) c->add_option("--count", o.count, "Scenes to render")->check(CLI::Range(1, 100000));
  obj->add_option("--camera-seed", o.camera_seed,
                  "Not 0: each camera 0.6-1.0 m away and 25-50 degrees above the table, drawn from this seed "
                  "(a second set, to check that a method is not tuned to the bundled poses)");
  obj->add_option("--every", o.every, "Only every n-th cloud, each as a full run makes it (a quick check)")
      ->check(CLI::Range(1, 1000000));
  ds->add_option("--count", o.count, "Clouds to render")->check(CLI::Range(1, 1000000));
  CLI11_PARSE(app, argc, argv);
  try {
    if (*obj) return objects(o);
    if (*sc) return scenes(o);
    if (*ds) return dataset(o);
    if (*scl) return scaling(o);
    if (*cl) return clutter(o);
    if (*st) return stacks(o);
    if (*pi) return piles(o);
    if (*pa) return pairs(o);
    if (*rr) return rerender(o, truth_in, without);
  } catch (const geograsp::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 2;
}
