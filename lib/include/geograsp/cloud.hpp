// The point cloud as geograsp holds it: plain Eigen points, optional colour
// and label channels, and the image grid of organized clouds.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace geograsp {

using Vec3 = Eigen::Vector3f;

struct Cloud {
  /// Coordinates in metres. Organized clouds keep their invalid pixels as NaN.
  std::vector<Vec3> points;
  /// Empty, or one 0xAARRGGBB colour per point.
  std::vector<std::uint32_t> rgba;
  /// Empty, or one label per point (the file's `label` field).
  std::vector<std::uint32_t> labels;
  /// Image grid: organized when height > 1 (width * height == points.size()).
  std::uint32_t width = 0;
  std::uint32_t height = 1;

  std::size_t size() const { return points.size(); }
  bool organized() const { return height > 1; }
};

/// Points held elsewhere (a numpy array, a PCL cloud), not owned: `count`
/// points, the first at `xyz`, each three floats (x, y, z), the next `stride`
/// floats further on (3 for packed points, 4 for PCL's padded ones).
struct PointsView {
  const float* xyz = nullptr;
  std::size_t count = 0;
  std::size_t stride = 3;
  std::uint32_t width = 0;   ///< image grid, as Cloud's: organized when height > 1
  std::uint32_t height = 1;

  std::size_t size() const { return count; }
  /// The one test of a usable image grid: height > 1 and width * height points.
  bool organized() const { return height > 1 && std::size_t(width) * height == count; }
  Vec3 operator[](std::size_t i) const {
    const float* p = xyz + i * stride;
    return Vec3(p[0], p[1], p[2]);
  }
  static PointsView of(const std::vector<Vec3>& points) {
    return {points.empty() ? nullptr : points.front().data(), points.size(), 3, std::uint32_t(points.size()), 1};
  }
};

/// A cloud's points, with its image grid.
inline PointsView view_of(const Cloud& cloud) {
  PointsView v = PointsView::of(cloud.points);
  v.width = cloud.width, v.height = cloud.height;
  return v;
}

/// A cloud as read from a file, with what the file said about itself.
struct LoadedCloud {
  Cloud cloud;
  std::string path;
  std::string format;  ///< e.g. "pcd/binary_compressed", "ply/ascii"
  /// Sensor pose in the cloud's frame (PCD VIEWPOINT); identity when absent.
  Eigen::Isometry3d T_cloud_sensor = Eigen::Isometry3d::Identity();
  bool has_viewpoint = false;
  std::vector<std::string> fields;  ///< field / property names, in file order
};

inline bool is_finite(const Vec3& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

}  // namespace geograsp
