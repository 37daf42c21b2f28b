#include "geograsp/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>

#include "core/centre_line.hpp"
#include "core/clusters.hpp"
#include "core/footprints.hpp"
#include "core/convex_split.hpp"
#include "core/step_split.hpp"
#include "core/flat_split.hpp"
#include "core/completion.hpp"
#include "core/crop.hpp"
#include "core/grasping_areas.hpp"
#include "core/object_axis.hpp"
#include "core/outliers.hpp"
#include "core/ranking.hpp"
#include "core/surface.hpp"
#include "core/frame_check.hpp"
#include "core/table.hpp"
#include "geograsp/errors.hpp"
#include "kernels/parallel.hpp"
#include "pipeline/grasp_object.hpp"
#include "pipeline/hand_targets.hpp"
#include "pipeline/pick_order.hpp"
#include "pipeline/settings_json.hpp"
#include "robot/hand_model.hpp"

namespace geograsp {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Segmentation methods registered from outside the core (register_cluster_method).
std::mutex registry_mutex;
std::map<std::string, ClusterMethod>& registry() {
  static std::map<std::string, ClusterMethod> methods;
  return methods;
}

ClusterMethod registered(const std::string& name) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  const auto it = registry().find(name);
  if (it == registry().end())
    throw ConfigError("cluster.method: " + name + " is not in this build (cluster.method=lccp needs geograsp built with " +
                      "PCL's segmentation module, the geograsp_lccp target, and geograsp::register_lccp() called)");
  return it->second;
}

// An outside method's clusters as the built-in ones come: each ascending, sizes within
// min_points..max_points, largest first, ties by first index.
std::vector<std::vector<std::uint32_t>> tidy(std::vector<std::vector<std::uint32_t>> clusters,
                                             const ClusterSettings& s) {
  std::vector<std::vector<std::uint32_t>> kept;
  for (auto& c : clusters) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    if (within_size_limits(c.size(), s)) kept.push_back(std::move(c));
  }
  order_largest_first(kept);
  return kept;
}

std::string fmt_m(double v) {
  std::ostringstream o;
  o.precision(3);
  o << std::fixed << v << " m";
  return o.str();
}

// Candidates of one grasping area: voxel representatives with their surface,
// estimated from the object points near the area.
std::vector<Candidate> area_candidates(const std::vector<Vec3>& pts, const Vec3& center, float radius,
                                       const GraspSettings& s, std::size_t& area_points) {
  // The points that normals may need, then the area itself among them.
  const std::vector<std::uint32_t> pool = sphere_points(pts, center, radius + float(s.normal_radius_m));
  std::vector<std::uint32_t> area;
  for (std::uint32_t i : pool)
    if ((pts[i] - center).squaredNorm() <= radius * radius) area.push_back(i);
  area_points = area.size();
  const float leaf = float(s.voxel_factor * s.fingertip_width_m);
  const std::vector<std::uint32_t> reps = voxel_representatives(pts, area, leaf);
  std::vector<Candidate> out;
  out.reserve(reps.size());
  const SurfacePool surfaces(pts, pool);
  for (std::uint32_t i : reps) out.push_back({pts[i], surfaces.estimate(pts[i], float(s.normal_radius_m))});
  return out;
}

// Grasps kept per object for stage 10, which keeps the first top_k whose hand clears the scene.
std::int64_t candidates(const GraspSettings& s) {
  return s.clearance ? std::max(s.top_k, s.clearance_candidates) : s.top_k;
}

Grasp make_grasp(const Candidate& a, const Candidate& b, const PairScore& score, bool fallback) {
  Grasp g;
  g.contacts = {a.point, b.point};
  g.normals = {a.surface.normal, b.surface.normal};
  g.curvatures = {a.surface.curvature, b.surface.curvature};
  g.width_m = double((b.point - a.point).norm());
  g.score = score;
  g.fallback = fallback;
  return g;
}

