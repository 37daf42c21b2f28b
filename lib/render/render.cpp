#include "render/render.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "core/crop.hpp"
#include "geograsp/errors.hpp"
#include "render/render_detail.hpp"

namespace geograsp {

std::uint32_t colours::object(int k) {
  static constexpr std::uint32_t kPalette[] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                               0x8c564b, 0xbcbd22, 0x17becf, 0xffbb78, 0x98df8a};
  return kPalette[std::size_t(k) % (sizeof kPalette / sizeof kPalette[0])];
}

bool View::project(const Eigen::Vector3d& p_camera, Eigen::Vector2d& uv) const {
  const Eigen::Vector3d p = T_view_camera * p_camera;
  if (!(p.z() > 1e-3)) return false;
  uv = {f_px * p.x() / p.z() + cx_px, f_px * p.y() / p.z() + cy_px};
  return uv.allFinite();
}

std::vector<std::int64_t> detail::point_colours(const SceneResult& result) {
  const std::vector<Vec3>& pts = result.points_camera;
  std::vector<std::int64_t> colour(pts.size(), -1);
  for (std::uint32_t i : result.cropped) colour[i] = colours::kOther;
  for (std::size_t i = 0; i < pts.size() && i < result.labels.size(); ++i) {
    if (result.labels[i] == 1) colour[i] = colours::kTable;
    if (result.labels[i] >= 2) colour[i] = colours::object(int(result.labels[i]) - 2);
  }
  return colour;
}

