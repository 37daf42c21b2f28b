// geograsp-cli compare: regression against golden JSON for users' CI. Two
// grasp documents or two batch results (JSON Lines), compared with tolerances
// by kind; exit 0 when equal within them, 1 when they differ, 2 for bad input.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "common.hpp"
#include "eval/compare.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/json.hpp"

namespace cli {
namespace {

using nlohmann::json;

struct CompareOptions {
  std::string golden, now, ignore, format = "text";
  geograsp::CompareTolerances tol;
  bool quiet = false;
};

// A document, or the records of a JSON Lines file (one object per line).
std::vector<json> read_records(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw geograsp::InputError(path, "cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  json whole = json::parse(s, nullptr, false);
  if (!whole.is_discarded()) {
    if (!whole.is_object()) throw geograsp::InputError(path, "not a geograsp document (a JSON object)");
    if (whole.contains("clouds") && whole["clouds"].is_array()) return whole["clouds"].get<std::vector<json>>();
    return {whole};
  }
  std::vector<json> records;
  std::istringstream lines(s);
  std::string line;
  for (std::size_t n = 1; std::getline(lines, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    json r = json::parse(line, nullptr, false);
    if (r.is_discarded() || !r.is_object())
      throw geograsp::InputError(path, "line " + std::to_string(n) + " is neither a JSON document nor a batch record");
    records.push_back(std::move(r));
  }
  if (records.empty()) throw geograsp::InputError(path, "no document and no record");
  return records;
}

int run_compare(CompareOptions opt) {
  std::vector<json> golden, now;
  try {
    std::istringstream rules(opt.ignore);
    for (std::string rule; std::getline(rules, rule, ',');)
      if (!rule.empty()) opt.tol.ignore.push_back(rule);
    golden = read_records(opt.golden);
    now = read_records(opt.now);
  } catch (const geograsp::Error& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;  // 2: bad input
  }
  geograsp::Comparison c;
  try {
    c = geograsp::compare_records(golden, now, opt.tol);
  } catch (const nlohmann::json::exception& e) {  // e.g. an object id that is not a number
    spdlog::error("{} or {}: not a geograsp document: {}", opt.golden, opt.now, e.what());
    return kExitUsage;  // 2: bad input
  }
  if (opt.format == "json") {
    json diffs = json::array();
    for (const geograsp::Difference& d : c.differences)
      diffs.push_back({{"cloud", d.cloud}, {"object", d.object}, {"field", d.field}, {"golden", d.golden},
                       {"new", d.now}, {"delta", geograsp::json_number(d.delta)},
                       {"tolerance", geograsp::json_number(d.tolerance)}, {"kind", d.kind}});
    const json out = {{"schema", "geograsp-compare/1"},
                      {"equal", c.equal()},
                      {"clouds", c.clouds},
                      {"clouds_differing", c.clouds_differing},
                      {"tolerances", {{"m", opt.tol.m}, {"rad", opt.tol.rad}, {"rank", opt.tol.rank},
                                      {"other", opt.tol.other}, {"ignore", opt.tol.ignore}}},
                      {"differences", diffs}};
    std::cout << pretty(out);
  } else {
    for (const geograsp::Difference& d : c.differences) std::cout << geograsp::describe(d) << "\n";
    if (!opt.quiet)
      std::cout << (c.equal() ? "equal within tolerance: " : "differ: ") << c.clouds << " clouds compared"
                << (c.equal() ? "" : ", " + std::to_string(c.clouds_differing) + " differ, " +
                                         std::to_string(c.differences.size()) + " fields beyond tolerance")
                << "\n";
  }
  return c.equal() ? kExitOk : kExitInput;  // 1: they differ
}

}  // namespace

void setup_compare(CLI::App& app, int& status) {
  auto opt = std::make_shared<CompareOptions>();
  CLI::App* compare = app.add_subcommand(
      "compare", "Compare results with golden ones (CI regression): exit 0 equal within tolerance, 1 differ, 2 bad input");
  compare->add_option("GOLDEN", opt->golden, "The committed results: a grasp document (-o) or batch results (.jsonl)")
      ->required();
  compare->add_option("NEW", opt->now, "The results to check, of the same kind")->required();
  compare->add_option("--tol-m", opt->tol.m, "Tolerance for positions, widths and distances (m; default 1e-4)")
      ->check(CLI::NonNegativeNumber);
  compare->add_option("--tol-rad", opt->tol.rad,
                      "Tolerance for angles, unit directions, quaternions and rotations (rad; default 1e-4)")
      ->check(CLI::NonNegativeNumber);
  compare->add_option("--tol-rank", opt->tol.rank, "Tolerance for rank, r1, r2 and the terms of equation (1) (default 1e-4)")
      ->check(CLI::NonNegativeNumber);
  compare->add_option("--tol", opt->tol.other, "Tolerance for any other non-integer number (default 1e-4)")
      ->check(CLI::NonNegativeNumber);
  compare->add_option("--ignore", opt->ignore,
                      "Fields to leave out, comma-separated, besides the times (timings_ms, time_ms): a key at any depth (config) or a "
                      "dotted path (objects.grasps.arm, input.path)");
  compare->add_option("--format", opt->format, "text (default: one line per difference) or json")
      ->check(CLI::IsMember({"text", "json"}));
  compare->add_flag("-q,--quiet", opt->quiet, "No summary line (the differences and the exit status only)");
  compare->callback([opt, &status] { status = run_compare(*opt); });
}

}  // namespace cli
