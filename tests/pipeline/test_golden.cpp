// Golden files: every bundled sample's output for the paper's method and the
// default (tests/golden/<method>, written by scripts/update-golden.sh) against a
// fresh run, with tolerances, and a readable account of what moved.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geograsp/json.hpp"
#include "eval/compare.hpp"
#include "eval/truth.hpp"
#include "helpers.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// The words after `key` on the first line of a tests/golden table (`key word...`, # comments) that
// starts with it; none when no line does.
std::vector<std::string> row_of(const std::string& table, const std::string& key) {
  std::ifstream in(test::source_path("tests/golden/" + table));
  std::string line, first, word;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    if (line.empty() || line[0] == '#' || !(s >> first) || first != key) continue;
    std::vector<std::string> out;
    while (s >> word) out.push_back(word);
    return out;
  }
  return {};
}

std::string config_for(const std::string& sample) {
  const std::vector<std::string> row = row_of("configs.txt", sample);
  return row.empty() ? "" : row[0];
}

// What a golden set is made with (tests/golden/methods.txt): configuration files, then settings.
struct MethodSettings {
  std::vector<std::string> configs, overrides;
};

// The CLI's document for a sample, computed in process: the sample's configuration, then the method's.
json fresh(const std::string& sample, const MethodSettings& method = {}) {
  std::vector<std::string> overrides = {"output.timings=false"}, configs;
  overrides.insert(overrides.end(), method.overrides.begin(), method.overrides.end());
  if (!config_for(sample).empty()) configs.push_back(config_for(sample));
  configs.insert(configs.end(), method.configs.begin(), method.configs.end());
  const test::Run run = test::run_file(test::source_path(sample), overrides, configs);
  json doc = geograsp::scene_json(run.loaded, run.result, run.settings);
  doc["input"]["path"] = sample;
  const std::string truth = geograsp::truth_path_for(test::source_path(sample));
  if (fs::exists(truth)) doc["truth"] = geograsp::score_against_truth(truth, run.loaded.cloud, run.result, run.settings);
  return doc;
}

// Differences beyond the golden tolerances, with geograsp-cli compare's
// comparison (lib/eval/compare.cpp): positions 1 mm, angles and directions
// 1e-3 rad, ranks and other numbers 1e-3; integers, statuses, messages, pick
// order, arm reachability and truth verdicts identical. The configuration echo
// is left out (it changes with every new setting).
std::vector<std::string> compare(const json& golden, const json& now) {
  geograsp::CompareTolerances tol;
  tol.m = 1e-3, tol.rad = 1e-3, tol.rank = 1e-3, tol.other = 1e-3;
  tol.ignore = {"timings_ms", "time_ms", "config"};
  std::vector<std::string> diffs;
  for (const geograsp::Difference& d : geograsp::compare_documents(golden, now, tol).differences)
    diffs.push_back(geograsp::describe(d));
  return diffs;
}

// A golden set's settings (tests/golden/methods.txt, which scripts/update-golden.sh reads too): each
// method named explicitly, the paper's with its segmentation (config/paper.json).
MethodSettings method_settings(const std::string& method) {
  const std::vector<std::string> row = row_of("methods.txt", method);
  MethodSettings out;
  if (row.empty()) out.overrides = {"no settings for " + method + " in tests/golden/methods.txt"};  // refused
  for (const std::string& word : row)
    (word.size() > 5 && word.compare(word.size() - 5, 5, ".json") == 0 ? out.configs : out.overrides).push_back(word);
  return out;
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
  REQUIRE(files.size() >= 2 * 209);  // per method: 193 objects in their poses, 5 scenes, 11 real clouds
  std::size_t failed = 0;
  for (const std::string& file : files) {
    const json golden = json::parse(test::read_bytes(file));
    const std::string sample = golden["input"]["path"].get<std::string>();
    const std::string method = fs::path(file).parent_path().parent_path().filename().string();
    INFO(file);
    REQUIRE((method == "paper" || method == "completed"));
    const std::vector<std::string> diffs = compare(golden, fresh(sample, method_settings(method)));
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
  CHECK(compare(golden, fresh(sample, method_settings("paper"))).empty());
  MethodSettings changed = method_settings("paper");
  changed.overrides.push_back("grasp.w1=2.0");
  const auto diffs = compare(golden, fresh(sample, changed));
  CHECK(!diffs.empty());
  bool rank_moved = false;
  for (const auto& d : diffs) rank_moved = rank_moved || d.find("rank") != std::string::npos;
  CHECK(rank_moved);
}
