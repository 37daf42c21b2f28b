// Ground-truth scoring by closing the hand on the true shape (README, "Bundled
// object set"), the way graspnetAPI and Dex-Net evaluate grasps: the fingertips
// close along the grasp's contact line until they touch the true surface; the
// touch points and the true normals there decide. Success: both fingers touch
// before they meet, the object fits the opening, force closure at truth.mu
// (Nguyen 1988: the line between the touch points within both friction cones),
// fingertips and palm clear of the table, and the line near the centre of mass.
#include "eval/truth.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "geograsp/errors.hpp"
#include "geograsp/json.hpp"
#include "robot/hand_model.hpp"
#include "shapes/raycast.hpp"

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

struct Truth {
  TruePlane table;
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
    t.table.normal = Vector3d(plane.at(0).get<double>(), plane.at(1).get<double>(), plane.at(2).get<double>());
    t.table.offset = plane.at(3).get<double>();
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

// Distance of a camera-frame point to the true surface (negative inside a
// primitive part), and the outward normal of the nearest surface (camera frame).
double object_distance(const TrueObject& o, const Vector3d& p_camera, Vector3d* normal) {
  const Vector3d p = o.T_camera_object.inverse() * p_camera;
  double best = std::numeric_limits<double>::infinity();
  for (const synth::Shape& s : o.parts) {
    Vector3d n;
    const double d = synth::surface_distance(s, s.T_world_shape.inverse() * p, &n);
    if (d < best) {
      best = d;
      if (normal) *normal = o.T_camera_object.linear() * s.T_world_shape.linear() * n;
    }
  }
  return best;
}

// Points of a fingertip relative to its centre: the centre of a sphere, or a
// 5 x 5 grid on a square pad facing the line.
std::vector<Vector3d> tip_samples(const ClosingHand& hand, const Vector3d& w) {
  if (hand.tip_radius_m > 0) return {Vector3d::Zero()};
  const Vector3d a = w.unitOrthogonal(), b = w.cross(a);
  std::vector<Vector3d> out;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j) out.push_back(hand.pad_width_m / 4 * (i * a + j * b));
  return out;
}

struct Touch {
  bool touched = false, inside_at_start = false;
  Vector3d centre = Vector3d::Zero(), point = Vector3d::Zero(), normal = Vector3d::Zero();
};

// Moves a fingertip from `start` towards `stop` until it touches the object
// (sphere tracing on the distance; a sphere touches at distance tip_radius_m, a
// pad when one of its points is within 0.2 mm).
Touch close_finger(const TrueObject& o, const ClosingHand& hand, const std::vector<Vector3d>& samples,
                   const Vector3d& start, const Vector3d& stop) {
  constexpr double kContact = 2e-4;
  const double reach = hand.tip_radius_m + kContact;
  const double length = (stop - start).norm();
  const Vector3d dir = length > 0 ? Vector3d((stop - start) / length) : Vector3d::UnitX();
  Touch t;
  double travelled = 0;
  for (int step = 0; step < 4000; ++step) {
    const Vector3d c = start + travelled * dir;
    double nearest = std::numeric_limits<double>::infinity();
    Vector3d n = Vector3d::Zero(), nearest_point = c;
    for (const Vector3d& s : samples) {
      Vector3d ns = Vector3d::Zero();
      const double d = object_distance(o, c + s, &ns);
      if (d < nearest) nearest = d, n = ns, nearest_point = c + s;
    }
    if (nearest <= reach) {
      t.touched = true;
      t.inside_at_start = step == 0;
      t.centre = c;
      t.normal = n.normalized();
      t.point = nearest_point - std::max(nearest, 0.0) * t.normal;  // the surface point under the tip
      return t;
    }
    // Half the clearance: the cylinder and ellipsoid distances are close, not exact.
    travelled += std::max(0.5 * (nearest - hand.tip_radius_m), 1e-4);
    if (travelled >= length) return t;
  }
  return t;
}

}  // namespace

bool Closing::holds(double mu) const {
  return touched[0] && touched[1] && fits && clear_of_table && centred && force_closure(mu);
}

