// A uniform grid over a subset of points, hashed by cell: the search structure
// of the clustering stage. Cells are numbered in the order of their first
// member and hold their points in member order, so every query gives the same
// answer on every run.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "geograsp/cloud.hpp"

namespace geograsp::detail {

class SpatialGrid {
 public:
  using Coords = std::array<std::int32_t, 3>;

  /// Indexes points[indices[m]] for every member m = 0 .. indices.size()-1 in cells of edge `cell_m`.
  SpatialGrid(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& indices, float cell_m);

  std::size_t cell_count() const { return coords_.size(); }
  const Coords& cell_coords(std::size_t c) const { return coords_[c]; }
  /// Slots [begin, end) of cell c; member(slot) and point(slot) read them.
  std::uint32_t begin(std::size_t c) const { return start_[c]; }
  std::uint32_t end(std::size_t c) const { return start_[c + 1]; }
  std::uint32_t member(std::uint32_t slot) const { return members_[slot]; }
  const Vec3& point(std::uint32_t slot) const { return points_[slot]; }
  /// Cell holding integer coordinates c, or -1.
  std::int64_t find(const Coords& c) const;

 private:
  float inv_cell_;
  struct Slot {
    std::uint64_t key;
    std::int32_t cell;  // -1: empty
  };
  std::vector<Coords> coords_;          // one per occupied cell
  std::vector<std::uint32_t> start_;    // cell c holds slots [start_[c], start_[c+1])
  std::vector<std::uint32_t> members_;  // member of each slot
  std::vector<Vec3> points_;            // coordinates of each slot
  std::vector<Slot> table_;             // open-addressing hash of packed coordinates -> cell
  std::uint64_t mask_ = 0;
  int shift_ = 60;  // 64 - log2(table size)

  std::size_t slot_of(std::uint64_t key) const;
  Coords coords_of(const Vec3& p) const;
};

}  // namespace geograsp::detail
