// Every configurable value of geograsp, with its default. This struct is the
// one home of each value: config/default.json, --set key=value, the README
// table and the "config" block of the JSON output are all derived from
// for_each_param() below.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "geograsp/output_settings.hpp"  // output.*: the JSON document
#include "geograsp/param_spec.hpp"       // ParamSpec, kInf
#include "geograsp/render_settings.hpp"  // render.*: pictures
#include "geograsp/truth_settings.hpp"   // truth.*: scoring against ground truth

namespace geograsp {

using Mat4 = std::array<double, 16>;  ///< row-major 4x4 transform

inline constexpr Mat4 kIdentity4 = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

struct InputSettings {
  std::int64_t max_points = 4'000'000;  ///< refuse clouds with more points
  std::string viewpoint = "auto";       ///< PCD VIEWPOINT policy: auto, honour, ignore
  std::string frame = "camera";         ///< frame of the cloud: camera or zup
  Mat4 T_zup_camera = kIdentity4;       ///< camera pose in the z-up frame (frame = zup)
};

/// Stage 1: pass-through box in the camera frame (the paper's z-cut).
struct CropSettings {
  double min_x_m = -kInf, max_x_m = kInf;
  double min_y_m = -kInf, max_y_m = kInf;
  double min_z_m = 0.0, max_z_m = 1.5;
};

/// Stage 2: table plane by RANSAC.
struct TableSettings {
  bool enabled = true;
  double distance_threshold_m = 0.006;
  std::int64_t max_iterations = 1000;
  double probability = 0.999;
  std::int64_t sample_points = 20000;  ///< points that score each hypothesis
  std::int64_t seed = 12345;
  double min_inlier_fraction = 0.05;  ///< of the cropped points
  double max_below_fraction = 0.25;   ///< more points beneath the plane: an object face, not a table
  double face_below_fraction = 0.02;  ///< more beneath than above, and this share beneath: an object face
  double max_tilt_rad = 0.7854;       ///< largest angle between the plane normal and "up"
  std::array<double, 3> fallback_normal = {0.0, -1.0, 0.0};  ///< camera frame, used without a table
};

/// Stage 3: Euclidean cluster extraction.
struct ClusterSettings {
  std::string method = "convex";  ///< convex (split along concave boundaries), euclidean (the paper's), lccp (PCL)
  double tolerance_m = 0.01;
  std::int64_t min_points = 200;
  std::int64_t max_points = 1'000'000;
  double concavity_rad = 0.5;         ///< convex: normals turning towards each other by more: a boundary
  double roughness_factor = 2.4;      ///< convex: ... and by more than this times the cluster's median turn
  std::int64_t normal_step_px = 2;    ///< convex: pixels between the compared normals and the pixel judged
  std::int64_t normal_window_px = 5;  ///< convex: pixel normals averaged over this square window
  double convex_cell_rad = 0.002;     ///< convex, unorganized clouds: the image grid they are projected onto
  double lccp_voxel_m = 0.0075;        ///< lccp: supervoxels' voxel size
  double lccp_seed_m = 0.02;           ///< lccp: supervoxels' seed spacing
  double lccp_concavity_rad = 0.4363;  ///< lccp: concavity tolerance (25 degrees)
  double join_gap_m = 0.005;  ///< completed: clusters whose table shadows come this close, without overlapping, join
  double join_lift_m = 0.0;   ///< completed: overlapping shadows join when one lies wholly this far above the other (0: off)
  double hang_lift_m = 0.005;  ///< convex: a piece this far above the lowest of one it touches, the table seen below it, joins it
  double overhang_radius_m = 0.005;  ///< convex: a hanging piece with its own points this near above the table seen below it ...
  double overhang_share = 0.75;      ///< convex: ... in this share of those columns rests on the table its body hides (0 m: off)
  double top_face_rad = 0.2618;  ///< convex: a piece resting on another stays apart when that one's top is a face within this of the table
  double top_face_share = 0.33;  ///< convex: ... in at least this share of its top
  double step_min_m = 0.008;       ///< convex: a cluster whose outline steps this much between level plateaus is cut (0: off)
  double step_plateau_m = 0.04;    ///< convex: ... each plateau this tall
  double step_flatness_m = 0.005;  ///< convex: ... and varying by at most this
  double flat_max_m = 0.02;   ///< convex: a cluster this low (all but 2%) is cut where its level tops differ (0: off)
  double flat_step_m = 0.002;  ///< convex: ... by this much or more
  double low_flat_max_m =
      0.016;  ///< convex: a flat thing whose level top is this low is cut from a taller one (0: off)
};

/// Stages 4-9: one object.
struct GraspSettings {
  /// paper: the paper's method as published; original: with the original code's extra filters;
  /// completed (the default): the hidden side completed from symmetry, the grasp the most antipodal
  /// line through the centre (centre_line.hpp; README).
  std::string method = "completed";
  std::int64_t outlier_neighbours = 50;  ///< statistical outlier removal: k
  double outlier_stddev = 1.0;           ///< statistical outlier removal: std-dev multiplier
  double outlier_min_threshold_m = 0.008;  ///< completed: the outlier threshold is never below this
  std::int64_t min_object_points = 10;   ///< fewer after filtering: too_few_points
  double cutting_plane_distance_m = 0.007;
  double top_view_cos = 0.9;  ///< |cos(table normal, Z_C)| above this: top view
  double fingertip_width_m = 0.030;
  double area_radius_factor = 2.0;  ///< r = factor * fingertip width
  double area_shrink = 0.9;         ///< r = shrink * w_obj / 2 when w_obj <= 2r
  double voxel_factor = 0.5;        ///< voxel leaf = factor * fingertip width
  double normal_radius_m = 0.03;
  double max_amplitude_m = 0.177;  ///< grasperMaxAmplitude
  double w1 = 1.5;
  double w2 = 1.0;
  std::int64_t top_k = 1;
  bool original_filters = false;  ///< the original code's extra candidate filters (not in the paper)
  // grasp.method = completed (the first three: the paper's stages' filters when no line fits):
  double closure_mu = 0.3;               ///< pairs whose estimated normals are within atan(this) of the line
  double centre_max_distance_m = 0.015;  ///< ... and whose line passes this near the completed centroid
  double min_contact_height_m = 0.02;    ///< ... and whose contacts are this high above the table
  double mirror_max_angle_rad = 1.05;
  double mirror_angle_step_rad = 0.175;
  double mirror_max_offset_m = 0.15;
  double mirror_tolerance_m = 0.01;
  double mirror_max_violations = 0.10;
  double view_cell_rad = 0.003;
  std::int64_t line_directions = 18;  ///< lines through the centre searched over 180 degrees
  double line_normal_window_m = 0.02;  ///< hull edges this near a contact give its normal
  double line_contact_patch_m = 0.004;         ///< hull edges this near a contact: a fingertip's patch
  double line_contact_max_angle_rad = 0.5236;  ///< lines with a patch edge turned further than this are not kept
  double line_max_tilt_rad = 0.175;    ///< lines at most this steep to the table
  double line_width_weight_rad_per_m = 1.0;  ///< cost = worst closure angle + this x width
  std::int64_t line_planes = 5;               ///< cutting planes searched around the centre
  double line_plane_step_m = 0.01;            ///< between two of them, along the axis
  double line_offset_weight_rad_per_m = 5.0;  ///< cost per metre of a plane's offset from the centre
  double line_support_radius_m = 0.005;       ///< the line moves along the axis to its contacts' points this near
  double centre_slice_m = 0.005;              ///< slices of the volume whose centroid is the centre
  bool overhang_centre = true;  ///< ... its height the seen volume's where what is seen is held over what it hides
  bool clearance = true;                  ///< keep the best grasp whose hand clears the observed scene
  double clearance_margin_m = 0.004;      ///< ... the hand grown by this against the scene's points
  double clearance_self_margin_m = 0.002;  ///< ... the palm and pre-shape fingers by this against the object's own
  bool clearance_columns = true;          ///< ... each object standing as a solid down to the table
  std::int64_t clearance_candidates = 32; ///< ... trying at most this many grasps per object, best first
  bool level_lines = true;                ///< ... then lines in level slices through the centre (completed)
  double rests_on_lift_m = 0.01;          ///< the pick order: resting on another when this far above its bottom
  double occlusion_reach_m = 0.03;  ///< clearance: a contact line continued this far behind a neighbour is not used
  double clearance_step_m = 0.01;         ///< ... with the fingers tested every this far along the approach
};

/// Hand pose (paper, "Estimation of hand pose"). A profile (hand.profile) sets
/// the values below and grasp.max_amplitude_m, grasp.fingertip_width_m.
struct HandSettings {
  bool enabled = true;
  /// Assigning a profile's name in C++ is enough: compute_grasps() applies its
  /// values (as --set hand.profile=... does) when they were not applied yet.
  std::string profile = "allegro-left";
  /// The profile whose values these are (kept by apply_config / apply_override;
  /// not a configuration key). compute_grasps() applies `profile` when the two
  /// differ, provided no value of the profile was changed by hand since.
  std::string applied_profile = "allegro-left";
  std::string kind = "allegro";  ///< allegro (spherical tips, width-dependent back-off) or parallel (two pads)
  std::int64_t fingers = 3;      ///< allegro: 3 (the paper) or 4; parallel: 2
  bool left = true;              ///< left hand: mirrors the hand's y offsets
  double tip_radius_m = 0.012;   ///< fingertip sphere radius (0: flat pads)
  double finger_spacing_m = 0.0435;  ///< between neighbouring finger bases, across Y_H
  double tool_offset_m = 0.0;        ///< parallel: palm origin to the pads' midpoint along X_H
  Mat4 T_flange_palm = {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0.14052, 0, 0, 0, 1};  ///< Tz(0.14052) Rz(pi)
  double pregrasp_distance_m = 0.10;  ///< pre-grasp: further back along X_H
  double lift_m = 0.15;               ///< lift: raised along the table normal
  /// The palm as a box in the palm frame (Allegro URDF base_link collision box), for collision checks.
  std::array<double, 3> palm_box_centre_m = {-0.0093, 0.0, -0.0475};
  std::array<double, 3> palm_box_size_m = {0.0408, 0.113, 0.095};
  double preshape_clearance_m = 0.025;  ///< at the pre-shape each fingertip stands this far outside its contact
  double link_radius_m = 0.011;        ///< finger links as capsules of this radius (parallel: the pads' spheres)
};

/// The arm: a 7-DoF S-R-S arm (PA-10) with closed-form inverse kinematics.
struct ArmSettings {
  bool enabled = true;
  std::string model = "pa10-7c";
  std::array<double, 4> link_lengths_m = {0.317, 0.450, 0.480, 0.070};  ///< d_bs, d_se, d_ew, d_wt
  std::array<double, 7> joint_min_rad = {-3.08923, -1.58825, -3.03687, -2.39110, -4.45059, -2.87979, -4.45059};
  std::array<double, 7> joint_max_rad = {3.08923, 1.58825, 3.03687, 2.39110, 4.45059, 2.87979, 4.45059};
  /// Camera 0.3 m to the arm's left, 0.9 m above its base, turned 30 deg towards its front, 37 deg down.
  Mat4 T_base_camera = {-0.5, -0.5211871, 0.6916386, 0.0, -0.8660254, 0.3009075, -0.3993178, 0.3,
                        0.0,  -0.7986355, -0.6018150, 0.9, 0,          0,         0,          1};
  std::array<double, 7> rest_rad = {0.0, 0.5236, 0.0, 1.5708, 0.0, 1.0472, 0.0};
  double psi_step_rad = 0.0873;  ///< arm-angle sampling step inside the feasible intervals
  double margin_weight = 1.0;    ///< cost = norm(q - rest) - margin_weight x smallest joint-limit margin
};


struct ComputeSettings {
  std::int64_t threads = 0;  ///< objects (and grasps) in parallel; 0: one thread per core
};



struct Settings {
  InputSettings input;
  CropSettings crop;
  TableSettings table;
  ClusterSettings cluster;
  GraspSettings grasp;
  HandSettings hand;
  ArmSettings arm;
  TruthSettings truth;
  ComputeSettings compute;
  RenderSettings render;
  OutputSettings output;
};


/// Calls f(key, field, spec) for every configurable value. S is Settings or
/// const Settings; f is overloaded on the field types used above.
template <class S, class F>
void for_each_param(S& s, F&& f) {
  f("input.max_points", s.input.max_points,
    ParamSpec{"points", "Clouds with more points are refused before any allocation.", 1, 1e9});
  f("input.viewpoint", s.input.viewpoint,
    ParamSpec{"",
              "PCD VIEWPOINT: honour maps points into the sensor frame; ignore leaves them; auto honours it "
              "unless it puts the cloud behind the sensor.",
              -kInf,
              kInf,
              false,
              {"auto", "honour", "ignore"}});
  f("input.frame", s.input.frame,
    ParamSpec{"",
              "camera: points are in the camera frame (x right, y down, z forward); zup: points are in a "
              "z-up robot/table frame and input.T_zup_camera gives the camera pose in it.",
              -kInf,
              kInf,
              false,
              {"camera", "zup"}});
  f("input.T_zup_camera", s.input.T_zup_camera,
    ParamSpec{"m",
              "Camera pose in the z-up frame (row-major 4x4, maps camera coordinates into the z-up frame); "
              "used when input.frame is zup."});
  f("crop.min_x_m", s.crop.min_x_m, ParamSpec{"m", "Points with x below this (camera frame) are dropped."});
  f("crop.max_x_m", s.crop.max_x_m, ParamSpec{"m", "Points with x above this are dropped."});
  f("crop.min_y_m", s.crop.min_y_m, ParamSpec{"m", "Points with y below this are dropped."});
  f("crop.max_y_m", s.crop.max_y_m, ParamSpec{"m", "Points with y above this are dropped."});
  f("crop.min_z_m", s.crop.min_z_m, ParamSpec{"m", "Points nearer than this along the optical axis are dropped."});
  f("crop.max_z_m", s.crop.max_z_m,
    ParamSpec{"m", "Points farther than this along the optical axis are dropped (the paper's z-cut, 1.5 m)."});
  f("table.enabled", s.table.enabled,
    ParamSpec{"", "Find and remove the table plane; off: the whole cloud is one object (pre-segmented clouds)."});
  f("table.distance_threshold_m", s.table.distance_threshold_m,
    ParamSpec{"m", "RANSAC inlier distance; points up to this far above the plane count as table.", 0, 1, true});
  f("table.max_iterations", s.table.max_iterations,
    ParamSpec{"", "Upper bound on RANSAC hypotheses (fewer when the adaptive test stops earlier).", 1, 1e7});
  f("table.probability", s.table.probability,
    ParamSpec{"", "RANSAC stops once an all-inlier sample has been drawn with this probability.", 0, 1, true});
  f("table.sample_points", s.table.sample_points,
    ParamSpec{"points",
              "Hypotheses are scored on this many points drawn once with the seed; the winner is refined "
              "on all points.",
              3, 1e9});
  f("table.seed", s.table.seed,
    ParamSpec{"", "Seed of the RANSAC sampler (fixed: same input, same plane).", 0, 4294967295.0});
  f("table.min_inlier_fraction", s.table.min_inlier_fraction,
    ParamSpec{"", "A plane holding a smaller share of the cropped points is not a table.", 0, 1});
  f("table.max_below_fraction", s.table.max_below_fraction,
    ParamSpec{"",
              "A plane with a larger share of the cropped points beneath it (away from the camera) is a face of "
              "an isolated object, not a table.",
              0, 1});
  f("table.face_below_fraction", s.table.face_below_fraction,
    ParamSpec{"",
              "A plane with more of the cropped points behind it than in front of it, and more than this share "
              "behind it, is the front face of an isolated object, not a table (a table has the objects in front).",
              0, 1});
  f("table.max_tilt_rad", s.table.max_tilt_rad,
    ParamSpec{"rad",
              "A plane tilted more than this from up is a wall or an object face, not a table. Up is the z-up "
              "frame's +z (input.frame = zup); for camera-frame clouds, the tilt is measured from the camera's "
              "Y-Z plane (a camera without roll, looking at the table from the side or from above).",
              0, 1.5708});
  f("table.fallback_normal", s.table.fallback_normal,
    ParamSpec{"",
              "Table normal (camera frame, towards the camera) when no table is used or found; the paper's "
              "Y_C parallel to the table normal."});
  f("cluster.tolerance_m", s.cluster.tolerance_m,
    ParamSpec{"m", "Euclidean clustering: points closer than this join one object.", 0, 1, true});
  f("cluster.min_points", s.cluster.min_points, ParamSpec{"points", "Smaller clusters are not objects.", 1, 1e9});
  f("cluster.max_points", s.cluster.max_points, ParamSpec{"points", "Larger clusters are not objects.", 1, 1e9});
  f("cluster.method", s.cluster.method,
    ParamSpec{"", "euclidean: the paper's Euclidean clusters; convex: each Euclidean cluster split where its "
                  "surface folds inwards (touching objects meet in a valley; core/convex_split.hpp), on the image "
                  "grid of an organized cloud or the grid an unorganized one is projected onto; lccp: PCL's "
                  "LCCPSegmentation on SupervoxelClustering, for comparison (only in builds with PCL: "
                  "lib/lccp/).",
              -kInf, kInf, false, {"euclidean", "convex", "lccp"}});
  f("cluster.concavity_rad", s.cluster.concavity_rad,
    ParamSpec{"rad", "convex: a pixel is on a boundary when the normals cluster.normal_step_px before and after it "
                     "turn towards each other by more than this.",
              0, 3.1416, true});
  f("cluster.roughness_factor", s.cluster.roughness_factor,
    ParamSpec{"", "convex: a boundary's normals must also turn by more than this many times the cluster's roughness: "
                  "the median turn, over every other row of the cluster's pixels, between the normals "
                  "cluster.normal_step_px before and after each along its row and its column: on a rough or noisy "
                  "surface only a deeper valley cuts. 0: cluster.concavity_rad alone.",
              0, 10});
  f("cluster.normal_step_px", s.cluster.normal_step_px,
    ParamSpec{"px", "convex: distance, in pixels, from a pixel to the two normals compared.", 1, 50});
  f("cluster.normal_window_px", s.cluster.normal_window_px,
    ParamSpec{"px", "convex: pixel normals are averaged over this square window (1: none).", 1, 31});
  f("cluster.convex_cell_rad", s.cluster.convex_cell_rad,
    ParamSpec{"rad", "convex, unorganized clouds: their points are projected from the camera onto an image grid of "
                     "cells this wide (a Kinect pixel: 0.0019), the nearest point of each cell standing for it, and "
                     "split there as an organized cloud is; each point follows its cell.",
              0.0001, 0.05});
  f("cluster.hang_lift_m", s.cluster.hang_lift_m,
    ParamSpec{"m", "convex: a piece of the split that hangs joins the piece it touches most: its lowest points (2nd "
                   "percentile) lie this far above the lowest of a piece it touches, it rests on none, and below its "
                   "lower edge the camera sees the table in at least a quarter of its columns (a mug's handle). 0 "
                   "turns off both rejoining rules (this and cluster.top_face_share's).",
              0, 1});
  f("cluster.overhang_radius_m", s.cluster.overhang_radius_m,
    ParamSpec{"m", "convex: a piece that would hang (cluster.hang_lift_m) stays apart when the table the camera sees "
                   "below its lower edge lies under the piece itself (one of its points within this distance of it, "
                   "across the table's normal) in at least cluster.overhang_share of those columns: a lying ball or "
                   "can, or a box beside another object, rests on the table its own body hides; a mug's handle does "
                   "not. 0 turns the test off.",
              0, 0.1});
  f("cluster.overhang_share", s.cluster.overhang_share,
    ParamSpec{"", "convex: see cluster.overhang_radius_m; 0 keeps every piece that would hang apart.", 0, 1});
  f("cluster.top_face_rad", s.cluster.top_face_rad,
    ParamSpec{"rad", "convex: a piece of the split resting on another (its lowest points within cluster.tolerance_m of "
                     "that one's highest) stays apart only when the top of the one below (its highest "
                     "cluster.tolerance_m) has normals within this angle of the table's in at least "
                     "cluster.top_face_share of its points: objects stand on faces; a figure's head on its body meets "
                     "none, and joins it.",
              0, 1.5708});
  f("cluster.top_face_share", s.cluster.top_face_share,
    ParamSpec{"", "convex: see cluster.top_face_rad; 0 keeps every resting piece apart.", 0, 1});
  f("cluster.step_min_m", s.cluster.step_min_m,
    ParamSpec{"m", "convex: objects stacked flush (issue 36). In level bands of 5 mm up from the table, a cluster's "
                   "outline (its leftmost and rightmost points across the view, its nearest along it: 2nd and 98th "
                   "percentiles) is cut at the band where one of them steps by this much or more between a plateau "
                   "below and one above (cluster.step_plateau_m, cluster.step_flatness_m); the largest step first, "
                   "then each part again, each piece at least cluster.min_points. A figure whose head is wider than "
                   "its body is cut too. 0 turns the cut off.",
              0, 1});
  f("cluster.step_plateau_m", s.cluster.step_plateau_m,
    ParamSpec{"m", "convex: see cluster.step_min_m; the height of the plateaus on either side of a step, every 5 mm "
                   "band in them seen (15 points or more).",
              0.005, 1});
  f("cluster.step_flatness_m", s.cluster.step_flatness_m,
    ParamSpec{"m", "convex: see cluster.step_min_m; a plateau's outline varies by at most this.", 0, 0.1});
  f("cluster.flat_max_m", s.cluster.flat_max_m,
    ParamSpec{"m", "convex, organized clouds: flat things side by side (issue 36). A cluster whose points all but 2% lie "
                   "within this of the table is cut between its level tops (regions of 50 pixels or more whose 5 x 5 "
                   "median heights change by under 0.6 mm from pixel to pixel) where their heights differ by "
                   "cluster.flat_step_m or more; its other pixels join the nearest top, each piece at least "
                   "cluster.min_points. 0 turns the cut off.",
              0, 1});
  f("cluster.flat_step_m", s.cluster.flat_step_m,
    ParamSpec{"m", "convex: see cluster.flat_max_m; level tops this far apart in height are different things.",
              0.0005, 1});
  f("cluster.low_flat_max_m", s.cluster.low_flat_max_m,
    ParamSpec{"m",
              "convex, organized clouds: a flat thing under or beside a taller one (a coaster under a cup, a card "
              "against a can; issue 36). In a cluster with more than 2% of its points above cluster.flat_max_m and "
              "above this and cluster.flat_step_m, the largest "
              "level top this low or lower (3 x 3 median heights), cluster.flat_step_m or more above the table, "
              "of 2 x cluster.min_points pixels or more, is cut off with the pixels reached from it no higher "
              "than it and cluster.flat_step_m, each piece at least cluster.min_points. 0 turns the cut off.",
              0, 1});
  f("cluster.lccp_voxel_m", s.cluster.lccp_voxel_m,
    ParamSpec{"m", "lccp: voxel size of PCL's supervoxels (the octree's leaf).", 0.001, 1});
  f("cluster.lccp_seed_m", s.cluster.lccp_seed_m,
    ParamSpec{"m", "lccp: seed spacing of PCL's supervoxels (about their size).", 0.001, 1});
  f("cluster.lccp_concavity_rad", s.cluster.lccp_concavity_rad,
    ParamSpec{"rad", "lccp: LCCP's concavity tolerance; supervoxels meeting at a concave angle beyond it stay "
                     "apart.",
              0, 3.1416});
  f("cluster.join_gap_m", s.cluster.join_gap_m,
    ParamSpec{"m", "completed: clusters whose shadows on the table (the convex hulls of their points dropped onto it) "
                   "come within this distance of each other without overlapping, and that touch in the camera's view, "
                   "are one object the view cut in two (core/footprints.hpp); 0 turns it off. The paper's and the "
                   "original code's methods keep the paper's clusters.",
              0, 0.1});
  f("cluster.join_lift_m", s.cluster.join_lift_m,
    ParamSpec{"m", "completed: clusters whose shadows overlap, and that touch in the camera's view, are one object when the upper "
                   "one's lowest point lies at least this far above the lower one's highest: the upper part hides the "
                   "surface that carries it (a figure's head over its body). An object resting on another meets the "
                   "visible top of the one below, and stays apart. 0 turns this off; cluster.join_gap_m = 0 turns "
                   "off both.",
              0, 0.1});
  f("grasp.outlier_neighbours", s.grasp.outlier_neighbours,
    ParamSpec{"points", "Statistical outlier removal: neighbours in each point's mean distance; 0 disables it.", 0,
              1000});
  f("grasp.outlier_stddev", s.grasp.outlier_stddev,
    ParamSpec{"", "Statistical outlier removal: points farther than mean + this x std-dev are dropped.", 0, 100, true});
  f("grasp.outlier_min_threshold_m", s.grasp.outlier_min_threshold_m,
    ParamSpec{"m", "completed: statistical outlier removal never drops a point whose mean distance to its "
                   "neighbours is at most this (the paper's relative threshold removes a face the camera sees at a "
                   "grazing angle, sparser than the rest, whole); 0: the paper's threshold alone.",
              0, 0.1});
  f("grasp.min_object_points", s.grasp.min_object_points,
    ParamSpec{"points", "Objects with fewer points after outlier removal get status too_few_points.", 3, 1e9});
  f("grasp.cutting_plane_distance_m", s.grasp.cutting_plane_distance_m,
    ParamSpec{"m", "Cutting cloud D: object points within this distance of the cutting plane (paper: 7 mm).", 0, 1,
              true});
  f("grasp.top_view_cos", s.grasp.top_view_cos,
    ParamSpec{"", "Top view when |cos| of the angle between table normal and optical axis exceeds this.", 0, 1});
  f("grasp.fingertip_width_m", s.grasp.fingertip_width_m,
    ParamSpec{"m", "The paper's fingerTipWidth: sets the grasp-area radius and the voxel size.", 0, 1, true});
  f("grasp.area_radius_factor", s.grasp.area_radius_factor,
    ParamSpec{"", "Grasp-area radius r = factor x fingertip width (paper: 2).", 0, 100, true});
  f("grasp.area_shrink", s.grasp.area_shrink,
    ParamSpec{"", "When w_obj <= 2r, r = shrink x w_obj / 2 (paper: 0.9; original code: 0.7).", 0, 1, true});
  f("grasp.voxel_factor", s.grasp.voxel_factor,
    ParamSpec{"", "Voxel leaf of the grasp areas = factor x fingertip width (paper: 0.5).", 0, 100, true});
  f("grasp.normal_radius_m", s.grasp.normal_radius_m,
    ParamSpec{"m", "Neighbourhood radius of normals and curvature (Pauly) at each candidate contact.", 0, 1, true});
  f("grasp.max_amplitude_m", s.grasp.max_amplitude_m,
    ParamSpec{"m", "grasperMaxAmplitude: contact pairs farther apart are discarded.", 0, 10, true});
  f("grasp.w1", s.grasp.w1,
    ParamSpec{"", "Weight of r1 (distance to the cutting plane, perpendicularity).", 0, 1000, true});
  f("grasp.w2", s.grasp.w2, ParamSpec{"", "Weight of r2 (curvature, antipodality).", 0, 1000, true});
  f("grasp.top_k", s.grasp.top_k, ParamSpec{"", "Grasps kept per object, best first.", 1, 10000});
  f("grasp.method", s.grasp.method,
    ParamSpec{"",
              "completed (the default, ours): the hidden side completed by symmetry, the grasp the most antipodal "
              "line through the completed centre in the cutting plane (README, \"Bundled object set\"); paper: the "
              "published method; original: with the original code's filters (as grasp.original_filters).",
              -kInf,
              kInf,
              false,
              {"paper", "original", "completed"}});
  f("grasp.closure_mu", s.grasp.closure_mu,
    ParamSpec{"", "completed, when no line through the centre fits (the paper's stages then run): keep pairs whose "
                  "estimated normals lie within atan(this) of the contact line.",
              0, 10,
              true});
  f("grasp.centre_max_distance_m", s.grasp.centre_max_distance_m,
    ParamSpec{"m", "completed, when no line fits: keep pairs whose line passes this near the completed object's "
                   "centroid.",
              0, 1, true});
  f("grasp.min_contact_height_m", s.grasp.min_contact_height_m,
    ParamSpec{"m", "completed, when no line fits: keep pairs whose contacts are at least this high above the table.",
              0, 1});
  f("grasp.mirror_max_angle_rad", s.grasp.mirror_max_angle_rad,
    ParamSpec{"rad", "completed: mirror-plane normals searched within this of the horizontal view direction.", 0,
              1.5708});
  f("grasp.mirror_angle_step_rad", s.grasp.mirror_angle_step_rad,
    ParamSpec{"rad", "completed: step of that search.", 0.01, 1.5708, true});
  f("grasp.mirror_max_offset_m", s.grasp.mirror_max_offset_m,
    ParamSpec{"m", "completed: mirror planes searched up to this far behind the visible centroid.", 0, 1});
  f("grasp.mirror_tolerance_m", s.grasp.mirror_tolerance_m,
    ParamSpec{"m", "completed: a mirrored point this far in front of the measured depth contradicts the view.", 0,
              1});
  f("grasp.mirror_max_violations", s.grasp.mirror_max_violations,
    ParamSpec{"", "completed: share of mirrored points allowed to contradict the view.", 0, 1});
  f("grasp.view_cell_rad", s.grasp.view_cell_rad,
    ParamSpec{"rad", "completed: cell of the image-plane depth grid the view test uses (about 2 pixels of a "
                     "640x480 camera; the grid spans at most +-2 in x/z and y/z: 64 MB at the smallest cell).",
              0.001, 0.1, true});
  f("grasp.line_directions", s.grasp.line_directions,
    ParamSpec{"", "completed: lines through the centre searched for p1, p2 over 180 degrees of the cutting plane.",
              1, 360});
  f("grasp.line_normal_window_m", s.grasp.line_normal_window_m,
    ParamSpec{"m", "completed: the cross-section hull's edges this near a contact, along its perimeter, average "
                   "into the contact's normal.",
              0.0005, 0.1, true});
  f("grasp.line_contact_patch_m", s.grasp.line_contact_patch_m,
    ParamSpec{"m",
              "completed: the cross-section hull's edges this near a contact, along its perimeter, are its "
              "fingertip's patch; a line is not kept where a patch's edge normal turns further than "
              "grasp.line_contact_max_angle_rad from it (a box's corner). 0: no test.",
              0, 0.1});
  f("grasp.line_contact_max_angle_rad", s.grasp.line_contact_max_angle_rad,
    ParamSpec{"rad",
              "completed: a line is not kept where an edge normal of a contact's patch "
              "(grasp.line_contact_patch_m) lies further than this from it.",
              0, 1.5708});
  f("grasp.line_max_tilt_rad", s.grasp.line_max_tilt_rad,
    ParamSpec{"rad", "completed: lines through the centre at most this steep to the table.", 0, 1.5708});
  f("grasp.line_width_weight_rad_per_m", s.grasp.line_width_weight_rad_per_m,
    ParamSpec{"rad/m", "completed: a line's cost is its larger closure angle plus this x its width (of two "
                       "equally antipodal lines, the narrower wins).",
              0, 100});
  f("grasp.line_planes", s.grasp.line_planes,
    ParamSpec{"", "completed: cutting planes searched for the line, the centre's, then 1, -1, 2, -2 ... "
                  "grasp.line_plane_step_m along the main axis (1: the centre's only).",
              1, 21});
  f("grasp.line_plane_step_m", s.grasp.line_plane_step_m,
    ParamSpec{"m", "completed: distance between two cutting planes searched for the line.", 0.001, 0.1});
  f("grasp.line_offset_weight_rad_per_m", s.grasp.line_offset_weight_rad_per_m,
    ParamSpec{"rad/m", "completed: a line's cost grows by this x its cutting plane's distance from the centre "
                       "(a plane off the centre must hold better to win).",
              0, 1000});
  f("grasp.line_support_radius_m", s.grasp.line_support_radius_m,
    ParamSpec{"m", "completed: the kept line moves along the main axis to the mean height of the cutting cloud's "
                   "points within this distance (in the cutting plane) of its contacts, where the fingertips "
                   "touch (a neck above a shoulder: the slab's hull is the shoulder's); 0 keeps it in its plane.",
              0, 0.05});
  f("grasp.centre_slice_m", s.grasp.centre_slice_m,
    ParamSpec{"m", "completed: the object's centre across the table is the centroid of its volume, taken as "
                   "slices this thick, each the convex hull of the shadow of everything above it.",
              0.001, 0.1});
  f("grasp.overhang_centre", s.grasp.overhang_centre,
    ParamSpec{"",
              "completed, an object the mirror completed: where no point of it lies in the 2 cm above half its "
              "height and nothing stands in front of points 2 cm below the lowest it saw of it (the camera sees "
              "past them, or a surface at most 2 cm in front of them: what it rests on), what is seen is held "
              "over a part it hides from the camera (a drill's body over its grip) or over another object (a "
              "box on a narrower one), and the centre is at the "
              "height of the centroid of the seen volume (each slice the hull of the points within 2 cm above "
              "it) instead of half way up, which lies in the air. false: always half way up."});
  f("grasp.clearance", s.grasp.clearance,
    ParamSpec{"", "Keep each object's best grasps whose hand (palm box, finger links, tips along their closing paths, "
                  "and all of it along the approach from the pre-grasp) clears the observed scene: the other "
                  "objects' points, their mirrored hidden sides (completed) and the table, the object's own points "
                  "for the palm and the fingers at the pre-shape; none: status blocked. Objects lower than the hand "
                  "closes on: too_flat. Off: the paper's (each object's best grasp, its hand unchecked)."});
  f("grasp.clearance_margin_m", s.grasp.clearance_margin_m,
    ParamSpec{"m", "The hand is grown by this against the scene's points (sensor noise, a point's spacing).", 0,
              0.05});
  f("grasp.clearance_self_margin_m", s.grasp.clearance_self_margin_m,
    ParamSpec{"m",
              "The palm and the fingers at the pre-shape (at the grasp and along the approach) are grown by this "
              "against the grasped object's own points, seen and mirrored (at most grasp.clearance_margin_m; "
              "the tips' closing paths are meant to meet it and are not tested against it).",
              0, 0.05});
  f("grasp.clearance_columns", s.grasp.clearance_columns,
    ParamSpec{"", "With grasp.clearance: every object (the grasped one too) stands as a solid from its seen and "
                  "mirrored points down to the table: on the rim of its footprint (5 mm cells on the table), "
                  "points every 1 cm below its highest point. What the target hides of a neighbour, and the "
                  "space under an object's own overhang, then count as taken."});
  f("grasp.clearance_candidates", s.grasp.clearance_candidates,
    ParamSpec{"", "Grasps tried per object, best first (completed: lines through the centre; paper: ranked pairs).",
              1, 1000});
  f("grasp.level_lines", s.grasp.level_lines,
    ParamSpec{"", "completed, with grasp.clearance: after the lines across the main axis, the best "
                  "grasp.clearance_candidates lines of grasp.line_planes level slices (parallel to the table) "
                  "through the centre are tried, for an object whose cutting plane is steeper than "
                  "grasp.line_max_tilt_rad (one lying down: held along its axis, or across it from above) when no "
                  "hand across its axis clears the scene, or no line across it fits (a flat thing, a wide one)."});
  f("grasp.rests_on_lift_m", s.grasp.rests_on_lift_m,
    ParamSpec{"m", "The pick order: an object rests on another, and is picked before it, when their shadows on the "
                   "table overlap and its lowest point lies at least this far above the other's lowest (rests_on).",
              0, 1});
  f("grasp.occlusion_reach_m", s.grasp.occlusion_reach_m,
    ParamSpec{"m", "With grasp.clearance: a grasp whose contact line, continued beyond either contact at every "
                   "grasp.clearance_step_m up to this far, passes behind another object's seen surface (more than "
                   "grasp.mirror_tolerance_m nearer the camera) is not used: the object may go on behind that "
                   "neighbour, and the fingers would start inside it. The neighbour counts as in the way "
                   "(blocked_by, the pick order). 0 turns the test off.",
              0, 0.2});
  f("grasp.clearance_step_m", s.grasp.clearance_step_m,
    ParamSpec{"m", "The fingers are tested at poses this far apart from the grasp back to the pre-grasp (the palm as "
                   "the box it sweeps).",
              0.001, 0.1});
  f("grasp.original_filters", s.grasp.original_filters,
    ParamSpec{"",
              "Apply the original implementation's filters, which the paper does not describe: candidates no "
              "nearer the centroid than their initial point, pairs no narrower than the initial points, r1 >= 1 "
              "and r2 >= 1 (see README, differences)."});
  f("hand.enabled", s.hand.enabled,
    ParamSpec{"", "Compute palm frames, fingertip targets and pre-shapes for every grasp (and arm targets if on)."});
  f("hand.profile", s.hand.profile,
    ParamSpec{"",
              "Hand profile: selecting one applies its hand.* values and grasp.max_amplitude_m, "
              "grasp.fingertip_width_m (config/hands/NAME.json); other values of the same configuration apply on "
              "top.",
              -kInf,
              kInf,
              false,
              {"allegro-left", "allegro-right", "robotiq-2f-85", "robotiq-2f-140", "franka-hand"}});
  f("hand.kind", s.hand.kind,
    ParamSpec{"",
              "allegro: spherical tips, back-off c(w) from the Allegro calibration; parallel: two pads, fixed "
              "hand.tool_offset_m.",
              -kInf,
              kInf,
              false,
              {"allegro", "parallel"}});
  f("hand.fingers", s.hand.fingers,
    ParamSpec{"", "Fingers in the grasp (paper, Figure 4): 2 (parallel), 3 or 4 (allegro).", 2, 4});
  f("hand.left", s.hand.left, ParamSpec{"", "A left hand (the paper's): mirrors the hand's y offsets and spread."});
  f("hand.tip_radius_m", s.hand.tip_radius_m,
    ParamSpec{"m", "Fingertip sphere radius: tip centres sit this far outside the contacts (0: flat pads).", 0, 0.1});
  f("hand.finger_spacing_m", s.hand.finger_spacing_m,
    ParamSpec{"m", "Spacing of neighbouring fingertips across Y_H when two or three fingers wrap q2.", 0, 0.2});
  f("hand.tool_offset_m", s.hand.tool_offset_m,
    ParamSpec{"m", "Parallel grippers: distance along X_H from the palm frame to the midpoint of the pads.", 0, 1});
  f("hand.T_flange_palm", s.hand.T_flange_palm,
    ParamSpec{"m", "Mount: the palm frame O_H in the arm's flange frame (row-major 4x4)."});
  f("hand.pregrasp_distance_m", s.hand.pregrasp_distance_m,
    ParamSpec{"m", "Pre-grasp pose: this much further back along X_H (paper: 10 cm).", 0, 1});
  f("hand.lift_m", s.hand.lift_m,
    ParamSpec{"m", "Lift pose: the grasp pose raised this much along the table normal (paper: 15 cm).", 0, 1});
  f("hand.palm_box_centre_m", s.hand.palm_box_centre_m,
    ParamSpec{"m", "Centre of the palm's collision box in the palm frame (Allegro: its URDF base_link box).", -1, 1});
  f("hand.palm_box_size_m", s.hand.palm_box_size_m,
    ParamSpec{"m", "Size of the palm's collision box along X_H, Y_H, Z_H (Allegro: 0.0408 x 0.113 x 0.095).", 0, 1});
  f("hand.preshape_clearance_m", s.hand.preshape_clearance_m,
    ParamSpec{"m", "At the pre-shape (and on the approach) each fingertip stands this far outside its contact (at most "
                   "the hand's widest: the Allegro's calibration ends at 0.202 m between tip centres); the palm is "
                   "placed so that the pre-shape's tips lie on the contact line, symmetric about the contacts.",
              0, 0.1});
  f("hand.link_radius_m", s.hand.link_radius_m,
    ParamSpec{"m", "The fingers' links as capsules of this radius in the collision tests (Allegro: its URDF's links "
                   "are 19.6 x 27.5 mm boxes); parallel grippers: each pad a sphere of this radius.",
              0, 0.1});
  f("arm.enabled", s.arm.enabled,
    ParamSpec{"", "Solve the arm's inverse kinematics for the pre-grasp, grasp and lift of every grasp."});
  f("arm.model", s.arm.model,
    ParamSpec{"", "Arm geometry preset: selecting one applies its arm.link_lengths_m.", -kInf, kInf, false,
              {"pa10-7c", "pa10-mhi"}});
  f("arm.link_lengths_m", s.arm.link_lengths_m,
    ParamSpec{"m", "d_bs (base to shoulder), d_se (shoulder to elbow), d_ew (elbow to wrist), d_wt (wrist to flange)."});
  f("arm.joint_min_rad", s.arm.joint_min_rad,
    ParamSpec{"rad", "Lower joint limits S1 S2 S3 E1 E2 W1 W2 (PA-10: -177 -91 -174 -137 -255 -165 -255 deg)."});
  f("arm.joint_max_rad", s.arm.joint_max_rad,
    ParamSpec{"rad", "Upper joint limits S1 S2 S3 E1 E2 W1 W2 (PA-10: 177 91 174 137 255 165 255 deg)."});
  f("arm.T_base_camera", s.arm.T_base_camera,
    ParamSpec{"m",
              "Camera pose in the arm's base frame (row-major 4x4, maps camera coordinates into the base frame); "
              "the default puts the camera beside the arm (0.3 m to its left, 0.9 m up, turned 30 deg towards the arm's "
              "front, 37 deg down), as in the paper's Figure 1."});
  f("arm.rest_rad", s.arm.rest_rad,
    ParamSpec{"rad", "Rest posture: of all solutions of the grasp, the one nearest this wins."});
  f("arm.psi_step_rad", s.arm.psi_step_rad,
    ParamSpec{"rad", "Arm-angle sampling step inside each exact feasible interval (then refined).", 0.001, 1});
  f("arm.margin_weight", s.arm.margin_weight,
    ParamSpec{"", "Solution cost = norm(q - reference) - this x the smallest joint-limit margin (rad).", 0, 100});
  for_each_truth_param(s.truth, f);
  f("compute.threads", s.compute.threads,
    ParamSpec{"", "Threads for one cloud (0: one per core): its clustering, its objects, and each object's "
                  "outlier filter when there are fewer objects than threads; the output is the same for any count. "
                  "batch -j N above 1 runs each cloud on one thread.",
              0, 1024});
  for_each_render_param(s.render, f);
  for_each_output_param(s.output, f);
}

/// Checks the rules that involve several values (min <= max, rigid frames, a
/// hand profile's name); throws ConfigError. Every
/// compute_grasps() call runs it. Single values are checked where they are set
/// (apply_config, apply_override).
void validate(const Settings& settings);

}  // namespace geograsp
