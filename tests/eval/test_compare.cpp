// geograsp-cli compare and its comparison (lib/eval/compare.cpp): tolerances
// by kind, objects matched by id or box, records by path or index, exit codes.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "eval/compare.hpp"
#include "helpers.hpp"

using nlohmann::json;

namespace {

json golden_doc() {
  return json::parse(test::read_bytes(test::source_path("tests/golden/completed/real/osd_learn33.json")));
}

// The first object with a grasp.
std::size_t grasped(const json& doc) {
  for (std::size_t k = 0; k < doc["objects"].size(); ++k)
    if (!doc["objects"][k]["grasps"].empty()) return k;
  FAIL("no object with a grasp");
  return 0;
}

int cli(const std::string& args, std::string* out = nullptr) {
  test::TempDir tmp;
  const std::string cmd = std::string(GEOGRASP_CLI) + " " + args + " > " + tmp.file("out") + " 2> " + tmp.file("err");
  const int raw = std::system(cmd.c_str());
  if (out) *out = test::read_bytes(tmp.file("out")) + test::read_bytes(tmp.file("err"));
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

}  // namespace

TEST_CASE("compare: equal documents, and tolerances by kind", "[compare]") {
  const json g = golden_doc();
  CHECK(geograsp::compare_documents(g, g).equal());
  const std::size_t k = grasped(g);
  const std::string object = "object " + std::to_string(g["objects"][k]["id"].get<int>());

  json moved = g;  // a contact 0.2 mm away: beyond 1e-4 m, within 1e-3 m
  moved["objects"][k]["grasps"][0]["contacts"][0][0] = g["objects"][k]["grasps"][0]["contacts"][0][0].get<double>() + 2e-4;
  geograsp::Comparison c = geograsp::compare_documents(g, moved);
  REQUIRE(c.differences.size() == 1);
  CHECK(c.differences[0].kind == "m");
  CHECK(c.differences[0].object == object);
  CHECK(c.differences[0].field == "grasps[0].contacts[0][0]");
  CHECK(c.differences[0].delta == Approx(2e-4).margin(1e-9));
  CHECK(geograsp::describe(c.differences[0]).find("contacts[0][0]") != std::string::npos);
  geograsp::CompareTolerances loose;
  loose.m = 1e-3;
  CHECK(geograsp::compare_documents(g, moved, loose).equal());

  json turned = g, ranked = g, status = g;
  turned["objects"][k]["grasps"][0]["normals"][1][2] = turned["objects"][k]["grasps"][0]["normals"][1][2].get<double>() + 0.01;
  ranked["objects"][k]["grasps"][0]["rank"] = ranked["objects"][k]["grasps"][0]["rank"].get<double>() + 0.01;
  status["objects"][k]["status"] = "no_valid_pair";
  CHECK(geograsp::compare_documents(g, turned).differences.at(0).kind == "rad");
  CHECK(geograsp::compare_documents(g, ranked).differences.at(0).kind == "rank");
  CHECK(geograsp::compare_documents(g, status).differences.at(0).kind == "exact");
  // A palm translation is metres, its rotation radians.
  json palm = g;
  palm["objects"][k]["grasps"][0]["hand"]["T_camera_palm"][1][3] = 5.0;
  palm["objects"][k]["grasps"][0]["hand"]["T_camera_palm"][1][1] = 5.0;
  c = geograsp::compare_documents(g, palm);
  REQUIRE(c.differences.size() == 2);
  CHECK(c.differences[0].kind == "rad");  // [1][1] comes first
  CHECK(c.differences[1].kind == "m");
}

TEST_CASE("compare: objects by id, else by their boxes, and ignored fields", "[compare]") {
  const json g = golden_doc();
  REQUIRE(g["objects"].size() >= 3);
  // The segmentation numbered the objects differently: same objects, reversed ids.
  json renumbered = g;
  const int n = int(g["objects"].size());
  for (int k = 0; k < n; ++k) renumbered["objects"][std::size_t(k)]["id"] = n - 1 - k;
  for (auto& id : renumbered["pick_order"]) id = n - 1 - id.get<int>();
  CHECK(geograsp::compare_documents(g, renumbered).equal());
  // One object lost: reported once, the others still compared.
  json lost = g;
  lost["objects"].erase(lost["objects"].begin() + 1);
  const geograsp::Comparison c = geograsp::compare_documents(g, lost);
  REQUIRE_FALSE(c.equal());
  CHECK(c.differences[0].kind == "missing");
  CHECK(c.differences[0].object == "object " + std::to_string(g["objects"][1]["id"].get<int>()));

  json other = g;
  other["config"]["grasp"]["method"] = "paper";
  other["input"]["path"] = "elsewhere/osd_learn33.pcd";
  CHECK(geograsp::compare_documents(g, other).differences.size() == 2);
  geograsp::CompareTolerances tol;
  tol.ignore = {"config", "input.path"};
  CHECK(geograsp::compare_documents(g, other, tol).equal());
}

TEST_CASE("compare: batch records by path, then by index", "[compare]") {
  json a = golden_doc(), b = golden_doc();
  a["index"] = 0, b["index"] = 1;
  b["input"]["path"] = "other.pcd";
  const std::vector<json> golden = {a, b};
  CHECK(geograsp::compare_records(golden, {b, a}).equal());  // order does not matter
  json moved = b;
  moved["input"]["path"] = "/ci/checkout/other.pcd";  // another dataset root: matched by index
  geograsp::Comparison c = geograsp::compare_records(golden, {a, moved});
  REQUIRE(c.differences.size() == 1);
  CHECK(c.differences[0].field == "input.path");
  c = geograsp::compare_records(golden, {a});
  REQUIRE(c.differences.size() == 1);
  CHECK(c.differences[0].kind == "missing");
  CHECK(c.clouds == 2);
  CHECK(c.clouds_differing == 1);
}

TEST_CASE("cli compare: exit 0 equal, 1 differ, 2 bad input, and a json report", "[compare][cli]") {
  test::TempDir tmp;
  const std::string golden = test::source_path("tests/golden/completed/real/osd_learn33.json");
  const std::string cloud = test::source_path("data/samples/real/osd_learn33.pcd");
  REQUIRE(cli("grasp " + cloud + " --truth auto -q --set output.timings=false -o " + tmp.file("now.json")) == 0);
  std::string out;
  CHECK(cli("compare " + golden + " " + tmp.file("now.json") + " --ignore input.path", &out) == 0);
  CHECK(out.find("equal within tolerance: 1 clouds") != std::string::npos);
  REQUIRE(cli("grasp " + cloud + " -q --set output.timings=false --set grasp.w1=2 --set grasp.method=paper -o " +
              tmp.file("paper.json")) != 2);
  CHECK(cli("compare " + golden + " " + tmp.file("paper.json") + " --ignore input.path,config --format json", &out) == 1);
  const json report = json::parse(out);
  CHECK(report["equal"] == false);
  CHECK(report["differences"].size() > 0);
  CHECK(report["differences"][0].contains("field"));
  test::write_bytes(tmp.file("broken.json"), "{\"objects\": [");
  CHECK(cli("compare " + golden + " " + tmp.file("broken.json"), &out) == 2);
  CHECK(out.find("broken.json") != std::string::npos);
  CHECK(cli("compare " + golden + " " + tmp.file("missing.json"), &out) == 2);
  CHECK(std::count(out.begin(), out.end(), '\n') == 1);
  json odd = golden_doc();  // JSON, but not a geograsp document where it matters
  odd["objects"][0]["id"] = "zero";
  test::write_bytes(tmp.file("odd.json"), odd.dump());
  CHECK(cli("compare " + golden + " " + tmp.file("odd.json"), &out) == 2);
  CHECK(out.find("not a geograsp document") != std::string::npos);
}

// Issue 19's acceptance: compare passes an unchanged batch of the bundled
// objects and catches a changed ranking weight in it (paper's method: its
// ranking uses the weights on every object).
TEST_CASE("cli compare: a batch of the bundled objects, unchanged and with a changed weight", "[compare][cli][batch]") {
  test::TempDir tmp;
  // Every third object of the bundled set, as a manifest.
  std::string manifest;
  std::vector<std::string> clouds;
  for (const auto& e : std::filesystem::directory_iterator(test::source_path("data/samples/objects")))
    if (e.path().extension() == ".pcd") clouds.push_back(e.path().string());
  std::sort(clouds.begin(), clouds.end());
  for (std::size_t i = 0; i < clouds.size(); i += 3) manifest += clouds[i] + "\n";
  test::write_bytes(tmp.file("objects.txt"), manifest);
  const std::string batch = "batch " + tmp.file("objects.txt") + " -q -j 2 --set grasp.method=paper -o ";
  REQUIRE(cli(batch + tmp.file("golden.jsonl")) % 3 == 0);  // 0, or 3 when some cloud has no grasp
  REQUIRE(cli(batch + tmp.file("again.jsonl")) % 3 == 0);
  REQUIRE(cli(batch + tmp.file("w1.jsonl") + " --set grasp.w1=2") % 3 == 0);
  std::string out;
  CHECK(cli("compare " + tmp.file("golden.jsonl") + " " + tmp.file("again.jsonl"), &out) == 0);
  CHECK(out.find("equal within tolerance: " + std::to_string((clouds.size() + 2) / 3) + " clouds") != std::string::npos);
  CHECK(cli("compare " + tmp.file("golden.jsonl") + " " + tmp.file("w1.jsonl") + " --ignore config,config_id", &out) == 1);
  CHECK(out.find("rank") != std::string::npos);
}
