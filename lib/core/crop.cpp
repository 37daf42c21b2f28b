#include "core/crop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/runs.hpp"

namespace geograsp {

namespace {

using detail::kRun;

// The box's bounds as floats that decide as the double bounds do: for a float f, f >= lo exactly when
// f >= at_least(lo), and f <= hi exactly when f <= at_most(hi). Clamped to kMaxRange_m first (in
// double, so that the conversion stays in range), which also applies the range test. A NaN bound,
// which no comparison fails against, bounds nothing.
float at_least(double bound) {
  const double r = kMaxRange_m, b = std::isnan(bound) ? -r : std::clamp(bound, -r, r);
  const float f = float(b);
  return double(f) < b ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}
float at_most(double bound) {
  const double r = kMaxRange_m, b = std::isnan(bound) ? r : std::clamp(bound, -r, r);
  const float f = float(b);
  return double(f) > b ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

// in[i] = 1 where point i of a run lies in the box [lo, hi]: without a branch, so that the loop
// vectorizes (a NaN fails every comparison, an infinity the range).
void inside(const float* __restrict x, const float* __restrict y, const float* __restrict z, std::size_t count,
            const float* lo, const float* hi, std::uint32_t* __restrict in) {
  for (std::size_t i = 0; i < count; ++i)
    in[i] = std::uint32_t(x[i] >= lo[0]) & std::uint32_t(x[i] <= hi[0]) & std::uint32_t(y[i] >= lo[1]) &
            std::uint32_t(y[i] <= hi[1]) & std::uint32_t(z[i] >= lo[2]) & std::uint32_t(z[i] <= hi[2]);
}

}  // namespace

std::vector<std::uint32_t> crop(const std::vector<Vec3>& points, const CropSettings& box) {
  std::vector<std::uint32_t> kept;
  kept.reserve(points.size());
  const float lo[3] = {at_least(box.min_x_m), at_least(box.min_y_m), at_least(box.min_z_m)};
  const float hi[3] = {at_most(box.max_x_m), at_most(box.max_y_m), at_most(box.max_z_m)};
  // A run at a time: coordinates apart, the test vectorized, then the kept indices.
  float x[kRun], y[kRun], z[kRun];
  std::uint32_t in[kRun], index[kRun];
  for (std::size_t b = 0; b < points.size(); b += kRun) {
    const std::size_t count = std::min(kRun, points.size() - b);
    for (std::size_t i = 0; i < count; ++i)
      x[i] = points[b + i].x(), y[i] = points[b + i].y(), z[i] = points[b + i].z();
    inside(x, y, z, count, lo, hi, in);
    const std::size_t n = detail::kept_indices(in, count, std::uint32_t(b), index);
    kept.insert(kept.end(), index, index + n);
  }
  return kept;
}

}  // namespace geograsp
