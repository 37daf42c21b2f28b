#include "synth/objects.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

namespace geograsp::synth {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix(); }
Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(); }
Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }
double deg(double d) { return d * kPi / 180.0; }

Shape part(ShapeKind kind, double sx, double sy, double sz, double x = 0, double y = 0, double z = 0,
           const Matrix3d& R = Matrix3d::Identity()) {
  Shape s;
  s.kind = kind;
  s.size_m = Vector3d(sx, sy, sz);
  s.T_world_shape = Isometry3d::Identity();
  s.T_world_shape.linear() = R;
  s.T_world_shape.translation() = Vector3d(x, y, z);
  return s;
}

ObjectModel single(const std::string& name, const std::string& category, ShapeKind kind, double w, double h, double d,
                   int poses) {
  // Table 1 lists W x H x D (mm); the object frame has x = W, y = D, z = H.
  return {name, category, Vector3d(w, d, h) / 1000.0, {part(kind, w / 1000.0, d / 1000.0, h / 1000.0)}, "", poses};
}

ObjectModel composite(const std::string& name, double w, double h, double d, std::vector<Shape> parts) {
  return {name, "complex", Vector3d(w, d, h) / 1000.0, std::move(parts), "", 6};
}

// Lowest world z of a part posed by P (world from part).
double lowest_z(const Shape& s, const Isometry3d& P) {
  const Vector3d h = s.size_m / 2;
  double low = std::numeric_limits<double>::infinity();
  switch (s.kind) {
    case ShapeKind::box:
      for (int i = 0; i < 8; ++i)
        low = std::min(low, (P * Vector3d(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z())).z());
      break;
    case ShapeKind::cylinder:
      for (int i = 0; i < 360; ++i)
        for (double z : {-h.z(), h.z()})
          low = std::min(low, (P * Vector3d(h.x() * std::cos(deg(i)), h.y() * std::sin(deg(i)), z)).z());
      break;
    case ShapeKind::ellipsoid: {
      const Matrix3d& M = P.linear();
      low = P.translation().z() - std::sqrt(std::pow(M(2, 0) * h.x(), 2) + std::pow(M(2, 1) * h.y(), 2) +
                                            std::pow(M(2, 2) * h.z(), 2));
      break;
    }
    case ShapeKind::mesh:
      for (const Vector3d& v : s.mesh->vertices) low = std::min(low, (P * v).z());
      break;
  }
  return low;
}

double bounding_radius(const Shape& s) {
  const Vector3d h = s.size_m / 2;
  switch (s.kind) {
    case ShapeKind::box: return h.norm();
    case ShapeKind::cylinder: return std::hypot(std::max(h.x(), h.y()), h.z());
    case ShapeKind::ellipsoid: return h.maxCoeff();
    case ShapeKind::mesh: return std::max(s.mesh->min.norm(), s.mesh->max.norm());
  }
  return 0;
}

// Deterministic per-pixel normal deviates (splitmix64, Box-Muller).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
// Uniform deviates in [0, 1) from a scene's seed and a salt per kind of scene (splitmix64: the same
// numbers with every standard library).
class Uniform {
 public:
  Uniform(std::uint64_t seed, std::uint64_t salt) : state_(mix(seed * 0x9e3779b97f4a7c15ull + salt)) {}
  double operator()() {
    state_ = mix(state_);
    return double(state_ >> 11) / 9007199254740992.0;
  }

 private:
  std::uint64_t state_;
};

// What stands on the table so far (stacks, pairs, objects alone) as circles: where another may stand,
// 1.5 cm or more from each, its centre within +-half.
class Footprints {
 public:
  explicit Footprints(const Eigen::Vector2d& half) : half_(half) {}
  bool free_at(const Eigen::Vector2d& c, double r) const {
    for (const auto& [c2, r2] : taken_)
      if ((c - c2).norm() < r + r2 + 0.015) return false;
    return std::abs(c.x()) <= half_.x() && std::abs(c.y()) <= half_.y();
  }
  void take(const Eigen::Vector2d& c, double r) { taken_.emplace_back(c, r); }

 private:
  Eigen::Vector2d half_;
  std::vector<std::pair<Eigen::Vector2d, double>> taken_;  // centre, radius
};

double gaussian(std::uint64_t seed, std::uint64_t i) {
  const std::uint64_t a = mix(seed * 0x100000001b3ull ^ (2 * i)), b = mix(seed * 0x100000001b3ull ^ (2 * i + 1));
  const double u1 = (double(a >> 11) + 0.5) / 9007199254740992.0, u2 = double(b >> 11) / 9007199254740992.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * kPi * u2);
}

