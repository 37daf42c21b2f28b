// geograsp-cli: grasping points for the objects of tabletop point clouds.
// The CLI owns everything the library does not: logging (spdlog, stderr),
// output files and exit codes.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "geograsp/config.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/io.hpp"
#include "geograsp/json.hpp"
#include "geograsp/pipeline.hpp"
#include "geograsp/profiles.hpp"

namespace {

// Exit codes (README, "Exit status").
constexpr int kExitOk = 0;
constexpr int kExitInput = 1;    // a cloud or the configuration could not be used
constexpr int kExitUsage = 2;    // bad command line
constexpr int kExitNoGrasp = 3;  // every cloud was read, but some cloud has no object with a grasp

using nlohmann::json;

struct GraspOptions {
  std::vector<std::string> clouds;
  std::string config_file;
  std::string hand, arm;
  std::vector<std::string> overrides;
  std::string output;
  std::string labels_out;
  std::string format = "json";
};

// JSON for people and diffs: two-space indents, but arrays of numbers (points,
// joint vectors, matrix rows) on one line each.
void pretty(const json& v, int indent, std::string& out) {
  const auto scalar = [](const json& e) { return !e.is_structured(); };
  const std::string pad(std::size_t(indent + 2), ' '), end(std::size_t(indent), ' ');
  if (v.is_array() && !v.empty() && std::all_of(v.begin(), v.end(), scalar)) {
    out += "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + v[i].dump();
    out += "]";
  } else if (v.is_array() && !v.empty()) {
    out += "[\n";
    for (std::size_t i = 0; i < v.size(); ++i) {
      out += pad;
      pretty(v[i], indent + 2, out);
      out += i + 1 < v.size() ? ",\n" : "\n";
    }
    out += end + "]";
  } else if (v.is_object() && !v.empty()) {
    out += "{\n";
    std::size_t i = 0;
    for (auto it = v.begin(); it != v.end(); ++it, ++i) {
      out += pad + json(it.key()).dump() + ": ";
      pretty(it.value(), indent + 2, out);
      out += i + 1 < v.size() ? ",\n" : "\n";
    }
    out += end + "}";
  } else {
    out += v.dump();
  }
}
std::string pretty(const json& v) {
  std::string out;
  pretty(v, 0, out);
  return out + "\n";
}

std::string stem(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  return name.substr(0, name.find_last_of('.'));
}

std::string fixed(double v, int decimals) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(decimals) << v;
  return o.str();
}

// The human-readable view of one cloud's result (--format table).
std::string table_text(const json& doc) {
  std::ostringstream o;
  const json& in = doc["input"];
  o << in["path"].get<std::string>();
  if (doc.contains("error")) {
    o << ": error: " << doc["error"].get<std::string>() << "\n";
    return o.str();
  }
  o << ": " << in["points"] << " points, table " << doc["table"]["source"].get<std::string>() << ", "
    << doc["objects"].size() << " objects, pick order " << doc["pick_order"].dump() << "\n";
  o << "  id  points  status           dist_m  width_m   rank     r1     r2  arm  contact 1 (m)              "
       "contact 2 (m)\n";
  for (const json& obj : doc["objects"]) {
    o << std::setw(4) << obj["id"].get<int>() << std::setw(8) << obj["points"].get<int>() << "  " << std::left
      << std::setw(15) << obj["status"].get<std::string>() << std::right;
    const auto dist = obj["distance_to_camera_m"];
    o << std::setw(8) << (dist.is_number() ? fixed(dist.get<double>(), 3) : "-");
    if (obj["grasps"].empty()) {
      o << "  " << obj["message"].get<std::string>() << "\n";
      continue;
    }
    const json& g = obj["grasps"][0];
    auto point = [](const json& p) {
      std::ostringstream s;
      s << "(" << fixed(p[0].get<double>(), 3) << ", " << fixed(p[1].get<double>(), 3) << ", "
        << fixed(p[2].get<double>(), 3) << ")";
      return s.str();
    };
    o << std::setw(9) << fixed(g["width_m"].get<double>(), 3) << std::setw(7) << fixed(g["rank"].get<double>(), 2)
      << std::setw(7) << fixed(g["r1"].get<double>(), 2) << std::setw(7) << fixed(g["r2"].get<double>(), 2) << "  "
      << (!g.contains("arm") ? "-  " : g["arm"]["grasp"]["reachable"].get<bool>() ? "yes" : "no ") << "  "
      << std::left << std::setw(27) << point(g["contacts"][0]) << point(g["contacts"][1]) << std::right
      << (g["fallback"].get<bool>() ? "  (initial points)" : "") << "\n";
  }
  return o.str();
}

