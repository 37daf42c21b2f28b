// What the grasp and batch commands share: settings from the command line,
// one cloud from file to JSON document, and JSON text for people and diffs.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geograsp/pipeline.hpp"
#include "geograsp/settings.hpp"

namespace cli {

// Exit codes (README, "Exit status").
constexpr int kExitOk = 0;
constexpr int kExitInput = 1;    // a cloud or the configuration could not be used
constexpr int kExitUsage = 2;    // bad command line
constexpr int kExitNoGrasp = 3;  // every cloud was read, but some cloud has no object with a grasp
constexpr int kExitInterrupted = 130;

struct SettingsOptions {
  std::vector<std::string> configs;  // -c, in the order given
  std::string hand, arm, truth;
  std::vector<std::string> overrides;
};

/// Adds -c, --set and, unless `truth_help` is null, --hand, --arm and --truth
/// (whose help is `truth_help`) to a subcommand.
void add_settings_options(CLI::App& sub, SettingsOptions& options, const char* truth_help);

/// -c, then --hand, --arm and --truth, then each --set. Throws geograsp::ConfigError.
geograsp::Settings load_settings(const SettingsOptions& options);

/// One cloud through the whole method.
struct CloudRun {
  nlohmann::json doc;  ///< the grasp document, or the error document
  bool failed = false;
  bool has_grasp = false;
  std::string error;                  ///< one line, naming the file
  std::vector<std::string> warnings;  ///< the scene's warnings
  std::vector<std::string> notes;     ///< per-object statuses other than ok
  std::string summary;                ///< "N points, K objects, ..."
  std::string thumbnail_png;          ///< CloudOutputs::thumbnail
};

/// Files written beside the document (empty: none), and a thumbnail for batch --report.
struct CloudOutputs {
  std::string labels_pcd, render_png, annotated_ply;
  bool thumbnail = false;
};

/// Reads, computes and documents one cloud, and writes the `outputs`; never
/// throws for a bad cloud. `extend`, when set, may add to the document from the
/// scene result.
/// `load`, when set, gives the cloud instead of reading the file at `path` (a
/// bag's message); such a cloud has no truth file beside it.
using Extend = std::function<void(const geograsp::SceneResult&, nlohmann::json&)>;
using Load = std::function<geograsp::LoadedCloud()>;
CloudRun run_cloud(const std::string& path, const geograsp::Settings& settings, const CloudOutputs& outputs = {},
                   const Extend& extend = nullptr, const Load& load = nullptr);

/// The log level a subcommand's -v / -q ask for (info when neither).
void set_verbosity(bool verbose, bool quiet);

/// Two-space indents, arrays of numbers on one line.
std::string pretty(const nlohmann::json& value);

std::string stem(const std::string& path);

/// A JSON number with `decimals` decimals, "-" when it is not a number (tables, reports).
std::string cell(const nlohmann::json& value, int decimals);

}  // namespace cli