CentreLineSettings line_settings(const GraspSettings& s, const SceneView& scene) {
  CentreLineSettings l;
  l.directions = s.line_directions;
  l.normal_window_m = s.line_normal_window_m;
  l.contact_patch_m = s.line_contact_patch_m;
  l.contact_max_angle_rad = s.line_contact_max_angle_rad;
  l.max_tilt_rad = s.line_max_tilt_rad;
  l.width_weight_rad_per_m = s.line_width_weight_rad_per_m;
  l.planes = s.line_planes;
  l.plane_step_m = s.line_plane_step_m;
  l.offset_weight_rad_per_m = s.line_offset_weight_rad_per_m;
  l.support_radius_m = s.line_support_radius_m;
  l.max_width_m = s.max_amplitude_m;
  l.tip_radius_m = scene.tip_radius_m;
  return l;
}

// The line's contacts as a grasp: normals turned towards the camera like the
// paper's, and equation (1) with the hull's terms (the contacts lie on gamma,
// on flat hull faces: d = 0, curvature 0).
Grasp line_grasp(const CentreLine& line, const Plane& gamma, const GraspSettings& s) {
  Grasp g;
  g.contacts = line.contacts;
  g.width_m = double((line.contacts[1] - line.contacts[0]).norm());
  const Eigen::Vector3d w = line.direction.cast<double>().normalized();
  std::array<double, 2> cos_alpha{};
  for (int i = 0; i < 2; ++i) {
    g.normals[i] = line.normals[i].dot(line.contacts[i]) > 0 ? Vec3(-line.normals[i]) : line.normals[i];
    cos_alpha[i] = std::abs(w.dot(g.normals[i].cast<double>()));
  }
  g.score = score({0, 0}, {0, 0}, cos_alpha, std::abs(w.dot(gamma.normal.cast<double>())), s.w1, s.w2);
  return g;
}

}  // namespace

const char* to_string(ObjectStatus s) {
  switch (s) {
    case ObjectStatus::ok: return "ok";
    case ObjectStatus::no_valid_pair: return "no_valid_pair";
    case ObjectStatus::too_wide: return "too_wide";
    case ObjectStatus::too_few_points: return "too_few_points";
    case ObjectStatus::empty_cutting_cloud: return "empty_cutting_cloud";
    case ObjectStatus::degenerate: return "degenerate";
    case ObjectStatus::blocked: return "blocked";
    case ObjectStatus::too_flat: return "too_flat";
  }
  return "unknown";
}

