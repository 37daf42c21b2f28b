// geograsp-cli config: the default configuration, the table of keys, a hand profile.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "geograsp/config.hpp"
#include "geograsp/errors.hpp"
#include "robot/profiles.hpp"

namespace cli {
namespace {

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

void setup_config(CLI::App& app, int& status) {
  struct Options {
    bool markdown = false;
    std::string hand;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* config = app.add_subcommand("config", "Print the default configuration (every key with its default)");
  config->add_flag("--markdown", opt->markdown, "Print the table of keys, units, defaults and effects instead");
  config->add_option("--hand", opt->hand, "Print the values a hand profile stands for (config/hands/NAME.json)");
  config->callback([opt, &status] { status = run_config(opt->markdown, opt->hand); });
}

}  // namespace cli
