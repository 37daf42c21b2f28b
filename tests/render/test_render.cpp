// Pictures: the PNG decodes at its size with the contact colours where the
// contacts project; the annotated PLY parses and holds its markers at the contacts.
#include <cairo.h>

#include <catch2/catch.hpp>
#include <array>
#include <cstring>

#include "geograsp/errors.hpp"
#include "geograsp/io.hpp"
#include "render/render.hpp"
#include "helpers.hpp"

using namespace geograsp;

namespace {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint32_t> rgb;  // 0xRRGGBB per pixel
  std::uint32_t at(int x, int y) const { return rgb[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

// Decodes with cairo's own PNG reader (libpng), independent of how we drew.
Image decode_png(const std::string& png) {
  struct Reader {
    const std::string& bytes;
    std::size_t pos = 0;
  } reader{png};
  cairo_surface_t* s = cairo_image_surface_create_from_png_stream(
      [](void* closure, unsigned char* data, unsigned int length) {
        auto* r = static_cast<Reader*>(closure);
        if (r->pos + length > r->bytes.size()) return CAIRO_STATUS_READ_ERROR;
        std::memcpy(data, r->bytes.data() + r->pos, length);
        r->pos += length;
        return CAIRO_STATUS_SUCCESS;
      },
      &reader);
  Image img;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    img.width = cairo_image_surface_get_width(s), img.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        img.rgb.push_back(reinterpret_cast<const std::uint32_t*>(data + std::ptrdiff_t(y) * stride)[x] & 0xffffff);
  }
  cairo_surface_destroy(s);
  return img;
}

}  // namespace

TEST_CASE("render: PNG of the requested size, contacts drawn where they project", "[render]") {
  const test::Run run = test::run_file(test::sample("osd_learn33.pcd"), {"grasp.clearance=false"});
  std::size_t with_grasp = 0;
  for (const auto& o : run.result.objects) with_grasp += !o.grasps.empty();
  REQUIRE(with_grasp >= 5);
  for (const char* view_name : {"camera", "side"}) {
    Settings s = run.settings;
    s.render.view = view_name;
    for (const auto& [w, h] : {std::pair{1280, 960}, std::pair{400, 300}}) {
      View view;
      const std::string png = render_png(run.loaded, run.result, s, w, h, true, &view);
      const Image img = decode_png(png);
      INFO(view_name << " " << w << "x" << h);
      REQUIRE(img.width == w);
      REQUIRE(img.height == h);
      std::size_t checked = 0;
      for (const auto& o : run.result.objects) {
        if (o.grasps.empty()) continue;
        std::array<Eigen::Vector2d, 2> both;
        for (int c = 0; c < 2; ++c) REQUIRE(view.project(o.grasps[0].contacts[std::size_t(c)].cast<double>(), both[c]));
        const bool apart = (both[0] - both[1]).norm() > 8;  // discs 7 px wide: each centre its own colour
        for (int c = 0; c < 2; ++c) {
          const Eigen::Vector2d uv = both[std::size_t(c)];
          const int x = int(std::lround(uv.x())), y = int(std::lround(uv.y()));
          if (x < 0 || y < 0 || x >= w || y >= h) continue;
          // Its disc, or a later one drawn over it (contacts of neighbouring objects
          // can touch in small pictures): a contact colour within a pixel.
          bool found = false;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const std::uint32_t px = img.at(std::clamp(x + dx, 0, w - 1), std::clamp(y + dy, 0, h - 1));
              found = found || px == colours::kThumb || px == colours::kFinger;
            }
          CHECK(found);
          if (w == 1280 && apart) CHECK(img.at(x, y) == (c == 0 ? colours::kThumb : colours::kFinger));
          ++checked;
        }
      }
      CHECK(checked >= 2 * with_grasp - 2);
      // The table is grey, shaded with depth, and covers a good part of the picture.
      std::size_t grey = 0;
      for (std::uint32_t px : img.rgb) {
        const int r = int(px >> 16), g = int((px >> 8) & 0xff), b = int(px & 0xff);
        grey += r == g && g == b && r > 40 && r < 0x9b;
      }
      CHECK(grey > img.rgb.size() / 5);
    }
  }
}

TEST_CASE("render: a cloud without objects or points still gives a picture", "[render][bad-input]") {
  LoadedCloud empty;
  empty.cloud.points = {Vec3(NAN, NAN, NAN)};
  empty.cloud.width = 1;
  Settings s;
  const SceneResult r = compute_grasps(empty.cloud, CameraFrame{}, s);
  const Image img = decode_png(render_png(empty, r, s, 64, 48));
  CHECK(img.width == 64);
  CHECK(img.at(32, 40) == colours::kBackground);
  CHECK_THROWS_AS(render_png(empty, r, s, 0, 48), ConfigError);
}

TEST_CASE("annotated PLY: the coloured cloud, then markers at the contacts", "[render]") {
  const test::Run run = test::run_file(test::sample("osd_learn28.pcd"));
  const std::string ply = annotated_ply(run.result, run.settings);
  // Our reader takes the vertices (points and marker vertices) with their colours.
  const LoadedCloud back = parse_cloud(ply, "annotated.ply");
  REQUIRE(back.cloud.rgba.size() == back.cloud.size());
  // The header's own account: vertex and face counts, and the face list after the vertices.
  const std::size_t end = ply.find("end_header\n") + 11;
  const std::string header = ply.substr(0, end);
  const auto count = [&](const std::string& element) {
    const std::size_t at = header.find("element " + element + " ");
    return std::stoul(header.substr(at + element.size() + 9));
  };
  const std::size_t vertices = count("vertex"), faces = count("face");
  CHECK(vertices == back.cloud.size());
  REQUIRE(ply.size() == end + vertices * 15 + faces * 13);
  for (std::size_t f = 0; f < faces; ++f) {
    const char* p = ply.data() + end + vertices * 15 + f * 13;
    REQUIRE(static_cast<unsigned char>(p[0]) == 3);
    std::int32_t idx[3];
    std::memcpy(idx, p + 1, 12);
    for (std::int32_t i : idx) REQUIRE((i >= 0 && std::size_t(i) < vertices));
  }
  // Each best grasp: 6 magenta vertices 6 mm around the thumb contact, 6 cyan around the finger's.
  std::size_t grasps = 0;
  for (const auto& o : run.result.objects) {
    if (o.grasps.empty()) continue;
    ++grasps;
    for (int c = 0; c < 2; ++c) {
      const Vec3 q = o.grasps[0].contacts[std::size_t(c)];
      const std::uint32_t want = 0xff000000u | (c == 0 ? colours::kThumb : colours::kFinger);
      int around = 0;
      for (std::size_t i = 0; i < back.cloud.size(); ++i)
        around += back.cloud.rgba[i] == want && std::abs((back.cloud.points[i] - q).norm() - 0.006f) < 1e-4f;
      CHECK(around == 6);
    }
  }
  CHECK(grasps >= 2);
  CHECK(header.find("comment markers per best grasp") != std::string::npos);
}
