// Golden files: every bundled sample's output for the paper's method and the
// default (tests/golden/<method>, written by scripts/update-golden.sh) against a
// fresh run, with tolerances, and a readable account of what moved.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geograsp/json.hpp"
#include "eval/truth.hpp"
#include "helpers.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string config_for(const std::string& sample) {
  std::ifstream in(test::source_path("tests/golden/configs.txt"));
  std::string a, b, line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    if (line.empty() || line[0] == '#' || !(s >> a >> b)) continue;
    if (a == sample) return b;
  }
  return "";
}

// The CLI's document for a sample, computed in process.
json fresh(const std::string& sample, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> overrides = {"output.timings=false"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  const test::Run run = test::run_file(test::source_path(sample), overrides, config_for(sample));
  json doc = geograsp::scene_json(run.loaded, run.result, run.settings);
  doc["input"]["path"] = sample;
  const std::string truth = geograsp::truth_path_for(test::source_path(sample));
  if (fs::exists(truth)) doc["truth"] = geograsp::score_against_truth(truth, run.loaded.cloud, run.result, run.settings);
  return doc;
}

std::string point(const json& p) {
  std::ostringstream o;
  o.precision(4);
  o << std::fixed << "(" << p[0].get<double>() << ", " << p[1].get<double>() << ", " << p[2].get<double>() << ")";
  return o.str();
}
double distance(const json& a, const json& b) {
  double s = 0;
  for (int i = 0; i < 3; ++i) s += std::pow(a[i].get<double>() - b[i].get<double>(), 2);
  return std::sqrt(s);
}

// Differences beyond the tolerances: positions 1 mm, ranks 1e-3; object count,
// statuses, pick order and truth verdicts identical.
std::vector<std::string> compare(const json& golden, const json& now) {
  std::vector<std::string> diffs;
  auto note = [&](const std::string& s) { diffs.push_back(s); };
  if (golden["objects"].size() != now["objects"].size()) {
    note("objects: " + std::to_string(golden["objects"].size()) + " -> " + std::to_string(now["objects"].size()));
    return diffs;
  }
  if (golden["pick_order"] != now["pick_order"])
    note("pick order: " + golden["pick_order"].dump() + " -> " + now["pick_order"].dump());
  for (std::size_t k = 0; k < golden["objects"].size(); ++k) {
    const json &g = golden["objects"][k], &n = now["objects"][k];
    const std::string id = "object " + std::to_string(k) + ": ";
    if (g["status"] != n["status"]) note(id + "status " + g["status"].dump() + " -> " + n["status"].dump());
    if (g["grasps"].size() != n["grasps"].size()) {
      note(id + "grasps " + std::to_string(g["grasps"].size()) + " -> " + std::to_string(n["grasps"].size()));
      continue;
    }
    for (std::size_t j = 0; j < g["grasps"].size(); ++j) {
      const json &a = g["grasps"][j], &b = n["grasps"][j];
      for (int c = 0; c < 2; ++c)
        if (distance(a["contacts"][c], b["contacts"][c]) > 1e-3)
          note(id + "contact " + std::to_string(c + 1) + " moved " +
               std::to_string(int(std::lround(distance(a["contacts"][c], b["contacts"][c]) * 1e3))) + " mm: " +
               point(a["contacts"][c]) + " -> " + point(b["contacts"][c]));
      if (std::abs(a["rank"].get<double>() - b["rank"].get<double>()) > 1e-3)
        note(id + "rank " + a["rank"].dump() + " -> " + b["rank"].dump());
      if (a.contains("hand") != b.contains("hand")) {
        note(id + "hand pose appeared or vanished");
      } else if (a.contains("hand") && distance(a["hand"]["position_m"], b["hand"]["position_m"]) > 1e-3) {
        note(id + "palm moved: " + point(a["hand"]["position_m"]) + " -> " + point(b["hand"]["position_m"]));
      }
      if (a.contains("arm") && a["arm"]["grasp"]["reachable"] != b["arm"]["grasp"]["reachable"])
        note(id + "arm reachable " + a["arm"]["grasp"]["reachable"].dump() + " -> " +
             b["arm"]["grasp"]["reachable"].dump());
    }
  }
  if (golden.contains("truth") && golden["truth"].contains("objects"))
    for (std::size_t k = 0; k < golden["truth"]["objects"].size(); ++k) {
      const json &g = golden["truth"]["objects"][k], &n = now["truth"]["objects"][k];
      if (g["success"] != n["success"] || g["recalled"] != n["recalled"])
        note("truth " + g["name"].get<std::string>() + ": success " + g["success"].dump() + " -> " +
             n["success"].dump() + ", recalled " + g["recalled"].dump() + " -> " + n["recalled"].dump());
    }
  return diffs;
}

std::vector<std::string> golden_files() {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(test::source_path("tests/golden")))
    if (e.path().extension() == ".json") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("golden files: every bundled sample gives its recorded output", "[golden]") {
  // tests/golden/<method>/<set>/<sample>.json, each method named explicitly.
  const std::vector<std::string> files = golden_files();
  REQUIRE(files.size() >= 2 * 208);  // per method: 193 objects in their poses, 5 scenes, 10 real clouds
  std::size_t failed = 0;
  for (const std::string& file : files) {
    const json golden = json::parse(test::read_bytes(file));
    const std::string sample = golden["input"]["path"].get<std::string>();
    const std::string method = fs::path(file).parent_path().parent_path().filename().string();
    INFO(file);
    REQUIRE((method == "paper" || method == "completed"));
    const std::vector<std::string> diffs = compare(golden, fresh(sample, {"grasp.method=" + method}));
    if (diffs.empty()) continue;
    ++failed;
    std::string text = sample + " differs from " + fs::path(file).filename().string() + ":";
    for (const std::string& d : diffs) text += "\n  " + d;
    FAIL_CHECK(text);
  }
  INFO("run scripts/update-golden.sh only for an intended change of the method, explained in its commit");
  CHECK(failed == 0);
}

TEST_CASE("golden files: a changed ranking weight is caught (paper)", "[golden]") {
  const std::string sample = "data/samples/scenes/clear_5.pcd";
  const json golden = json::parse(test::read_bytes(test::source_path("tests/golden/paper/scenes/clear_5.json")));
  CHECK(compare(golden, fresh(sample, {"grasp.method=paper"})).empty());
  const auto diffs = compare(golden, fresh(sample, {"grasp.method=paper", "grasp.w1=2.0"}));
  CHECK(!diffs.empty());
  bool rank_moved = false;
  for (const auto& d : diffs) rank_moved = rank_moved || d.find("rank") != std::string::npos;
  CHECK(rank_moved);
}
