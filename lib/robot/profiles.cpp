// The presets' numbers and where they come from (README, "Hands and arm").
#include "robot/profiles.hpp"

#include "geograsp/errors.hpp"

namespace geograsp {
namespace {

using nlohmann::json;

// Allegro v4 base on the PA-10 flange through the lab's force sensor: Tz(0.14052 m) Rz(pi).
const json kAllegroMount = {{-1, 0, 0, 0}, {0, -1, 0, 0}, {0, 0, 1, 0.14052}, {0, 0, 0, 1}};
// Grippers on the flange directly, approach (X_H) along the flange's z, closing (Z_H) along its x.
const json kGripperMount = {{0, 0, 1, 0}, {0, -1, 0, 0}, {1, 0, 0, 0}, {0, 0, 0, 1}};

json allegro(bool left) {
  return {{"description", std::string("Allegro v4 ") + (left ? "left" : "right") +
                              " hand, three fingers (thumb, index, middle) as in the paper; spherical tips of "
                              "24 mm; aperture 0.177 m between tip surfaces (aurobot pre-shape calibration)"},
          {"hand",
           {{"kind", "allegro"},
            {"fingers", 3},
            {"left", left},
            {"tip_radius_m", 0.012},
            {"finger_spacing_m", 0.0435},
            {"tool_offset_m", 0.0},
            {"link_radius_m", 0.011},
            {"T_flange_palm", kAllegroMount}}},
          {"grasp", {{"max_amplitude_m", 0.177}, {"fingertip_width_m", 0.030}}}};
}

json gripper(const std::string& description, double opening_m, double pad_width_m, double tool_offset_m) {
  return {{"description", description},
          {"hand",
           {{"kind", "parallel"},
            {"fingers", 2},
            {"left", false},
            {"tip_radius_m", 0.0},
            {"finger_spacing_m", 0.0},
            {"tool_offset_m", tool_offset_m},
            {"link_radius_m", 0.5 * pad_width_m},
            {"T_flange_palm", kGripperMount}}},
          {"grasp", {{"max_amplitude_m", opening_m}, {"fingertip_width_m", pad_width_m}}}};
}

json hand_table() {
  return {{"allegro-left", allegro(true)},
          {"allegro-right", allegro(false)},
          {"robotiq-2f-85",
           gripper("Robotiq 2F-85: 85 mm opening, pads 22 mm wide (ros-industrial robotiq xacro); tool point 0.14 m "
                   "from the coupling is approximate (no published TCP): calibrate hand.tool_offset_m",
                   0.085, 0.022, 0.14)},
          {"robotiq-2f-140",
           gripper("Robotiq 2F-140: 140 mm opening, pads 27 mm wide (ros-industrial robotiq xacro); tool point 0.20 m "
                   "from the coupling is approximate (no published TCP): calibrate hand.tool_offset_m",
                   0.140, 0.027, 0.20)},
          {"franka-hand",
           gripper("Franka Emika Hand: 80 mm opening, rubber tips 17.5 mm wide, tool point 0.1034 m from the hand "
                   "flange (franka_ros franka_hand.xacro)",
                   0.080, 0.0175, 0.1034)}};
}

json arm_table() {
  return {{"pa10-7c",
           {{"description", "Mitsubishi PA10-7C (PA-10 controller code: cfg_arm.h, pa10_simulator, libmove3d)"},
            {"arm", {{"link_lengths_m", {0.317, 0.450, 0.480, 0.070}}}}}},
          {"pa10-mhi",
           {{"description",
             "PA-10 with Mitsubishi Heavy Industries' data (OpenHRP3 / Choreonoid models; the paper's lab arm)"},
            {"arm", {{"link_lengths_m", {0.315, 0.450, 0.500, 0.080}}}}}}};
}

std::vector<std::string> names(const json& table) {
  std::vector<std::string> out;
  for (auto it = table.begin(); it != table.end(); ++it) out.push_back(it.key());
  return out;
}

json lookup(const json& table, const std::string& name, const char* what) {
  if (!table.contains(name)) {
    std::string list;
    for (const std::string& n : names(table)) list += (list.empty() ? "" : ", ") + n;
    throw ConfigError(std::string("unknown ") + what + " '" + name + "' (known: " + list + ")");
  }
  return table[name];
}

}  // namespace

std::vector<std::string> hand_profile_names() {
  return names(hand_table());
}
std::vector<std::string> arm_model_names() {
  return names(arm_table());
}
json hand_profile(const std::string& name) {
  return lookup(hand_table(), name, "hand profile");
}
json arm_model(const std::string& name) {
  return lookup(arm_table(), name, "arm model");
}

}  // namespace geograsp
