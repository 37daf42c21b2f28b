// Pictures of a processed cloud: a PNG (cairo) from the camera's viewpoint or a
// side view, and an annotated PLY for 3D viewers. Library target geograsp_render.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>

#include "geograsp/cloud.hpp"
#include "geograsp/pipeline.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

/// A pinhole view of the camera-frame scene: T_view_camera maps camera
/// coordinates into the view's (x right, y down, z forward), then
/// u = f x / z + cx, v = f y / z + cy, in pixels.
struct View {
  Eigen::Isometry3d T_view_camera = Eigen::Isometry3d::Identity();
  double f_px = 1.0, cx_px = 0.0, cy_px = 0.0;
  int width_px = 0, height_px = 0;
  /// Pixel of a camera-frame point; false when it lies behind the view.
  bool project(const Eigen::Vector3d& p_camera, Eigen::Vector2d& uv) const;
};

/// The colours of the pictures, 0xRRGGBB.
namespace colours {
inline constexpr std::uint32_t kTable = 0x9a9a9a, kOther = 0xd8d8d8, kBackground = 0xffffff;
inline constexpr std::uint32_t kThumb = 0xff00ff, kFinger = 0x00e5ff, kLine = 0x000000;
inline constexpr std::uint32_t kAxisX = 0xe00000, kAxisY = 0x00b000, kAxisZ = 0x0000e0;
/// Object k's colour: muted, never one of the contact or axis colours.
std::uint32_t object(int k);
}  // namespace colours

/// The picture as PNG bytes: points as depth-shaded splats (table grey, each
/// object in its colour), each best grasp's contacts as discs (thumb magenta,
/// finger cyan) joined by the contact line, the palm axes (X red, Y green,
/// Z blue) when a hand pose was computed, and per object its id, status and
/// rank. `labels` false leaves the text out (thumbnails). `used` receives the view.
std::string render_png(const LoadedCloud& input, const SceneResult& result, const Settings& settings, int width_px,
                       int height_px, bool labels = true, View* used = nullptr);

/// The cloud with one colour per point as in render_png, followed by marker
/// meshes for each best grasp: an octahedron at each contact (thumb magenta,
/// finger cyan), a thin bar along the contact line, and bars for the palm axes.
/// Binary little-endian PLY: vertex (x y z, uchar red green blue), face lists.
std::string annotated_ply(const SceneResult& result, const Settings& settings);

}  // namespace geograsp
