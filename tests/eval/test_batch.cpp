// Batch scoring: inputs, references, the summary, and geograsp-cli batch/merge end to end.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <chrono>
#include <fstream>
#include <random>
#include <set>
#include <thread>

#include "eval/batch.hpp"
#include "geograsp/errors.hpp"
#include "helpers.hpp"

using namespace geograsp;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

void touch(const std::string& path, const std::string& text = "x") {
  fs::create_directories(fs::path(path).parent_path());
  test::write_bytes(path, text);
}

std::vector<std::string> paths(const std::vector<BatchInput>& in) {
  std::vector<std::string> out;
  for (const auto& i : in) out.push_back(i.path);
  return out;
}

}  // namespace

TEST_CASE("batch inputs: files, directories and manifests", "[batch]") {
  test::TempDir tmp;
  const std::string d = tmp.path;
  touch(d + "/ds/bleach/1561629162/cloud-object.pcd");
  touch(d + "/ds/bleach/1561629170/cloud-object.pcd");
  touch(d + "/ds/mug/a.PLY");
  touch(d + "/ds/mug/notes.txt");  // inside a directory, only clouds count
  touch(d + "/ds/mug/b.pcd");
  const auto dir = expand_inputs({d + "/ds"});
  CHECK(paths(dir) == std::vector<std::string>{d + "/ds/bleach/1561629162/cloud-object.pcd",
                                               d + "/ds/bleach/1561629170/cloud-object.pcd", d + "/ds/mug/a.PLY",
                                               d + "/ds/mug/b.pcd"});
  CHECK(dir[0].name == "bleach");
  CHECK(dir[2].name == "mug");

  touch(d + "/list.txt", "# a comment\nds/mug/b.pcd\n\n  " + d + "/ds/mug/a.PLY  \n");
  const auto txt = expand_inputs({d + "/list.txt", d + "/ds/mug/b.pcd"});
  CHECK(paths(txt) == std::vector<std::string>{d + "/ds/mug/b.pcd", d + "/ds/mug/a.PLY", d + "/ds/mug/b.pcd"});

  touch(d + "/list.jsonl",
        "{\"path\": \"ds/mug/b.pcd\", \"name\": \"cup\", \"reference\": [[0,0,1],[0.1,0,1]]}\n{\"path\": \"ds/mug/a.PLY\"}\n");
  const auto jl = expand_inputs({d + "/list.jsonl"});
  REQUIRE(jl.size() == 2);
  CHECK(jl[0].name == "cup");
  REQUIRE(jl[0].reference);
  CHECK((*jl[0].reference)[1].x() == 0.1);
  CHECK(jl[1].name == "mug");
  CHECK(!jl[1].reference);

  CHECK_THROWS_WITH(expand_inputs({d + "/nope"}), Catch::Contains("no such file"));
  touch(d + "/bad.jsonl", "{\"path\": \"ds/mug/b.pcd\"}\n[1,2]\n");
  CHECK_THROWS_WITH(expand_inputs({d + "/bad.jsonl"}), Catch::Contains("bad.jsonl:2"));
}

TEST_CASE("object names come from the folder, skipping timestamps", "[batch]") {
  CHECK(object_name("dataset/bleach/1561629162/cloud-object.pcd") == "bleach");
  CHECK(object_name("dataset/bleach/2019-06-27_10-00-00/cloud.pcd") == "bleach");
  CHECK(object_name("dataset/mug_2/cloud.pcd") == "mug_2");
  CHECK(object_name("/abs/12/3.pcd") == "abs");
  CHECK(object_name("scene.pcd") == "scene");
}

