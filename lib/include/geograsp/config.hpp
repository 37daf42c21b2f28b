// Reading and writing Settings as JSON, and --set key=value overrides.
// Unknown keys, wrong types and out-of-range values throw ConfigError naming the key.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "geograsp/settings.hpp"

namespace geograsp {

/// Applies a configuration document (nested objects, e.g. {"table": {"seed": 1}})
/// on top of `settings`. `origin` (a file name) prefixes error messages.
void apply_config(Settings& settings, const nlohmann::json& doc, const std::string& origin = "config");

/// Reads a JSON configuration file and applies it on top of `settings`.
void apply_config_file(Settings& settings, const std::string& path);

/// Applies one "key=value" override; the value is JSON (1.5, true, [0,-1,0]) or a bare string.
/// `origin` starts error messages ("--set: unknown key ...").
void apply_override(Settings& settings, const std::string& assignment, const std::string& origin = "--set");

/// A hand given by name (hand.profile=NAME: "allegro-left", "robotiq-2f-85", ...) or
/// as a profile file (a name with ".json": config/hands/*.json), as the CLI's --hand
/// and the ROS node's ~hand take it. `origin` starts error messages.
void apply_hand(Settings& settings, const std::string& name_or_file, const std::string& origin = "--set");

/// Every value, nested by section, as config/default.json holds it.
nlohmann::json to_json(const Settings& settings);

/// One row per value: key, unit, default (as JSON text), doc. For the README and `geograsp-cli config`.
struct ParamRow {
  std::string key, unit, default_value, doc, range;
};
std::vector<ParamRow> describe_params();

}  // namespace geograsp