namespace {

using detail::point_colours;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

View fit(const std::vector<Vec3>& pts, const std::vector<std::int64_t>& colour, const SceneResult& result,
         const Settings& settings, int width_px, int height_px) {
  View view;
  view.width_px = width_px, view.height_px = height_px;
  if (settings.render.view == "side") {
    // Round the scene centre (the objects, else the scene), about the table normal.
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    std::size_t n = 0;
    for (int pass = 0; pass < 2 && n == 0; ++pass)
      for (std::size_t i = 0; i < pts.size(); ++i)
        if (colour[i] >= 0 && (pass == 1 || (i < result.labels.size() && result.labels[i] >= 2)))
          centre += pts[i].cast<double>(), ++n;
    if (n > 0) centre /= double(n);
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(settings.render.side_angle_rad, result.table_normal.cast<double>().normalized())
            .toRotationMatrix();
    Eigen::Isometry3d T_camera_view = Eigen::Isometry3d::Identity();
    T_camera_view.linear() = R;
    T_camera_view.translation() = centre - R * centre;
    view.T_view_camera = T_camera_view.inverse();
  }
  std::vector<double> a, b;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (colour[i] < 0) continue;
    const Eigen::Vector3d p = view.T_view_camera * pts[i].cast<double>();
    if (p.z() > 0.05) a.push_back(p.x() / p.z()), b.push_back(p.y() / p.z());
  }
  double a0 = quantile(a, 0.005), a1 = quantile(a, 0.995), b0 = quantile(b, 0.005), b1 = quantile(b, 0.995);
  if (a.empty() || !(a1 - a0 > 1e-6) || !(b1 - b0 > 1e-6)) a0 = -0.5, a1 = 0.5, b0 = -0.375, b1 = 0.375;
  const double margin = 0.06;
  view.f_px = std::min(width_px * (1 - 2 * margin) / (a1 - a0), height_px * (1 - 2 * margin) / (b1 - b0));
  view.cx_px = width_px / 2.0 - view.f_px * (a0 + a1) / 2;
  view.cy_px = height_px / 2.0 - view.f_px * (b0 + b1) / 2 + height_px * margin / 3;  // room for the title
  return view;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

void set_colour(cairo_t* cr, std::uint32_t rgb, double alpha = 1.0) {
  cairo_set_source_rgba(cr, ((rgb >> 16) & 0xff) / 255.0, ((rgb >> 8) & 0xff) / 255.0, (rgb & 0xff) / 255.0, alpha);
}

// Points as square splats, nearest first wins (a z-buffer), darker with depth.
void draw_splats(cairo_surface_t* surface, const View& view, const std::vector<Vec3>& pts,
                 const std::vector<std::int64_t>& colour, double splat_m) {
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface), W = view.width_px, H = view.height_px;
  std::vector<float> depth(std::size_t(W) * std::size_t(H), std::numeric_limits<float>::infinity());
  std::vector<std::pair<Eigen::Vector3d, std::uint32_t>> drawn;  // view-frame point, colour
  std::vector<double> zs;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (colour[i] >= 0) {
      drawn.emplace_back(view.T_view_camera * pts[i].cast<double>(), std::uint32_t(colour[i]));
      zs.push_back(drawn.back().first.z());
    }
  const double z0 = quantile(zs, 0.02), z1 = std::max(quantile(zs, 0.98), z0 + 1e-3);
  for (const auto& [p, c] : drawn) {
    if (!(p.z() > 0.05)) continue;
    const double u = view.f_px * p.x() / p.z() + view.cx_px, v = view.f_px * p.y() / p.z() + view.cy_px;
    if (!(u > -50 && u < W + 50 && v > -50 && v < H + 50)) continue;
    const int half = std::min(12, int(view.f_px * splat_m / (2 * p.z())));
    const double shade = 1.0 - 0.5 * std::clamp((p.z() - z0) / (z1 - z0), 0.0, 1.0);
    const std::uint32_t pixel = 0xff000000u | (std::uint32_t(((c >> 16) & 0xff) * shade) << 16) |
                                (std::uint32_t(((c >> 8) & 0xff) * shade) << 8) | std::uint32_t((c & 0xff) * shade);
    const int iu = int(std::lround(u)), iv = int(std::lround(v));
    for (int y = std::max(0, iv - half); y <= std::min(H - 1, iv + half); ++y)
      for (int x = std::max(0, iu - half); x <= std::min(W - 1, iu + half); ++x) {
        float& d = depth[std::size_t(y) * std::size_t(W) + std::size_t(x)];
        if (float(p.z()) >= d) continue;
        d = float(p.z());
        std::uint32_t* row = reinterpret_cast<std::uint32_t*>(data + std::ptrdiff_t(y) * stride);
        row[x] = pixel;
      }
  }
  cairo_surface_mark_dirty(surface);
}

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string rank_text(const ObjectResult& o) {
  std::string text = "#" + std::to_string(o.id) + " " + to_string(o.status);
  if (!o.grasps.empty()) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "  rank %.2f  %.0f mm", o.grasps[0].score.rank, o.grasps[0].width_m * 1000);
    text += buf;
  }
  return text;
}

}  // namespace

