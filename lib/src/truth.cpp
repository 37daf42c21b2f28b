// Ground-truth scoring. The criteria (README, "Bundled object set"):
// antipodal within the friction cone, the hand opens around the object along
// the contact line, the line passes near the centre of mass, no contact on the
// face resting on the table. "success" = all four.
#include "geograsp/truth.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "geograsp/errors.hpp"
#include "geograsp/json.hpp"
#include "geograsp/synth/raycast.hpp"

namespace geograsp {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;
using nlohmann::json;

Isometry3d pose(const json& rows, const std::string& where) {
  if (!rows.is_array() || rows.size() != 4) throw InputError(where, "a transform must be 4 rows of 4 numbers");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    if (!rows[r].is_array() || rows[r].size() != 4) throw InputError(where, "a transform must be 4 rows of 4 numbers");
    for (int c = 0; c < 4; ++c) {
      if (!rows[r][c].is_number()) throw InputError(where, "a transform holds a non-number");
      m(r, c) = rows[r][c].get<double>();
    }
  }
  Isometry3d T;
  T.matrix() = m;
  return T;
}

Vector3d vec3(const json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw InputError(where, "expected [x, y, z]");
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

struct TrueObject {
  std::uint32_t label = 0;
  std::string name, category;
  Isometry3d T_camera_object = Isometry3d::Identity();
  Vector3d com = Vector3d::Zero();
  std::vector<synth::Shape> parts;  // T_world_shape = T_object_part
};

struct Truth {
  Vector3d table_normal = Vector3d(0, -1, 0);
  double table_offset = 0;
  std::vector<TrueObject> objects;
};

Truth read_truth(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the truth file");
  const json doc = json::parse(in, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || doc.value("schema", "") != "geograsp-truth/1")
    throw InputError(path, "not a geograsp-truth/1 document");
  Truth t;
  try {
    const json& plane = doc.at("table").at("plane");
    t.table_normal = Vector3d(plane.at(0).get<double>(), plane.at(1).get<double>(), plane.at(2).get<double>());
    t.table_offset = plane.at(3).get<double>();
    std::map<std::string, std::shared_ptr<const synth::Mesh>> meshes;
    for (const json& o : doc.at("objects")) {
      TrueObject obj;
      obj.label = o.at("label").get<std::uint32_t>();
      obj.name = o.at("name").get<std::string>();
      obj.category = o.at("category").get<std::string>();
      obj.T_camera_object = pose(o.at("T_camera_object"), path);
      obj.com = vec3(o.at("centre_of_mass"), path);
      for (const json& p : o.at("parts")) {
        synth::Shape s;
        const std::string kind = p.at("kind").get<std::string>();
        s.size_m = vec3(p.at("size_m"), path);
        s.T_world_shape = pose(p.at("T_object_part"), path);
        if (kind == "box") s.kind = synth::ShapeKind::box;
        else if (kind == "cylinder") s.kind = synth::ShapeKind::cylinder;
        else if (kind == "ellipsoid") s.kind = synth::ShapeKind::ellipsoid;
        else if (kind == "mesh") {
          s.kind = synth::ShapeKind::mesh;
          const std::string file =
              (fs::path(path).parent_path() / p.value("mesh_dir", std::string(".")) / p.at("mesh").get<std::string>())
                  .string();
          auto& m = meshes[file];
          if (!m) {
            auto mesh = std::make_shared<synth::Mesh>(synth::Mesh::read_obj(file));
            const Vector3d centre = 0.5 * (mesh->min + mesh->max);  // as the generator centres it
            for (Vector3d& v : mesh->vertices) v -= centre;
            mesh->build();
            m = mesh;
          }
          s.mesh = m;
        } else {
          throw InputError(path, "unknown part kind '" + kind + "'");
        }
        obj.parts.push_back(s);
      }
      t.objects.push_back(std::move(obj));
    }
  } catch (const json::exception& e) {
    throw InputError(path, std::string("malformed truth: ") + e.what());
  }
  return t;
}

// Distance of a camera-frame point to the true surface, and the outward normal there.
double surface(const TrueObject& o, const Vector3d& p_camera, Vector3d& normal) {
  const Vector3d p = o.T_camera_object.inverse() * p_camera;
  double best = std::numeric_limits<double>::infinity();
  for (const synth::Shape& s : o.parts) {
    Vector3d n;
    const double d = std::abs(synth::surface_distance(s, s.T_world_shape.inverse() * p, &n));
    if (d < best) best = d, normal = o.T_camera_object.linear() * s.T_world_shape.linear() * n;
  }
  return best;
}

// Length of the object along the line through m with direction w (entry to exit).
double extent_along(const TrueObject& o, const Vector3d& m, const Vector3d& w) {
  const double far = 2.0;
  auto first_hit = [&](const Vector3d& origin, const Vector3d& dir) {
    double best = -1;
    const Isometry3d T_object_camera = o.T_camera_object.inverse();
    for (const synth::Shape& s : o.parts) {
      const Isometry3d T = s.T_world_shape.inverse() * T_object_camera;
      const double t = synth::intersect(s, T * origin, T.linear() * dir);
      if (t > 0 && (best < 0 || t < best)) best = t;
    }
    return best;
  };
  const double a = first_hit(m - far * w, w), b = first_hit(m + far * w, -w);
  return a > 0 && b > 0 ? std::max(0.0, 2 * far - a - b) : 0.0;
}

}  // namespace