TEST_CASE("reference grasps: formats and the closer pairing", "[batch]") {
  const ContactPair a = parse_reference("0.1,0.2,0.7,0.2,0.2,0.7\n", "r");
  CHECK(a[0] == Eigen::Vector3d(0.1, 0.2, 0.7));
  CHECK(parse_reference("0.1 0.2 0.7  0.2 0.2 0.7", "r")[1] == a[1]);
  CHECK(parse_reference("[[0.1,0.2,0.7],[0.2,0.2,0.7]]", "r")[1] == a[1]);
  CHECK(parse_reference("{\"contacts\": [0.1,0.2,0.7,0.2,0.2,0.7]}", "r")[0] == a[0]);
  CHECK_THROWS_WITH(parse_reference("1,2,3", "ref.txt"), Catch::Contains("ref.txt") && Catch::Contains("6 numbers"));
  CHECK_THROWS_WITH(parse_reference("1,2,3,4,5,x", "r"), Catch::Contains("'x'"));
  CHECK_THROWS_WITH(parse_reference("", "r"), Catch::Contains("empty"));
  CHECK_THROWS_WITH(parse_reference("[1,2]", "r"), Catch::Contains("two contacts"));
  CHECK_THROWS_WITH(parse_reference("[1,2,3,4,5,1e999]", "r"), Catch::Contains("valid JSON") || Catch::Contains("finite"));

  // 3 mm and 5 mm off: 4 mm either way round.
  const ContactPair b = {Eigen::Vector3d(0.1, 0.203, 0.7), Eigen::Vector3d(0.2, 0.2, 0.705)};
  CHECK(contact_distance_m(a, b) == Approx(0.004));
  CHECK(contact_distance_m(a, {b[1], b[0]}) == Approx(0.004));
  CHECK(contact_distance_m(a, {Eigen::Vector3d(0.2, 0.2, 0.7), Eigen::Vector3d(0.2, 0.2, 0.7)}) == Approx(0.05));
}

TEST_CASE("reference against the largest object's best grasp, in the camera frame", "[batch]") {
  SceneResult r;
  r.frame.T_camera_cloud = Eigen::Translation3d(0, 0, 1.0) * Eigen::Isometry3d::Identity();
  ObjectResult small, large;
  small.id = 0, small.indices.assign(10, 0);
  large.id = 1, large.indices.assign(20, 0);
  Grasp g;
  g.contacts = {Vec3(0.1f, 0, 1.5f), Vec3(0.2f, 0, 1.5f)};
  small.grasps.push_back(g);
  g.contacts = {Vec3(0, 0, 1.5f), Vec3(0.1f, 0, 1.5f)};
  large.grasps.push_back(g);
  r.objects = {small, large};
  // In the cloud's frame, z is 1 m less; given in swapped order and 2 mm off.
  const json j = compare_reference(r, {Eigen::Vector3d(0.1, 0.002, 0.5), Eigen::Vector3d(0, 0.002, 0.5)});
  CHECK(j["object"] == 1);
  CHECK(j["distance_m"].get<double>() == Approx(0.002).margin(1e-6));
  CHECK(j["contacts"][0][2].get<double>() == Approx(1.5));
  r.objects[1].grasps.clear();
  CHECK(compare_reference(r, {}).contains("error"));
}

