// geograsp-cli end to end: exit codes, one-line errors, files written.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "helpers.hpp"

namespace {

struct Result {
  int status = -1;
  std::string out, err;
};

using test::read_bytes;

// A temporary directory to run the CLI in.
struct Sandbox {
  test::TempDir tmp;
  const std::string& dir = tmp.path;
  std::string file(const std::string& name) const { return tmp.file(name); }
  void write(const std::string& name, const std::string& bytes) const { test::write_bytes(file(name), bytes); }
  Result cli(const std::string& args, const std::string& env = "") const {
    const std::string cmd = (env.empty() ? "" : env + " ") + std::string(GEOGRASP_CLI) + " " + args + " > " +
                            file("stdout") + " 2> " + file("stderr");
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_bytes(file("stdout")), read_bytes(file("stderr"))};
  }
};

std::size_t lines(const std::string& s) {
  return std::size_t(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace

TEST_CASE("cli: a real scene to JSON on stdout", "[cli]") {
  Sandbox box;
  const Result r = box.cli("grasp " + test::sample("osd_learn27_quarter.pcd"));
  CHECK(r.status == 0);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc["schema"] == "geograsp/1");
  CHECK(doc["objects"].size() == 2);
  CHECK(doc["pick_order"].size() == 2);
  CHECK(doc["timings_ms"]["total"].get<double>() > 0);
  CHECK(r.err.find("2 objects") != std::string::npos);
}

TEST_CASE("cli: -o, --labels-out, several clouds, table format", "[cli]") {
  Sandbox box;
  Result r = box.cli("grasp " + test::sample("osd_learn27_quarter.pcd") + " " + test::sample("milk.pcd") + " -o " +
                     box.file("out.json") + " --labels-out " + box.file("{name}.labels.pcd") + " -q");
  CHECK(r.status == 0);
  CHECK(r.out.empty());
  CHECK(r.err.empty());  // -q
  const auto doc = nlohmann::json::parse(read_bytes(box.file("out.json")));
  REQUIRE(doc["clouds"].size() == 2);
  CHECK(doc["clouds"][1]["input"]["path"] == test::sample("milk.pcd"));
  const geograsp::LoadedCloud labels = geograsp::read_cloud(box.file("osd_learn27_quarter.labels.pcd"));
  CHECK(labels.cloud.organized());
  CHECK(std::count(labels.cloud.labels.begin(), labels.cloud.labels.end(), 2u) ==
        doc["clouds"][0]["objects"][0]["points"].get<long>());
  CHECK(geograsp::read_cloud(box.file("milk.labels.pcd")).cloud.size() == 13704);

  r = box.cli("grasp " + test::sample("osd_learn27_quarter.pcd") + " --format table");
  CHECK(r.status == 0);
  CHECK(r.out.find("status") != std::string::npos);
  CHECK(lines(r.out) == 4);  // title, header, two objects

  r = box.cli("grasp " + test::sample("osd_learn0.pcd") + " " + test::sample("milk.pcd") + " --labels-out x.pcd");
  CHECK(r.status == 2);
  CHECK(r.err.find("{name}") != std::string::npos);
}

TEST_CASE("cli: a bad file in a list: one line, exit 1, the others still reported", "[cli][bad-input]") {
  Sandbox box;
  box.write("bad.pcd",
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000\nHEIGHT 1\n"
            "POINTS 1000000000\nDATA binary\n" +
                std::string(1000, 'x'));
  const Result r =
      box.cli("grasp " + test::sample("milk.pcd") + " " + box.file("bad.pcd") + " " + test::sample("osd_learn0.pcd"));
  CHECK(r.status == 1);
  CHECK(r.err.find("error: " + box.file("bad.pcd") + ": PCD header: WIDTH x HEIGHT") != std::string::npos);
  const auto doc = nlohmann::json::parse(r.out);
  REQUIRE(doc["clouds"].size() == 3);
  CHECK(doc["clouds"][0]["objects"].size() == 1);
  CHECK(doc["clouds"][1]["error"].get<std::string>().find("exceeds the limit") != std::string::npos);
  CHECK(doc["clouds"][2]["objects"].size() == 2);
}

TEST_CASE("cli: every kind of bad input fails fast with a clear message", "[cli][bad-input]") {
  Sandbox box;
  box.write("empty.pcd", "");
  box.write("noise.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n");
  box.write("nan.pcd",
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n"
            "nan nan nan\nnan nan nan\n");
  box.write("one.pcd",
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n"
            "0 0 1\n");
  struct Expect {
    std::string args;
    int status;
    std::string message;
  };
  const std::vector<Expect> cases = {
      {"grasp " + box.file("missing.pcd"), 1, "missing.pcd: No such file or directory"},
      {"grasp " + box.dir, 1, "is a directory"},
      {"grasp " + box.file("empty.pcd"), 1, "empty.pcd: empty file"},
      {"grasp " + box.file("noise.ply"), 1, "no x, y, z properties"},
      {"grasp " + box.file("nan.pcd"), 3, "no finite point"},
      {"grasp " + box.file("one.pcd"), 3, "too_few_points"},
      {"grasp --set grasp.w1=0 " + test::sample("milk.pcd"), 1, "grasp.w1: must be > 0"},
      {"grasp " + test::sample("milk.pcd") + " --set grasp.bogus=1", 1, "unknown key 'grasp.bogus'"},
      {"grasp " + test::sample("milk.pcd") + " -c " + box.file("missing.json"), 1, "missing.json"},
      {"grasp " + test::sample("milk.pcd") + " --frobnicate", 2, "frobnicate"},
      {"grasp", 2, "CLOUD"},
      {"grasp " + test::sample("milk.pcd") + " -o /nonexistent-dir/out.json", 1, "/nonexistent-dir/out.json"},
  };
  for (const Expect& e : cases) {
    INFO(e.args);
    const Result r = box.cli(e.args);
    CHECK(r.status == e.status);
    CHECK(r.err.find(e.message) != std::string::npos);
    INFO(r.err);
  }
}

TEST_CASE("cli: same input, same bytes out", "[cli][determinism]") {
  Sandbox box;
  const std::string args = "grasp " + test::sample("osd_learn33.pcd") + " --set output.timings=false -q";
  const Result a = box.cli(args), b = box.cli(args);
  CHECK(a.status == 0);
  CHECK(a.out == b.out);
  CHECK(a.out.find("timings_ms") == std::string::npos);
}

TEST_CASE("cli: --hand and --arm select presets, and config --hand prints one", "[cli][hand]") {
  Sandbox box;
  Result r = box.cli("grasp " + test::sample("milk.pcd") + " --hand robotiq-2f-85 --arm pa10-mhi -q");
  REQUIRE(r.status == 0);
  auto doc = nlohmann::json::parse(r.out);
  CHECK(doc["hand_model"]["profile"] == "robotiq-2f-85");
  CHECK(doc["hand_model"]["max_amplitude_m"] == 0.085);
  CHECK(doc["arm_model"]["link_lengths_m"][2] == 0.5);
  const auto& hand = doc["objects"][0]["grasps"][0]["hand"];
  CHECK(hand["fingertips"].contains("pad_1"));
  CHECK(hand["joints_rad"].empty());

  // A profile file works like its name; --set applies on top.
  r = box.cli("grasp " + test::sample("osd_learn0.pcd") + " --hand " + test::source_path("config/hands/franka-hand.json") +
              " --set grasp.fingertip_width_m=0.02 -q");
  REQUIRE(r.status == 0);
  doc = nlohmann::json::parse(r.out);
  CHECK(doc["hand_model"]["tool_offset_m"] == 0.1034);
  CHECK(doc["hand_model"]["fingertip_width_m"] == 0.02);
  CHECK(doc["hand_model"]["max_amplitude_m"] == 0.08);

  r = box.cli("grasp " + test::sample("milk.pcd") + " --hand shadow-hand");
  CHECK(r.status == 1);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find("unknown hand profile 'shadow-hand'") != std::string::npos);

  r = box.cli("config --hand allegro-right");
  CHECK(r.status == 0);
  CHECK(nlohmann::json::parse(r.out)["hand"]["left"] == false);
}

