// One home per value: config/default.json, the README table and the
// validation all follow the Settings struct.
#include <catch2/catch.hpp>
#include <fstream>

#include "geograsp/config.hpp"
#include "geograsp/errors.hpp"
#include "helpers.hpp"

using namespace geograsp;
using nlohmann::json;

namespace {
std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
std::string config_error(const std::string& assignment) {
  Settings s;
  try {
    apply_override(s, assignment);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("config/default.json holds every value with its default", "[config]") {
  const json file = json::parse(read_text(test::source_path("config/default.json")));
  CHECK(file == to_json(Settings{}));
  Settings s;
  apply_config_file(s, test::source_path("config/default.json"));
  CHECK(to_json(s) == to_json(Settings{}));
}

TEST_CASE("the README documents every value with unit and default", "[config]") {
  const std::string readme = read_text(test::source_path("README.md"));
  for (const ParamRow& row : describe_params()) {
    INFO(row.key);
    const std::string line_start =
        "| `" + row.key + "` | " + (row.unit.empty() ? "-" : row.unit) + " | `" + row.default_value + "` |";
    CHECK(readme.find(line_start) != std::string::npos);
  }
}

TEST_CASE("shipped configurations are valid", "[config]") {
  for (const char* f : {"config/haf-zup.json", "config/haf-object-zup.json"}) {
    Settings s;
    CHECK_NOTHROW(apply_config_file(s, test::source_path(f)));
    CHECK(s.input.frame == "zup");
  }
  Settings paper;
  CHECK_NOTHROW(apply_config_file(paper, test::source_path("config/paper.json")));
  CHECK(paper.grasp.method == "paper");
  CHECK(paper.cluster.method == "euclidean");
  CHECK(paper.table.distance_threshold_m == 0.01);
}

TEST_CASE("overrides parse JSON values", "[config]") {
  Settings s;
  apply_override(s, "grasp.top_k=3");
  apply_override(s, "table.enabled=false");
  apply_override(s, "input.viewpoint=ignore");
  apply_override(s, "table.fallback_normal=[0,0,-1]");
  apply_override(s, "crop.max_z_m=null");
  apply_override(s, "grasp.w1=2.5");
  CHECK(s.grasp.top_k == 3);
  CHECK_FALSE(s.table.enabled);
  CHECK(s.input.viewpoint == "ignore");
  CHECK(s.table.fallback_normal == std::array<double, 3>{0, 0, -1});
  CHECK(std::isinf(s.crop.max_z_m));
  CHECK(s.grasp.w1 == 2.5);
  CHECK(to_json(s)["crop"]["max_z_m"].is_null());
}

TEST_CASE("bad values are refused, naming the key", "[config][bad-input]") {
  CHECK(config_error("grasp.normal_radius_m=-0.01").find("grasp.normal_radius_m: must be > 0") != std::string::npos);
  CHECK(config_error("grasp.w1=0").find("grasp.w1: must be > 0") != std::string::npos);
  CHECK(config_error("grasp.w1=1,5").find("grasp.w1: expects a number") != std::string::npos);
  CHECK(config_error("grasp.top_k=1.5").find("grasp.top_k: expects an integer") != std::string::npos);
  CHECK(config_error("table.enabled=1").find("table.enabled: expects true or false") != std::string::npos);
  CHECK(config_error("input.viewpoint=sometimes").find("must be one of auto, honour, ignore") != std::string::npos);
  CHECK(config_error("table.distnce_threshold_m=0.01").find("unknown key 'table.distnce_threshold_m'") !=
        std::string::npos);
  CHECK(config_error("nonsense").find("expected key=value") != std::string::npos);
  CHECK(config_error("cluster.min_points=5000000").find("cluster.min_points must not exceed cluster.max_points") !=
        std::string::npos);
  CHECK(config_error("crop.min_z_m=2").find("crop.min_z_m must not exceed crop.max_z_m") != std::string::npos);
  CHECK(config_error("table.fallback_normal=[0,0,0]").find("must not be zero") != std::string::npos);
  CHECK(config_error("input.frame=zup").find("input.T_zup_camera") != std::string::npos);
  CHECK(config_error("input.T_zup_camera=[1,0,0,0, 0,2,0,0, 0,0,1,0, 0,0,0,1]").find("rigid transform") !=
        std::string::npos);
  CHECK(config_error("grasp.area_shrink=1.5").find("grasp.area_shrink") != std::string::npos);

  Settings s;
  CHECK_THROWS_WITH(apply_config(s, json::parse(R"({"table": {"seed": -1}})"), "my.json"),
                    Catch::Contains("my.json: table.seed"));
  CHECK_THROWS_WITH(apply_config(s, json::parse(R"({"tabel": {"seed": 1}})"), "my.json"),
                    Catch::Contains("unknown key 'tabel.seed'"));
  CHECK_THROWS_WITH(apply_config(s, json::parse("[1, 2]"), "my.json"), Catch::Contains("JSON object"));
  CHECK_THROWS_WITH(apply_config_file(s, "/nonexistent.json"), Catch::Contains("/nonexistent.json"));
}