TEST_CASE("summary numbers, recomputed by hand", "[batch]") {
  auto record = [](const std::string& name, double points, double load, double total,
                   std::vector<std::pair<std::string, double>> objects, json reference = nullptr) {
    json objs = json::array();
    for (const auto& [status, rank] : objects) {
      json grasps = json::array();
      if (rank > 0) grasps.push_back({{"rank", rank}});
      objs.push_back({{"status", status}, {"grasps", grasps}});
    }
    json r = {{"name", name},
              {"input", {{"path", name + std::to_string(points)}, {"points", points}}},
              {"timings_ms", {{"load", load}, {"total", total}}},
              {"objects", objs}};
    if (!reference.is_null()) r["reference"] = reference;
    return r;
  };
  SummaryBuilder b;
  b.add(record("mug", 1000, 2, 8, {{"ok", 7.0}}, {{"distance_m", 0.004}}));                          // 10 ms
  b.add(record("mug", 3000, 5, 25, {{"ok", 9.0}, {"too_wide", 0}}, {{"distance_m", 0.020}}));         // 30 ms
  b.add(record("mug", 2000, 0, 20, {{"no_valid_pair", 3.0}}, {{"error", "the largest object has no grasp"}}));  // 20 ms
  b.add({{"name", "mug"}, {"input", {{"path", "bad"}}}, {"error", "not a PCD or PLY file"}});
  b.add(record("box", 500, 1, 1, {}));
  const json s = b.summary();
  const json& mug = s["by_name"]["mug"];
  CHECK(mug["clouds"] == 4);
  CHECK(mug["failures"] == 1);
  CHECK(mug["mean_points"].get<double>() == Approx(2000));
  CHECK(mug["mean_time_ms"].get<double>() == Approx(20));
  CHECK(mug["rmse_time_ms"].get<double>() == Approx(std::sqrt(200.0 / 3.0)));  // (100 + 100 + 0) / 3
  CHECK(mug["mean_best_rank"].get<double>() == Approx(8));                      // ok objects only: (7 + 9) / 2
  CHECK(mug["objects"] == 4);
  CHECK(mug["objects_ok_share"].get<double>() == Approx(0.5));
  CHECK(mug["clouds_with_grasp"] == 3);
  CHECK(mug["reference"]["compared"] == 2);
  CHECK(mug["reference"]["missing"] == 1);
  CHECK(mug["reference"]["median_mm"].get<double>() == Approx(12));  // between 4 and 20
  CHECK(mug["reference"]["p90_mm"].get<double>() == Approx(4 + 0.9 * 16));
  CHECK(mug["reference"]["within_10mm"].get<double>() == Approx(0.5));
  const json& box = s["by_name"]["box"];
  CHECK(box["objects_ok_share"].is_null());
  CHECK(box["mean_best_rank"].is_null());
  CHECK(box["clouds_with_grasp"] == 0);
  CHECK(s["overall"]["clouds"] == 5);
  CHECK(s["overall"]["mean_time_ms"].get<double>() == Approx((10 + 30 + 20 + 2) / 4.0));
  CHECK(!s["overall"].contains("reference") == false);
}

TEST_CASE("shards and config fingerprints", "[batch]") {
  CHECK(parse_shard("3/8") == std::pair<int, int>{3, 8});
  CHECK_THROWS_AS(parse_shard("0/8"), ConfigError);
  CHECK_THROWS_AS(parse_shard("9/8"), ConfigError);
  CHECK_THROWS_AS(parse_shard("3"), ConfigError);
  CHECK_THROWS_AS(parse_shard("3/8x"), ConfigError);
  CHECK(config_id(json{{"a", 1}}) == config_id(json{{"a", 1}}));
  CHECK(config_id(json{{"a", 1}}) != config_id(json{{"a", 2}}));
}

// ---- geograsp-cli batch / merge end to end ----

namespace {

struct Cli {
  int status;
  std::string err;
};
Cli cli(const test::TempDir& box, const std::string& args) {
  const std::string cmd = std::string(GEOGRASP_CLI) + " " + args + " 2> " + box.file("stderr");
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, test::read_bytes(box.file("stderr"))};
}

std::vector<json> records(const std::string& path) {
  std::vector<json> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) out.push_back(json::parse(line));
  std::sort(out.begin(), out.end(), [](const json& a, const json& b) { return a["index"] < b["index"]; });
  return out;
}

