#include "core/crop.hpp"

namespace geograsp {

std::vector<std::uint32_t> crop(const std::vector<Vec3>& points, const CropSettings& box) {
  std::vector<std::uint32_t> kept;
  kept.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!is_finite(p) || p.cwiseAbs().maxCoeff() > kMaxRange_m) continue;
    if (p.x() < box.min_x_m || p.x() > box.max_x_m || p.y() < box.min_y_m || p.y() > box.max_y_m ||
        p.z() < box.min_z_m || p.z() > box.max_z_m)
      continue;
    kept.push_back(std::uint32_t(i));
  }
  return kept;
}

}  // namespace geograsp
