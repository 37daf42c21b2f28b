#include "spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace geograsp::detail {
namespace {

constexpr std::int32_t kHalfRange = 1 << 20;  // 21 bits per axis

std::int32_t clamp_cell(float v) {
  // floor, clamped: far-away points share the border cells, which keeps every
  // query complete (clamping is monotonic) at the cost of a few extra checks.
  if (!(v > -float(kHalfRange))) return -kHalfRange;
  if (!(v < float(kHalfRange - 1))) return kHalfRange - 1;
  return static_cast<std::int32_t>(std::floor(v));
}

std::uint64_t pack(const SpatialGrid::Coords& c) {
  return (std::uint64_t(c[0] + kHalfRange) << 42) | (std::uint64_t(c[1] + kHalfRange) << 21) |
         std::uint64_t(c[2] + kHalfRange);
}

}  // namespace

SpatialGrid::Coords SpatialGrid::coords_of(const Vec3& p) const {
  return {clamp_cell(p.x() * inv_cell_), clamp_cell(p.y() * inv_cell_), clamp_cell(p.z() * inv_cell_)};
}

// Fibonacci hashing: the product's top bits depend on every bit of the key.
// (Middle bits would ignore x, the key's top field, and chain whole rows of cells.)
std::size_t SpatialGrid::slot_of(std::uint64_t key) const {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
}

SpatialGrid::SpatialGrid(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& indices, float cell_m)
    : inv_cell_(1.0f / cell_m) {
  const std::size_t n = indices.size();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::size_t m = 0; m < n; ++m) keyed[m] = {pack(coords_of(points[indices[m]])), std::uint32_t(m)};
  std::sort(keyed.begin(), keyed.end());  // by cell, then by member: a fixed order

  members_.resize(n);
  points_.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    if (s == 0 || keyed[s].first != keyed[s - 1].first) {
      start_.push_back(std::uint32_t(s));
      const std::uint64_t k = keyed[s].first;
      coords_.push_back({std::int32_t(k >> 42) - kHalfRange, std::int32_t((k >> 21) & 0x1FFFFF) - kHalfRange,
                         std::int32_t(k & 0x1FFFFF) - kHalfRange});
    }
    members_[s] = keyed[s].second;
    points_[s] = points[indices[keyed[s].second]];
  }
  start_.push_back(std::uint32_t(n));

  std::size_t capacity = 16;
  int bits = 4;
  while (capacity < 2 * coords_.size()) capacity <<= 1, ++bits;
  mask_ = capacity - 1;
  shift_ = 64 - bits;
  table_.assign(capacity, -1);
  for (std::size_t c = 0; c < coords_.size(); ++c) {
    std::size_t s = slot_of(pack(coords_[c]));
    while (table_[s] >= 0) s = (s + 1) & mask_;
    table_[s] = std::int32_t(c);
  }
}

std::int64_t SpatialGrid::find(const Coords& c) const {
  if (coords_.empty()) return -1;
  const std::uint64_t key = pack(c);
  for (std::size_t s = slot_of(key);; s = (s + 1) & mask_) {
    const std::int32_t cell = table_[s];
    if (cell < 0) return -1;
    if (coords_[cell] == c) return cell;
  }
}

}  // namespace geograsp::detail