nlohmann::json rows(const Isometry3d& T) {
  nlohmann::json out = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(std::round(T.matrix()(r, c) * 1e9) / 1e9 + 0.0);
    out.push_back(row);
  }
  return out;
}
nlohmann::json vec(const Vector3d& v) {
  return {std::round(v.x() * 1e9) / 1e9 + 0.0, std::round(v.y() * 1e9) / 1e9 + 0.0, std::round(v.z() * 1e9) / 1e9 + 0.0};
}

const char* kind_name(ShapeKind k) {
  switch (k) {
    case ShapeKind::box: return "box";
    case ShapeKind::cylinder: return "cylinder";
    case ShapeKind::ellipsoid: return "ellipsoid";
    case ShapeKind::mesh: return "mesh";
  }
  return "?";
}

}  // namespace

std::vector<ObjectModel> catalogue(const std::string& mesh_dir) {
  using K = ShapeKind;
  std::vector<ObjectModel> out = {
      single("milk", "box", K::box, 97, 195, 58, 8),
      single("toothpaste", "box", K::box, 123, 202, 25, 8),
      single("sponge", "box", K::box, 91, 125, 42, 8),
      single("pencil_holder", "box", K::box, 72, 72, 115, 8),
      single("juice", "box", K::box, 49, 121, 38, 8),
      single("pen_box", "box", K::box, 72, 140, 27, 8),
      single("chips", "cylinder", K::cylinder, 74, 232, 74, 5),
      single("soap", "cylinder", K::cylinder, 87, 308, 60, 7),
      single("coke", "cylinder", K::cylinder, 65, 115, 65, 5),
      single("twisted", "cylinder", K::cylinder, 77, 151, 77, 6),
      single("detergent", "cylinder", K::cylinder, 112, 133, 112, 5),
      single("salt", "cylinder", K::cylinder, 55, 143, 55, 5),
      single("apple", "sphere", K::ellipsoid, 87, 74, 87, 2),
      single("pink_ball", "sphere", K::ellipsoid, 103, 103, 103, 2),
      // Complex objects: simple likenesses within Table 1's sizes (object frame at the box centre).
      composite("minion", 104, 200, 83,
                {part(K::cylinder, 0.104, 0.083, 0.148, 0, 0, -0.026), part(K::ellipsoid, 0.104, 0.083, 0.104, 0, 0, 0.048)}),
      composite("train", 64, 137, 81,
                {part(K::box, 0.064, 0.081, 0.080, 0, 0, -0.0285), part(K::box, 0.050, 0.040, 0.057, 0, -0.02, 0.040)}),
      composite("wardrobe", 90, 128, 35,
                {part(K::box, 0.090, 0.035, 0.118, 0, 0, 0.005), part(K::box, 0.015, 0.030, 0.010, -0.03, 0, -0.059),
                 part(K::box, 0.015, 0.030, 0.010, 0.03, 0, -0.059)}),
      composite("olaf", 144, 294, 120,
                {part(K::ellipsoid, 0.144, 0.120, 0.130, 0, 0, -0.082), part(K::ellipsoid, 0.110, 0.095, 0.100, 0, 0, 0.013),
                 part(K::ellipsoid, 0.100, 0.090, 0.100, 0, 0, 0.097)}),
      composite("football", 116, 116, 116, {part(K::ellipsoid, 0.116, 0.116, 0.116)}),
      composite("rugby", 102, 157, 102, {part(K::ellipsoid, 0.102, 0.102, 0.157)}),
      composite("horn", 78, 128, 70,
                {part(K::cylinder, 0.078, 0.070, 0.030, 0, 0, -0.049), part(K::cylinder, 0.050, 0.045, 0.030, 0, 0, -0.019),
                 part(K::cylinder, 0.022, 0.022, 0.068, 0, 0, 0.030)}),
      composite("shoe", 98, 76, 283,
                {part(K::box, 0.098, 0.283, 0.020, 0, 0, -0.028), part(K::cylinder, 0.090, 0.200, 0.056, 0, -0.035, 0.010)}),
      composite("bunny", 97, 79, 126,
                {part(K::ellipsoid, 0.097, 0.100, 0.065, 0, 0.013, -0.007),
                 part(K::ellipsoid, 0.050, 0.045, 0.050, 0, -0.040, 0.0145)}),
      composite("hammer", 27, 24, 300,
                {part(K::cylinder, 0.022, 0.020, 0.260, 0, 0.020, 0, Rx(kPi / 2)), part(K::box, 0.027, 0.040, 0.024, 0, -0.130, 0)}),
      composite("mug", 67, 80, 67,
                {part(K::cylinder, 0.055, 0.055, 0.080, -0.006, 0, 0), part(K::box, 0.012, 0.012, 0.050, 0.0275, 0, 0)}),
      composite("creeper", 176, 149, 140,
                {part(K::box, 0.176, 0.140, 0.040, 0, 0, -0.0545), part(K::box, 0.100, 0.080, 0.060, 0, 0, -0.0045),
                 part(K::box, 0.120, 0.120, 0.049, 0, 0, 0.050)}),
      composite("mini_drill", 37, 141, 115,
                {part(K::cylinder, 0.037, 0.037, 0.090, 0, 0.035, -0.0255), part(K::box, 0.037, 0.115, 0.051, 0, 0, 0.045)}),
  };
  if (mesh_dir.empty()) return out;
  const std::pair<const char*, const char*> meshes[] = {{"master_chef_can", "ycb_002_master_chef_can.obj"},
                                                        {"cracker_box", "ycb_003_cracker_box.obj"},
                                                        {"sugar_box", "ycb_004_sugar_box.obj"},
                                                        {"tomato_soup_can", "ycb_005_tomato_soup_can.obj"},
                                                        {"mustard_bottle", "ycb_006_mustard_bottle.obj"}};
  for (const auto& [name, file] : meshes) {
    auto mesh = std::make_shared<Mesh>(Mesh::read_obj(mesh_dir + "/" + file));
    const Vector3d centre = 0.5 * (mesh->min + mesh->max);
    for (Vector3d& v : mesh->vertices) v -= centre;  // the object frame at the box centre
    mesh->build();
    Shape s;
    s.kind = ShapeKind::mesh;
    s.size_m = mesh->max - mesh->min;
    s.mesh = mesh;
    out.push_back({name, "mesh", s.size_m, {s}, file, 6});
  }
  return out;
}

