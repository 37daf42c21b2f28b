// Settings <-> JSON, for the configuration API (io/config.cpp) and for
// compute_grasps(), which applies a hand profile named in C++. Internal: the
// core target keeps nlohmann out of its interface.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "geograsp/settings.hpp"

namespace geograsp::detail {

/// Applies one "section.key" value (a preset first applies what it stands for); throws ConfigError.
void apply_settings_value(Settings& settings, const std::string& key, const nlohmann::json& value,
                          const std::string& origin);
/// Applies a configuration document, presets (hand.profile, arm.model) first; throws ConfigError.
void apply_settings_object(Settings& settings, const nlohmann::json& doc, const std::string& origin);
/// A JSON value as compact text, cut to max_chars with "..." (geograsp::json_excerpt is this).
std::string json_excerpt(const nlohmann::json& value, std::size_t max_chars);
/// Every value, by section.
nlohmann::json settings_to_json(const Settings& settings);
/// A value as the configuration document writes it (null for an infinite bound).
template <class T>
nlohmann::json setting_json(const T& value);

/// hand.profile assigned in C++ (settings.hand.profile = "franka-hand") names
/// a profile whose values were not applied: the settings with them applied, if
/// the profile's keys still hold the previously applied profile's values;
/// std::nullopt when there is nothing to apply. Throws ConfigError when a
/// profile value was changed too (which of the two was meant is unknown).
std::optional<Settings> with_named_hand_profile(const Settings& settings);

}  // namespace geograsp::detail
