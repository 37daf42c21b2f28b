#include "kernels/spatial_grid.hpp"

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
  // floor without a library call (x86-64's baseline has no rounding instruction): truncate, then step
  // down where that rounded up (negative fractions). |v| < 2^20 here, so the float converts exactly.
  const std::int32_t t = static_cast<std::int32_t>(v);
  return t - std::int32_t(v < float(t));
}

std::uint64_t pack(const SpatialGrid::Coords& c) {
  return (std::uint64_t(c[0] + kHalfRange) << 42) | (std::uint64_t(c[1] + kHalfRange) << 21) |
         std::uint64_t(c[2] + kHalfRange);
}

// Fibonacci hashing: the product's top bits depend on every bit of the key.
// (Middle bits would ignore the key's top field and chain whole rows of cells.)
std::size_t slot_of(std::uint64_t key, int shift) {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift);
}

// An open-addressing table of 2^bits slots, at least twice `items`.
int table_bits(std::size_t items) {
  int bits = 4;
  while ((std::size_t(1) << bits) < 2 * items) ++bits;
  return bits;
}

}  // namespace

SpatialGrid::Coords SpatialGrid::coords_of(const Vec3& p) const {
  return {clamp_cell(p.x() * inv_cell_), clamp_cell(p.y() * inv_cell_), clamp_cell(p.z() * inv_cell_)};
}

SpatialGrid::SpatialGrid(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& indices, float cell_m)
    : inv_cell_(1.0f / cell_m) {
  const std::size_t n = indices.size();
  // Cells numbered in the order their first member comes (a fixed order), by
  // hashing; then the members counted into place, in member order per cell.
  // The table starts small and doubles at half full (cells hold several members).
  struct Slot {
    std::uint64_t key;
    std::int32_t cell;  // -1: empty
  };
  int bits = table_bits(n / 16);
  std::vector<Slot> table(std::size_t(1) << bits, Slot{0, -1});
  auto insert = [&](std::uint64_t key, std::int32_t cell) {
    const std::size_t mask = table.size() - 1;
    std::size_t s = slot_of(key, 64 - bits);
    while (table[s].cell >= 0 && table[s].key != key) s = (s + 1) & mask;
    if (table[s].cell < 0) table[s] = {key, cell};
    return table[s].cell;
  };
  std::vector<std::uint32_t>& cell_of = cell_of_;
  cell_of.resize(n);
  std::vector<std::uint32_t> count;
  std::vector<std::uint64_t> keys;
  std::uint64_t last_key = ~0ull;  // consecutive members (neighbouring pixels) often share a cell
  std::int32_t last_cell = -1;
  for (std::size_t m = 0; m < n; ++m) {
    const std::uint64_t key = pack(coords_of(points[indices[m]]));
    if (key == last_key) {
      cell_of[m] = std::uint32_t(last_cell);
      ++count[std::size_t(last_cell)];
      continue;
    }
    const std::int32_t cell = insert(key, std::int32_t(keys.size()));
    last_key = key, last_cell = cell;
    if (std::size_t(cell) == keys.size()) {  // a new cell
      keys.push_back(key);
      count.push_back(0);
      if (2 * keys.size() > table.size()) {
        ++bits;
        table.assign(std::size_t(1) << bits, Slot{0, -1});
        for (std::size_t c = 0; c < keys.size(); ++c) insert(keys[c], std::int32_t(c));
      }
    }
    cell_of[m] = std::uint32_t(cell);
    ++count[std::size_t(cell)];
  }
  coords_.resize(keys.size());
  for (std::size_t c = 0; c < keys.size(); ++c)
    coords_[c] = {std::int32_t(keys[c] >> 42) - kHalfRange, std::int32_t((keys[c] >> 21) & 0x1FFFFF) - kHalfRange,
                  std::int32_t(keys[c] & 0x1FFFFF) - kHalfRange};
  start_.assign(coords_.size() + 1, 0);
  for (std::size_t c = 0; c < coords_.size(); ++c) start_[c + 1] = start_[c] + count[c];
  members_.resize(n);
  points_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t m = 0; m < n; ++m) {
    const std::uint32_t slot = fill[cell_of[m]]++;
    members_[slot] = std::uint32_t(m);
    points_[slot] = points[indices[m]];
  }

  // Columns (x, y): hashed in the order of their first cell, their cells
  // counted into place, then each column's few cells sorted by z.
  const std::size_t cells = keys.size();
  const int column_bits = table_bits(cells);
  shift_ = 64 - column_bits;
  columns_.assign(std::size_t(1) << column_bits, Column{});
  const std::size_t column_mask = columns_.size() - 1;
  std::vector<std::uint32_t> column_of(cells);
  std::vector<Column*> column_slots;
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint64_t key = keys[c] >> 21;
    std::size_t s = slot_of(key, shift_);
    while (columns_[s].key != ~0ull && columns_[s].key != key) s = (s + 1) & column_mask;
    if (columns_[s].key == ~0ull) columns_[s].key = key, column_slots.push_back(&columns_[s]);
    ++columns_[s].last;  // a count for now
    column_of[c] = std::uint32_t(&columns_[s] - columns_.data());
  }
  std::uint32_t first = 0;
  for (Column* col : column_slots) col->first = first, first += col->last, col->last = col->first;
  by_column_.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) by_column_[columns_[column_of[c]].last++] = std::uint32_t(c);
  for (const Column* col : column_slots)
    std::sort(by_column_.begin() + col->first, by_column_.begin() + col->last,
              [&](std::uint32_t a, std::uint32_t b) { return coords_[a][2] < coords_[b][2]; });
}

std::pair<std::uint32_t, std::uint32_t> SpatialGrid::column(std::int32_t x, std::int32_t y) const {
  if (coords_.empty()) return {0, 0};
  const std::uint64_t key = pack({x, y, 0}) >> 21;
  const std::size_t mask = columns_.size() - 1;
  for (std::size_t s = slot_of(key, shift_);; s = (s + 1) & mask) {
    if (columns_[s].key == ~0ull) return {0, 0};
    if (columns_[s].key == key) return {columns_[s].first, columns_[s].last};
  }
}

}  // namespace geograsp::detail
