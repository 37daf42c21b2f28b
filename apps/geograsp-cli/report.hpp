// batch --report: one self-contained HTML file (inline CSS, SVG plots, PNG
// thumbnails as data: URIs; no script, no network resource).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cli {

/// `summary`: the batch summary document; `records`: the results, in index
/// order; `thumbnails`: PNG bytes by record index (clouds without one are
/// listed without a picture).
std::string report_html(const nlohmann::json& summary, const std::vector<nlohmann::json>& records,
                        const std::map<std::size_t, std::string>& thumbnails);

}  // namespace cli
