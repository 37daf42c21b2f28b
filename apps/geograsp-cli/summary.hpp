// What batch and merge share: reading a results file back, the summary
// document and its table, the HTML report.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/batch.hpp"

namespace cli {

/// The records already in a results file (complete lines only); the file is
/// cut after the last complete line so that appending continues cleanly.
std::vector<nlohmann::json> read_existing(const std::string& path);

/// The summary as the paper's Tables 1 and 3: one row per object name.
std::string summary_table(const nlohmann::json& summary);

/// `configuration` is "config" (batch: the whole configuration) or "config_id" (merge: its fingerprint).
nlohmann::json summary_document(const geograsp::SummaryBuilder& builder, const char* configuration,
                                const nlohmann::json& config, std::size_t inputs);

/// The HTML report of `records`, in index order.
void write_report(const std::string& path, const nlohmann::json& summary, std::vector<nlohmann::json> records,
                  const std::map<std::size_t, std::string>& thumbnails);

/// Writes the summary to `path` (when given) and its table to stderr (unless quiet).
void finish_summary(const nlohmann::json& summary, const std::string& path, bool quiet);

}  // namespace cli