Isometry3d rest(const ObjectModel& o, const Matrix3d& R, double x, double y) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = R;
  double low = std::numeric_limits<double>::infinity();
  for (const Shape& s : o.parts) low = std::min(low, lowest_z(s, T * s.T_world_shape));
  T.translation() = Vector3d(x, y, -low);
  return T;
}

std::vector<Pose> resting_poses(const ObjectModel& o) {
  std::vector<std::pair<std::string, Matrix3d>> rs;
  if (o.category == "box") {
    rs = {{"standing", Matrix3d::Identity()}, {"standing_yaw45", Rz(deg(45))}, {"standing_yaw90", Rz(deg(90))},
          {"on_back", Rx(deg(90))},            {"on_back_yaw45", Rz(deg(45)) * Rx(deg(90))},
          {"on_side", Ry(deg(90))},            {"on_side_yaw45", Rz(deg(45)) * Ry(deg(90))},
          {"on_side_yaw90", Rz(deg(90)) * Ry(deg(90))}};
  } else if (o.category == "cylinder") {
    rs = {{"standing", Matrix3d::Identity()},       {"lying_x", Ry(deg(90))}, {"lying_z", Rx(deg(-90))},
          {"lying_yaw45", Rz(deg(45)) * Ry(deg(90))}, {"standing_yaw90", Rz(deg(90))},
          {"lying_yaw135", Rz(deg(135)) * Ry(deg(90))}, {"upside_down", Rx(deg(180))}};
  } else if (o.category == "sphere") {
    rs = {{"standing", Matrix3d::Identity()}, {"on_side", Ry(deg(90))}};
  } else {
    rs = {{"standing", Matrix3d::Identity()}, {"standing_yaw90", Rz(deg(90))},
          {"lying_x", Ry(deg(90))},           {"lying_z", Rx(deg(-90))},
          {"lying_yaw45", Rz(deg(45)) * Ry(deg(90))}, {"standing_yaw225", Rz(deg(225))}};
  }
  std::vector<Pose> out;
  for (int i = 0; i < o.poses && i < int(rs.size()); ++i) out.push_back({rs[std::size_t(i)].first, rest(o, rs[std::size_t(i)].second)});
  return out;
}

Camera side_camera(const Vector3d& target, double distance_m, double elevation_rad) {
  Camera cam;
  cam.min_range_m = 0.2, cam.max_range_m = 1.5;
  const Vector3d eye = target + distance_m * Vector3d(0, -std::cos(elevation_rad), std::sin(elevation_rad));
  cam.T_world_camera = look_at(eye, target);
  return cam;
}

Camera top_camera(const Vector3d& target, double height_m) {
  Camera cam;
  cam.min_range_m = 0.2, cam.max_range_m = 1.5;
  cam.T_world_camera = look_at(target + Vector3d(0, 0, height_m), target, Vector3d::UnitY());
  return cam;
}