// A small dataset: isolated objects rendered by the virtual camera, a real
// object, and broken files in the middle.
void make_dataset(const std::string& dir) {
  using namespace geograsp::synth;
  const std::vector<std::pair<ShapeKind, Eigen::Vector3d>> shapes = {
      {ShapeKind::cylinder, {0.07, 0.07, 0.12}}, {ShapeKind::box, {0.06, 0.09, 0.15}},
      {ShapeKind::ellipsoid, {0.08, 0.08, 0.08}}, {ShapeKind::cylinder, {0.05, 0.05, 0.2}}};
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    Camera cam = test::side_camera(0.6);
    const Cloud full = render(cam, {test::resting(shapes[k].first, shapes[k].second, 0, 0.3 * double(k))}, nullptr);
    Cloud object;
    for (std::size_t i = 0; i < full.size(); ++i)
      if (full.labels[i] >= 2) object.points.push_back(full.points[i]);
    object.width = std::uint32_t(object.points.size()), object.height = 1;
    const std::string name = k % 2 ? "box" : "can";
    const std::string path = dir + "/" + name + "/" + std::to_string(1561629162 + k) + "/cloud.pcd";
    fs::create_directories(fs::path(path).parent_path());
    write_labelled_pcd(path, object, std::vector<std::uint32_t>(object.size(), 2));
    test::write_bytes(fs::path(path).parent_path().string() + "/grasp.txt", "0,0,0.7,0.05,0,0.7\n");
  }
  fs::copy_file(test::sample("milk.pcd"), dir + "/milk/a.pcd", fs::copy_options::overwrite_existing);
  test::write_bytes(dir + "/box/broken.pcd", "VERSION .7\nFIELDS x y z\nPOINTS 1000000000\n");
  test::write_bytes(dir + "/can/empty.ply", "");
}

}  // namespace

TEST_CASE("cli batch: broken files in the middle, -j 1 and -j 2, resume, shards, merge", "[batch][cli]") {
  test::TempDir box;
  fs::create_directories(box.file("ds/milk"));
  make_dataset(box.file("ds"));
  const std::string common = box.file("ds") + " --set output.timings=false -q";

  Cli r = cli(box, "batch " + common + " -j 1 -o " + box.file("j1.jsonl") + " --summary " + box.file("s1.json"));
  CHECK(r.status == 1);  // two inputs are broken
  CHECK(r.err.find("2 of 7 inputs failed") != std::string::npos);
  const auto j1 = records(box.file("j1.jsonl"));
  REQUIRE(j1.size() == 7);
  std::set<std::size_t> indices;
  int errors = 0;
  for (std::size_t i = 0; i < j1.size(); ++i) {
    indices.insert(j1[i]["index"].get<std::size_t>());
    if (j1[i].contains("error")) {
      ++errors;
      CHECK(!j1[i]["error"].get<std::string>().empty());
    } else {
      CHECK(j1[i]["objects"].size() >= 1);
      CHECK(!j1[i].contains("config"));
    }
  }
  CHECK(errors == 2);
  CHECK(indices.size() == 7);
  const json s1 = json::parse(test::read_bytes(box.file("s1.json")));
  CHECK(s1["overall"]["clouds"] == 7);
  CHECK(s1["overall"]["failures"] == 2);
  CHECK(s1["by_name"]["can"]["clouds"] == 3);
  CHECK(s1["by_name"].contains("milk"));
  CHECK(s1["config"]["grasp"]["w1"] == 1.5);

  // Two workers: the same records.
  r = cli(box, "batch " + common + " -j 2 -o " + box.file("j2.jsonl"));
  CHECK(r.status == 1);
  CHECK(records(box.file("j2.jsonl")) == j1);

  // A run cut short (two whole lines and half of a third), then --resume.
  std::string text = test::read_bytes(box.file("j1.jsonl"));
  std::size_t cut = 0;
  for (int n = 0; n < 2; ++n) cut = text.find('\n', cut) + 1;
  test::write_bytes(box.file("resumed.jsonl"), text.substr(0, cut + 50));
  r = cli(box, "batch " + common + " -j 2 --resume -o " + box.file("resumed.jsonl") + " --summary " +
                   box.file("s2.json"));
  CHECK(r.status == 1);
  CHECK(records(box.file("resumed.jsonl")) == j1);  // nothing lost, nothing twice
  json s2 = json::parse(test::read_bytes(box.file("s2.json")));
  CHECK(s2["overall"] == s1["overall"]);
  // Resuming a complete run does nothing; another configuration is refused.
  r = cli(box, "batch " + common + " --resume -o " + box.file("resumed.jsonl"));
  CHECK(records(box.file("resumed.jsonl")) == j1);
  r = cli(box, "batch " + common + " --resume --set grasp.w1=2 -o " + box.file("resumed.jsonl"));
  CHECK(r.status == 1);
  CHECK(r.err.find("another configuration") != std::string::npos);

  // Three shards, merged: the whole run.
  for (int k = 1; k <= 3; ++k)
    cli(box, "batch " + common + " --shard " + std::to_string(k) + "/3 -o " + box.file("shard" + std::to_string(k) + ".jsonl"));
  CHECK(records(box.file("shard2.jsonl")).size() == 2);
  r = cli(box, "merge " + box.file("shard1.jsonl") + " " + box.file("shard2.jsonl") + " " + box.file("shard3.jsonl") +
                   " --summary " + box.file("merged.json") + " -o " + box.file("merged.jsonl") + " -q");
  CHECK(r.status == 0);
  CHECK(records(box.file("merged.jsonl")) == j1);
  CHECK(json::parse(test::read_bytes(box.file("merged.json")))["by_name"] == s1["by_name"]);
}

