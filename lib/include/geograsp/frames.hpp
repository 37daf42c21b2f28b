// Which frame the cloud is in, and the transform into the camera frame
// (x right, y down, z forward) that every stage works in.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

struct CameraFrame {
  Eigen::Isometry3d T_camera_cloud = Eigen::Isometry3d::Identity();  ///< maps cloud coordinates into the camera frame
  std::string source;             ///< "camera", "viewpoint", "viewpoint_ignored", "zup"
  std::string warning;            ///< non-empty when the file's own frame information was overruled
  std::optional<Vec3> up_camera;  ///< the z-up frame's +z in camera coordinates (input.frame = zup)
};

/// Decides the frame from the settings and, for PCD files, the VIEWPOINT.
CameraFrame camera_frame(const LoadedCloud& loaded, const InputSettings& settings);
/// The same for points held elsewhere, with the sensor pose when there is one.
CameraFrame camera_frame(const PointsView& points, const std::optional<Eigen::Isometry3d>& T_cloud_sensor,
                         const InputSettings& settings);

/// The points in the camera frame: T_camera_cloud applied (a plain copy when it is the identity).
std::vector<Vec3> points_in_camera(const PointsView& points, const CameraFrame& frame);

/// Row-major 4x4 <-> isometry.
Eigen::Isometry3d to_isometry(const Mat4& m);
Mat4 to_mat4(const Eigen::Isometry3d& T);

}  // namespace geograsp