TEST_CASE("cli: -c repeats, applied in order: a later file's keys over an earlier one's", "[cli]") {
  Sandbox box;
  box.write("a.json", R"({"grasp": {"top_k": 2}, "cluster": {"min_points": 150}})");
  box.write("b.json", R"({"grasp": {"top_k": 4}})");
  const std::string milk = test::sample("milk.pcd"), a = box.file("a.json"), b = box.file("b.json");
  Result r = box.cli("grasp " + milk + " -c " + a + " -c " + b + " -q");
  REQUIRE(r.status == 0);
  auto doc = nlohmann::json::parse(r.out);
  CHECK(doc["config"]["grasp"]["top_k"] == 4);
  CHECK(doc["config"]["cluster"]["min_points"] == 150);  // a.json's key, which b.json leaves alone
  r = box.cli("grasp " + milk + " -c " + b + " -c " + a + " --set grasp.top_k=3 -q");
  REQUIRE(r.status == 0);
  CHECK(nlohmann::json::parse(r.out)["config"]["grasp"]["top_k"] == 3);  // --set after every file
  r = box.cli("grasp " + milk + " -c " + b + " -c " + a + " -q");
  REQUIRE(r.status == 0);
  CHECK(nlohmann::json::parse(r.out)["config"]["grasp"]["top_k"] == 2);
  // -c takes one file: the cloud named after it is a cloud.
  r = box.cli("grasp -c " + a + " " + milk + " -q");
  REQUIRE(r.status == 0);
  CHECK(nlohmann::json::parse(r.out)["input"]["path"] == milk);
}