ObjectResult grasp_object(const std::vector<Vec3>& raw, const Vec3& table_normal, const GraspSettings& s,
                          int threads, const SceneView& scene) {
  const auto t0 = Clock::now();
  ObjectResult o;
  auto finish = [&](ObjectStatus status, std::string message) {
    o.status = status;
    o.message = std::move(message);
    o.time_ms = ms_since(t0);
    return o;
  };

  // 4. Outlier removal, centroid c and main axis v, cutting plane gamma and cutting cloud D.
  // Ours (completed): a threshold never below outlier_min_threshold_m (outliers.hpp).
  const bool completed = s.method == "completed";
  std::vector<Vec3> pts;
  for (std::uint32_t i : remove_statistical_outliers(raw, std::size_t(s.outlier_neighbours), s.outlier_stddev, threads,
                                                     completed ? s.outlier_min_threshold_m : 0.0))
    pts.push_back(raw[i]);
  o.filtered_points = pts.size();
  if (std::int64_t(pts.size()) < s.min_object_points)
    return finish(ObjectStatus::too_few_points, std::to_string(pts.size()) +
                                                    " points after outlier removal, fewer than " +
                                                    std::to_string(s.min_object_points));
  o.axis = object_axis(pts, table_normal);
  o.distance_to_camera_m = double(o.axis.centroid.norm());  // of the points as seen
  if (scene.table) {
    // Ours: a thing lower than the hand can close on without its tips meeting the table.
    for (const Vec3& p : pts) o.height_m = std::max(o.height_m, double(scene.table->signed_distance(p)));
    if (o.height_m < scene.min_height_m)
      return finish(ObjectStatus::too_flat, "its top is " + fmt_m(o.height_m) + " above the table, lower than the " +
                                                fmt_m(scene.min_height_m) + " the hand closes on without its " +
                                                "fingertips meeting the table");
  }
  // Ours (grasp.method = completed): the hidden side mirrored from the visible one.
  // Only above a table the view can rule planes out and "vertical" means anything.
  if (completed && scene.view && scene.table) {
    const SymmetrySettings mirror{s.mirror_max_angle_rad, s.mirror_angle_step_rad, s.mirror_max_offset_m,
                                  s.mirror_tolerance_m, s.mirror_max_violations};
    Completion c = complete_by_symmetry(pts, o.axis.centroid, table_normal, *scene.view, mirror);
    o.completion = {c.mirrored, c.offset_m, c.violations};
    o.hidden_points.assign(c.points.begin() + std::ptrdiff_t(pts.size()), c.points.end());
    pts = std::move(c.points);
    if (c.mirrored) o.axis = object_axis(pts, table_normal);
    // The object stands on the table: its centre is half way up, across the
    // table its volume's (completion.hpp).
    // Ours (grasp.overhang_centre): at the seen volume's height where what is seen is held over what it hides.
    const ViewDepth* overhang = c.mirrored && s.overhang_centre ? scene.view : nullptr;
    o.axis.centroid =
        supported_centre(pts, *scene.table, s.centre_slice_m, o.axis.centroid, overhang, o.filtered_points);
  }
  if (o.axis.degenerate) return finish(ObjectStatus::degenerate, "all points coincide");
  const Plane gamma = cutting_plane(o.axis.centroid, o.axis.axis);
  const std::vector<std::uint32_t> cut = cutting_cloud(pts, gamma, float(s.cutting_plane_distance_m));
  o.cutting_points = cut.size();
  if (cut.empty())
    return finish(ObjectStatus::empty_cutting_cloud,
                  "no point within " + fmt_m(s.cutting_plane_distance_m) + " of the cutting plane");

  // 5. The geometric rules give the initial points p1, p2.
  std::string no_line;  // completed: why no line through the centre was kept
  o.initial = initial_points(pts, cut, o.axis.axis, table_normal, float(s.top_view_cos));
  if (completed && scene.table) {
    // 5-9, ours: the most antipodal line through the centre of the completed
    // cross-section (centre_line.hpp); its contacts are the grasp.
    // grasp.clearance: the next lines too, for the hand that must clear the scene (stage 10).
    CentreLineSettings lines = line_settings(s, scene);
    lines.keep = candidates(s);
    double narrowest = 0;
    const std::vector<CentreLine> found = lines_near(pts, o.axis.centroid, o.axis.axis, o.initial.direction,
                                                     scene.table, float(s.cutting_plane_distance_m), lines, &narrowest);
    for (const CentreLine& l : found) o.grasps.push_back(line_grasp(l, gamma, s));
    // Ours (grasp.level_lines): then the lines of level slices through the centre, for the hand that
    // clears the scene when none across the axis does (a lying object held along it, or from above; a
    // flat one no line across its axis fits above the table).
    std::optional<CentreLine> best = found.empty() ? std::nullopt : std::optional<CentreLine>(found.front());
    if (s.clearance && s.level_lines && std::abs(o.axis.axis.dot(table_normal)) < std::cos(s.line_max_tilt_rad)) {
      const Plane level = cutting_plane(o.axis.centroid, table_normal);
      const Vec3 first = best ? best->direction : o.initial.direction;
      for (const CentreLine& l : lines_near(pts, o.axis.centroid, table_normal, first, scene.table,
                                            float(s.cutting_plane_distance_m), lines)) {
        if (!best) best = l;
        o.grasps.push_back(line_grasp(l, level, s));
      }
    }
    if (best) {
      o.has_initial = true;
      o.initial.direction = best->direction;
      o.initial_points = best->contacts;
      o.object_width_m = double((best->contacts[1] - best->contacts[0]).norm());
      return finish(ObjectStatus::ok, "");
    }
    // No line fits the hand above the table: the paper's stages, with the completed method's filters.
    if (narrowest > s.max_amplitude_m)
      no_line = "every line through the centre is wider than " + fmt_m(s.max_amplitude_m) + " (narrowest " +
                fmt_m(narrowest) + "); ";
  }
  o.has_initial = true;
  const Vec3 p1 = pts[o.initial.first], p2 = pts[o.initial.second];
  o.initial_points = {p1, p2};
  o.object_width_m = double((p2 - p1).norm());
  if (!(o.object_width_m > 1e-6))
    return finish(ObjectStatus::degenerate, "the initial points coincide: no width along the grasp direction");

  // 6-8. Grasping areas Q1, Q2, voxelized, with normals and curvatures.
  const float r = area_radius(float(o.object_width_m), float(s.fingertip_width_m), float(s.area_radius_factor),
                              float(s.area_shrink));
  o.area_radius_m = r;
  const std::vector<Candidate> q1 = area_candidates(pts, p1, r, s, o.area_points[0]);
  const std::vector<Candidate> q2 = area_candidates(pts, p2, r, s, o.area_points[1]);
  o.candidates = {q1.size(), q2.size()};

  // 9. Ranking with equation (1).
  RankingOptions options;
  options.w1 = s.w1, options.w2 = s.w2, options.max_amplitude_m = s.max_amplitude_m;
  options.top_k = std::size_t(std::max(s.top_k, candidates(s)));
  options.original_filters = s.original_filters || s.method == "original";
  if (completed && scene.table) {
    options.closure_max_angle_rad = std::atan(s.closure_mu);
    options.centre_max_distance_m = s.centre_max_distance_m;
    options.table = scene.table;
    options.min_contact_height_m = s.min_contact_height_m;
  }
  options.centroid = o.axis.centroid, options.p1 = p1, options.p2 = p2;
  const Ranking ranking = rank_pairs(q1, q2, gamma, options);
  o.pairs_evaluated = ranking.evaluated;
  o.pairs_too_wide = ranking.too_wide;
  for (const RankedPair& p : ranking.best) o.grasps.push_back(make_grasp(q1[p.first], q2[p.second], p.score, false));
  if (!o.grasps.empty()) return finish(ObjectStatus::ok, "");
  if (ranking.too_wide > 0 && ranking.evaluated == 0) {
    // Every pair is too wide, or the narrower ones failed a filter: either way none fits and holds.
    if (ranking.filtered == 0 && ranking.unusable == 0)
      return finish(ObjectStatus::too_wide, no_line + "all " + std::to_string(ranking.too_wide) +
                                                " pairs are wider than " + fmt_m(s.max_amplitude_m) + " (narrowest " +
                                                fmt_m(ranking.narrowest_m) + ")");
    return finish(ObjectStatus::too_wide,
                  no_line + std::to_string(ranking.too_wide) + " pairs are wider than " + fmt_m(s.max_amplitude_m) +
                      (ranking.filtered > 0 ? ", " + std::to_string(ranking.filtered) + " narrower ones fail " +
                                                  (completed ? "force closure near the centroid above the table"
                                                             : "the original implementation's filters")
                                            : std::string()) +
                      (ranking.unusable > 0 ? ", " + std::to_string(ranking.unusable) + " have a contact without a normal"
                                            : std::string()));
  }

  // 10. No usable pair: the initial points, ranked like any pair.
  const std::vector<std::uint32_t> all_near1 = sphere_points(pts, p1, float(s.normal_radius_m));
  const std::vector<std::uint32_t> all_near2 = sphere_points(pts, p2, float(s.normal_radius_m));
  const Candidate c1{p1, estimate_surface(pts, all_near1, p1, float(s.normal_radius_m))};
  const Candidate c2{p2, estimate_surface(pts, all_near2, p2, float(s.normal_radius_m))};
  PairScore score = score_pair(c1, c2, gamma, AreaScale::of(q1, gamma), AreaScale::of(q2, gamma), s.w1, s.w2);
  o.grasps.push_back(make_grasp(c1, c2, score, true));
  return finish(ObjectStatus::no_valid_pair,
                std::string(ranking.filtered == 0 ? "no pair had a normal at both contacts"
                            : completed       ? "no pair was in force closure near the centroid above the table"
                                              : "every pair failed the original implementation's filters") +
                    "; the grasp is the initial points p1, p2");
}

