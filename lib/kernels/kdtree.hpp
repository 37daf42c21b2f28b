// A static k-d tree for exact k-nearest-neighbour queries. Its cost does not
// depend on how the points are spread: coincident points, lines and far-flung
// outliers cost what an even surface costs.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "geograsp/cloud.hpp"

namespace geograsp::detail {

class KdTree {
 public:
  explicit KdTree(const std::vector<Vec3>& points);

  /// Squared distances (double: no overflow for any float input) of the k nearest points to q (q itself included when
  /// it is one of the points), ascending. Fewer when the tree holds fewer.
  void nearest_distances(const Vec3& q, std::size_t k, std::vector<double>& out) const;

 private:
  struct Node {
    std::uint32_t begin, end;  // range in order_ (leaves)
    std::int32_t left = -1, right = -1;
    float split = 0;
    int axis = -1;            // -1: leaf
    bool coincident = false;  // a leaf whose points are all equal
  };
  std::vector<Vec3> pts_;  // in tree order
  std::vector<Node> nodes_;
  std::int32_t build(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                     const std::vector<Vec3>& points);
};

}  // namespace geograsp::detail
