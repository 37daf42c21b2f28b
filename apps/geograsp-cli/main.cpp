// geograsp-cli: grasping points for the objects of tabletop point clouds.
// The CLI owns everything the library does not: logging (spdlog, stderr),
// output files and exit codes.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <malloc.h>

#include <algorithm>
#include <thread>
#include <tuple>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "batch.hpp"
#include "bench.hpp"
#include "common.hpp"
#include "geograsp/config.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/io.hpp"
#include "geograsp/json.hpp"
#include "geograsp/pipeline.hpp"
#include "robot/profiles.hpp"

namespace {

using namespace cli;
using nlohmann::json;

struct GraspOptions {
  std::vector<std::string> clouds;
  SettingsOptions settings;
  std::string output;
  std::string labels_out, render, annotated_out, view;
  std::string format = "json";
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
  // Keep large blocks in the heap once freed: the next cloud (and the next
  // stage) reuses warm pages instead of faulting fresh ones in, which costs
  // more than the parsing on virtual machines. Memory stays bounded by the
  // largest cloud's working set.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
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
  grasp->add_option("CLOUD", g.clouds, "PCD or PLY files; - reads one from standard input")->required();
  grasp->add_option("-c,--config", g.settings.config_file, "JSON configuration file (see config/default.json)");
  grasp->add_option("--hand", g.settings.hand,
                    "Hand profile: allegro-left (default), allegro-right, robotiq-2f-85, robotiq-2f-140, "
                    "franka-hand, or a profile file (config/hands/*.json); applied after -c, before --set");
  grasp->add_option("--arm", g.settings.arm, "Arm geometry: pa10-7c (default) or pa10-mhi; applied after -c, before --set");
  grasp->add_option("--truth", g.settings.truth,
                    "Score against ground truth: a geograsp-truth/1 file, or auto for CLOUD.truth.json beside each "
                    "cloud (truth.file; default none)");
  grasp->add_option("--set", g.settings.overrides, "Override one value: key=value (repeatable), e.g. grasp.top_k=3")
      ->allow_extra_args(false);
  grasp->add_option("-o,--output", g.output, "Write the JSON here instead of stdout (- is stdout; regular files are replaced atomically)");
  grasp->add_option("--labels-out", g.labels_out,
                    "Write the input cloud with a label field (0 none, 1 table, 2+k object k); "
                    "with several clouds, use {name} for the file stem");
  grasp->add_option("--render", g.render,
                    "Write a PNG of the scene with each object's best grasp (contacts, contact line, palm axes, "
                    "id, status, rank); render.* settings; with several clouds, use {name}");
  grasp->add_option("--view", g.view, "Picture viewpoint: camera (default) or side (render.view)")
      ->check(CLI::IsMember({"camera", "side"}));
  grasp->add_option("--annotated-out", g.annotated_out,
                    "Write a PLY of the coloured cloud with marker meshes for contacts, contact line and palm axes "
                    "(MeshLab, CloudCompare); with several clouds, use {name}");
  grasp->add_option("--format", g.format, "json (default) or table (human-readable)")
      ->check(CLI::IsMember({"json", "table"}));
  grasp->add_flag("-v,--verbose", verbose, "More log lines on stderr");
  grasp->add_flag("-q,--quiet", quiet, "Only errors on stderr");

  bool markdown = false;
  std::string profile;
  CLI::App* config = app.add_subcommand("config", "Print the default configuration (every key with its default)");
  config->add_flag("--markdown", markdown, "Print the table of keys, units, defaults and effects instead");
  config->add_option("--hand", profile, "Print the values a hand profile stands for (config/hands/NAME.json)");

  BatchOptions b;
  b.jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* batch = app.add_subcommand(
      "batch", "Score a dataset: one JSON line per cloud (written as each finishes), a summary, shards");
  batch->add_option("INPUT", b.inputs, "Clouds, directories (recursive *.pcd, *.ply) or manifests (.txt, .jsonl)")
      ->required();
  batch->add_option("-o,--output", b.output, "Results, one JSON record per input (JSON Lines)")->required();
  batch->add_option("--summary", b.summary, "Write the summary (per object name and overall) here");
  batch->add_option("--report", b.report,
                    "Write a self-contained HTML report: summary tables, time against size, rank and reference "
                    "histograms, a thumbnail per cloud (the first render.report_thumbnails)");
  batch->add_option("-j,--jobs", b.jobs, "Clouds processed in parallel (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  batch->add_flag("--resume", b.resume, "Skip inputs already in the results file and append the rest");
  batch->add_option("--shard", b.shard, "Process the K-th of N deterministic shares of the inputs (K/N, 1-based)");
  batch->add_option("--reference", b.reference,
                    "File name beside each cloud holding the executed grasp (x1,y1,z1,x2,y2,z2 or JSON)");
  batch->add_option("-c,--config", b.settings.config_file, "JSON configuration file");
  batch->add_option("--hand", b.settings.hand, "Hand profile or profile file (see grasp --help)");
  batch->add_option("--arm", b.settings.arm, "Arm geometry: pa10-7c or pa10-mhi");
  batch->add_option("--truth", b.settings.truth,
                    "auto: score each cloud against CLOUD.truth.json beside it, when there is one (truth.file)");
  batch->add_option("--set", b.settings.overrides, "Override one value: key=value (repeatable)")
      ->allow_extra_args(false);
  batch->add_flag("-v,--verbose", verbose, "A log line per cloud");
  batch->add_flag("-q,--quiet", b.quiet, "No progress and no summary table; errors only");

  MergeOptions m;
  CLI::App* merge = app.add_subcommand("merge", "Join the results of several shards into one summary");
  merge->add_option("RESULTS", m.results, "Results files of batch runs (JSON Lines)")->required();
  merge->add_option("--summary", m.summary, "Write the joint summary here");
  merge->add_option("-o,--output", m.output, "Also write all records, sorted by input index, into one file");
  merge->add_option("--report", m.report,
                    "Write the HTML report of all records (as batch --report, without thumbnails)");
  merge->add_flag("-q,--quiet", m.quiet, "No summary table on stderr");

  BenchOptions bo;
  CLI::App* bench = app.add_subcommand("bench", "Per-stage medians on the samples, per-object cost, scaling");
  bench->add_option("--samples", bo.samples, "The samples folder (default data/samples)");
  bench->add_option("--repeat", bo.repeat, "Runs per measurement (median)")->check(CLI::Range(1, 1000));
  bench->add_option("--scale-threads", bo.scale_threads, "Threads for the scaling series")->check(CLI::Range(1, 64));
  bench->add_option("-c,--config", bo.settings.config_file, "JSON configuration file");
  bench->add_option("--set", bo.settings.overrides, "Override one value: key=value")->allow_extra_args(false);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  if (verbose) spdlog::set_level(spdlog::level::debug);
  if (quiet || b.quiet || m.quiet) spdlog::set_level(spdlog::level::err);

  try {
    if (*grasp) return run_grasp(g);
    if (*config) return run_config(markdown, profile);
    if (*batch) return run_batch(b);
    if (*merge) return run_merge(m);
    if (*bench) return run_bench(bo);
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return kExitInput;
  }
  return kExitUsage;
}
