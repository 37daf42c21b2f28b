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
  std::size_t capacity = 16;
  int bits = 4;
  while (capacity < 2 * n) capacity <<= 1, ++bits;
  mask_ = capacity - 1;
  shift_ = 64 - bits;
  table_.assign(capacity, Slot{0, -1});

  // Cells numbered in the order their first member comes (a fixed order), by
  // hashing; then the members counted into place, in member order per cell.
  std::vector<std::int32_t> cell_of(n);
  std::vector<std::uint32_t> count;
  for (std::size_t m = 0; m < n; ++m) {
    const std::uint64_t key = pack(coords_of(points[indices[m]]));
    std::size_t s = slot_of(key);
    while (table_[s].cell >= 0 && table_[s].key != key) s = (s + 1) & mask_;
    if (table_[s].cell < 0) {
      table_[s] = {key, std::int32_t(coords_.size())};
      coords_.push_back({std::int32_t(key >> 42) - kHalfRange, std::int32_t((key >> 21) & 0x1FFFFF) - kHalfRange,
                         std::int32_t(key & 0x1FFFFF) - kHalfRange});
      count.push_back(0);
    }
    cell_of[m] = table_[s].cell;
    ++count[std::size_t(table_[s].cell)];
  }
  start_.assign(coords_.size() + 1, 0);
  for (std::size_t c = 0; c < coords_.size(); ++c) start_[c + 1] = start_[c] + count[c];
  members_.resize(n);
  points_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t m = 0; m < n; ++m) {
    const std::uint32_t slot = fill[std::size_t(cell_of[m])]++;
    members_[slot] = std::uint32_t(m);
    points_[slot] = points[indices[m]];
  }
}

std::int64_t SpatialGrid::find(const Coords& c) const {
  if (coords_.empty()) return -1;
  const std::uint64_t key = pack(c);
  for (std::size_t s = slot_of(key);; s = (s + 1) & mask_) {
    if (table_[s].cell < 0) return -1;
    if (table_[s].key == key) return table_[s].cell;
  }
}

}  // namespace geograsp::detail
