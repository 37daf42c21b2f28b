// Ours: a contact line that runs on behind another object. In clutter a neighbour nearer the camera
// hides part of the object it stands beside; the completion (completion.hpp) then ends the object at
// what the camera saw, and a line whose contact lies at that edge holds a width the true object does
// not have: its fingers start inside the hidden part. Continued beyond each contact, such a line
// passes behind the neighbour's seen surface. Where it passes behind the object's own surface, or
// where the camera sees past it, the completion speaks for it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "geograsp/result.hpp"

namespace geograsp {

/// The seen objects' points by view direction (x/z, y/z in cells of cell_rad): per cell the
/// nearest point's depth and its object. Memory grows with the points, not with the cells.
class ViewOwners {
 public:
  /// points_camera with owners[i] >= 0 (an object's id) are kept; the others are not occluders.
  ViewOwners(const std::vector<Vec3>& points_camera, const std::vector<int>& owners, float cell_rad);
  /// The object whose seen surface lies more than tolerance_m nearer the camera than p along the
  /// ray through p, or -1: nothing seen there, or nothing nearer.
  int in_front_of(const Vec3& p, float tolerance_m) const;

 private:
  std::uint64_t key(const Vec3& p, bool& ok) const;
  float cell_;
  std::vector<std::uint64_t> keys_;  // ascending, one per seen cell
  std::vector<float> z_;
  std::vector<int> owner_;
};

/// The first object other than `self` behind which the line through the contacts, continued beyond
/// either contact at every step_m up to reach_m, passes (the first contact's side first); -1: none.
int hidden_behind(const ViewOwners& view, const std::array<Vec3, 2>& contacts, int self, double reach_m,
                  double step_m, double tolerance_m);

}  // namespace geograsp