Cloud render_scene(const Camera& cam, const std::vector<Placed>& objects, const Table& table, const Sensor& sensor) {
  struct View {
    const Shape* shape;
    Isometry3d T_part_camera;
    Matrix3d R_camera_part;
    Vector3d centre;
    double radius;
    std::uint32_t label;
  };
  std::vector<View> views;
  for (std::size_t k = 0; k < objects.size(); ++k)
    for (const Shape& s : objects[k].model->parts) {
      const Isometry3d T_camera_part = cam.T_world_camera.inverse() * objects[k].T_world_object * s.T_world_shape;
      views.push_back({&s, T_camera_part.inverse(), T_camera_part.linear(), T_camera_part.translation(),
                       bounding_radius(s), std::uint32_t(2 + k)});
    }
  const std::size_t w = std::size_t(cam.width), h = std::size_t(cam.height), n = w * h;
  std::vector<double> depth(n, -1.0);
  std::vector<Vector3d> normal(n, Vector3d::Zero());
  std::vector<std::uint32_t> label(n, 0);
  const Vector3d table_o = cam.T_world_camera.translation();
  for (std::size_t v = 0; v < h; ++v)
    for (std::size_t u = 0; u < w; ++u) {
      const std::size_t i = v * w + u;
      const Vector3d ray((double(u) - cam.cx) / cam.fx, (double(v) - cam.cy) / cam.fy, 1.0);
      const Vector3d unit = ray.normalized();
      for (const View& view : views) {
        const double along = view.centre.dot(unit);
        if ((view.centre - along * unit).squaredNorm() > view.radius * view.radius) continue;
        Vector3d nrm;
        const double t = intersect(*view.shape, view.T_part_camera.translation(), view.T_part_camera.linear() * ray, &nrm);
        if (t > 0 && (depth[i] < 0 || t < depth[i])) depth[i] = t, normal[i] = view.R_camera_part * nrm, label[i] = view.label;
      }
      const Vector3d d = cam.T_world_camera.linear() * ray;
      if (std::abs(d.z()) > 1e-12) {
        const double t = -table_o.z() / d.z();
        const Vector3d p = table_o + t * d;
        if (t > 0 && std::abs(p.x()) <= table.size_x_m / 2 && std::abs(p.y()) <= table.size_y_m / 2 &&
            (depth[i] < 0 || t < depth[i]))
          depth[i] = t, normal[i] = cam.T_world_camera.linear().transpose() * Vector3d::UnitZ(), label[i] = 1;
      }
    }

  Cloud cloud;
  cloud.width = std::uint32_t(w), cloud.height = std::uint32_t(h);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.points.assign(n, Vec3(nan, nan, nan));
  cloud.labels.assign(n, 0);
  const double cos_grazing = std::cos(sensor.grazing_max_rad);
  for (std::size_t v = 0; v < h; ++v)
    for (std::size_t u = 0; u < w; ++u) {
      const std::size_t i = v * w + u;
      if (depth[i] < 0) continue;
      double z = depth[i];
      const Vector3d ray((double(u) - cam.cx) / cam.fx, (double(v) - cam.cy) / cam.fy, 1.0);
      if (sensor.enabled) {
        bool edge = false;
        const std::size_t nb[4] = {u > 0 ? i - 1 : i, u + 1 < w ? i + 1 : i, v > 0 ? i - w : i, v + 1 < h ? i + w : i};
        for (std::size_t j : nb) edge = edge || depth[j] < 0 || std::abs(depth[j] - z) > sensor.edge_jump_m;
        if (edge || std::abs(normal[i].dot(ray.normalized())) < cos_grazing) continue;
        z += sensor.noise_m_per_m2 * z * z * gaussian(sensor.seed, i);
        // Disparity (1/z) in steps of q: depth steps of q z^2, as a stereo or structured-light sensor has.
        const double q = sensor.quantization_m_per_m2;
        if (q > 0 && z > 0) z = 1.0 / (std::max(1.0, std::round(1.0 / (z * q))) * q);
      }
      if (z < sensor.min_range_m || z > sensor.max_range_m || z < cam.min_range_m || z > cam.max_range_m) continue;
      cloud.points[i] = (z * ray).cast<float>();
      cloud.labels[i] = label[i];
    }
  return cloud;
}

