#include "common.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include <unistd.h>

#include "geograsp/config.hpp"
#include "lccp/plugin.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/io.hpp"
#include "geograsp/json.hpp"
#include "render/render.hpp"
#include "eval/truth.hpp"

namespace cli {

using nlohmann::json;

void add_settings_options(CLI::App& sub, SettingsOptions& s, const char* truth_help) {
  sub.add_option("-c,--config", s.configs,
                 "JSON configuration file (see config/default.json); repeatable: applied in order, a later "
                 "file's keys over an earlier one's")
      ->allow_extra_args(false);
  if (truth_help) {
    sub.add_option("--hand", s.hand,
                   "Hand profile: allegro-left (default), allegro-right, robotiq-2f-85, robotiq-2f-140, "
                   "franka-hand, or a profile file (config/hands/*.json); applied after -c, before --set");
    sub.add_option("--arm", s.arm, "Arm geometry: pa10-7c (default) or pa10-mhi; applied after -c, before --set");
    sub.add_option("--truth", s.truth, truth_help);
  }
  sub.add_option("--set", s.overrides, "Override one value: key=value (repeatable), e.g. grasp.top_k=3")
      ->allow_extra_args(false);
}

namespace {

// cluster.method = lccp: PCL's LCCP from its plugin, loaded the first time a run asks for it
// (lib/lccp/plugin.hpp): ../lib/geograsp-lccp.so from this binary (or GEOGRASP_LCCP_PLUGIN's file).
void load_lccp() {
  std::vector<std::string> paths;
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0)
    paths.push_back(
        (std::filesystem::path(std::string(exe, std::size_t(n))).parent_path().parent_path() / "lib" / "geograsp-lccp.so")
            .string());
  geograsp::load_lccp_plugin(paths);
}

}  // namespace

geograsp::Settings load_settings(const SettingsOptions& opt) {
  geograsp::Settings settings;
  for (const std::string& file : opt.configs) geograsp::apply_config_file(settings, file);
  if (!opt.hand.empty()) geograsp::apply_hand(settings, opt.hand);
  if (!opt.arm.empty()) geograsp::apply_override(settings, "arm.model=" + opt.arm);
  if (!opt.truth.empty()) settings.truth.file = opt.truth;  // a path may hold '='
  for (const std::string& kv : opt.overrides) geograsp::apply_override(settings, kv);
  geograsp::validate(settings);
  if (settings.cluster.method == "lccp") load_lccp();
  return settings;
}

CloudRun run_cloud(const std::string& path, const geograsp::Settings& settings, const CloudOutputs& outputs,
                   const Extend& extend, const Load& load) {
  CloudRun run;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    // "-": the cloud comes down a pipe (standard input), with the same limits as a file.
    const geograsp::LoadedCloud loaded =
        load          ? load()
        : path == "-" ? geograsp::read_cloud_from(STDIN_FILENO, "-", {settings.input.max_points})
                      : geograsp::read_cloud(path, {settings.input.max_points});
    const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const geograsp::CameraFrame frame = geograsp::camera_frame(loaded, settings.input);
    const geograsp::SceneResult result = geograsp::compute_grasps(loaded.cloud, frame, settings);
    run.doc = geograsp::scene_json(loaded, result, settings);
    if (settings.output.timings) run.doc["timings_ms"]["load"] = std::round(load_ms * 1e3) / 1e3;
    run.warnings = result.warnings;
    std::size_t with_grasp = 0;
    for (const auto& o : result.objects) {
      with_grasp += !o.grasps.empty();
      if (o.status != geograsp::ObjectStatus::ok)
        run.notes.push_back("object " + std::to_string(o.id) + ": " + geograsp::to_string(o.status) + ": " +
                            o.message);
    }
    run.has_grasp = with_grasp > 0;
    char line[200];
    std::snprintf(line, sizeof line, "%zu points, %zu objects, %zu with a grasp (%.1f ms + %.1f ms load)",
                  result.points, result.objects.size(), with_grasp, result.times.total_ms, load_ms);
    run.summary = line;
    if (extend) extend(result, run.doc);
    // Ground truth only when asked for: a stray file beside a cloud changes nothing.
    const std::string& asked = settings.truth.file;
    std::string truth =
        asked == "auto" ? (path == "-" || load ? std::string() : geograsp::truth_path_for(path)) : asked;
    std::error_code ec;
    if (asked == "auto" && !truth.empty() && !std::filesystem::exists(truth, ec)) truth.clear();
    if (!truth.empty()) {
      try {
        run.doc["truth"] = geograsp::score_against_truth(truth, loaded.cloud, result, settings);
      } catch (const geograsp::Error& e) {
        run.warnings.push_back(std::string("ground truth not used: ") + e.what());
        run.doc["truth"] = {{"error", e.what()}};
      }
    }
    if (!outputs.labels_pcd.empty()) geograsp::write_labelled_pcd(outputs.labels_pcd, loaded.cloud, result.labels);
    const geograsp::RenderSettings& pic = settings.render;
    if (!outputs.render_png.empty())
      geograsp::write_output(outputs.render_png, geograsp::render_png(loaded, result, settings,
                                                                               int(pic.width_px), int(pic.height_px)));
    if (!outputs.annotated_ply.empty())
      geograsp::write_output(outputs.annotated_ply, geograsp::annotated_ply(result, settings));
    if (outputs.thumbnail)
      run.thumbnail_png = geograsp::render_png(loaded, result, settings, int(pic.thumbnail_width_px),
                                               int(pic.thumbnail_width_px * 3 / 4), false);
  } catch (const geograsp::Error& e) {
    const auto* input = dynamic_cast<const geograsp::InputError*>(&e);
    run.failed = true;
    // One line that names the file: an InputError about another file (a truth file, a bag's message) names that one.
    run.error = input ? std::string(e.what()) : path + ": " + e.what();
    run.doc = geograsp::error_json(path, input && input->path() == path ? input->problem() : e.what());
  } catch (const std::bad_alloc&) {
    run.failed = true;
    run.error = path + ": out of memory";
    run.doc = geograsp::error_json(path, "out of memory");
  }
  return run;
}

namespace {
void pretty(const json& v, int indent, std::string& out) {
  const auto scalar = [](const json& e) { return !e.is_structured(); };
  const std::string pad(std::size_t(indent + 2), ' '), end(std::size_t(indent), ' ');
  if (v.is_array() && !v.empty() && std::all_of(v.begin(), v.end(), scalar)) {
    out += "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + geograsp::json_text(v[i]);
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
      out += pad + geograsp::json_text(it.key()) + ": ";
      pretty(it.value(), indent + 2, out);
      out += i + 1 < v.size() ? ",\n" : "\n";
    }
    out += end + "}";
  } else {
    out += geograsp::json_text(v);
  }
}
}  // namespace

void set_verbosity(bool verbose, bool quiet) {
  if (verbose) spdlog::set_level(spdlog::level::debug);
  if (quiet) spdlog::set_level(spdlog::level::err);
}

std::string pretty(const json& v) {
  std::string out;
  pretty(v, 0, out);
  return out + "\n";
}

std::string cell(const json& value, int decimals) {
  if (!value.is_number()) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(decimals) << value.get<double>();
  return o.str();
}

std::string stem(const std::string& path) {
  if (path == "-") return "stdin";
  std::string name = path.substr(path.find_last_of('/') + 1);
  return name.substr(0, name.find_last_of('.'));
}

}  // namespace cli
