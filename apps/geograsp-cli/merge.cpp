// geograsp-cli merge: the results of several shards joined into one summary
// (and optionally one results file and one report).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <fstream>
#include <set>

#include "commands.hpp"
#include "common.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/io.hpp"
#include "summary.hpp"

namespace cli {
namespace {

using nlohmann::json;

struct MergeOptions {
  std::vector<std::string> results;
  std::string summary, output, report;
  bool quiet = false;
};

int run_merge(const MergeOptions& opt) {
  geograsp::SummaryBuilder summary;
  std::set<std::string> seen;
  std::vector<std::pair<std::size_t, std::string>> lines;  // only with -o
  std::vector<json> kept;                                   // only with --report
  json config;
  std::size_t records = 0, duplicates = 0;
  for (const std::string& path : opt.results) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      spdlog::error("{}: cannot open", path);
      return kExitInput;
    }
    std::string line;
    for (std::size_t n = 1; std::getline(in, line); ++n) {
      if (line.empty()) continue;
      const json r = json::parse(line, nullptr, false);
      if (r.is_discarded() || !r.is_object() || !r.contains("input")) {
        if (in.eof()) break;  // a last line cut short by a crash
        spdlog::error("{}:{}: not a batch record", path, n);
        return kExitInput;
      }
      const std::string key = r["input"].value("path", std::string());
      if (!seen.insert(key).second) {
        ++duplicates;
        continue;
      }
      if (r.contains("config_id")) {
        if (config.is_null()) config = r["config_id"];
        if (r["config_id"] != config) {
          spdlog::error("{}:{}: written with another configuration (config_id {}, first {})", path, n,
                        r["config_id"].get<std::string>(), config.get<std::string>());
          return kExitInput;
        }
      }
      summary.add(r);
      ++records;
      if (!opt.output.empty()) lines.emplace_back(r.value("index", std::size_t(0)), line);
      if (!opt.report.empty()) kept.push_back(r);
    }
  }
  if (duplicates) spdlog::warn("{} duplicate records (same input path) skipped", duplicates);
  try {
    if (!opt.output.empty()) {
      std::stable_sort(lines.begin(), lines.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      std::string text;
      for (const auto& l : lines) text += l.second + "\n";
      geograsp::write_output(opt.output, text);
    }
    const json document = summary_document(summary, "config_id", config, records);
    finish_summary(document, opt.summary, opt.quiet);
    if (!opt.report.empty()) write_report(opt.report, document, std::move(kept), {});
  } catch (const geograsp::Error& e) {
    spdlog::error("{}", e.what());
    return kExitInput;
  }
  return kExitOk;
}

}  // namespace

void setup_merge(CLI::App& app, int& status) {
  auto opt = std::make_shared<MergeOptions>();
  CLI::App* merge = app.add_subcommand("merge", "Join the results of several shards into one summary");
  merge->add_option("RESULTS", opt->results, "Results files of batch runs (JSON Lines)")->required();
  merge->add_option("--summary", opt->summary, "Write the joint summary here");
  merge->add_option("-o,--output", opt->output, "Also write all records, sorted by input index, into one file");
  merge->add_option("--report", opt->report,
                    "Write the HTML report of all records (as batch --report, without thumbnails)");
  merge->add_flag("-q,--quiet", opt->quiet, "No summary table on stderr");
  merge->callback([opt, &status] {
    set_verbosity(false, opt->quiet);
    status = run_merge(*opt);
  });
}

}  // namespace cli
