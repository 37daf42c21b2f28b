// geograsp-cli bench (README, "Speed").
#pragma once

#include <string>

#include "common.hpp"

namespace cli {

struct BenchOptions {
  SettingsOptions settings;
  std::string samples = "data/samples";
  int repeat = 7;
  int scale_threads = 1;
};
int run_bench(const BenchOptions& options);

}  // namespace cli