Cloud crop_to_objects(const Cloud& cloud, Camera& cam, int margin, int table_ring_px) {
  int u0 = cam.width, v0 = cam.height, u1 = -1, v1 = -1;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u)
      if (cloud.labels[std::size_t(v) * std::size_t(cam.width) + std::size_t(u)] >= 2)
        u0 = std::min(u0, u), v0 = std::min(v0, v), u1 = std::max(u1, u), v1 = std::max(v1, v);
  if (u1 < 0) return cloud;
  u0 = std::max(0, u0 - margin), v0 = std::max(0, v0 - margin);
  u1 = std::min(cam.width - 1, u1 + margin), v1 = std::min(cam.height - 1, v1 + margin);
  Cloud out;
  out.width = std::uint32_t(u1 - u0 + 1), out.height = std::uint32_t(v1 - v0 + 1);
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const std::size_t i = std::size_t(v) * std::size_t(cam.width) + std::size_t(u);
      out.points.push_back(cloud.points[i]);
      out.labels.push_back(cloud.labels[i]);
    }
  cam.cx -= u0, cam.cy -= v0;
  cam.width = int(out.width), cam.height = int(out.height);
  if (table_ring_px < 0) return out;
  // Only the table near the objects: every other pixel becomes "no return".
  // The ring widens until the table has at least as many pixels as the objects,
  // so that the table stays the largest plane in view.
  const int W = cam.width, H = cam.height;
  std::vector<int> dist(std::size_t(W) * std::size_t(H), 1 << 20);  // squared pixel distance to an object pixel
  std::size_t object_px = 0;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u)
      if (out.labels[std::size_t(v * W + u)] >= 2) ++object_px;
  const int r_max = std::max(table_ring_px, 60);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      if (out.labels[std::size_t(v * W + u)] < 2) continue;
      for (int dv = -r_max; dv <= r_max; ++dv)
        for (int du = -r_max; du <= r_max; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
          int& d = dist[std::size_t(vv * W + uu)];
          d = std::min(d, du * du + dv * dv);
        }
    }
  int r = table_ring_px;
  for (; r < r_max; r += 2) {
    std::size_t table_px = 0;
    for (std::size_t i = 0; i < out.points.size(); ++i) table_px += out.labels[i] == 1 && dist[i] <= r * r;
    if (double(table_px) >= 1.0 * double(object_px)) break;
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < out.points.size(); ++i)
    if (out.labels[i] == 1 && dist[i] > r * r) out.points[i] = Vec3(nan, nan, nan), out.labels[i] = 0;
  return out;
}

std::vector<Vector3d> surface_samples(const ObjectModel& o, double spacing) {
  Vector3d lo = Vector3d::Constant(1e9), hi = Vector3d::Constant(-1e9);
  for (const Shape& s : o.parts) {
    const double r = bounding_radius(s);
    lo = lo.cwiseMin(s.T_world_shape.translation() - Vector3d::Constant(r));
    hi = hi.cwiseMax(s.T_world_shape.translation() + Vector3d::Constant(r));
  }
  std::vector<Vector3d> out;
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0}) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      Vector3d dir = Vector3d::Zero();
      dir[axis] = -sign;
      for (double u = lo[a]; u <= hi[a]; u += spacing)
        for (double v = lo[b]; v <= hi[b]; v += spacing) {
          Vector3d origin;
          origin[axis] = sign > 0 ? hi[axis] + 0.01 : lo[axis] - 0.01;
          origin[a] = u, origin[b] = v;
          double best = -1;
          for (const Shape& s : o.parts) {
            const Isometry3d T = s.T_world_shape.inverse();
            const double t = intersect(s, T * origin, T.linear() * dir);
            if (t > 0 && (best < 0 || t < best)) best = t;
          }
          if (best > 0) out.push_back(origin + best * dir);
        }
    }
  return out;
}

namespace {

double distance_to(const Placed& o, const Vector3d& p_world) {
  const Vector3d p = o.T_world_object.inverse() * p_world;
  double best = std::numeric_limits<double>::infinity();
  for (const Shape& s : o.model->parts) best = std::min(best, surface_distance(s, s.T_world_shape.inverse() * p));
  return best;
}

// The objects' bounding spheres (world): a cheap bound before the samples.
double bound_radius(const ObjectModel& m) {
  return 0.5 * m.size_m.norm();
}

}  // namespace

double object_gap(const Placed& a, const std::vector<Vector3d>& as, const Placed& b, const std::vector<Vector3d>& bs) {
  // A sample farther from the other object's bounding sphere (its samples' reach, 5 mm more) than the gap
  // so far, and outside it, cannot be nearer: skipped, the same minimum.
  auto reach = [](const std::vector<Vector3d>& samples) {
    double r = 0;
    for (const Vector3d& p : samples) r = std::max(r, p.norm());
    return r + 0.005;
  };
  double gap = std::numeric_limits<double>::infinity();
  auto scan = [&](const Placed& from, const std::vector<Vector3d>& samples, const Placed& to, double to_reach) {
    const Vector3d centre = to.T_world_object.translation();
    for (const Vector3d& p : samples) {
      const Vector3d w = from.T_world_object * p;
      const double bound = (w - centre).norm() - to_reach;
      if (bound > 0 && bound > gap) continue;
      gap = std::min(gap, distance_to(to, w));
    }
  };
  scan(a, as, b, reach(bs));
  scan(b, bs, a, reach(as));
  return gap;
}