PointLabel point_label(const SceneResult& r, std::size_t index) {
  PointLabel p;
  if (index >= r.labels.size()) throw Error("point_label: index " + std::to_string(index) + " beyond the cloud's " +
                                            std::to_string(r.labels.size()) + " points");
  const std::uint32_t label = r.labels[index];
  if (label >= 2) {
    p.kind = PointLabel::object, p.object_id = int(label - 2);
  } else if (label == 1) {
    p.kind = PointLabel::table;
  } else {
    p.kind = std::binary_search(r.cropped.begin(), r.cropped.end(), std::uint32_t(index)) ? PointLabel::none
                                                                                           : PointLabel::cropped;
  }
  return p;
}

void register_cluster_method(const std::string& name, ClusterMethod method) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  registry()[name] = std::move(method);
}

SceneResult compute_grasps(const Cloud& cloud, const CameraFrame& frame, const Settings& settings) {
  return compute_grasps(view_of(cloud), frame, settings);
}

namespace {
// A cloud read as seen from its origin that cannot have been (core/frame_check.hpp):
// a z-up frame without its camera pose. Its whole scene would be one object.
void refuse_zup_cloud(const std::vector<Vec3>& pts, const std::vector<std::uint32_t>& cropped, const TableFit& table,
                      const Settings& s) {
  const std::string why = zup_frame_evidence(pts, cropped, table.plane, float(s.table.distance_threshold_m));
  if (!why.empty())
    throw ConfigError("the cloud is in a z-up frame, not seen from its origin (" + why +
                      "): set input.frame=zup and input.T_zup_camera, the camera pose in that frame (config/haf-zup.json "
                      "is one; scripts/fit_camera_pose.py fits one to an organized cloud)");
}

// Stage 3 above the table: Euclidean clusters (or an outside method's); ours, with the completed
// method, joined by their shadows; with cluster.method = convex, split where they fold inwards, where
// their outline steps (a flush stack), where their level tops differ (flat things) and where a flat
// thing lies under or beside a taller one.
std::vector<std::vector<std::uint32_t>> objects_above(const std::vector<Vec3>& pts,
                                                      const std::vector<std::uint32_t>& above, const PointsView& cloud,
                                                      const Plane& table, const Settings& s,
                                                      const ClusterMethod& outside_method) {
  if (outside_method) return tidy(outside_method(pts, above, s.cluster), s.cluster);
  const int threads = int(s.compute.threads);
  const std::uint32_t width = cloud.organized() ? cloud.width : 0;
  std::vector<std::vector<std::uint32_t>> clusters = euclidean_clusters(pts, above, s.cluster, threads, width);
  if (s.grasp.method == "completed")  // ours; the paper's and the original code's keep the paper's clusters
    clusters = join_by_shadows(pts, std::move(clusters), table, s.cluster.join_gap_m, s.cluster.join_lift_m);
  if (s.cluster.method != "convex") return clusters;
  Support support;
  support.table = table;
  support.table_threshold_m = s.table.distance_threshold_m;
  const Support* held = s.cluster.hang_lift_m > 0 ? &support : nullptr;  // 0: no rejoining
  clusters = width > 0  // an organized cloud's grid matches its points
                 ? split_concave(pts, cloud.width, cloud.height, clusters, s.cluster, held, threads)
                 : split_concave_projected(pts, clusters, s.cluster, held, threads);
  if (s.cluster.step_min_m > 0)  // ours: objects stacked flush
    clusters = split_at_steps(pts, std::move(clusters), table, above, s.cluster);
  if (s.cluster.flat_max_m > 0 && width > 0)  // ours: flat things side by side
    clusters = split_flat_levels(pts, cloud.width, cloud.height, std::move(clusters), table, s.cluster);
  if (s.cluster.low_flat_max_m > 0 && width > 0)  // ours: a flat thing under or beside a taller one
    clusters = split_low_flats(pts, cloud.width, cloud.height, std::move(clusters), table, s.cluster);
  return clusters;
}

}  // namespace

