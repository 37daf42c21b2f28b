// geograsp-cli grasp: every object of each cloud, its grasps as JSON (or a
// table), and on request the labels, a picture and an annotated PLY.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <tuple>

#include "commands.hpp"
#include "common.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/io.hpp"
#include "geograsp/json.hpp"

namespace cli {
namespace {

using nlohmann::json;

struct GraspOptions {
  std::vector<std::string> clouds;
  SettingsOptions settings;
  std::string output;
  std::string labels_out, render, annotated_out, view;
  std::string format = "json";
  bool verbose = false, quiet = false;
};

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
    o << std::setw(8) << cell(dist, 3);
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
    settings = load_settings(opt.settings);
  } catch (const geograsp::ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitInput;
  }
  if (!opt.view.empty()) settings.render.view = opt.view;
  for (const auto& [flag, value, example] : {std::tuple{"--labels-out", &opt.labels_out, "labels.pcd"},
                                             std::tuple{"--render", &opt.render, "png"},
                                             std::tuple{"--annotated-out", &opt.annotated_out, "ply"}})
    if (opt.clouds.size() > 1 && !value->empty() && value->find("{name}") == std::string::npos) {
      spdlog::error("{} needs a {{name}} placeholder when several clouds are given (e.g. out/{{name}}.{})", flag,
                    example);
      return kExitUsage;
    }

  if (std::count(opt.clouds.begin(), opt.clouds.end(), "-") > 1) {
    spdlog::error("- (standard input) can be given once");
    return kExitUsage;
  }
  int status = kExitOk;
  json docs = json::array();
  for (const std::string& path : opt.clouds) {
    auto named = [&](std::string file) {
      if (const auto at = file.find("{name}"); at != std::string::npos) file.replace(at, 6, stem(path));
      return file;
    };
    CloudOutputs outputs;
    outputs.labels_pcd = named(opt.labels_out);
    outputs.render_png = named(opt.render);
    outputs.annotated_ply = named(opt.annotated_out);
    CloudRun run = run_cloud(path, settings, outputs);
    if (run.failed) {
      spdlog::error("{}", run.error);
      status = kExitInput;
    } else {
      for (const std::string& w : run.warnings) spdlog::warn("{}: {}", path, w);
      for (const std::string& n : run.notes) spdlog::info("{}: {}", path, n);
      spdlog::info("{}: {}", path, run.summary);
      if (!run.has_grasp) {
        spdlog::warn("{}: no object with a grasp", path);
        if (status == kExitOk) status = kExitNoGrasp;
      }
    }
    docs.push_back(std::move(run.doc));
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
      geograsp::write_output(opt.output, text);
    } catch (const geograsp::Error& e) {
      spdlog::error("{}", e.what());
      return kExitInput;
    }
  }
  return status;
}

}  // namespace

void setup_grasp(CLI::App& app, int& status) {
  auto opt = std::make_shared<GraspOptions>();
  CLI::App* grasp = app.add_subcommand("grasp", "Compute grasps for every object of each cloud; JSON to stdout or -o");
  grasp->add_option("CLOUD", opt->clouds, "PCD or PLY files; - reads one from standard input")->required();
  add_settings_options(*grasp, opt->settings,
                       "Score against ground truth: a geograsp-truth/1 file, or auto for CLOUD.truth.json beside "
                       "each cloud (truth.file; default none)");
  grasp->add_option("-o,--output", opt->output,
                    "Write the JSON here instead of stdout (- is stdout; regular files are replaced atomically)");
  grasp->add_option("--labels-out", opt->labels_out,
                    "Write the input cloud with a label field (0 none, 1 table, 2+k object k); "
                    "with several clouds, use {name} for the file stem");
  grasp->add_option("--render", opt->render,
                    "Write a PNG of the scene with each object's best grasp (contacts, contact line, palm axes, "
                    "id, status, rank); render.* settings; with several clouds, use {name}");
  grasp->add_option("--view", opt->view, "Picture viewpoint: camera (default) or side (render.view)")
      ->check(CLI::IsMember({"camera", "side"}));
  grasp->add_option("--annotated-out", opt->annotated_out,
                    "Write a PLY of the coloured cloud with marker meshes for contacts, contact line and palm axes "
                    "(MeshLab, CloudCompare); with several clouds, use {name}");
  grasp->add_option("--format", opt->format, "json (default) or table (human-readable)")
      ->check(CLI::IsMember({"json", "table"}));
  grasp->add_flag("-v,--verbose", opt->verbose, "More log lines on stderr");
  grasp->add_flag("-q,--quiet", opt->quiet, "Only errors on stderr");
  grasp->callback([opt, &status] {
    set_verbosity(opt->verbose, opt->quiet);
    status = run_grasp(*opt);
  });
}

}  // namespace cli