namespace {

// Objects scattered on the table (clutter_scene, pile_scene): count in [lo, hi], the first n_flat of
// them (in [flat_lo, flat_hi], none without flats) drawn from `flats`, the others from the catalogue.
std::vector<Placed> scatter(const std::vector<ObjectModel>& cat, const std::vector<ObjectModel>& flats,
                            Uniform uniform, int lo, int hi, int flat_lo, int flat_hi, double touching,
                            const Eigen::Vector2d& half) {
  const int count = lo + int(uniform() * double(hi - lo + 1));
  const int n_flat = flats.empty() ? 0 : flat_lo + int(uniform() * double(flat_hi - flat_lo + 1));
  std::vector<Placed> placed;
  std::vector<std::vector<Vector3d>> samples;
  // The gap to every placed object: those whose bounding spheres are far are skipped.
  auto nearest_gap = [&](const Placed& p, const std::vector<Vector3d>& ps, std::size_t skip) {
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < placed.size(); ++k) {
      if (k == skip) continue;
      const double centres = (p.T_world_object.translation() - placed[k].T_world_object.translation()).head<2>().norm();
      if (centres > bound_radius(*p.model) + bound_radius(*placed[k].model) + 0.02) continue;
      gap = std::min(gap, object_gap(p, ps, placed[k], samples[k]));
    }
    return gap;
  };
  for (int n = 0; n < count; ++n) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const std::vector<ObjectModel>& from = n < n_flat ? flats : cat;
      const ObjectModel& m = from[std::size_t(uniform() * double(from.size())) % from.size()];
      const std::vector<Pose> poses = resting_poses(m);
      const Pose& pose = poses[std::size_t(uniform() * double(poses.size())) % poses.size()];
      const Matrix3d R = Rz(2 * kPi * uniform()) * pose.T_world_object.linear();
      const std::vector<Vector3d> ps = surface_samples(m);
      Placed p{&m, rest(m, R), pose.name};
      const bool touch = !placed.empty() && uniform() < touching;
      if (touch) {
        // Beside a placed object, in a random direction, moved until the gap is 2-6 mm.
        const std::size_t k = std::size_t(uniform() * double(placed.size())) % placed.size();
        const double angle = 2 * kPi * uniform(), want = 0.002 + 0.004 * uniform();
        const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
        const Eigen::Vector2d from = placed[k].T_world_object.translation().head<2>();
        auto at = [&](double distance) {
          Placed q = p;
          q.T_world_object = rest(m, R, from.x() + distance * dir.x(), from.y() + distance * dir.y());
          return q;
        };
        double near = 0, far = bound_radius(m) + bound_radius(*placed[k].model) + 0.01;
        for (int it = 0; it < 24; ++it) {  // the gap grows with the distance along the direction
          const double mid = 0.5 * (near + far);
          (object_gap(at(mid), ps, placed[k], samples[k]) < want ? near : far) = mid;
        }
        p = at(far);
        const double gap = object_gap(p, ps, placed[k], samples[k]);
        if (gap < 0.0015 || gap > 0.0065 || nearest_gap(p, ps, k) < 0.0015) continue;
      } else {
        p.T_world_object = rest(m, R, (2 * uniform() - 1) * half.x(), (2 * uniform() - 1) * half.y());
        if (nearest_gap(p, ps, placed.size()) < 0.015) continue;
      }
      const Vector3d c = p.T_world_object.translation();
      if (std::abs(c.x()) > half.x() + 0.03 || std::abs(c.y()) > half.y() + 0.03) continue;
      placed.push_back(p);
      samples.push_back(ps);
      break;
    }
  }
  return placed;
}

}  // namespace

std::vector<Placed> clutter_scene(const std::vector<ObjectModel>& cat, std::uint64_t seed, double touching,
                                  const Eigen::Vector2d& half) {
  return scatter(cat, {}, Uniform(seed, 7), 3, 6, 0, 0, touching, half);
}

std::vector<ObjectModel> flat_things() {
  using K = ShapeKind;
  return {single("lid", "cylinder", K::cylinder, 100, 8, 100, 1), single("notebook", "box", K::box, 150, 12, 110, 1),
          single("tray", "box", K::box, 120, 15, 90, 1), single("card_box", "box", K::box, 90, 10, 60, 1)};
}

std::vector<Placed> pile_scene(const std::vector<ObjectModel>& cat, const std::vector<ObjectModel>& flats,
                               std::uint64_t seed, const Eigen::Vector2d& half) {
  return scatter(cat, flats, Uniform(seed, 13), 10, 20, 2, 4, 0.8, half);
}

namespace {

// The xy box and the height of an object's flat top, placed: the samples within 3 mm of its highest.
struct Top {
  Eigen::Vector2d lo, hi;
  double z = 0;
};
Top top_of(const Placed& p, const std::vector<Vector3d>& samples) {
  Top t;
  t.z = -std::numeric_limits<double>::infinity();
  for (const Vector3d& s : samples) t.z = std::max(t.z, (p.T_world_object * s).z());
  t.lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  t.hi = -t.lo;
  for (const Vector3d& s : samples) {
    const Vector3d w = p.T_world_object * s;
    if (w.z() < t.z - 0.003) continue;
    t.lo = t.lo.cwiseMin(w.head<2>()), t.hi = t.hi.cwiseMax(w.head<2>());
  }
  return t;
}

// Flat-topped in this pose: every box pose; cylinders and the YCB cans and boxes standing.
bool stackable(const ObjectModel& m, const std::string& pose) {
  if (m.category == "box") return true;
  const bool standing = pose == "standing" || pose == "standing_yaw90" || pose == "upside_down";
  if (m.category == "cylinder") return standing;
  return m.category == "mesh" && standing &&
         (m.name.find("can") != std::string::npos || m.name.find("box") != std::string::npos);
}

}  // namespace

