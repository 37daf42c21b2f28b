// Shared fixtures of the test suite.
#pragma once

#include <Eigen/Geometry>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "geograsp/config.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/io.hpp"
#include "geograsp/pipeline.hpp"
#include "shapes/raycast.hpp"

namespace test {

/// The cloud's valid points (and their labels) without its image grid: an unorganized cloud.
inline geograsp::Cloud without_grid(const geograsp::Cloud& grid) {
  geograsp::Cloud flat;
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (std::isfinite(grid.points[i].z())) {
      flat.points.push_back(grid.points[i]);
      if (!grid.labels.empty()) flat.labels.push_back(grid.labels[i]);
    }
  flat.width = std::uint32_t(flat.size()), flat.height = 1;
  return flat;
}

/// Per true label (those >= min_label, each one object), the best IoU of a found object with it.
inline std::map<std::uint32_t, double> best_iou_per_label(const std::vector<std::uint32_t>& labels,
                                                          const std::vector<geograsp::ObjectResult>& objects,
                                                          std::uint32_t min_label) {
  std::map<std::uint32_t, std::size_t> truth_size;
  for (std::uint32_t l : labels)
    if (l >= min_label) ++truth_size[l];
  std::map<std::uint32_t, double> best;
  for (const auto& [label, size] : truth_size) {
    double& b = best[label];
    for (const geograsp::ObjectResult& o : objects) {
      std::size_t common = 0;
      for (std::uint32_t i : o.indices) common += labels[i] == label;
      b = std::max(b, double(common) / double(size + o.indices.size() - common));
    }
  }
  return best;
}

inline std::string source_path(const std::string& relative) {
  return std::string(GEOGRASP_SOURCE_DIR) + "/" + relative;
}
inline std::string sample(const std::string& name) {
  return source_path("data/samples/real/" + name);
}

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

/// A fresh directory under /tmp, removed with its contents at the end of the scope.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/geograsp-test-XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error("cannot make a folder under /tmp");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);  // a symbolic link in it is removed, not followed
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return path + "/" + name; }
};

/// Runs the whole method on a file with optional overrides.
struct Run {
  geograsp::LoadedCloud loaded;
  geograsp::Settings settings;
  geograsp::SceneResult result;
};
/// The configuration files (relative to the repository) apply in order, then the overrides.
inline Run run_file(const std::string& path, const std::vector<std::string>& overrides,
                    const std::vector<std::string>& configs) {
  Run r;
  for (const auto& c : configs) geograsp::apply_config_file(r.settings, source_path(c));
  for (const auto& o : overrides) geograsp::apply_override(r.settings, o);
  r.loaded = geograsp::read_cloud(path, {r.settings.input.max_points});
  r.result = geograsp::compute_grasps(r.loaded.cloud, geograsp::camera_frame(r.loaded, r.settings.input), r.settings);
  return r;
}
inline Run run_file(const std::string& path, const std::vector<std::string>& overrides = {},
                    const std::string& config = "") {
  return run_file(path, overrides, config.empty() ? std::vector<std::string>{} : std::vector<std::string>{config});
}

/// The PA-10's forward kinematics (T_base_flange) from its DH table, written out
/// here independently of the library: T_i = Rz(q_i) Tz(d_i) Rx(alpha_i) as the
/// textbook matrix, d = (d_bs, 0, d_se, 0, d_ew, 0, d_wt).
inline Eigen::Matrix4d pa10_forward(const std::array<double, 4>& lengths, const std::array<double, 7>& q) {
  const double h = M_PI / 2, alpha[7] = {-h, h, -h, h, -h, h, 0};
  const double d[7] = {lengths[0], 0, lengths[1], 0, lengths[2], 0, lengths[3]};
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 7; ++i) {
    const double ct = std::cos(q[i]), st = std::sin(q[i]), ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    Eigen::Matrix4d A;
    A << ct, -st * ca, st * sa, 0, st, ct * ca, -ct * sa, 0, 0, sa, ca, d[i], 0, 0, 0, 1;
    T = T * A;
  }
  return T;
}

inline double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / M_PI;
}

/// A tabletop scene seen by a camera beside the table, `elevation_rad` above
/// the table plane, 0.75 m from the object: the paper's set-up (Figure 1).
inline geograsp::synth::Camera side_camera(double elevation_rad = 0.5) {
  geograsp::synth::Camera cam;
  cam.T_world_camera = geograsp::synth::look_at(
      {0, -0.75 * std::cos(elevation_rad), 0.05 + 0.75 * std::sin(elevation_rad)}, {0, 0, 0.05});
  return cam;
}

/// A shape resting on the table z = 0 at the origin, rotated by yaw about the
/// table normal after `tilt` (rotation about world x).
inline geograsp::synth::Shape resting(geograsp::synth::ShapeKind kind, const Eigen::Vector3d& size, double tilt_rad,
                                      double yaw_rad) {
  geograsp::synth::Shape s;
  s.kind = kind;
  s.size_m = size;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  double lowest = 0;
  if (kind == geograsp::synth::ShapeKind::ellipsoid) {
    lowest = -size.z() / 2;  // upright ellipsoids only
  } else {
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d c((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                              (i & 4 ? 0.5 : -0.5) * size.z());
      lowest = std::min(lowest, (T.linear() * c).z());
    }
  }
  T.translation() = Eigen::Vector3d(0, 0, -lowest);
  s.T_world_shape = T;
  return s;
}

}  // namespace test
