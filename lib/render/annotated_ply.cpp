// The annotated PLY of render.hpp: the coloured cloud, then marker meshes.
#include <array>
#include <cstring>
#include <sstream>
#include <vector>

#include "render/render.hpp"
#include "render/render_detail.hpp"

namespace geograsp {
namespace {

struct Mesh {
  std::vector<std::pair<Eigen::Vector3f, std::uint32_t>> vertices;  // position, 0xRRGGBB
  std::vector<std::array<std::int32_t, 3>> faces;

  // An octahedron of radius r: a marker that reads as a ball in any viewer.
  void ball(const Eigen::Vector3d& c, double r, std::uint32_t rgb) {
    const auto base = std::int32_t(vertices.size());
    for (int a = 0; a < 3; ++a)
      for (double s : {r, -r}) {
        Eigen::Vector3d p = c;
        p[a] += s;
        vertices.emplace_back(p.cast<float>(), rgb);
      }
    // +x 0, -x 1, +y 2, -y 3, +z 4, -z 5
    for (int x : {0, 1})
      for (int y : {2, 3})
        for (int z : {4, 5}) {
          const bool flip = (x == 1) ^ (y == 3) ^ (z == 5);
          faces.push_back(flip ? std::array<std::int32_t, 3>{base + x, base + z, base + y}
                               : std::array<std::int32_t, 3>{base + x, base + y, base + z});
        }
  }

  // A square bar of side w from a to b.
  void bar(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double w, std::uint32_t rgb) {
    const Eigen::Vector3d d = b - a;
    if (!(d.norm() > 1e-9)) return;
    const Eigen::Vector3d t = d.normalized();
    const Eigen::Vector3d u = t.unitOrthogonal() * (w / 2), v = t.cross(u);
    const auto base = std::int32_t(vertices.size());
    const std::array<Eigen::Vector3d, 4> corners = {u + v, u - v, -u - v, -u + v};
    for (const Eigen::Vector3d& end : {a, b})
      for (const Eigen::Vector3d& corner : corners) vertices.emplace_back((end + corner).cast<float>(), rgb);
    for (std::int32_t k = 0; k < 4; ++k) {  // four sides, two triangles each
      const std::int32_t k1 = (k + 1) % 4;
      faces.push_back({base + k, base + k1, base + 4 + k1});
      faces.push_back({base + k, base + 4 + k1, base + 4 + k});
    }
    for (const std::array<std::int32_t, 3>& cap : {std::array<std::int32_t, 3>{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}})
      faces.push_back({base + cap[0], base + cap[1], base + cap[2]});
  }
};

void put(std::string& out, const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }

}  // namespace

std::string annotated_ply(const SceneResult& result, const Settings& settings) {
  const std::vector<Vec3>& pts = result.points_camera;
  const std::vector<std::int64_t> colour = detail::point_colours(result);
  Mesh mesh;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (colour[i] >= 0) mesh.vertices.emplace_back(pts[i], std::uint32_t(colour[i]));
  const std::size_t cloud_vertices = mesh.vertices.size();
  std::size_t markers = 0;
  for (const ObjectResult& o : result.objects) {
    if (o.grasps.empty()) continue;
    const Grasp& g = o.grasps[0];
    const Eigen::Vector3d q1 = g.contacts[0].cast<double>(), q2 = g.contacts[1].cast<double>();
    mesh.ball(q1, 0.006, colours::kThumb);
    mesh.ball(q2, 0.006, colours::kFinger);
    mesh.bar(q1, q2, 0.002, colours::kLine);
    markers += 3;
    if (g.hand) {
      const Eigen::Isometry3d& P = g.hand->T_camera_palm;
      const std::uint32_t axis[3] = {colours::kAxisX, colours::kAxisY, colours::kAxisZ};
      for (int a = 0; a < 3; ++a)
        mesh.bar(P.translation(), P.translation() + settings.render.axis_length_m * P.linear().col(a), 0.003, axis[a]);
      markers += 3;
    }
  }
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\n"
         << "comment geograsp annotated cloud, camera frame, metres\n"
         << "comment vertices 0.." << (cloud_vertices ? cloud_vertices - 1 : 0)
         << " are the cloud (table grey, objects coloured); the rest belong to " << markers << " markers\n"
         << "comment markers per best grasp: thumb contact (magenta ball), finger contact (cyan ball), "
            "contact line (black bar), palm axes X red, Y green, Z blue\n"
         << "element vertex " << mesh.vertices.size() << "\n"
         << "property float x\nproperty float y\nproperty float z\n"
         << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
         << "element face " << mesh.faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string out = header.str();
  out.reserve(out.size() + mesh.vertices.size() * 15 + mesh.faces.size() * 13);
  for (const auto& [p, rgb] : mesh.vertices) {
    put(out, p.data(), 12);
    const unsigned char c[3] = {static_cast<unsigned char>(rgb >> 16), static_cast<unsigned char>(rgb >> 8),
                                static_cast<unsigned char>(rgb)};
    put(out, c, 3);
  }
  for (const auto& f : mesh.faces) {
    const unsigned char n = 3;
    put(out, &n, 1);
    put(out, f.data(), 12);
  }
  return out;
}

}  // namespace geograsp