std::vector<Placed> stack_scene(const std::vector<ObjectModel>& cat, std::uint64_t seed, const Eigen::Vector2d& half) {
  Uniform uniform(seed, 11);
  std::vector<Placed> placed;
  Footprints footprints(half);  // each stack's or single's
  auto pick = [&](bool flat_top, const ObjectModel*& m, Matrix3d& R, std::string& pose) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      m = &cat[std::size_t(uniform() * double(cat.size())) % cat.size()];
      const std::vector<Pose> poses = resting_poses(*m);
      const Pose& p = poses[std::size_t(uniform() * double(poses.size())) % poses.size()];
      if (flat_top && !stackable(*m, p.name)) continue;
      R = Rz(2 * kPi * uniform()) * p.T_world_object.linear();
      pose = p.name;
      return true;
    }
    return false;
  };
  const int stacks = 1 + int(uniform() * 2), singles = int(uniform() * 3);
  for (int k = 0; k < stacks + singles; ++k) {
    const bool stack = k < stacks;
    for (int attempt = 0; attempt < 100; ++attempt) {
      const ObjectModel* m = nullptr;
      Matrix3d R;
      std::string pose;
      if (!pick(stack, m, R, pose)) break;
      const Eigen::Vector2d c((2 * uniform() - 1) * half.x(), (2 * uniform() - 1) * half.y());
      if (!footprints.free_at(c, bound_radius(*m))) continue;
      std::vector<Placed> column = {{m, rest(*m, R, c.x(), c.y()), pose}};
      double radius = bound_radius(*m);
      const int height = stack ? 2 + int(uniform() * 3) : 1;
      while (int(column.size()) < height) {
        const Top top = top_of(column.back(), surface_samples(*column.back().model));
        bool on = false;
        for (int tries = 0; tries < 60 && !on; ++tries) {
          const ObjectModel* u = nullptr;
          Matrix3d Ru;
          std::string pose_u;
          const bool last = int(column.size()) + 1 == height;
          if (!pick(!last, u, Ru, pose_u)) break;
          const Eigen::Vector2d mid = 0.5 * (top.lo + top.hi);
          Placed q{u, rest(*u, Ru, mid.x(), mid.y()), pose_u};
          // Its footprint within the top below, 2 cm over at most; the stack within 0.35 m.
          const std::vector<Vector3d> us = surface_samples(*u);
          Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = -lo;
          double up = 0;
          for (const Vector3d& s : us) {
            const Vector3d w = q.T_world_object * s;
            lo = lo.cwiseMin(w.head<2>()), hi = hi.cwiseMax(w.head<2>()), up = std::max(up, w.z());
          }
          if ((top.lo - lo).maxCoeff() > 0.02 || (hi - top.hi).maxCoeff() > 0.02) continue;
          if (top.z + 0.0005 + up > 0.35) continue;
          q.T_world_object.translation().z() += top.z + 0.0005;
          column.push_back(q);
          radius = std::max(radius, bound_radius(*u));
          on = true;
        }
        if (!on) break;
      }
      if (stack && column.size() < 2) continue;
      if (!footprints.free_at(c, radius)) continue;
      footprints.take(c, radius);
      placed.insert(placed.end(), column.begin(), column.end());
      break;
    }
  }
  return placed;
}

