#include "kernels/kdtree.hpp"

#include <numeric>

namespace geograsp::detail {
namespace {
constexpr std::uint32_t kLeafSize = 12;
double dist2(const Vec3& a, const Vec3& b) {
  return (a.cast<double>() - b.cast<double>()).squaredNorm();
}
}  // namespace

KdTree::KdTree(const std::vector<Vec3>& points) {
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  nodes_.reserve(2 * points.size() / kLeafSize + 2);
  if (!points.empty()) build(order, 0, std::uint32_t(points.size()), points);
  pts_.resize(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) pts_[i] = points[order[i]];
}

std::int32_t KdTree::build(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                           const std::vector<Vec3>& points) {
  const std::int32_t id = std::int32_t(nodes_.size());
  nodes_.push_back({begin, end});
  if (end - begin <= kLeafSize) return id;
  Vec3 lo = points[order[begin]], hi = lo;
  for (std::uint32_t i = begin; i < end; ++i) lo = lo.cwiseMin(points[order[i]]), hi = hi.cwiseMax(points[order[i]]);
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  if (!(hi[axis] > lo[axis])) {  // all points coincide: one leaf, read as one point
    nodes_[std::size_t(id)].coincident = true;
    return id;
  }
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) { return points[a][axis] < points[b][axis]; });
  const float split = points[order[mid]][axis];
  const std::int32_t left = build(order, begin, mid, points);
  const std::int32_t right = build(order, mid, end, points);
  nodes_[std::size_t(id)].axis = axis;
  nodes_[std::size_t(id)].split = split;
  nodes_[std::size_t(id)].left = left;
  nodes_[std::size_t(id)].right = right;
  return id;
}

void KdTree::nearest_distances(const Vec3& q, std::size_t k, std::vector<double>& out) const {
  out.clear();
  if (k == 0 || pts_.empty()) return;
  // `out` is kept as a max-heap of the best k squared distances.
  auto offer = [&](double d2) {
    if (out.size() < k) {
      out.push_back(d2);
      std::push_heap(out.begin(), out.end());
    } else if (d2 < out.front()) {
      std::pop_heap(out.begin(), out.end());
      out.back() = d2;
      std::push_heap(out.begin(), out.end());
    }
  };
  // Depth-first, nearer side first; a subtree is skipped when its slab is no
  // nearer than the current k-th distance.
  struct Item {
    std::int32_t node;
    double gap2;
  };
  Item stack[128];
  int top = 0;
  stack[top++] = {0, 0.0};
  while (top > 0) {
    const Item it = stack[--top];
    if (out.size() == k && it.gap2 >= out.front()) continue;
    const Node& n = nodes_[std::size_t(it.node)];
    if (n.axis < 0) {
      if (n.coincident) {
        const double d2 = dist2(pts_[n.begin], q);
        for (std::uint32_t i = n.begin; i < n.end && (out.size() < k || d2 < out.front()); ++i) offer(d2);
      } else {
        for (std::uint32_t i = n.begin; i < n.end; ++i) offer(dist2(pts_[i], q));
      }
      continue;
    }
    const double diff = double(q[n.axis]) - double(n.split);
    const std::int32_t near = diff < 0 ? n.left : n.right, far = diff < 0 ? n.right : n.left;
    if (top + 2 > 128) {  // cannot happen for balanced trees of < 2^60 points; stay safe
      for (std::uint32_t i = n.begin; i < n.end; ++i) offer(dist2(pts_[i], q));
      continue;
    }
    stack[top++] = {far, std::max(it.gap2, diff * diff)};
    stack[top++] = {near, it.gap2};
  }
  std::sort_heap(out.begin(), out.end());
}

}  // namespace geograsp::detail
