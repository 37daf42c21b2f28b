// The JSON document of one cloud, schema "geograsp/1" (docs/output-schema.json).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "geograsp/cloud.hpp"
#include "geograsp/pipeline.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

inline constexpr const char* kSchema = "geograsp/1";
inline constexpr const char* kVersion = "0.1.0";

/// What a document says of its input: a file's, or a message's (the ROS node).
struct InputInfo {
  std::string path;    ///< the file, or what names the message (its topic)
  std::string format;  ///< "pcd/binary", "rosbag/PointCloud2", "ros/PointCloud2", ...
  std::vector<std::string> fields;
  std::uint32_t width = 0, height = 1;
};
InputInfo input_info(const LoadedCloud& loaded);

/// Everything about one processed cloud. Coordinates are in the camera frame,
/// in metres, rounded to the micrometre.
nlohmann::json scene_json(const InputInfo& input, const SceneResult& result, const Settings& settings);
inline nlohmann::json scene_json(const LoadedCloud& input, const SceneResult& result, const Settings& settings) {
  return scene_json(input_info(input), result, settings);
}

/// A number as every geograsp document writes it: rounded to micro-units (stable
/// text, readable diffs), null when not finite, never "-0.0".
nlohmann::json json_number(double v);
/// Compact JSON text. Strings that are not UTF-8 (file names, words quoted from a
/// broken file) are written with U+FFFD in place of the bad bytes instead of throwing.
std::string json_text(const nlohmann::json& value);
/// json_text cut to at most `max_chars` (ending "..."), for quoting a value in a message.
std::string json_excerpt(const nlohmann::json& value, std::size_t max_chars);
/// [x, y, z], each as json_number().
nlohmann::json json_point(const Eigen::Vector3d& p);

/// The document of a cloud that could not be processed.
nlohmann::json error_json(const std::string& path, const std::string& message);

}  // namespace geograsp