std::vector<Placed> pair_scene(const std::vector<ObjectModel>& cat, std::uint64_t seed, const Eigen::Vector2d& half) {
  Uniform uniform(seed, 17);
  std::vector<const ObjectModel*> boxes;
  for (const ObjectModel& m : cat)
    if (m.category == "box") boxes.push_back(&m);
  std::vector<Placed> placed;
  Footprints footprints(half);  // each pair's or single's
  const int pairs = 1 + int(uniform() * 3), singles = int(uniform() * 2);
  for (int k = 0; k < pairs + singles; ++k) {
    const bool pair = k < pairs;
    for (int attempt = 0; attempt < 100; ++attempt) {
      const ObjectModel& a = *boxes[std::size_t(uniform() * double(boxes.size())) % boxes.size()];
      const bool twin = uniform() < 0.4;  // the same box twice: their faces flush and level
      const ObjectModel& b = twin ? a : *boxes[std::size_t(uniform() * double(boxes.size())) % boxes.size()];
      const std::vector<Pose> poses = resting_poses(a);
      const Pose& pose = poses[std::size_t(uniform() * double(poses.size())) % poses.size()];
      const Matrix3d R = Rz(2 * kPi * uniform()) * pose.T_world_object.linear();
      // The face they share: one of the object axes that lie level in this pose.
      std::vector<int> level;
      for (int e = 0; e < 3; ++e)
        if (std::abs(R.col(e).z()) < 0.1) level.push_back(e);
      const int e = level[std::size_t(uniform() * double(level.size())) % level.size()];
      const double gap = 0.0005 + 0.0005 * uniform();
      const Eigen::Vector2d c((2 * uniform() - 1) * half.x(), (2 * uniform() - 1) * half.y());
      if (!pair) {
        if (!footprints.free_at(c, bound_radius(a))) continue;
        footprints.take(c, bound_radius(a));
        placed.push_back({&a, rest(a, R, c.x(), c.y()), pose.name, "alone"});
        break;
      }
      const Eigen::Vector2d step = R.col(e).head<2>().normalized() * (0.5 * (a.size_m[e] + b.size_m[e]) + gap);
      const double radius = 0.5 * step.norm() + std::max(bound_radius(a), bound_radius(b));
      if (!footprints.free_at(c, radius)) continue;
      footprints.take(c, radius);
      const Eigen::Vector2d ca = c - 0.5 * step, cb = c + 0.5 * step;
      const char* group = &a == &b ? "twin" : "different";  // the same box twice, drawn so or by chance
      placed.push_back({&a, rest(a, R, ca.x(), ca.y()), pose.name, group});
      placed.push_back({&b, rest(b, R, cb.x(), cb.y()), pose.name, group});
      break;
    }
  }
  return placed;
}

Vector3d centre_of_mass(const ObjectModel& o) {
  if (o.parts.size() == 1 && o.parts[0].kind == ShapeKind::mesh) return o.parts[0].mesh->volume_centroid();
  // The union of the parts, sampled on a grid over the bounding box.
  const int n = 48;
  const Vector3d lo = -o.size_m / 2, step = o.size_m / n;
  Vector3d sum = Vector3d::Zero();
  std::size_t inside = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vector3d p = lo + Vector3d((i + 0.5) * step.x(), (j + 0.5) * step.y(), (k + 0.5) * step.z());
        for (const Shape& s : o.parts)
          if (surface_distance(s, s.T_world_shape.inverse() * p) < 0) {
            sum += p, ++inside;
            break;
          }
      }
  return inside ? Vector3d(sum / double(inside)) : Vector3d::Zero();
}

nlohmann::json truth_json(const Camera& cam, const std::vector<Placed>& objects, const Table& table,
                          const Sensor& sensor, const std::string& mesh_dir) {
  using nlohmann::json;
  const Isometry3d T_camera_world = cam.T_world_camera.inverse();
  const Vector3d n = T_camera_world.linear() * Vector3d::UnitZ();
  const double d = -n.dot(T_camera_world.translation());
  json objs = json::array();
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const ObjectModel& m = *objects[k].model;
    json parts = json::array();
    for (const Shape& s : m.parts) {
      json p = {{"kind", kind_name(s.kind)}, {"size_m", vec(s.size_m)}, {"T_object_part", rows(s.T_world_shape)}};
      if (s.kind == ShapeKind::mesh) {
        p["mesh"] = m.mesh_file;  // its vertices minus their bounding-box centre
        p["mesh_dir"] = mesh_dir;
      }
      parts.push_back(p);
    }
    const Isometry3d T_camera_object = T_camera_world * objects[k].T_world_object;
    objs.push_back({{"label", 2 + k},
                    {"name", m.name},
                    {"category", m.category},
                    {"pose", objects[k].pose},
                    {"size_m", vec(m.size_m)},
                    {"T_camera_object", rows(T_camera_object)},
                    {"centre_of_mass", vec(T_camera_object * centre_of_mass(m))},
                    {"parts", parts}});
    if (!objects[k].group.empty()) objs.back()["group"] = objects[k].group;
  }
  return {{"schema", "geograsp-truth/1"},
          {"camera",
           {{"width", cam.width},
            {"height", cam.height},
            {"fx", cam.fx},
            {"fy", cam.fy},
            {"cx", cam.cx},
            {"cy", cam.cy},
            {"T_world_camera", rows(cam.T_world_camera)}}},
          {"sensor",
           {{"enabled", sensor.enabled},
            {"noise_m_per_m2", sensor.noise_m_per_m2},
            {"quantization_m_per_m2", sensor.quantization_m_per_m2},
            {"grazing_max_rad", sensor.grazing_max_rad},
            {"edge_jump_m", sensor.edge_jump_m},
            {"range_m", {sensor.min_range_m, sensor.max_range_m}},
            {"seed", sensor.seed}}},
          {"table", {{"size_m", {table.size_x_m, table.size_y_m}}, {"plane", {n.x(), n.y(), n.z(), d}}}},
          {"objects", objs}};
}

}  // namespace geograsp::synth
