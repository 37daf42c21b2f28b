// A uniform grid over a subset of points: the search structure of the
// clustering stage. Cells are numbered in the order of their first member and
// hold their points in member order, so every query gives the same answer on
// every run; neighbours are found by column (x, y), one hash lookup for the
// cells at every z, sorted.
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
  /// The cell of member m.
  std::uint32_t cell_of_member(std::size_t m) const { return cell_of_[m]; }
  const Vec3& point(std::uint32_t slot) const { return points_[slot]; }
  /// The cells of column (x, y), every z, in ascending z: column_cell(k) for
  /// k in the returned [first, last) (empty when no cell is there).
  std::pair<std::uint32_t, std::uint32_t> column(std::int32_t x, std::int32_t y) const;
  std::uint32_t column_cell(std::uint32_t k) const { return by_column_[k]; }

 private:
  float inv_cell_;
  std::vector<Coords> coords_;          // one per occupied cell
  std::vector<std::uint32_t> start_;    // cell c holds slots [start_[c], start_[c+1])
  std::vector<std::uint32_t> members_;  // member of each slot
  std::vector<std::uint32_t> cell_of_;  // cell of each member
  std::vector<Vec3> points_;            // coordinates of each slot
  std::vector<std::uint32_t> by_column_;  // the cells sorted by (x, y, z)
  struct Column {
    std::uint64_t key = ~0ull;  // packed (x, y); ~0: empty slot
    std::uint32_t first = 0, last = 0;
  };
  std::vector<Column> columns_;  // open-addressing hash of packed (x, y) -> run of by_column_
  int shift_ = 60;               // 64 - log2(columns_.size())

  Coords coords_of(const Vec3& p) const;
};

}  // namespace geograsp::detail
