#include "pipeline/settings_json.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "geograsp/errors.hpp"
#include "robot/profiles.hpp"

namespace geograsp::detail {
namespace {

using nlohmann::json;

// A value in a message, at most 60 characters.
std::string show(const json& v) { return json_excerpt(v, 60); }

std::string last_segment(const std::string& key) {
  return key.substr(key.rfind('.') + 1);
}

// Applies one JSON value to one field, with the checks its ParamSpec asks for.
struct Setter {
  std::string origin;
  const std::string& key;
  const json& value;
  bool found = false;

  [[noreturn]] void fail(const std::string& problem) const { throw ConfigError(origin + ": " + key + ": " + problem); }

  void check_range(double v, const ParamSpec& spec) const {
    const bool low = spec.min_exclusive ? !(v > spec.min) : !(v >= spec.min);
    if (low || !(v <= spec.max)) {
      std::ostringstream o;
      o << "must be " << (spec.min_exclusive ? "> " : ">= ") << spec.min;
      if (std::isfinite(spec.max)) o << " and <= " << spec.max;
      o << " (got " << show(value) << ")";
      fail(o.str());
    }
  }
  double number(const json& v) const {
    if (!v.is_number()) fail("expects a number, got " + show(value));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail("expects a finite number, got " + show(value));
    return d;
  }

  void set(double& f, const ParamSpec& spec) {
    if (value.is_null()) {  // "no limit", for bounds
      const std::string name = last_segment(key);
      if (name.rfind("min", 0) == 0)
        f = -kInf;
      else if (name.rfind("max", 0) == 0)
        f = kInf;
      else
        fail("expects a number, got null");
      return;
    }
    const double d = number(value);
    check_range(d, spec);
    f = d;
  }
  void set(std::int64_t& f, const ParamSpec& spec) {
    const double d = number(value);
    if (d != std::floor(d)) fail("expects an integer, got " + show(value));
    check_range(d, spec);
    f = std::int64_t(d);
  }
  void set(bool& f, const ParamSpec&) {
    if (!value.is_boolean()) fail("expects true or false, got " + show(value));
    f = value.get<bool>();
  }
  void set(std::string& f, const ParamSpec& spec) {
    if (!value.is_string()) fail("expects a string, got " + show(value));
    const std::string v = value.get<std::string>();
    if (!spec.choices.empty() && std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end()) {
      std::string list;
      for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
      fail("must be one of " + list + " (got \"" + v + "\")");
    }
    f = v;
  }
  template <std::size_t N>
  void set(std::array<double, N>& f, const ParamSpec&) {
    if (!value.is_array() || value.size() != N)
      fail("expects an array of " + std::to_string(N) + " numbers, got " + show(value));
    for (std::size_t i = 0; i < N; ++i) f[i] = number(value[i]);
  }
  void set(Mat4& f, const ParamSpec&) {
    std::vector<double> flat;
    if (value.is_array() && value.size() == 4 && value[0].is_array()) {
      for (const json& row : value) {
        if (!row.is_array() || row.size() != 4) fail("expects 4 rows of 4 numbers");
        for (const json& x : row) flat.push_back(number(x));
      }
    } else if (value.is_array() && value.size() == 16) {
      for (const json& x : value) flat.push_back(number(x));
    } else {
      fail("expects a 4x4 matrix (16 numbers, row-major, or 4 rows of 4), got " + show(value));
    }
    std::copy(flat.begin(), flat.end(), f.begin());
  }

