// The subcommands of geograsp-cli, one file each: setup_X registers X's
// options on the app and a callback that runs it and sets `status` (the exit
// status) once the command line is parsed.
#pragma once

#include <CLI/CLI.hpp>

namespace cli {

void setup_grasp(CLI::App& app, int& status);   // grasp.cpp
void setup_config(CLI::App& app, int& status);  // config.cpp
void setup_batch(CLI::App& app, int& status);   // batch.cpp
void setup_merge(CLI::App& app, int& status);   // merge.cpp
void setup_bench(CLI::App& app, int& status);   // bench.cpp
void setup_compare(CLI::App& app, int& status); // compare.cpp

}  // namespace cli