ClosingHand ClosingHand::from(const Settings& s) {
  ClosingHand h;
  h.tip_radius_m = s.hand.tip_radius_m;
  h.pad_width_m = s.grasp.fingertip_width_m;
  h.max_opening_m = s.grasp.max_amplitude_m;
  h.palm_centre_m = Vector3d(s.hand.palm_box_centre_m[0], s.hand.palm_box_centre_m[1], s.hand.palm_box_centre_m[2]);
  h.palm_size_m = Vector3d(s.hand.palm_box_size_m[0], s.hand.palm_box_size_m[1], s.hand.palm_box_size_m[2]);
  return h;
}

namespace {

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

Closing close_hand(const TrueObject& o, const TruePlane& table, const std::array<Vector3d, 2>& contacts,
                   const std::optional<Isometry3d>& T_camera_palm, const ClosingHand& hand,
                   double com_max_distance_m, double table_clearance_m) {
  Closing c;
  const Vector3d m = 0.5 * (contacts[0] + contacts[1]);
  const Vector3d w = (contacts[1] - contacts[0]).norm() > 1e-12 ? Vector3d((contacts[1] - contacts[0]).normalized())
                                                                 : Vector3d::UnitX();
  const double half = 0.5 * hand.max_opening_m + hand.tip_radius_m;
  const std::vector<Vector3d> samples = tip_samples(hand, w);
  const std::array<Vector3d, 2> start = {m - half * w, m + half * w};
  const std::array<Touch, 2> t = {close_finger(o, hand, samples, start[0], m),
                                  close_finger(o, hand, samples, start[1], m)};
  c.true_extent_m = extent_along(o, m, w);
  c.fits = !t[0].inside_at_start && !t[1].inside_at_start && c.true_extent_m <= hand.max_opening_m;
  double lowest = std::numeric_limits<double>::infinity();
  for (int f = 0; f < 2; ++f) {
    c.touched[f] = t[f].touched;
    c.touch[f] = t[f].point;
    c.normal[f] = t[f].normal;
    const Vector3d end = t[f].touched ? t[f].centre : m;
    for (const Vector3d& s : samples)
      for (const Vector3d& p : {start[f], end})
        lowest = std::min(lowest, table.height(p + s) - hand.tip_radius_m);
  }
  c.lowest_tip_m = lowest;
  if (T_camera_palm) {
    double palm = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 8; ++k) {
      const Vector3d corner(k & 1 ? 0.5 : -0.5, k & 2 ? 0.5 : -0.5, k & 4 ? 0.5 : -0.5);
      palm = std::min(palm, table.height(*T_camera_palm * (hand.palm_centre_m + hand.palm_size_m.cwiseProduct(corner))));
    }
    c.lowest_palm_m = palm;
  }
  c.clear_of_table = c.lowest_tip_m >= table_clearance_m && (!c.lowest_palm_m || *c.lowest_palm_m >= table_clearance_m);
  if (!(c.touched[0] && c.touched[1])) return c;
  const Vector3d line = c.touch[1] - c.touch[0];
  if (line.norm() < 1e-6) return c;  // the fingers met on an edge: no grasp across
  const Vector3d u = line.normalized();
  // Finger 1 pushes along +u, finger 2 along -u; each against its inward normal -n.
  c.angle_rad = {std::acos(std::clamp(-c.normal[0].dot(u), -1.0, 1.0)),
                 std::acos(std::clamp(c.normal[1].dot(u), -1.0, 1.0))};
  const double worst = std::max(c.angle_rad[0], c.angle_rad[1]);
  for (double mu : kMuGrid)
    if (worst <= std::atan(mu) + 1e-12) {
      c.min_mu = mu;
      break;
    }
  const Vector3d r = o.com - c.touch[0];
  c.com_distance_m = (r - r.dot(u) * u).norm();
  c.centred = c.com_distance_m <= com_max_distance_m;
  return c;
}