int run_grasp(const GraspOptions& opt) {
  geograsp::Settings settings;
  try {
    if (!opt.config_file.empty()) geograsp::apply_config_file(settings, opt.config_file);
    if (!opt.hand.empty()) {
      if (opt.hand.find(".json") != std::string::npos)
        geograsp::apply_config_file(settings, opt.hand);
      else
        geograsp::apply_override(settings, "hand.profile=" + opt.hand);
    }
    if (!opt.arm.empty()) geograsp::apply_override(settings, "arm.model=" + opt.arm);
    for (const std::string& kv : opt.overrides) geograsp::apply_override(settings, kv);
    geograsp::validate(settings);
  } catch (const geograsp::ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitInput;
  }
  if (opt.clouds.size() > 1 && !opt.labels_out.empty() && opt.labels_out.find("{name}") == std::string::npos) {
    spdlog::error(
        "--labels-out needs a {{name}} placeholder when several clouds are given (e.g. out/{{name}}.labels.pcd)");
    return kExitUsage;
  }

  int status = kExitOk;
  json docs = json::array();
  for (const std::string& path : opt.clouds) {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const geograsp::LoadedCloud loaded = geograsp::read_cloud(path, {settings.input.max_points});
      const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const geograsp::CameraFrame frame = geograsp::camera_frame(loaded, settings.input);
      const geograsp::SceneResult result = geograsp::compute_grasps(loaded.cloud, frame, settings);
      json doc = geograsp::scene_json(loaded, result, settings);
      if (settings.output.timings) doc["timings_ms"]["load"] = std::round(load_ms * 1e3) / 1e3;
      for (const std::string& w : result.warnings) spdlog::warn("{}: {}", path, w);
      std::size_t with_grasp = 0;
      for (const auto& o : result.objects) {
        with_grasp += !o.grasps.empty();
        if (o.status != geograsp::ObjectStatus::ok)
          spdlog::info("{}: object {}: {}: {}", path, o.id, geograsp::to_string(o.status), o.message);
      }
      spdlog::info("{}: {} points, {} objects, {} with a grasp ({:.1f} ms + {:.1f} ms load)", path, result.points,
                   result.objects.size(), with_grasp, result.times.total_ms, load_ms);
      if (with_grasp == 0) {
        spdlog::warn("{}: no object with a grasp", path);
        if (status == kExitOk) status = kExitNoGrasp;
      }
      if (!opt.labels_out.empty()) {
        std::string out = opt.labels_out;
        if (const auto at = out.find("{name}"); at != std::string::npos) out.replace(at, 6, stem(path));
        geograsp::write_labelled_pcd(out, loaded.cloud, result.labels);
      }
      docs.push_back(std::move(doc));
    } catch (const geograsp::Error& e) {
      spdlog::error("{}", e.what());
      const auto* input = dynamic_cast<const geograsp::InputError*>(&e);
      docs.push_back(geograsp::error_json(path, input && input->path() == path ? input->problem() : e.what()));
      status = kExitInput;
    } catch (const std::bad_alloc&) {
      spdlog::error("{}: out of memory", path);
      docs.push_back(geograsp::error_json(path, "out of memory"));
      status = kExitInput;
    }
  }

  std::string text;
  if (opt.format == "table") {
    for (const json& d : docs) text += table_text(d);
  } else {
    const json out = docs.size() == 1 ? docs[0] : json{{"schema", geograsp::kSchema}, {"clouds", docs}};
    text = pretty(out);
  }
  if (opt.output.empty()) {
    std::cout << text << std::flush;
  } else {
    try {
      geograsp::write_file_atomically(opt.output, text);
    } catch (const geograsp::Error& e) {
      spdlog::error("{}", e.what());
      return kExitInput;
    }
  }
  return status;
}