TEST_CASE("cli batch: references beside the clouds and in a manifest", "[batch][cli]") {
  test::TempDir box;
  fs::create_directories(box.file("ds/milk"));
  make_dataset(box.file("ds"));
  Cli r = cli(box, "batch " + box.file("ds/can") + " " + box.file("ds/box") +
                       " --reference grasp.txt -q --set output.timings=false -o " + box.file("r.jsonl") +
                       " --summary " + box.file("s.json"));
  const auto recs = records(box.file("r.jsonl"));
  int compared = 0;
  for (const json& rec : recs) {
    if (rec.contains("error")) continue;
    REQUIRE(rec.contains("reference"));
    if (!rec["reference"].contains("distance_m")) continue;
    ++compared;
    // Recompute: the reference against the largest object's best grasp.
    const auto& g = rec["objects"][rec["reference"]["object"].get<int>()]["grasps"][0]["contacts"];
    const ContactPair ours = {Eigen::Vector3d(g[0][0], g[0][1], g[0][2]), Eigen::Vector3d(g[1][0], g[1][1], g[1][2])};
    const double d = contact_distance_m(ours, {Eigen::Vector3d(0, 0, 0.7), Eigen::Vector3d(0.05, 0, 0.7)});
    CHECK(rec["reference"]["distance_m"].get<double>() == Approx(d).margin(2e-6));
  }
  CHECK(compared == 4);
  const json s = json::parse(test::read_bytes(box.file("s.json")));
  CHECK(s["overall"]["reference"]["compared"] == 4);

  // A manifest's reference, given swapped, matches our own best grasp exactly.
  const json first = recs[0];
  const auto& g = first["objects"][0]["grasps"][0]["contacts"];
  test::write_bytes(box.file("m.jsonl"), json{{"path", first["input"]["path"]}, {"name", "thing"},
                                              {"reference", json::array({g[1], g[0]})}}
                                                 .dump() +
                                             "\n");
  r = cli(box, "batch " + box.file("m.jsonl") + " -q -o " + box.file("m_out.jsonl"));
  const auto m = records(box.file("m_out.jsonl"));
  REQUIRE(m.size() == 1);
  CHECK(m[0]["name"] == "thing");
  CHECK(m[0]["reference"]["distance_m"].get<double>() < 2e-6);
}

