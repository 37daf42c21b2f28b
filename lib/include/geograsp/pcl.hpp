// PCL adapter, header only: the core library needs no PCL, a PCL user includes
// this and links PCL's common module.
//
//   pcl::PointCloud<pcl::PointXYZRGBA> scene;  pcl::io::loadPCDFile("scene.pcd", scene);
//   const geograsp::LoadedCloud in = geograsp::from_pcl(scene, "scene");
//   const geograsp::SceneResult r = geograsp::compute_grasps(in.cloud, geograsp::camera_frame(in, s.input), s);
//   const pcl::PointCloud<pcl::PointXYZRGBL> labelled = geograsp::labels_to_pcl(in.cloud, r);
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <type_traits>

#include "geograsp/geograsp.hpp"

namespace geograsp {

namespace detail {
template <class PointT, class = void>
struct has_rgb : std::false_type {};
template <class PointT>
struct has_rgb<PointT, std::void_t<decltype(std::declval<const PointT&>().rgba)>> : std::true_type {};
}  // namespace detail

/// A PCL cloud as geograsp reads it: points (organized clouds keep their grid
/// and NaN pixels), colour when the point type has one (PointXYZRGB and
/// PointXYZRGBA: 0xAARRGGBB), and the sensor pose (sensor_origin_,
/// sensor_orientation_, as a PCD file's VIEWPOINT). `name` stands for the
/// file name in messages and in the JSON's input block.
template <class PointT>
LoadedCloud from_pcl(const pcl::PointCloud<PointT>& in, const std::string& name = "pcl") {
  LoadedCloud out;
  out.path = name;
  out.format = "pcl";
  out.fields = {"x", "y", "z"};
  Cloud& c = out.cloud;
  c.points.reserve(in.size());
  for (const PointT& p : in.points) c.points.emplace_back(p.x, p.y, p.z);
  if constexpr (detail::has_rgb<PointT>::value) {
    out.fields.push_back("rgb");
    c.rgba.reserve(in.size());
    for (const PointT& p : in.points) c.rgba.push_back(std::uint32_t(p.rgba));
  }
  c.width = in.height > 1 ? in.width : std::uint32_t(in.size());
  c.height = in.height > 1 ? in.height : 1;
  out.T_cloud_sensor.translation() = in.sensor_origin_.template head<3>().template cast<double>();
  out.T_cloud_sensor.linear() = in.sensor_orientation_.template cast<double>().toRotationMatrix();
  out.has_viewpoint = !out.T_cloud_sensor.isApprox(Eigen::Isometry3d::Identity());
  return out;
}

/// The input cloud with geograsp's per-point labels (SceneResult::labels: 0
/// none or removed, 1 table, 2 + k object k), the grid kept; colour when the
/// cloud has one, else white.
inline pcl::PointCloud<pcl::PointXYZRGBL> labels_to_pcl(const Cloud& cloud, const SceneResult& result) {
  if (result.labels.size() != cloud.size()) throw Error("labels_to_pcl: the result is not of this cloud");
  pcl::PointCloud<pcl::PointXYZRGBL> out;
  out.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    pcl::PointXYZRGBL& p = out.points[i];
    p.x = cloud.points[i].x(), p.y = cloud.points[i].y(), p.z = cloud.points[i].z();
    p.rgba = cloud.rgba.empty() ? 0xffffffffu : cloud.rgba[i];
    p.label = result.labels[i];
  }
  out.width = cloud.organized() ? cloud.width : std::uint32_t(cloud.size());
  out.height = cloud.organized() ? cloud.height : 1;
  bool dense = true;
  for (const Vec3& p : cloud.points) dense = dense && is_finite(p);
  out.is_dense = dense;
  return out;
}

}  // namespace geograsp