namespace {

// Whether a capsule comes within its radius of the object: points along its
// segment at most 1 mm apart, those far from the object (by the distance at the
// segment's middle, a bound since a distance changes no faster than the point
// moves) skipped at once.
bool capsule_meets(const TrueObject& o, const Capsule& c) {
  const double half = 0.5 * (c.b - c.a).norm();
  if (object_distance(o, 0.5 * (c.a + c.b), nullptr) > half + c.radius_m + 1e-3) return false;
  const int steps = std::max(1, int(std::ceil(2 * half / 1e-3)));
  for (int k = 0; k <= steps; ++k)
    if (object_distance(o, c.a + (c.b - c.a) * (double(k) / steps), nullptr) < c.radius_m) return true;
  return false;
}

// Whether the object's surface (or, for primitives, its inside) reaches into
// the box: halved until the halves are 1 mm, each skipped when the distance at
// its centre exceeds its half-diagonal.
bool box_meets(const TrueObject& o, const Isometry3d& T_camera_box, const Vector3d& half) {
  const double d = object_distance(o, T_camera_box.translation(), nullptr);
  if (d > half.norm()) return false;
  if (d < 0 || half.maxCoeff() <= 1e-3) return d < 0.5 * half.norm();
  int axis = 0;
  half.maxCoeff(&axis);
  Vector3d h = half;
  h[axis] *= 0.5;
  for (double side : {-1.0, 1.0}) {
    Vector3d shift = Vector3d::Zero();
    shift[axis] = side * h[axis];
    if (box_meets(o, T_camera_box * Eigen::Translation3d(shift), h)) return true;
  }
  return false;
}

}  // namespace

