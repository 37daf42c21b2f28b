#include "robot/occlusion.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/radix_sort.hpp"

namespace geograsp {

std::uint64_t ViewOwners::key(const Vec3& p, bool& ok) const {
  ok = is_finite(p) && p.z() > 0.05f;
  if (!ok) return 0;
  // Directions beyond +-2 (63 degrees off the axis) are no camera's: clamped, as ViewDepth's grid.
  const float u = std::clamp(p.x() / p.z(), -2.0f, 2.0f), v = std::clamp(p.y() / p.z(), -2.0f, 2.0f);
  const auto cu = std::uint64_t(std::floor((u + 2.0f) / cell_)), cv = std::uint64_t(std::floor((v + 2.0f) / cell_));
  return (cu << 32) | cv;
}

ViewOwners::ViewOwners(const std::vector<Vec3>& points_camera, const std::vector<int>& owners, float cell_rad)
    : cell_(cell_rad) {
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> index;
  for (std::size_t i = 0; i < points_camera.size() && i < owners.size(); ++i) {
    bool ok = false;
    const std::uint64_t k = key(points_camera[i], ok);
    if (ok && owners[i] >= 0) keys.push_back(k), index.push_back(std::uint32_t(i));
  }
  detail::radix_sort(keys, index);  // stable: within a cell, in input order
  for (std::size_t a = 0; a < keys.size();) {
    std::size_t b = a, nearest = a;
    for (; b < keys.size() && keys[b] == keys[a]; ++b)
      if (points_camera[index[b]].z() < points_camera[index[nearest]].z()) nearest = b;
    keys_.push_back(keys[a]);
    z_.push_back(points_camera[index[nearest]].z());
    owner_.push_back(owners[index[nearest]]);
    a = b;
  }
}

int ViewOwners::in_front_of(const Vec3& p, float tolerance_m) const {
  bool ok = false;
  const std::uint64_t k = key(p, ok);
  if (!ok) return -1;
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), k);
  if (it == keys_.end() || *it != k) return -1;
  const std::size_t c = std::size_t(it - keys_.begin());
  return z_[c] < p.z() - tolerance_m ? owner_[c] : -1;
}

int hidden_behind(const ViewOwners& view, const std::array<Vec3, 2>& contacts, int self, double reach_m,
                  double step_m, double tolerance_m) {
  const Vec3 line = contacts[1] - contacts[0];
  if (!(reach_m > 0) || !(step_m > 0) || !(line.norm() > 1e-6f)) return -1;
  const Vec3 u = line.normalized();
  const int steps = int(std::min(1000.0, std::floor(reach_m / step_m + 1e-9)));
  for (int side = 0; side < 2; ++side)
    for (int k = 1; k <= steps; ++k) {
      const float d = float(k * step_m);
      const Vec3 q = side == 0 ? Vec3(contacts[0] - d * u) : Vec3(contacts[1] + d * u);
      const int owner = view.in_front_of(q, float(tolerance_m));
      if (owner >= 0 && owner != self) return owner;
    }
  return -1;
}

}  // namespace geograsp
