#include <cmath>

#include "geograsp/config.hpp"
#include "geograsp/json.hpp"

namespace geograsp {
namespace {

using nlohmann::json;

// Micro-units: stable text across runs and readable diffs; never NaN.
json num(double v) {
  if (!std::isfinite(v)) return nullptr;
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}
json vec(const Vec3& v) {
  return json::array({num(v.x()), num(v.y()), num(v.z())});
}
template <std::size_t N>
json arr(const std::array<double, N>& a) {
  json out = json::array();
  for (double v : a) out.push_back(num(v));
  return out;
}
json mat4(const Eigen::Isometry3d& T) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    json row = json::array();
    for (int c = 0; c < 4; ++c) row.push_back(num(T.matrix()(r, c)));
    rows.push_back(row);
  }
  return rows;
}

json grasp_json(const Grasp& g) {
  return {{"rank", num(g.score.rank)},
          {"r1", num(g.score.r1)},
          {"r2", num(g.score.r2)},
          {"contacts", json::array({vec(g.contacts[0]), vec(g.contacts[1])})},
          {"normals", json::array({vec(g.normals[0]), vec(g.normals[1])})},
          {"curvatures", arr(g.curvatures)},
          {"width_m", num(g.width_m)},
          {"terms",
           {{"plane_distance_scaled", arr(g.score.plane_distance_scaled)},
            {"curvature_scaled", arr(g.score.curvature_scaled)},
            {"cos_alpha", arr(g.score.cos_alpha)},
            {"cos_beta", num(g.score.cos_beta)}}},
          {"fallback", g.fallback}};
}

json object_json(const ObjectResult& o, bool timings) {
  const bool has_axis = o.filtered_points > 0 && o.status != ObjectStatus::too_few_points;
  json obb = nullptr;
  if (has_axis) {
    json axes = json::array();
    for (int a = 0; a < 3; ++a) axes.push_back(vec(o.axis.box.axes.col(a)));
    obb = {{"center", vec(o.axis.box.center)}, {"axes", axes}, {"size_m", vec(o.axis.box.size_m)}};
  }
  json grasps = json::array();
  for (const Grasp& g : o.grasps) grasps.push_back(grasp_json(g));
  json j = {{"id", o.id},
            {"points", o.indices.size()},
            {"points_filtered", o.filtered_points},
            {"centroid", has_axis ? vec(o.axis.centroid) : json(nullptr)},
            {"axis", has_axis ? vec(o.axis.axis) : json(nullptr)},
            {"obb", obb},
            {"distance_to_camera_m", has_axis ? num(o.distance_to_camera_m) : json(nullptr)},
            {"status", to_string(o.status)},
            {"message", o.message},
            {"view", o.has_initial ? json(o.initial.top_view ? "top" : "side") : json(nullptr)},
            {"rule", o.has_initial ? json(to_string(o.initial.rule)) : json(nullptr)},
            {"initial_points",
             o.has_initial ? json::array({vec(o.initial_points[0]), vec(o.initial_points[1])}) : json(nullptr)},
            {"object_width_m", o.has_initial ? num(o.object_width_m) : json(nullptr)},
            {"area_radius_m", o.has_initial ? num(o.area_radius_m) : json(nullptr)},
            {"cutting_points", o.cutting_points},
            {"area_points", o.area_points},
            {"candidates", o.candidates},
            {"pairs_evaluated", o.pairs_evaluated},
            {"pairs_too_wide", o.pairs_too_wide},
            {"grasps", grasps}};
  if (timings) j["time_ms"] = num(o.time_ms);
  return j;
}

}  // namespace

json scene_json(const LoadedCloud& in, const SceneResult& r, const Settings& s) {
  json plane = nullptr;
  if (r.table_source == "ransac")
    plane = json::array({num(r.table.plane.normal.x()), num(r.table.plane.normal.y()), num(r.table.plane.normal.z()),
                         num(r.table.plane.offset)});
  json table = {{"found", r.table_source == "ransac"},
                {"source", r.table_source},
                {"plane", plane},
                {"normal", vec(r.table_normal)},
                {"inliers", r.table_source == "ransac" ? r.table.inliers.size() : 0},
                {"iterations", r.table.iterations},
                {"reason", r.table.reason}};
  json objects = json::array();
  for (const ObjectResult& o : r.objects) objects.push_back(object_json(o, s.output.timings));
  json doc = {{"schema", kSchema},
              {"generator", {{"name", "geograsp"}, {"version", kVersion}}},
              {"input",
               {{"path", in.path},
                {"format", in.format},
                {"fields", in.fields},
                {"points", r.points},
                {"finite_points", r.finite_points},
                {"cropped_points", r.cropped_points},
                {"width", in.cloud.width},
                {"height", in.cloud.height},
                {"organized", in.cloud.organized()},
                {"frame", r.frame.source},
                {"T_camera_cloud", mat4(r.frame.T_camera_cloud)}}},
              {"config", to_json(s)},
              {"table", table},
              {"objects", objects},
              {"pick_order", r.pick_order},
              {"warnings", r.warnings}};
  if (s.output.timings) {
    const StageTimes& t = r.times;
    doc["timings_ms"] = {{"load", nullptr},          {"frame", num(t.frame_ms)},       {"crop", num(t.crop_ms)},
                         {"table", num(t.table_ms)}, {"clusters", num(t.clusters_ms)}, {"objects", num(t.objects_ms)},
                         {"total", num(t.total_ms)}};
  }
  return doc;
}

json error_json(const std::string& path, const std::string& message) {
  return {{"schema", kSchema}, {"input", {{"path", path}}}, {"error", message}};
}

}  // namespace geograsp