TEST_CASE("cli: PCL loads only for cluster.method=lccp, from its plugin", "[cli][lccp]") {
  Sandbox box;
  // The loader lists every library it opens (LD_DEBUG=files): none of PCL's for a run without lccp.
  Result r = box.cli("grasp " + test::sample("milk.pcd") + " -q -o " + box.file("milk.json"), "LD_DEBUG=files");
  REQUIRE(r.status == 0);
  CHECK(r.err.find("libpcl") == std::string::npos);
  CHECK(r.err.find("geograsp-lccp") == std::string::npos);
  CHECK(r.err.find("libgeograsp") == std::string::npos);
  CHECK(r.err.find("calling init") != std::string::npos);  // the listing is there
  // A plugin that is not there: one line, exit 1.
  r = box.cli("grasp " + test::sample("milk.pcd") + " --set cluster.method=lccp -q");
#ifdef GEOGRASP_HAS_LCCP
  CHECK(r.status == 0);  // built with PCL: the plugin beside the CLI
  CHECK(nlohmann::json::parse(r.out)["objects"].size() >= 1);
#else
  CHECK(r.status == 1);
  CHECK(r.err.find("lccp is not in this build") != std::string::npos);
#endif
  const std::string missing = box.file("none.so");
  r = box.cli("grasp " + test::sample("milk.pcd") + " --set cluster.method=lccp -q", "GEOGRASP_LCCP_PLUGIN=" + missing);
  CHECK(r.status == 1);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find(missing) != std::string::npos);
}