SceneCollision scene_collision(const std::vector<TrueObject>& objects, std::size_t target, const TruePlane& table,
                               const HandPose& pose, const HandSettings& hand, double table_clearance_m) {
  auto object_hit = [&](const char* part, std::size_t k) {
    SceneCollision c{true, part, k == target ? "target" : "object", objects[k].label, objects[k].name};
    return c;
  };
  auto table_hit = [&](const char* part) { return SceneCollision{true, part, "table", 0, ""}; };
  // The solid at the pre-shape, moved by `move`: palm, links, tips; the
  // fingers against the target too.
  auto solid_hit = [&](const HandSolid& h, const Isometry3d& move, const char* palm_part,
                       const char* finger_part) -> SceneCollision {
    const Isometry3d box = move * h.palm.T_camera_box;
    for (const Vector3d& corner : corners(SolidBox{box, h.palm.half_m}))
      if (table.height(corner) < table_clearance_m) return table_hit(palm_part);
    for (std::size_t k = 0; k < objects.size(); ++k)
      if (box_meets(objects[k], box, h.palm.half_m)) return object_hit(palm_part, k);
    for (const FingerSolid& f : h.fingers) {
      std::vector<Capsule> parts(f.links.begin(), f.links.end());
      parts.push_back({f.tip, f.tip, h.tip_radius_m});
      for (const Capsule& local : parts) {
        const Capsule c{move * local.a, move * local.b, local.radius_m};
        if (std::min(table.height(c.a), table.height(c.b)) - c.radius_m < table_clearance_m)
          return table_hit(finger_part);
        for (std::size_t k = 0; k < objects.size(); ++k)
          if (capsule_meets(objects[k], c)) return object_hit(finger_part, k);
      }
    }
    return {};
  };
  const HandSolid at_grasp = hand_solid(pose.T_camera_palm, pose.opening_m, hand);
  if (SceneCollision c = solid_hit(at_grasp, Isometry3d::Identity(), "palm", "finger"); c.hit) return c;
  // The tips along their closing paths (the target excluded: they are meant to meet it).
  for (const Capsule& swept : tip_paths(pose.T_camera_palm, pose.opening_m, pose.closing_opening_m, hand, 8)) {
    if (std::min(table.height(swept.a), table.height(swept.b)) - swept.radius_m < table_clearance_m)
      return table_hit("tip path");
    for (std::size_t k = 0; k < objects.size(); ++k)
      if (k != target && capsule_meets(objects[k], swept)) return object_hit("tip path", k);
  }
  // The approach, every 5 mm from the grasp back to the pre-grasp.
  const Vector3d X = pose.T_camera_palm.linear().col(0);
  const double distance = (pose.T_camera_palm.translation() - pose.T_camera_pregrasp.translation()).norm();
  const int steps = std::max(1, int(std::ceil(distance / 0.005)));
  for (int k = 1; k <= steps; ++k) {
    const Isometry3d move(Eigen::Translation3d(-X * (distance * k / steps)));
    if (SceneCollision c = solid_hit(at_grasp, move, "approach", "approach"); c.hit) return c;
  }
  return {};
}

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
  const ClosingHand hand = ClosingHand::from(s);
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
    const std::array<Vector3d, 2> q = {g.contacts[0].cast<double>(), g.contacts[1].cast<double>()};
    std::optional<Isometry3d> palm;
    if (g.hand) palm = g.hand->T_camera_palm;
    const Closing c = close_hand(t, truth.table, q, palm, hand, s.truth.com_max_distance_m, s.truth.table_clearance_m);
    // The hand in the true scene: the other objects, the table, and its fingers outside the target.
    SceneCollision hit;
    if (g.hand) hit = scene_collision(truth.objects, std::size_t(k), truth.table, *g.hand, s.hand, s.truth.table_clearance_m);
    json collision = nullptr;
    if (hit.hit) {
      collision = {{"part", hit.part}, {"with", hit.with}};
      if (hit.with != "table") collision["label"] = hit.label, collision["name"] = hit.name;
    }
    const bool holds = c.holds(s.truth.mu);
    const double d1 = std::abs(object_distance(t, q[0], nullptr)), d2 = std::abs(object_distance(t, q[1], nullptr));
    j["grasp"] = {{"contact_distance_m", {json_number(d1), json_number(d2)}},
                  {"touched", {c.touched[0], c.touched[1]}},
                  {"touch_points", {json_point(c.touch[0]), json_point(c.touch[1])}},
                  {"true_normals", {json_point(c.normal[0]), json_point(c.normal[1])}},
                  {"normal_angles_rad", {json_number(c.angle_rad[0]), json_number(c.angle_rad[1])}},
                  {"min_mu", c.min_mu ? json(*c.min_mu) : json(nullptr)},
                  {"true_extent_m", json_number(c.true_extent_m)},
                  {"com_distance_m", json_number(c.com_distance_m)},
                  {"lowest_tip_m", json_number(c.lowest_tip_m)},
                  {"lowest_palm_m", c.lowest_palm_m ? json_number(*c.lowest_palm_m) : json(nullptr)},
                  {"criteria",
                   {{"touches", c.touched[0] && c.touched[1]},
                    {"fits", c.fits},
                    {"force_closure", c.force_closure(s.truth.mu)},
                    {"centre_of_mass", c.centred},
                    {"clear_of_table", c.clear_of_table},
                    {"clear_of_scene", !hit.hit}}},
                  {"collision", collision},
                  {"success", holds && !hit.hit},
                  {"success_without_collisions", holds}};
    // The smallest mu at which every criterion holds (none: some other criterion fails).
    j["holds_at_mu"] = c.holds(kMuGrid.back()) && !hit.hit ? json(*c.min_mu) : json(nullptr);
    per_object.push_back(j);
  }
  // A true object's verdict is that of its best-overlapping segment's grasp.
  json objects = json::array();
  std::size_t recalled = 0, succeeded = 0, held = 0, given_count = 0;
  for (std::size_t k = 0; k < truth.objects.size(); ++k) {
    const TrueObject& t = truth.objects[k];
    bool ok = false, holds = false, given = false;
    json holds_at = nullptr, collision = nullptr;
    for (const json& p : per_object)
      if (p["object"] == best_found[k] && p.contains("grasp") && p["grasp"].is_object()) {
        given = true;
        ok = p["grasp"]["success"].get<bool>();
        holds = p["grasp"]["success_without_collisions"].get<bool>();
        collision = p["grasp"]["collision"];
        holds_at = p["holds_at_mu"];
      }
    const bool rec = best_iou[k] >= s.truth.min_iou;
    recalled += rec;
    succeeded += ok;
    held += holds;
    given_count += given;
    objects.push_back({{"label", t.label},
                       {"name", t.name},
                       {"category", t.category},
                       {"matched_object", best_found[k] >= 0 ? json(best_found[k]) : json(nullptr)},
                       {"iou", json_number(best_iou[k])},
                       {"recalled", rec},
                       {"grasp_given", given},
                       {"success", ok},
                       {"success_without_collisions", holds},
                       {"collision", collision},
                       {"holds_at_mu", holds_at}});
  }
  const double n = double(std::max<std::size_t>(1, truth.objects.size()));
  return {{"file", fs::path(path).filename().string()},
          {"objects", objects},
          {"per_object", per_object},
          {"recall", json_number(double(recalled) / n)},
          {"success_rate", json_number(double(succeeded) / n)},
          {"success_rate_without_collisions", json_number(double(held) / n)},
          {"grasps_given", given_count},
          {"success_of_given", given_count ? json_number(double(succeeded) / double(given_count)) : json(nullptr)}};
}

}  // namespace geograsp
