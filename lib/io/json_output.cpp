#include <cmath>

#include "geograsp/config.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/json.hpp"

#include "pipeline/settings_json.hpp"

namespace geograsp {
namespace {

using nlohmann::json;

json num(double v) {
  return json_number(v);
}
json vec(const Vec3& v) {
  return json_point(v.cast<double>());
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

json pose_json(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const double sign = q.w() < 0 ? -1.0 : 1.0;  // one of the two equal quaternions: w >= 0
  return {{"T_camera_palm", mat4(T)},
          {"position_m", vec(T.translation().cast<float>())},
          {"quaternion_wxyz", json::array({num(sign * q.w()), num(sign * q.x()), num(sign * q.y()), num(sign * q.z())})}};
}

json hand_json(const HandPose& h, const HandSettings& s) {
  json j = pose_json(h.T_camera_palm);
  j["profile"] = s.profile;
  j["pregrasp"] = pose_json(h.T_camera_pregrasp);
  j["lift"] = pose_json(h.T_camera_lift);
  j["opening_m"] = num(h.opening_m);
  j["closing_opening_m"] = num(h.closing_opening_m);
  json tips = json::object(), joints = json::object();
  for (const auto& [name, p] : h.fingertips) tips[name] = vec(p.cast<float>());
  for (const auto& [name, q] : h.joints_rad) joints[name] = arr(q);
  j["fingertips"] = tips;
  j["joints_rad"] = joints;
  j["joints_within_limits"] = h.joints_within_limits;
  j["notes"] = h.notes;
  return j;
}

json ik_json(const IkSolution& k) {
  return {{"reachable", k.reachable},
          {"reason", k.reason},
          {"joints_rad", k.reachable ? arr(k.q) : json(nullptr)},
          {"psi_rad", k.reachable ? num(k.psi_rad) : json(nullptr)},
          {"branch", k.branch},
          {"residual_m", k.reachable ? num(k.residual_m) : json(nullptr)},
          {"residual_rad", k.reachable ? num(k.residual_rad) : json(nullptr)}};
}

json grasp_json(const Grasp& g, const Settings& s) {
  json j = {{"rank", num(g.score.rank)},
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
  if (g.hand) j["hand"] = hand_json(*g.hand, s.hand);
  if (g.arm)
    j["arm"] = {{"pregrasp", ik_json(g.arm->pregrasp)}, {"grasp", ik_json(g.arm->grasp)}, {"lift", ik_json(g.arm->lift)}};
  return j;
}

json object_json(const ObjectResult& o, const Settings& s) {
  const bool timings = s.output.timings;
  const bool has_axis = o.filtered_points > 0 && o.status != ObjectStatus::too_few_points;
  json obb = nullptr;
  if (has_axis) {
    json axes = json::array();
    for (int a = 0; a < 3; ++a) axes.push_back(vec(o.axis.box.axes.col(a)));
    obb = {{"center", vec(o.axis.box.center)}, {"axes", axes}, {"size_m", vec(o.axis.box.size_m)}};
  }
  json grasps = json::array();
  for (const Grasp& g : o.grasps) grasps.push_back(grasp_json(g, s));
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
            {"grasps", grasps},
            {"height_m", num(o.height_m)},
            {"rests_on", o.rests_on},
            {"blocked_by", o.blocked_by}};
  if (s.grasp.clearance && s.hand.enabled)
    j["clearance"] = {{"grasps_rejected", o.grasps_rejected}, {"table_in_way", o.blocked_by_table}};
  if (o.completion)
    j["completion"] = {{"mirrored", o.completion->mirrored},
                       {"offset_m", num(o.completion->offset_m)},
                       {"violations", num(o.completion->violations)}};
  if (timings) j["time_ms"] = num(o.time_ms);
  return j;
}

}  // namespace

json json_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

json json_point(const Eigen::Vector3d& p) {
  return json::array({json_number(p.x()), json_number(p.y()), json_number(p.z())});
}

InputInfo input_info(const LoadedCloud& loaded) {
  return {loaded.path, loaded.format, loaded.fields, loaded.cloud.width, loaded.cloud.height};
}

json scene_json(const InputInfo& in, const SceneResult& r, const Settings& s) {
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
  for (const ObjectResult& o : r.objects) objects.push_back(object_json(o, s));
  json not_picked = json::array();
  for (const auto& [id, reason] : r.not_picked) not_picked.push_back({{"id", id}, {"reason", reason}});
  json doc = {{"schema", kSchema},
              {"generator", {{"name", "geograsp"}, {"version", kVersion}}},
              {"input",
               {{"path", in.path},
                {"format", in.format},
                {"fields", in.fields},
                {"points", r.points},
                {"finite_points", r.finite_points},
                {"cropped_points", r.cropped.size()},
                {"width", in.width},
                {"height", in.height},
                {"organized", in.height > 1},
                {"frame", r.frame.source},
                {"T_camera_cloud", mat4(r.frame.T_camera_cloud)}}},
              {"config", to_json(s)},
              {"table", table},
              {"objects", objects},
              {"pick_order", r.pick_order},
              {"not_picked", not_picked},
              {"warnings", r.warnings}};
  if (s.hand.enabled) {
    doc["transforms"] = {{"T_base_camera", mat4(to_isometry(s.arm.T_base_camera))},
                         {"T_flange_palm", mat4(to_isometry(s.hand.T_flange_palm))}};
    json limits = json::array();
    for (std::size_t i = 0; i < 7; ++i)
      limits.push_back(json::array({num(s.arm.joint_min_rad[i]), num(s.arm.joint_max_rad[i])}));
    doc["arm_model"] = {
        {"name", s.arm.model}, {"link_lengths_m", arr(s.arm.link_lengths_m)}, {"joint_limits_rad", limits}};
    doc["hand_model"] = {{"profile", s.hand.profile},
                         {"kind", s.hand.kind},
                         {"fingers", s.hand.fingers},
                         {"left", s.hand.left},
                         {"tip_radius_m", num(s.hand.tip_radius_m)},
                         {"finger_spacing_m", num(s.hand.finger_spacing_m)},
                         {"tool_offset_m", num(s.hand.tool_offset_m)},
                         {"max_amplitude_m", num(s.grasp.max_amplitude_m)},
                         {"fingertip_width_m", num(s.grasp.fingertip_width_m)}};
  }
  if (s.output.timings) {
    const StageTimes& t = r.times;
    doc["timings_ms"] = {{"load", nullptr},          {"frame", num(t.frame_ms)},       {"crop", num(t.crop_ms)},
                         {"table", num(t.table_ms)}, {"clusters", num(t.clusters_ms)}, {"objects", num(t.objects_ms)},
                         {"targets", num(t.targets_ms)}, {"total", num(t.total_ms)}};
  }
  return doc;
}

std::string json_text(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string json_excerpt(const json& value, std::size_t max_chars) { return detail::json_excerpt(value, max_chars); }

json error_json(const std::string& path, const std::string& message) {
  return {{"schema", kSchema}, {"input", {{"path", path}}}, {"error", message}};
}

}  // namespace geograsp