// Issue "hostile input": SIGINT or SIGTERM at any moment of a batch leaves only
// whole lines, and --resume then gives what an uninterrupted run gives.
TEST_CASE("cli batch: killed at random moments, then resumed", "[batch][cli][signals]") {
  test::TempDir box;
  const std::string inputs = test::source_path("data/samples/objects");
  const std::string common = inputs + " --set output.timings=false --set grasp.clearance=false -q -j 2";
  const auto start = std::chrono::steady_clock::now();
  Cli r = cli(box, "batch " + common + " -o " + box.file("full.jsonl") + " --summary " + box.file("full.json"));
  REQUIRE(r.status == 0);
  const double full_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const auto full = records(box.file("full.jsonl"));
  const json full_summary = json::parse(test::read_bytes(box.file("full.json")));
  REQUIRE(full.size() > 100);

  // Moments between 5% and 80% of an uninterrupted run (so also under the
  // sanitizers' slower start), from a fixed seed.
  std::mt19937 random(20261214);
  std::uniform_real_distribution<double> share(0.05, 0.8);
  int interrupted = 0;
  for (int run = 0; run < 5; ++run) {
    const std::string out = box.file("cut" + std::to_string(run) + ".jsonl");
    const std::string cmd = std::string(GEOGRASP_CLI) + " batch " + common + " -o " + out;
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      execl("/bin/sh", "sh", "-c", ("exec " + cmd + " 2>/dev/null").c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    const int wait_ms = int(share(random) * full_ms);
    std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
    kill(pid, run % 2 ? SIGTERM : SIGINT);
    int raw = 0;
    REQUIRE(waitpid(pid, &raw, 0) == pid);
    INFO("run " << run << ", signal after " << wait_ms << " ms");
    const std::string text = fs::exists(out) ? test::read_bytes(out) : "";
    if (WIFSIGNALED(raw)) {
      CHECK(text.empty());  // only before main() installed its handlers: nothing written yet
    } else {
      const int status = WEXITSTATUS(raw);
      CHECK((status == 130 || status == 0));
      interrupted += status == 130;
    }
    CHECK((text.empty() || text.back() == '\n'));  // only whole lines
    const auto partial = records(out);              // each one parses
    CHECK(partial.size() <= full.size());
    r = cli(box, "batch " + common + " --resume -o " + out + " --summary " + box.file("resumed.json"));
    CHECK(r.status == 0);
    CHECK(records(out) == full);
    const json resumed = json::parse(test::read_bytes(box.file("resumed.json")));
    CHECK(resumed["overall"] == full_summary["overall"]);
    CHECK(resumed["by_name"] == full_summary["by_name"]);
  }
  CHECK(interrupted >= 3);  // most signals land while the batch runs
}

// Issue 19: a second Ctrl-C stops the batch at once (the first lets the clouds in
// flight finish); the lines written stay whole and --resume completes the run.
TEST_CASE("cli batch: a second signal stops at once, between two lines", "[batch][cli][signals]") {
  test::TempDir box;
  fs::create_directories(box.file("ds"));
  for (int i = 0; i < 6; ++i)
    fs::copy_file(test::sample("osd_learn33.pcd"), box.file("ds/s" + std::to_string(i) + ".pcd"));
  // Large report thumbnails keep each cloud in flight long enough (about 0.2 s) for the second signal.
  const std::string common = box.file("ds") + " --set output.timings=false -j 1 --report " + box.file("r.html") +
                             " --set render.thumbnail_width_px=2048";
  const auto start = std::chrono::steady_clock::now();
  Cli r = cli(box, "batch " + common + " -q -o " + box.file("full.jsonl"));
  REQUIRE(r.status == 0);
  // Not a timing assertion: where to aim the first signal (the middle of the second cloud).
  const auto per_cloud = (std::chrono::steady_clock::now() - start) / 6;
  const auto full = records(box.file("full.jsonl"));
  bool stopped = false;
  const std::string out = box.file("cut.jsonl"), err = box.file("err.txt");
  // The second signal must land while a cloud is in flight: a few tries. A try
  // whose batch ended first (its handlers gone, the second signal then kills it,
  // or the message never comes) only shows that lines stay whole.
  for (int attempt = 0; attempt < 5 && !stopped; ++attempt) {
    fs::remove(out);
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      const std::string cmd = std::string(GEOGRASP_CLI) + " batch " + common + " -o " + out + " 2>" + err;
      execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    // Once the first record is written (the handlers are in place, the second cloud in flight).
    for (int i = 0; i < 5000 && (!fs::exists(out) || test::read_bytes(out).find('\n') == std::string::npos); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::this_thread::sleep_for(per_cloud * (attempt + 1) / 6);
    kill(pid, SIGINT);
    // The second once the first was handled (two pending signals of one kind are one).
    for (int i = 0; i < 5000 && test::read_bytes(err).find("interrupt again to stop at once") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    kill(pid, SIGINT);
    int raw = 0;
    REQUIRE(waitpid(pid, &raw, 0) == pid);
    const std::string text = test::read_bytes(out), messages = test::read_bytes(err);
    INFO("attempt " << attempt << ": " << messages);
    CHECK((text.empty() || text.back() == '\n'));  // only whole lines
    const auto partial = records(out);               // each one parses
    CHECK(partial.size() <= full.size());
    if (!WIFEXITED(raw)) continue;  // the batch had ended: the second signal met the default handler
    CHECK(WEXITSTATUS(raw) == 130);
    stopped = messages.find("interrupted again: stopping now") != std::string::npos;
    if (stopped) CHECK(partial.size() < full.size());
  }
  CHECK(stopped);
  r = cli(box, "batch " + common + " -q --resume -o " + out);
  CHECK(r.status == 0);
  CHECK(records(out) == full);
}

TEST_CASE("cli batch --resume refuses a results file with a broken line in the middle", "[batch][cli]") {
  test::TempDir box;
  test::write_bytes(box.file("r.jsonl"), "{\"index\": 0}\nnot json\n{\"index\": 1}\n");
  const Cli r = cli(box, "batch " + test::sample("milk.pcd") + " --resume -q -o " + box.file("r.jsonl"));
  CHECK(r.status == 1);
  CHECK(r.err.find("line 2 is not a geograsp record") != std::string::npos);
  CHECK(test::read_bytes(box.file("r.jsonl")) == "{\"index\": 0}\nnot json\n{\"index\": 1}\n");  // untouched
}

TEST_CASE("cli batch: bytes that are not UTF-8 in a reference file end up in valid JSON", "[batch][cli][bad-input]") {
  test::TempDir box;
  fs::create_directories(box.file("ds/milk"));
  fs::copy_file(test::sample("milk.pcd"), box.file("ds/milk/a.pcd"));
  test::write_bytes(box.file("ds/milk/grasp.txt"), "\xff\xfe,0,1,0,0,1\n");  // found by fuzzing (a crash)
  const Cli r = cli(box, "batch " + box.file("ds") + " --reference grasp.txt -q -o " + box.file("r.jsonl"));
  CHECK(r.status == 0);
  const auto recs = records(box.file("r.jsonl"));
  REQUIRE(recs.size() == 1);
  CHECK(recs[0]["reference"]["error"].get<std::string>().find("non-number") != std::string::npos);
}

TEST_CASE("cli batch: exit 3 names the clouds without a grasp and why", "[batch][cli]") {
  test::TempDir box;
  fs::create_directories(box.file("ds"));
  fs::copy_file(test::sample("osd_learn28.pcd"), box.file("ds/a_scene.pcd"));
  // One point: no table, the whole cloud one object, too few points for a grasp.
  test::write_bytes(box.file("ds/b_one.pcd"), "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\n"
                                              "POINTS 1\nDATA ascii\n0 0 1\n");
  const Cli r = cli(box, "batch " + box.file("ds") + " --set grasp.method=paper -o " + box.file("r.jsonl"));
  CHECK(r.status == 3);
  INFO(r.err);
  CHECK(r.err.find("1 of 2 clouds have no object with a grasp") != std::string::npos);
  CHECK(r.err.find("b_one.pcd: 1 object, none with a grasp: 1 too_few_points") != std::string::npos);
  CHECK(r.err.find("a_scene.pcd:") == std::string::npos);
  // -q: one line, still on stderr.
  const Cli q = cli(box, "batch " + box.file("ds") + " --set grasp.method=paper -q -o " + box.file("q.jsonl"));
  CHECK(q.status == 3);
  CHECK(q.err.find("1 of 2 clouds have no object with a grasp (exit status 3)") != std::string::npos);
}
