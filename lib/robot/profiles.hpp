// Named presets: hand profiles (hand.profile) and arm geometries (arm.model).
// A preset is a partial configuration; selecting it applies its values, then
// any other value of the same configuration applies on top.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace geograsp {

std::vector<std::string> hand_profile_names();
std::vector<std::string> arm_model_names();

/// The configuration a preset stands for; throws ConfigError for an unknown name.
nlohmann::json hand_profile(const std::string& name);
nlohmann::json arm_model(const std::string& name);

}  // namespace geograsp
