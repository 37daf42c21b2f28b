// Triangle meshes for the virtual camera: a Wavefront OBJ reader, a bounding
// volume hierarchy for ray casting, and the closest surface point.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace geograsp::synth {

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();  ///< bounding box

  /// Reads the vertices and faces of an OBJ file (polygons are fanned into
  /// triangles); throws InputError. Builds the hierarchy.
  static Mesh read_obj(const std::string& path);
  void build();  ///< (re)builds the hierarchy after changing vertices or faces

  /// Nearest hit along o + t d (t > 0): t, or a negative value; the face's unit normal in `normal`.
  double intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d& normal) const;
  /// Distance to the nearest surface point, and that face's outward normal.
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d& normal) const;
  /// Centroid of the enclosed volume (divergence theorem) and the volume.
  Eigen::Vector3d volume_centroid(double* volume = nullptr) const;

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int first = 0, count = 0, left = -1, right = -1;  // a leaf when count > 0
  };
  std::vector<Node> nodes_;
  std::vector<int> order_;  // face indices, leaves reference ranges of it
  int build_node(int first, int count);
};

}  // namespace geograsp::synth
