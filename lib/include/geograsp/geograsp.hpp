// geograsp's public API in one header: read a cloud, settings, compute grasps,
// the result, the JSON document. A program needs nothing else:
//
//   geograsp::Settings settings;                                 // config/default.json's values
//   geograsp::apply_override(settings, "grasp.method=paper");    // as --set does
//   const geograsp::LoadedCloud in = geograsp::read_cloud("scene.pcd");
//   const geograsp::SceneResult r =
//       geograsp::compute_grasps(in.cloud, geograsp::camera_frame(in, settings.input), settings);
//   std::cout << geograsp::json_text(geograsp::scene_json(in, r, settings));
//
// The library never prints and never exits: errors are exceptions derived from
// geograsp::Error (InputError names the file, ConfigError the key).
// PCL users: <geograsp/pcl.hpp> converts pcl::PointCloud in both directions.
#pragma once

#include "geograsp/cloud.hpp"     // Cloud, LoadedCloud
#include "geograsp/config.hpp"    // apply_config(_file), apply_override, validate, to_json
#include "geograsp/errors.hpp"    // Error, InputError, ConfigError
#include "geograsp/frames.hpp"    // CameraFrame, camera_frame
#include "geograsp/io.hpp"        // read_cloud, parse_cloud, read_cloud_from, write_output
#include "geograsp/json.hpp"      // scene_json, json_text: the CLI's document (schema geograsp/1)
#include "geograsp/pipeline.hpp"  // compute_grasps, SceneResult, ObjectResult, Grasp
#include "geograsp/pointcloud2.hpp"  // PointCloud2Message, read_points: ROS clouds without ROS
#include "geograsp/rosbag.hpp"  // scan_bag, read_bag_message: ROS 1 bags without ROS
#include "geograsp/settings.hpp"  // Settings: every key of config/default.json