std::string render_png(const LoadedCloud& input, const SceneResult& result, const Settings& settings, int width_px,
                       int height_px, bool labels, View* used) {
  if (width_px < 16 || height_px < 16 || width_px > 8192 || height_px > 8192)
    throw ConfigError("render: image size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                      " outside 16..8192 pixels");
  const std::vector<Vec3>& pts = result.points_camera;
  const std::vector<std::int64_t> colour = point_colours(result);
  const View view = fit(pts, colour, result, settings, width_px, height_px);
  if (used) *used = view;

  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) throw Error("render: cannot create the image");
  std::unique_ptr<cairo_t, ContextDeleter> context(cairo_create(surface.get()));
  cairo_t* cr = context.get();
  set_colour(cr, colours::kBackground);
  cairo_paint(cr);
  draw_splats(surface.get(), view, pts, colour, settings.render.splat_m);

  const double scale = std::max(0.5, width_px / 1280.0);
  auto at = [&](const Eigen::Vector3d& p, Eigen::Vector2d& uv) { return view.project(p, uv); };
  auto line = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::uint32_t rgb, double width) {
    Eigen::Vector2d ua, ub;
    if (!at(a, ua) || !at(b, ub)) return;
    set_colour(cr, rgb);
    cairo_set_line_width(cr, width * scale);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_move_to(cr, ua.x(), ua.y());
    cairo_line_to(cr, ub.x(), ub.y());
    cairo_stroke(cr);
  };
  // Lines and palm axes first, the text, then the contacts on top of everything.
  for (const ObjectResult& o : result.objects) {
    if (o.grasps.empty()) continue;
    const Grasp& g = o.grasps[0];
    const Eigen::Vector3d q1 = g.contacts[0].cast<double>(), q2 = g.contacts[1].cast<double>();
    line(q1, q2, colours::kLine, 2.5);
    if (g.hand) {
      const Eigen::Isometry3d& T = g.hand->T_camera_palm;
      const std::uint32_t axis_colour[3] = {colours::kAxisX, colours::kAxisY, colours::kAxisZ};
      for (int a = 0; a < 3; ++a)
        line(T.translation(), T.translation() + settings.render.axis_length_m * T.linear().col(a), axis_colour[a], 3);
    }
  }
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  if (labels) {
    cairo_set_font_size(cr, 15 * scale);
    for (const ObjectResult& o : result.objects) {
      // Above the object's picture, centred on it.
      double u0 = 1e9, u1 = -1e9, v0 = 1e9;
      for (std::uint32_t i : o.indices) {
        Eigen::Vector2d uv;
        if (i < pts.size() && at(pts[i].cast<double>(), uv))
          u0 = std::min(u0, uv.x()), u1 = std::max(u1, uv.x()), v0 = std::min(v0, uv.y());
      }
      if (u0 > u1) continue;
      const std::string text = rank_text(o);
      cairo_text_extents_t ext;
      cairo_text_extents(cr, text.c_str(), &ext);
      const double x = std::clamp((u0 + u1) / 2 - ext.width / 2, 4.0, width_px - ext.width - 4),
                   y = std::clamp(v0 - 10 * scale, ext.height + 4, double(height_px) - 4);
      set_colour(cr, 0xffffff, 0.8);
      cairo_rectangle(cr, x - 3, y - ext.height - 3, ext.width + 6, ext.height + 6);
      cairo_fill(cr);
      set_colour(cr, o.status == ObjectStatus::ok ? colours::object(o.id) : 0x606060);
      cairo_move_to(cr, x - ext.x_bearing, y);
      cairo_show_text(cr, text.c_str());
    }
    const std::string title = input.path.substr(input.path.find_last_of('/') + 1) + "   " +
                              std::to_string(result.objects.size()) + " objects   table: " + result.table_source +
                              (settings.render.view == "side" ? "   (side view)" : "");
    cairo_set_font_size(cr, 16 * scale);
    set_colour(cr, 0x202020);
    cairo_move_to(cr, 10 * scale, 22 * scale);
    cairo_show_text(cr, title.c_str());
  }
  const double radius = std::max(3.0, 7 * scale);
  for (const ObjectResult& o : result.objects) {
    if (o.grasps.empty()) continue;
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d uv;
      if (!at(o.grasps[0].contacts[std::size_t(c)].cast<double>(), uv)) continue;
      cairo_new_path(cr);  // not joined to the text's current point
      cairo_arc(cr, uv.x(), uv.y(), radius, 0, 2 * M_PI);
      set_colour(cr, c == 0 ? colours::kThumb : colours::kFinger);
      cairo_fill_preserve(cr);
      set_colour(cr, colours::kLine);
      cairo_set_line_width(cr, 1.5 * scale);
      cairo_stroke(cr);
    }
  }
  cairo_surface_flush(surface.get());
  std::string png;
  if (cairo_surface_write_to_png_stream(surface.get(), append_bytes, &png) != CAIRO_STATUS_SUCCESS)
    throw Error("render: PNG encoding failed");
  return png;
}

}  // namespace geograsp
