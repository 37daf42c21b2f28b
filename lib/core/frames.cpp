#include "geograsp/frames.hpp"

#include <algorithm>
#include <sstream>

namespace geograsp {

std::vector<Vec3> points_in_camera(const PointsView& points, const CameraFrame& frame) {
  std::vector<Vec3> out(points.size());
  if (points.stride == 3 && points.size() > 0)
    std::copy(points.xyz, points.xyz + 3 * points.size(), out.front().data());
  else
    for (std::size_t i = 0; i < points.size(); ++i) out[i] = points[i];
  if (!frame.T_camera_cloud.isApprox(Eigen::Isometry3d::Identity())) {
    const Eigen::Isometry3f T = frame.T_camera_cloud.cast<float>();
    for (Vec3& p : out) p = T * p;
  }
  return out;
}

Eigen::Isometry3d to_isometry(const Mat4& m) {
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m[std::size_t(4 * r + c)];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = M.topLeftCorner<3, 3>();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

Mat4 to_mat4(const Eigen::Isometry3d& T) {
  Mat4 m{};
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[std::size_t(4 * r + c)] = M(r, c);
  return m;
}

CameraFrame camera_frame(const LoadedCloud& loaded, const InputSettings& s) {
  return camera_frame(PointsView::of(loaded.cloud.points),
                      loaded.has_viewpoint ? std::optional<Eigen::Isometry3d>(loaded.T_cloud_sensor) : std::nullopt, s);
}

CameraFrame camera_frame(const PointsView& points, const std::optional<Eigen::Isometry3d>& T_cloud_sensor,
                         const InputSettings& s) {
  CameraFrame f;
  if (s.frame == "zup") {
    const Eigen::Isometry3d T_zup_camera = to_isometry(s.T_zup_camera);
    f.T_camera_cloud = T_zup_camera.inverse();
    f.source = "zup";
    f.up_camera = (f.T_camera_cloud.linear() * Eigen::Vector3d::UnitZ()).cast<float>();
    return f;
  }
  f.source = "camera";
  if (!T_cloud_sensor || T_cloud_sensor->isApprox(Eigen::Isometry3d::Identity()) || s.viewpoint == "ignore") return f;
  const Eigen::Isometry3d T_sensor_cloud = T_cloud_sensor->inverse();
  if (s.viewpoint == "auto") {
    // A VIEWPOINT that puts most of the cloud behind the sensor, while the raw
    // coordinates lie in front of it, is a viewer convention, not a pose
    // (PCL's own test clouds carry such a quaternion 0 1 0 0).
    std::size_t finite = 0, in_front_raw = 0, in_front_sensor = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec3 p = points[i];
      if (!is_finite(p)) continue;
      ++finite;
      in_front_raw += p.z() > 0;
      in_front_sensor += (T_sensor_cloud * p.cast<double>()).z() > 0;
    }
    if (2 * in_front_sensor < finite && 2 * in_front_raw >= finite) {
      std::ostringstream w;
      const Eigen::Quaterniond q(T_cloud_sensor->linear());
      w << "VIEWPOINT orientation (" << q.w() << " " << q.x() << " " << q.y() << " " << q.z()
        << ") would put the cloud behind the sensor; ignored (input.viewpoint=honour forces it)";
      f.warning = w.str();
      f.source = "viewpoint_ignored";
      return f;
    }
  }
  f.T_camera_cloud = T_sensor_cloud;
  f.source = "viewpoint";
  return f;
}

}  // namespace geograsp