SceneResult compute_grasps(const PointsView& cloud, const CameraFrame& frame, const Settings& requested) {
  // A hand profile assigned by name in C++ brings its values, as --set does.
  const std::optional<Settings> with_profile = detail::with_named_hand_profile(requested);
  const Settings& s = with_profile ? *with_profile : requested;
  validate(s);  // settings edited in C++ are checked like a file's
  const ClusterMethod outside_method = s.cluster.method == "lccp" ? registered("lccp") : ClusterMethod{};
  const auto t_total = Clock::now();
  SceneResult out;
  out.frame = frame;
  out.points = cloud.size();
  out.labels.assign(cloud.size(), 0);
  if (!frame.warning.empty()) out.warnings.push_back(frame.warning);

  // Into the camera frame.
  auto t = Clock::now();
  out.points_camera = points_in_camera(cloud, frame);
  const std::vector<Vec3>& pts = out.points_camera;
  for (const Vec3& p : pts) out.finite_points += is_finite(p);
  out.times.frame_ms = ms_since(t);

  // 1. z-cut.
  t = Clock::now();
  out.cropped = crop(pts, s.crop);
  const std::vector<std::uint32_t>& cropped = out.cropped;
  out.times.crop_ms = ms_since(t);
  if (out.finite_points == 0)
    out.warnings.push_back("the cloud has no finite point");
  else if (cropped.empty())
    out.warnings.push_back("no point lies inside the crop box; are the coordinates in metres?");

  // 2. Table plane, and the points above it.
  t = Clock::now();
  std::vector<std::uint32_t> above;
  out.table_normal =
      Vec3(float(s.table.fallback_normal[0]), float(s.table.fallback_normal[1]), float(s.table.fallback_normal[2]))
          .normalized();
  if (frame.up_camera) out.table_normal = frame.up_camera->normalized();
  if (s.table.enabled && !cropped.empty()) {
    out.table = find_table(pts, cropped, s.table, frame.up_camera);
    if (out.table.found) {
      out.table_source = "ransac";
      out.table_normal = out.table.plane.normal;
      for (std::uint32_t i : out.table.inliers) out.labels[i] = 1;
      above = above_plane(pts, cropped, out.table.plane, float(s.table.distance_threshold_m));
    } else {
      if (frame.source == "camera" || frame.source == "viewpoint_ignored") refuse_zup_cloud(pts, cropped, out.table, s);
      out.table_source = "fallback";
      out.warnings.push_back("no table: " + out.table.reason + "; the whole cloud is one object");
    }
  } else {
    out.table_source = s.table.enabled ? "fallback" : "disabled";
  }
  out.times.table_ms = ms_since(t);

  // 3. Objects: Euclidean clusters above the table, or the whole cloud.
  t = Clock::now();
  std::vector<std::vector<std::uint32_t>> clusters;
  if (out.table_source == "ransac") clusters = objects_above(pts, above, cloud, out.table.plane, s, outside_method);
  else if (!cropped.empty()) clusters.push_back(cropped);
  out.times.clusters_ms = ms_since(t);

  // 4-9. Each object (in parallel: objects are independent).
  t = Clock::now();
  SceneView scene;
  ViewDepth view;
  if (s.grasp.method == "completed") {
    view = ViewDepth(pts, float(s.grasp.view_cell_rad));
    scene.view = &view;
    scene.tip_radius_m = s.hand.tip_radius_m;
  }
  if (out.table.found) scene.table = out.table.plane;  // the paper's methods too: too_flat
  if (s.hand.enabled && s.grasp.clearance) scene.min_height_m = min_object_height_m(s.hand);
  out.objects.resize(clusters.size());
  // Threads to spare beyond one per object go into each object's outlier filter.
  const int threads = detail::thread_count(int(s.compute.threads));
  const int per_object = std::max(1, threads / int(std::max<std::size_t>(clusters.size(), 1)));
  detail::parallel_for(clusters.size(), threads, [&](std::size_t k) {
    std::vector<Vec3> object;
    object.reserve(clusters[k].size());
    for (std::uint32_t i : clusters[k]) object.push_back(pts[i]);
    out.objects[k] = grasp_object(object, out.table_normal, s.grasp, per_object, scene);
  });
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    ObjectResult& o = out.objects[k];
    o.id = int(k);
    o.indices = std::move(clusters[k]);
    for (std::uint32_t i : o.indices) out.labels[i] = std::uint32_t(2 + k);
  }
  out.times.objects_ms = ms_since(t);

  // 10. Hand pose (paper, "Estimation of hand pose") and arm targets; ours: the best grasps whose hand
  // clears the scene. Then the paper's clear-the-table order, nearest first, and ours around it.
  t = Clock::now();
  detail::hand_and_arm_targets(out, s, above, cloud.organized() ? cloud.width : 0);
  detail::pick_order(out, s);
  out.times.targets_ms = ms_since(t);
  if (out.objects.empty() && !cropped.empty()) out.warnings.push_back("no object found above the table");
  out.times.total_ms = ms_since(t_total);
  return out;
}

}  // namespace geograsp