int run_config(bool markdown, const std::string& hand) {
  if (!hand.empty()) {
    try {
      std::cout << pretty(geograsp::hand_profile(hand));
    } catch (const geograsp::ConfigError& e) {
      spdlog::error("{}", e.what());
      return kExitUsage;
    }
    return kExitOk;
  }
  if (!markdown) {
    std::cout << pretty(geograsp::to_json(geograsp::Settings{}));
    return kExitOk;
  }
  std::cout << "| key | unit | default | range | effect |\n|---|---|---|---|---|\n";
  for (const auto& row : geograsp::describe_params())
    std::cout << "| `" << row.key << "` | " << (row.unit.empty() ? "-" : row.unit) << " | `" << row.default_value
              << "` | " << (row.range.empty() ? "-" : row.range) << " | " << row.doc << " |\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("geograsp-cli");
  logger->set_pattern("%^%l%$: %v");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::info);

  CLI::App app{
      "geograsp: grasping points on 3D point clouds of tabletop scenes "
      "(Zapata-Impata et al., IJARS 2019)",
      "geograsp-cli"};
  app.set_version_flag("--version", std::string("geograsp-cli ") + geograsp::kVersion);
  app.require_subcommand(1);

  GraspOptions g;
  bool verbose = false, quiet = false;
  CLI::App* grasp = app.add_subcommand("grasp", "Compute grasps for every object of each cloud; JSON to stdout or -o");
  grasp->add_option("CLOUD", g.clouds, "PCD or PLY files")->required();
  grasp->add_option("-c,--config", g.config_file, "JSON configuration file (see config/default.json)");
  grasp->add_option("--hand", g.hand,
                    "Hand profile: allegro-left (default), allegro-right, robotiq-2f-85, robotiq-2f-140, "
                    "franka-hand, or a profile file (config/hands/*.json); applied after -c, before --set");
  grasp->add_option("--arm", g.arm, "Arm geometry: pa10-7c (default) or pa10-mhi; applied after -c, before --set");
  grasp->add_option("--set", g.overrides, "Override one value: key=value (repeatable), e.g. grasp.top_k=3")
      ->allow_extra_args(false);
  grasp->add_option("-o,--output", g.output, "Write the JSON here instead of stdout (written atomically)");
  grasp->add_option("--labels-out", g.labels_out,
                    "Write the input cloud with a label field (0 none, 1 table, 2+k object k); "
                    "with several clouds, use {name} for the file stem");
  grasp->add_option("--format", g.format, "json (default) or table (human-readable)")
      ->check(CLI::IsMember({"json", "table"}));
  grasp->add_flag("-v,--verbose", verbose, "More log lines on stderr");
  grasp->add_flag("-q,--quiet", quiet, "Only errors on stderr");

  bool markdown = false;
  std::string profile;
  CLI::App* config = app.add_subcommand("config", "Print the default configuration (every key with its default)");
  config->add_flag("--markdown", markdown, "Print the table of keys, units, defaults and effects instead");
  config->add_option("--hand", profile, "Print the values a hand profile stands for (config/hands/NAME.json)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  if (verbose) spdlog::set_level(spdlog::level::debug);
  if (quiet) spdlog::set_level(spdlog::level::err);

  try {
    if (*grasp) return run_grasp(g);
    if (*config) return run_config(markdown, profile);
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return kExitInput;
  }
  return kExitUsage;
}
