// A virtual depth camera over simple shapes: the test fixture that gives
// clouds with a known answer (true sizes, poses and per-point labels).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "geograsp/cloud.hpp"
#include "shapes/mesh.hpp"

namespace geograsp::synth {

enum class ShapeKind { box, cylinder, ellipsoid, mesh };

struct Shape {
  ShapeKind kind = ShapeKind::box;
  /// box: full extents along local x, y, z; cylinder: diameters along local x, y
  /// (elliptic when they differ) and height along local z; ellipsoid: diameters.
  Eigen::Vector3d size_m = Eigen::Vector3d::Constant(0.1);
  Eigen::Isometry3d T_world_shape = Eigen::Isometry3d::Identity();
  std::shared_ptr<const Mesh> mesh;  ///< kind mesh: triangles in the shape frame
};

/// A pinhole camera; the default intrinsics are those of a 640x480 Kinect-class sensor.
struct Camera {
  int width = 640, height = 480;
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;
  double min_range_m = 0.2, max_range_m = 3.0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
};

/// A rectangular table top in the world plane z = 0, centred at the origin.
struct Table {
  double size_x_m = 1.2, size_y_m = 0.8;
};

/// Camera pose at `eye` looking at `target`, with image "up" towards world `up`
/// (camera x right, y down, z forward).
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                          const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

/// Ray-casts every pixel: an organized cloud in the camera frame, NaN where a
/// ray hits nothing, with labels 0 (none), 1 (table), 2 + k (shape k).
Cloud render(const Camera& camera, const std::vector<Shape>& shapes, const Table* table);

/// Distance along the unit ray (origin o, direction d, shape frame) to the shape, or a negative value;
/// with `normal`, the outward unit normal there (shape frame).
double intersect(const Shape& shape, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 Eigen::Vector3d* normal = nullptr);

/// Distance from p (shape frame) to the shape's surface (exact for boxes and
/// meshes, close for cylinders and ellipsoids), negative inside for primitives;
/// with `normal`, the outward unit normal of the nearest surface.
double surface_distance(const Shape& shape, const Eigen::Vector3d& p, Eigen::Vector3d* normal = nullptr);

}  // namespace geograsp::synth
