// The bundled object set: the 27 objects of the paper's Table 1 (and five YCB
// meshes) as primitives or composites of primitives, their resting poses, a
// depth sensor model like the paper's RealSense SR300, and the ground truth
// written beside every rendered cloud.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "shapes/raycast.hpp"

namespace geograsp::synth {

struct ObjectModel {
  std::string name;             ///< "milk", "coke", ...
  std::string category;         ///< box, cylinder, sphere, complex, mesh
  Eigen::Vector3d size_m;       ///< bounding size standing: width (x), depth (y), height (z)
  std::vector<Shape> parts;     ///< T_world_shape of each part is T_object_part
  std::string mesh_file;        ///< mesh objects: the OBJ file
  int poses = 6;                ///< resting poses in the set
};

/// The objects of Table 1 (sizes from the table) and the YCB meshes found in
/// `mesh_dir` (none when empty). Throws InputError for an unreadable mesh.
std::vector<ObjectModel> catalogue(const std::string& mesh_dir);

struct Pose {
  std::string name;                 ///< "standing", "lying_x", ...
  Eigen::Isometry3d T_world_object;  ///< resting on the table z = 0, centred over the origin
};
std::vector<Pose> resting_poses(const ObjectModel& object);
/// T_world_object for rotation R resting on z = 0 with its footprint centred at (x, y).
Eigen::Isometry3d rest(const ObjectModel& object, const Eigen::Matrix3d& R, double x = 0, double y = 0);

/// Depth sensor model (README, "Bundled object set"): range, noise growing with
/// the square of the depth, depth quantization, no returns at grazing angles
/// or along depth discontinuities.
struct Sensor {
  bool enabled = true;                 ///< false: exact depths, every hit kept
  double noise_m_per_m2 = 0.0012;      ///< depth noise sigma = this x z^2
  double quantization_m_per_m2 = 0.0005;  ///< disparity step (1/m): depth steps of this x z^2
  double grazing_max_rad = 1.3963;     ///< 80 degrees between ray and surface normal
  double edge_jump_m = 0.02;           ///< a 4-neighbour this much deeper or missing: no return
  double min_range_m = 0.2, max_range_m = 1.5;
  std::uint64_t seed = 1;
};

struct Placed {
  const ObjectModel* model = nullptr;
  Eigen::Isometry3d T_world_object = Eigen::Isometry3d::Identity();
  std::string pose;
  std::string group;  ///< what kind of case it is, when a set tells them apart (pairs: twin, different, alone)
  Placed() = default;
  Placed(const ObjectModel* m, const Eigen::Isometry3d& T, std::string pose_name, std::string group_name = "")
      : model(m), T_world_object(T), pose(std::move(pose_name)), group(std::move(group_name)) {}
};

/// The camera beside the robot, looking down at the table: `distance_m` from
/// `target`, `elevation_rad` above the table plane, from world -y.
Camera side_camera(const Eigen::Vector3d& target, double distance_m, double elevation_rad);
/// Straight down from `height_m` above the table.
Camera top_camera(const Eigen::Vector3d& target, double height_m);

/// Renders an organized cloud in the camera frame with labels 0 (none), 1
/// (table), 2 + k (object k).
Cloud render_scene(const Camera& camera, const std::vector<Placed>& objects, const Table& table, const Sensor& sensor);

/// The ground truth of a rendered scene (schema geograsp-truth/1). Mesh files
/// are named by file and `mesh_dir`, the mesh folder relative to the truth file's folder.
nlohmann::json truth_json(const Camera& camera, const std::vector<Placed>& objects, const Table& table,
                          const Sensor& sensor, const std::string& mesh_dir);

/// Keeps the window of the image around the labelled objects (plus `margin_px`);
/// `camera`'s principal point moves with it. With `table_ring_px` >= 0, table
/// pixels farther than that from every object pixel become "no return".
Cloud crop_to_objects(const Cloud& cloud, Camera& camera, int margin_px, int table_ring_px = -1);

/// Points on an object's surface (object frame), about `spacing_m` apart: where
/// rays from the six faces of its bounding box meet it.
std::vector<Eigen::Vector3d> surface_samples(const ObjectModel& object, double spacing_m = 0.003);

/// The smallest distance between two placed objects' surfaces (negative: they
/// overlap), from each one's surface samples (object frame) to the other's shape.
double object_gap(const Placed& a, const std::vector<Eigen::Vector3d>& a_samples, const Placed& b,
                  const std::vector<Eigen::Vector3d>& b_samples);

/// A cluttered table (geograsp-synth clutter): 3-6 objects of the catalogue in
/// random resting poses and yaws, drawn from `seed`, inside x, y within
/// +-half_extent_m; each placed touching an earlier one (a gap of 2-6 mm) with
/// probability `touching`, else at least 1.5 cm from every other. Deterministic.
std::vector<Placed> clutter_scene(const std::vector<ObjectModel>& catalogue, std::uint64_t seed, double touching = 0.4,
                                  const Eigen::Vector2d& half_extent_m = Eigen::Vector2d(0.22, 0.16));

/// Stacks (geograsp-synth stacks, issue 36): 1-2 stacks of 2-4 objects, each
/// resting flush (0.5 mm) on the flat top of the one below (boxes in any pose,
/// cylinders and YCB cans and boxes standing; the one above overhanging the top
/// by at most 2 cm, a stack at most 0.35 m high), and 0-2 objects standing alone,
/// at least 1.5 cm from everything else. Deterministic in `seed`.
std::vector<Placed> stack_scene(const std::vector<ObjectModel>& catalogue, std::uint64_t seed,
                                const Eigen::Vector2d& half_extent_m = Eigen::Vector2d(0.2, 0.14));

/// Flat things for piles: a lid (10 cm across, 8 mm), a notebook (15 x 11 x 1.2 cm), a tray (12 x 9 x
/// 1.5 cm) and a card box (9 x 6 x 1 cm), each in one pose, lying flat.
std::vector<ObjectModel> flat_things();

/// Piles (geograsp-synth piles, issue 36): 10-20 objects, 2-4 of them flat things, as clutter_scene
/// places them but about 80% touching an earlier one (2-6 mm). Deterministic in `seed`.
std::vector<Placed> pile_scene(const std::vector<ObjectModel>& catalogue, const std::vector<ObjectModel>& flats,
                               std::uint64_t seed, const Eigen::Vector2d& half_extent_m = Eigen::Vector2d(0.24, 0.17));

/// Flush pairs (geograsp-synth pairs, issue 36): 1-3 pairs of boxes of the catalogue in one pose and
/// yaw, a level face of one against the other's, 0.5-1 mm apart (the same box twice in 40% of them:
/// their faces flush and level), and 0-1 box alone; at least 1.5 cm between pairs. Deterministic.
std::vector<Placed> pair_scene(const std::vector<ObjectModel>& catalogue, std::uint64_t seed,
                               const Eigen::Vector2d& half_extent_m = Eigen::Vector2d(0.2, 0.14));

/// Centre of mass (uniform density) of an object, object frame.
Eigen::Vector3d centre_of_mass(const ObjectModel& object);

}  // namespace geograsp::synth
