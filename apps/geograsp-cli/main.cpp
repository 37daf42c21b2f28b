// geograsp-cli: grasping points for the objects of tabletop point clouds.
// The CLI owns everything the library does not: logging (spdlog, stderr),
// output files and exit codes. One file per subcommand (commands.hpp).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <malloc.h>

#include "commands.hpp"
#include "common.hpp"
#include "geograsp/json.hpp"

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
  int status = cli::kExitUsage;  // set by the subcommand that ran
  cli::setup_grasp(app, status);
  cli::setup_config(app, status);
  cli::setup_batch(app, status);
  cli::setup_merge(app, status);
  cli::setup_bench(app, status);
  cli::setup_compare(app, status);
  try {
    app.parse(argc, argv);  // runs the chosen subcommand
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? cli::kExitOk : cli::kExitUsage;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return cli::kExitInput;
  }
  return status;
}
