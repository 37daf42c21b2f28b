// What batch and merge share: reading a results file back, the summary
// document and its table, the HTML report.
#include "summary.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "common.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/io.hpp"
#include "geograsp/json.hpp"
#include "report.hpp"

namespace cli {

using nlohmann::json;

// The records already in a results file (complete lines only); the file is cut
// after the last complete line so that appending continues cleanly.
std::vector<json> read_existing(const std::string& path) {
  std::vector<json> records;
  if (!geograsp::is_regular_file(path)) return records;  // stdout, a device or a FIFO: nothing to read back
  std::ifstream in(path, std::ios::binary);
  if (!in) return records;
  std::string line;
  std::streamoff good_end = 0, pos = 0;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const bool complete = !in.eof();  // a last line without '\n' was cut short: dropped
    pos += std::streamoff(line.size()) + (complete ? 1 : 0);
    if (!complete) break;
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object())
      throw geograsp::Error(path + ": line " + std::to_string(number) +
                            " is not a geograsp record; not resuming into this file");
    records.push_back(std::move(j));
    good_end = pos;
  }
  in.close();
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) != std::uintmax_t(good_end)) std::filesystem::resize_file(path, std::uintmax_t(good_end), ec);
  if (ec) throw geograsp::Error(path + ": cannot truncate the partial last line: " + ec.message());
  return records;
}

// The summary as the paper's Tables 1 and 3: one row per object name.
std::string summary_table(const json& summary) {
  std::ostringstream o;
  const bool refs = summary["overall"].contains("reference");
  o << std::left << std::setw(24) << "name" << std::right << std::setw(8) << "clouds" << std::setw(8) << "failed"
    << std::setw(10) << "points" << std::setw(10) << "ms" << std::setw(9) << "rmse" << std::setw(8) << "rank"
    << std::setw(8) << "ok";
  if (refs) o << std::setw(8) << "ref" << std::setw(9) << "med_mm" << std::setw(9) << "p90_mm" << std::setw(8) << "<10mm";
  o << "\n";
  auto row = [&](const std::string& name, const json& s) {
    o << std::left << std::setw(24) << (name.size() > 23 ? name.substr(0, 22) + "~" : name) << std::right
      << std::setw(8) << s["clouds"].get<std::size_t>() << std::setw(8) << s["failures"].get<std::size_t>()
      << std::setw(10) << cell(s["mean_points"], 0) << std::setw(10) << cell(s["mean_time_ms"], 2) << std::setw(9)
      << cell(s["rmse_time_ms"], 2) << std::setw(8) << cell(s["mean_best_rank"], 2) << std::setw(8)
      << cell(s["objects_ok_share"], 2);
    if (refs) {
      const json r = s.contains("reference") ? s["reference"] : json::object();
      o << std::setw(8) << (r.contains("compared") ? std::to_string(r["compared"].get<std::size_t>()) : "-")
        << std::setw(9) << cell(r.value("median_mm", json()), 1) << std::setw(9) << cell(r.value("p90_mm", json()), 1)
        << std::setw(8) << cell(r.value("within_10mm", json()), 2);
    }
    o << "\n";
  };
  for (auto it = summary["by_name"].begin(); it != summary["by_name"].end(); ++it) row(it.key(), it.value());
  row("(all)", summary["overall"]);
  return o.str();
}

// `configuration` is "config" (batch: the whole configuration) or "config_id" (merge: its fingerprint).
json summary_document(const geograsp::SummaryBuilder& builder, const char* configuration, const json& config,
                      std::size_t inputs) {
  json s = builder.summary();
  s["schema"] = "geograsp-summary/1";
  s["generator"] = {{"name", "geograsp"}, {"version", geograsp::kVersion}};
  s["inputs"] = inputs;
  s[configuration] = config;
  return s;
}

// The HTML report of `records`, in index order.
void write_report(const std::string& path, const json& summary, std::vector<json> records,
                  const std::map<std::size_t, std::string>& thumbnails) {
  std::stable_sort(records.begin(), records.end(),
                   [](const json& a, const json& b) { return a.value("index", 0) < b.value("index", 0); });
  geograsp::write_output(path, report_html(summary, records, thumbnails));
}

void finish_summary(const json& summary, const std::string& path, bool quiet) {
  if (!path.empty()) geograsp::write_output(path, pretty(summary));
  if (!quiet) std::fprintf(stderr, "%s", summary_table(summary).c_str());
}

}  // namespace cli