std::string truth_path_for(const std::string& cloud_path) {
  fs::path p(cloud_path);
  return (p.parent_path() / (p.stem().string() + ".truth.json")).string();
}

json score_against_truth(const std::string& path, const Cloud& cloud, const SceneResult& r, const Settings& s) {
  const Truth truth = read_truth(path);
  if (cloud.labels.size() != cloud.size()) throw InputError(path, "the cloud has no label field to match objects by");
  std::map<std::uint32_t, std::size_t> label_points;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (is_finite(cloud.points[i])) ++label_points[cloud.labels[i]];
  auto truth_index = [&](std::uint32_t label) -> int {
    for (std::size_t k = 0; k < truth.objects.size(); ++k)
      if (truth.objects[k].label == label) return int(k);
    return -1;
  };

  std::vector<double> best_iou(truth.objects.size(), 0.0);
  std::vector<int> best_found(truth.objects.size(), -1);
  json per_object = json::array();
  const double cone = std::atan(s.truth.mu);
  for (const ObjectResult& o : r.objects) {
    std::map<std::uint32_t, std::size_t> overlap;
    for (std::uint32_t i : o.indices) ++overlap[cloud.labels[i]];
    std::uint32_t label = 0;
    std::size_t inter = 0;
    for (const auto& [l, c] : overlap)
      if (l >= 2 && c > inter) label = l, inter = c;
    const int k = truth_index(label);
    json j = {{"object", o.id}, {"truth_label", k >= 0 ? json(label) : json(nullptr)}};
    if (k < 0) {
      j["iou"] = 0.0;
      per_object.push_back(j);
      continue;
    }
    const TrueObject& t = truth.objects[std::size_t(k)];
    const double iou = double(inter) / double(o.indices.size() + label_points[label] - inter);
    j["name"] = t.name;
    j["iou"] = json_number(iou);
    if (iou > best_iou[std::size_t(k)]) best_iou[std::size_t(k)] = iou, best_found[std::size_t(k)] = o.id;
    if (o.grasps.empty()) {
      j["grasp"] = nullptr;
      per_object.push_back(j);
      continue;
    }
    const Grasp& g = o.grasps.front();
    const Vector3d q1 = g.contacts[0].cast<double>(), q2 = g.contacts[1].cast<double>();
    Vector3d n1, n2;
    const double d1 = surface(t, q1, n1), d2 = surface(t, q2, n2);
    const Vector3d w = (q2 - q1).norm() > 1e-12 ? Vector3d((q2 - q1).normalized()) : Vector3d::UnitX();
    const double a1 = std::acos(std::clamp(-n1.dot(w), -1.0, 1.0)), a2 = std::acos(std::clamp(n2.dot(w), -1.0, 1.0));
    const double extent = extent_along(t, 0.5 * (q1 + q2), w);
    const double com_distance = ((t.com - q1) - (t.com - q1).dot(w) * w).norm();
    const double h1 = truth.table_normal.dot(q1) + truth.table_offset;
    const double h2 = truth.table_normal.dot(q2) + truth.table_offset;
    const bool antipodal = a1 <= cone && a2 <= cone;
    const bool width = g.width_m <= s.grasp.max_amplitude_m && extent <= s.grasp.max_amplitude_m;
    const bool centred = com_distance <= s.truth.com_max_distance_m;
    const bool off_table = h1 >= s.truth.table_clearance_m && h2 >= s.truth.table_clearance_m;
    const bool ok = antipodal && width && centred && off_table;
    j["grasp"] = {{"contact_distance_m", {json_number(d1), json_number(d2)}},
                  {"true_normals", {json_point(n1), json_point(n2)}},
                  {"normal_angles_rad", {json_number(a1), json_number(a2)}},
                  {"true_extent_m", json_number(extent)},
                  {"com_distance_m", json_number(com_distance)},
                  {"contact_heights_m", {json_number(h1), json_number(h2)}},
                  {"criteria",
                   {{"antipodal", antipodal}, {"width", width}, {"centre_of_mass", centred}, {"off_table", off_table}}},
                  {"success", ok}};
    per_object.push_back(j);
  }
  // A true object's verdict is that of its best-overlapping segment's grasp.
  json objects = json::array();
  std::size_t recalled = 0, succeeded = 0;
  for (std::size_t k = 0; k < truth.objects.size(); ++k) {
    const TrueObject& t = truth.objects[k];
    bool ok = false;
    for (const json& p : per_object)
      if (p["object"] == best_found[k] && p.contains("grasp") && p["grasp"].is_object())
        ok = p["grasp"]["success"].get<bool>();
    const bool rec = best_iou[k] >= s.truth.min_iou;
    recalled += rec;
    succeeded += ok;
    objects.push_back({{"label", t.label},
                       {"name", t.name},
                       {"category", t.category},
                       {"matched_object", best_found[k] >= 0 ? json(best_found[k]) : json(nullptr)},
                       {"iou", json_number(best_iou[k])},
                       {"recalled", rec},
                       {"success", ok}});
  }
  const double n = double(std::max<std::size_t>(1, truth.objects.size()));
  return {{"file", fs::path(path).filename().string()},
          {"objects", objects},
          {"per_object", per_object},
          {"recall", json_number(double(recalled) / n)},
          {"success_rate", json_number(double(succeeded) / n)}};
}

}  // namespace geograsp
