// geograsp-cli batch and merge (README, "Batch").
#pragma once

#include <string>
#include <vector>

#include "common.hpp"

namespace cli {

struct BatchOptions {
  std::vector<std::string> inputs;
  SettingsOptions settings;
  std::string output, summary, shard, reference, report;
  int jobs = 1;
  bool resume = false, quiet = false;
};
int run_batch(const BatchOptions& options);

struct MergeOptions {
  std::vector<std::string> results;
  std::string summary, output, report;
  bool quiet = false;
};
int run_merge(const MergeOptions& options);

}  // namespace cli