// Issue 19: "-" reads the cloud from standard input (a pipe from a capture
// program), with the same checks as a file.
TEST_CASE("cli: - reads a PCD or PLY from standard input", "[cli][bad-input]") {
  Sandbox box;
  const std::string sample = test::sample("osd_learn28.pcd");
  const std::string cli = std::string(GEOGRASP_CLI) + " grasp - --set output.timings=false -q";
  auto piped = [&](const std::string& producer, const std::string& args = "") {
    const std::string cmd = producer + " | " + cli + " " + args + " > " + box.file("stdout") + " 2> " + box.file("stderr");
    const int raw = std::system(cmd.c_str());
    return Result{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_bytes(box.file("stdout")), read_bytes(box.file("stderr"))};
  };
  // Down a pipe, the same document as from the file (but for the path).
  const Result file = box.cli("grasp " + sample + " --set output.timings=false -q");
  REQUIRE(file.status == 0);
  const Result pipe = piped("cat " + sample);
  REQUIRE(pipe.status == 0);
  auto a = nlohmann::json::parse(file.out), b = nlohmann::json::parse(pipe.out);
  CHECK(b["input"]["path"] == "-");
  a["input"].erase("path"), b["input"].erase("path");
  CHECK(a == b);
  // A PLY, chosen by content as for files.
  box.write("three.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                         "property float z\nend_header\n0 0 1\n0.1 0 1\n0 0.1 1\n");
  const Result ply = piped("cat " + box.file("three.ply"));
  CHECK(ply.status == 3);  // read, but three points hold no object
  CHECK(nlohmann::json::parse(ply.out)["input"]["points"] == 3);
  CHECK(nlohmann::json::parse(ply.out)["input"]["format"] == "ply/ascii");
  // A truncated stream, an empty one, one over the point limit: one line naming "-".
  const Result cut = piped("head -c 100000 " + sample);
  CHECK(cut.status == 1);
  CHECK(cut.err.find("error: -: truncated") != std::string::npos);
  const Result empty = piped("true");
  CHECK(empty.status == 1);
  CHECK(empty.err.find("error: -: empty file") != std::string::npos);
  const Result big = piped("cat " + sample, "--set input.max_points=1000");
  CHECK(big.status == 1);
  CHECK(big.err.find("input.max_points") != std::string::npos);
  // Standard input once.
  const Result twice = box.cli("grasp - - < /dev/null");
  CHECK(twice.status == 2);
  CHECK(twice.err.find("can be given once") != std::string::npos);
}

// Issue "The library as a product": ground truth is scored only when asked
// for, so a stray CLOUD.truth.json beside a cloud never changes the output.
TEST_CASE("cli: --truth off by default, auto beside the cloud, or one file", "[cli][truth]") {
  Sandbox box;
  const std::string cloud = test::source_path("data/samples/objects/milk_standing.pcd");
  const std::string truth = test::source_path("data/samples/objects/milk_standing.truth.json");
  box.write("box.pcd", read_bytes(cloud));
  box.write("box.truth.json", read_bytes(truth));
  box.write("elsewhere.pcd", read_bytes(cloud));

  Result r = box.cli("grasp " + box.file("box.pcd") + " -q");
  REQUIRE(r.status == 0);
  CHECK_FALSE(nlohmann::json::parse(r.out).contains("truth"));

  r = box.cli("grasp " + box.file("box.pcd") + " --truth auto -q");
  REQUIRE(r.status == 0);
  const auto beside = nlohmann::json::parse(r.out);
  REQUIRE(beside.contains("truth"));
  CHECK(beside["truth"]["per_object"].size() == 1);

  r = box.cli("grasp " + box.file("elsewhere.pcd") + " --truth auto -q");  // none beside: no block, no error
  CHECK(r.status == 0);
  CHECK_FALSE(nlohmann::json::parse(r.out).contains("truth"));

  r = box.cli("grasp " + box.file("elsewhere.pcd") + " --truth " + box.file("box.truth.json") + " -q");
  REQUIRE(r.status == 0);
  CHECK(nlohmann::json::parse(r.out)["truth"] == beside["truth"]);

  r = box.cli("batch " + box.file("box.pcd") + " --truth " + box.file("box.truth.json") + " -q -o " + box.file("r.jsonl"));
  CHECK(r.status == 1);
  CHECK(r.err.find("--truth auto") != std::string::npos);
  CHECK(lines(r.err) == 1);
}

TEST_CASE("cli: a z-up cloud without its camera pose: one line naming the file and what to set, exit 1", "[cli][bad-input]") {
  Sandbox box;
  const std::string haf = test::sample("haf_table1_zup.pcd");
  const Result r = box.cli("grasp " + haf);
  CHECK(r.status == 1);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.rfind("error: " + haf + ": the cloud is in a z-up frame", 0) == 0);
  CHECK(r.err.find("input.frame=zup and input.T_zup_camera") != std::string::npos);
  CHECK(box.cli("grasp " + haf + " -c " + test::source_path("config/haf-zup.json") + " -q").status == 0);
}
