#include "geograsp/config.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "geograsp/errors.hpp"
#include "pipeline/settings_json.hpp"

namespace geograsp {

using nlohmann::json;

void apply_config(Settings& s, const json& doc, const std::string& origin) {
  detail::apply_settings_object(s, doc, origin);
  validate(s);
}

void apply_config_file(Settings& s, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  json doc = json::parse(in, nullptr, false);
  if (doc.is_discarded()) throw ConfigError(path + ": not valid JSON");
  apply_config(s, doc, path);
}

void apply_override(Settings& s, const std::string& assignment, const std::string& origin) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(origin + " " + assignment + ": expected key=value, e.g. table.distance_threshold_m=0.01");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  json value = json::parse(text, nullptr, false);
  if (value.is_discarded()) value = text;  // a bare word: a string
  detail::apply_settings_value(s, key, value, origin);
  validate(s);
}

void apply_hand(Settings& s, const std::string& name_or_file, const std::string& origin) {
  if (name_or_file.find(".json") != std::string::npos)
    apply_config_file(s, name_or_file);
  else
    apply_override(s, "hand.profile=" + name_or_file, origin);
}

json to_json(const Settings& s) { return detail::settings_to_json(s); }

std::vector<ParamRow> describe_params() {
  std::vector<ParamRow> rows;
  const Settings s;
  for_each_param(s, [&](const char* key, const auto& field, const ParamSpec& spec) {
    std::ostringstream range;
    if (!spec.choices.empty()) {
      for (const auto& c : spec.choices) range << (range.tellp() > 0 ? " \\| " : "") << c;
    } else if (std::isfinite(spec.min) || std::isfinite(spec.max)) {
      range << (spec.min_exclusive ? "(" : "[") << spec.min << ", " << spec.max << "]";
    }
    rows.push_back({key, spec.unit, detail::setting_json(field).dump(), spec.doc, range.str()});
  });
  return rows;
}

}  // namespace geograsp