  template <class T>
  void operator()(const char* k, T& field, const ParamSpec& spec) {
    if (key != k) return;
    found = true;
    set(field, spec);
  }
};

struct Dumper {
  json& out;
  template <class T>
  static json value_of(const T& v) {
    return json(v);
  }
  static json value_of(const double& v) { return std::isfinite(v) ? json(v) : json(nullptr); }
  static json value_of(const Mat4& m) {  // 4 rows of 4
    json rows = json::array();
    for (std::size_t r = 0; r < 4; ++r) rows.push_back({m[4 * r], m[4 * r + 1], m[4 * r + 2], m[4 * r + 3]});
    return rows;
  }
  template <class T>
  void operator()(const char* key, const T& field, const ParamSpec&) {
    const std::string k = key;
    out[k.substr(0, k.find('.'))][k.substr(k.find('.') + 1)] = value_of(field);
  }
};

std::vector<std::string> all_keys() {
  std::vector<std::string> keys;
  Settings s;
  for_each_param(s, [&](const char* k, const auto&, const ParamSpec&) { keys.push_back(k); });
  return keys;
}

void apply_config_object(Settings& s, const json& doc, const std::string& origin);

void apply_value(Settings& s, const std::string& key, const json& value, const std::string& origin) {
  // A preset first applies the values it stands for.
  if ((key == "hand.profile" || key == "arm.model") && value.is_string()) {
    try {
      const std::string name = value.get<std::string>();
      apply_config_object(s, key == "hand.profile" ? hand_profile(name) : arm_model(name), origin + ": " + key);
    } catch (const ConfigError& e) {
      throw ConfigError(origin + ": " + key + ": " + e.what());
    }
  }
  Setter setter{origin, key, value};
  for_each_param(s, setter);
  if (setter.found) {
    if (key == "hand.profile") s.hand.applied_profile = s.hand.profile;  // its values are in
    return;
  }
  // Unknown: name the section's keys to help with typos.
  const std::string section = key.substr(0, key.find('.'));
  std::string known;
  for (const std::string& k : all_keys())
    if (k.compare(0, section.size() + 1, section + ".") == 0) known += (known.empty() ? "" : ", ") + k;
  throw ConfigError(origin + ": unknown key '" + key + "'" + (known.empty() ? "" : " (known: " + known + ")"));
}

// Presets (hand.profile, arm.model) first, so that the document's other values
// apply on top of them whatever their order.
void apply_config_object(Settings& s, const json& doc, const std::string& origin) {
  if (!doc.is_object()) throw ConfigError(origin + ": a configuration must be a JSON object");
  std::vector<std::pair<std::string, const json*>> values;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (it.key() == "description" && it.value().is_string()) continue;  // free text for the reader
    if (!it.value().is_object()) {
      values.emplace_back(it.key(), &it.value());  // "section.key": value
      continue;
    }
    for (auto jt = it.value().begin(); jt != it.value().end(); ++jt)
      values.emplace_back(it.key() + "." + jt.key(), &jt.value());
  }
  std::stable_partition(values.begin(), values.end(),
                        [](const auto& v) { return v.first == "hand.profile" || v.first == "arm.model"; });
  for (const auto& [key, value] : values) apply_value(s, key, *value, origin);
}

}  // namespace

std::string json_excerpt(const json& value, std::size_t max_chars) {
  const std::string s = value.dump(-1, ' ', false, json::error_handler_t::replace);
  return s.size() > max_chars && max_chars >= 3 ? s.substr(0, max_chars - 3) + "..." : s;
}

void apply_settings_value(Settings& s, const std::string& key, const json& value, const std::string& origin) {
  apply_value(s, key, value, origin);
}

void apply_settings_object(Settings& s, const json& doc, const std::string& origin) {
  apply_config_object(s, doc, origin);
}

json settings_to_json(const Settings& s) {
  json out = json::object();
  for_each_param(s, Dumper{out});
  return out;
}

template <class T>
json setting_json(const T& value) {
  return Dumper::value_of(value);
}
template json setting_json(const double&);
template json setting_json(const std::int64_t&);
template json setting_json(const bool&);
template json setting_json(const std::string&);
template json setting_json(const std::array<double, 3>&);
template json setting_json(const std::array<double, 4>&);
template json setting_json(const std::array<double, 7>&);
template json setting_json(const Mat4&);

std::optional<Settings> with_named_hand_profile(const Settings& s) {
  if (s.hand.profile == s.hand.applied_profile) return std::nullopt;
  const json named = hand_profile(s.hand.profile);  // throws for an unknown name
  const json before = hand_profile(s.hand.applied_profile);
  const json now = settings_to_json(s);
  // Whether the profile's keys (both profiles') hold `preset`'s values, and the first that does not.
  auto first_other = [&](const json& preset) -> std::string {
    for (const json* p : {&named, &before})
      for (auto section = p->begin(); section != p->end(); ++section) {
        if (!section.value().is_object()) continue;
        for (auto v = section.value().begin(); v != section.value().end(); ++v) {
          const json* want = preset.contains(section.key()) && preset[section.key()].contains(v.key())
                                 ? &preset[section.key()][v.key()]
                                 : nullptr;
          if (want && now[section.key()][v.key()] != *want) return section.key() + "." + v.key();
        }
      }
    return "";
  };
  if (first_other(named).empty()) return std::nullopt;  // its values are in already (a profile file)
  const std::string changed = first_other(before);
  if (!changed.empty())
    throw ConfigError("config: hand.profile is " + s.hand.profile + ", but " + changed + " no longer holds " +
                      s.hand.applied_profile + "'s value: select the profile first, then change its values " +
                      "(apply_override(settings, \"hand.profile=" + s.hand.profile + "\"), or --hand " +
                      s.hand.profile + ")");
  Settings out = s;
  apply_config_object(out, named, "hand.profile " + s.hand.profile);
  out.hand.profile = s.hand.profile;
  out.hand.applied_profile = s.hand.profile;
  return out;
}

}  // namespace geograsp::detail
