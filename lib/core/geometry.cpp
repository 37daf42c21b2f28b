#include "core/geometry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdint>
#include <cstring>

#include "kernels/radix_sort.hpp"

namespace geograsp {

Moments moments(const std::vector<Vec3>& points, const std::vector<std::uint32_t>* indices) {
  return moments(points, indices ? indices->data() : nullptr, indices ? indices->size() : points.size());
}

Moments moments(const std::vector<Vec3>& points, const std::uint32_t* indices, std::size_t n) {
  Moments m;
  if (n == 0) return m;
  // Two passes: the mean first, then the centred second moments (stable for
  // clouds far from the origin).
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) sum += points[indices ? indices[i] : i].cast<double>();
  m.mean = sum / double(n);
  // The six distinct entries only (the same products in the same order as the full outer product, so
  // the same sums), mirrored.
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = points[indices ? indices[i] : i].cast<double>() - m.mean;
    xx += d.x() * d.x(), xy += d.x() * d.y(), xz += d.x() * d.z();
    yy += d.y() * d.y(), yz += d.y() * d.z(), zz += d.z() * d.z();
  }
  Eigen::Matrix3d c;
  c << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  m.covariance = c / double(n);
  m.count = n;
  return m;
}

Eigen3 eigen_decompose(const Eigen::Matrix3d& covariance) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  return {solver.eigenvalues(), solver.eigenvectors()};
}

namespace {
float cross(const Eigen::Vector2f& o, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// A float's bits as an unsigned integer that orders as the float does (-0 as +0, which compare equal).
std::uint64_t order_key(float f) {
  if (f == 0) f = 0;
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}

// p sorted by x, then y: for many points by their keys (x's, then y's), least significant byte first,
// each pass stable (about twice as fast as std::sort from a thousand points: no branch to mispredict);
// points that compare equal are equal (up to the sign of a zero), so either order gives the same hull.
void sort_by_x_then_y(std::vector<Eigen::Vector2f>& p) {
  using P2 = Eigen::Vector2f;
  const std::size_t n = p.size();
  if (n < 1024) {
    std::sort(p.begin(), p.end(),
              [](const P2& a, const P2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    return;
  }
  std::vector<std::uint64_t> key(n);
  std::vector<std::uint32_t> at(n);
  for (std::size_t i = 0; i < n; ++i)
    key[i] = order_key(p[i].x()) << 32 | order_key(p[i].y()), at[i] = std::uint32_t(i);
  detail::radix_sort(key, at);
  std::vector<P2> sorted(n);
  for (std::size_t i = 0; i < n; ++i) sorted[i] = p[at[i]];
  p.swap(sorted);
}

// Akl and Toussaint's filter: the points well inside the octagon of the extremes in x, y, x + y and x - y
// are no hull vertices, and leave before the sort. "Well": by more than a rounding's worth (1e-5 of the
// octagon's squared extent), so that the chain sees every point it could keep; the hull is the same.
void drop_inner(std::vector<Eigen::Vector2f>& p) {
  if (p.size() < 64) return;
  // The extremes in 8 directions, counter-clockwise from +x.
  std::size_t best[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  float top[8];
  auto values = [](const Eigen::Vector2f& q, float* v) {
    v[0] = q.x(), v[1] = q.x() + q.y(), v[2] = q.y(), v[3] = q.y() - q.x();
    for (int d = 0; d < 4; ++d) v[d + 4] = -v[d];
  };
  values(p[0], top);
  for (std::size_t i = 1; i < p.size(); ++i) {
    float v[8];
    values(p[i], v);
    for (int d = 0; d < 8; ++d)
      if (v[d] > top[d]) top[d] = v[d], best[d] = i;
  }
  std::vector<Eigen::Vector2f> octagon;
  for (int d = 0; d < 8; ++d)
    if (octagon.empty() || p[best[d]] != octagon.back()) octagon.push_back(p[best[d]]);
  while (octagon.size() > 1 && octagon.front() == octagon.back()) octagon.pop_back();
  if (octagon.size() < 3) return;
  // Each edge as a half-plane a x + b y > c (+ margin), padded to 8 with the first, in coordinates
  // relative to the octagon's first vertex (so that rounding scales with the extent, not with the
  // distance from the origin).
  const float extent = top[0] + top[4] + top[2] + top[6];
  const float margin = 1e-5f * extent * extent;
  const Eigen::Vector2f origin = octagon[0];
  float ea[8], eb[8], ec[8];
  for (std::size_t k = 0; k < 8; ++k) {
    const std::size_t j = k < octagon.size() ? k : 0;
    const Eigen::Vector2f o = octagon[j] - origin, e = octagon[(j + 1) % octagon.size()] - octagon[j];
    ea[k] = -e.y(), eb[k] = e.x(), ec[k] = e.x() * o.y() - e.y() * o.x() + margin;
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const float x = p[i].x() - origin.x(), y = p[i].y() - origin.y();
    bool inside = true;
    for (int k = 0; k < 8; ++k) inside &= ea[k] * x + eb[k] * y > ec[k];
    p[kept] = p[i];
    kept += inside ? 0 : 1;
  }
  p.resize(kept);
}

}  // namespace

std::vector<Eigen::Vector2f> convex_hull(std::vector<Eigen::Vector2f> p) {
  drop_inner(p);
  sort_by_x_then_y(p);
  return convex_hull_of_sorted(p);
}

std::vector<Eigen::Vector2f> convex_hull_of_sorted(const std::vector<Eigen::Vector2f>& p) {
  using P2 = Eigen::Vector2f;
  if (p.size() < 3) return p;
  std::vector<P2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

PolygonMoments polygon_moments(const std::vector<Eigen::Vector2f>& polygon) {
  PolygonMoments m;
  double area2 = 0;
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2f &a = polygon[i], &b = polygon[(i + 1) % polygon.size()];
    const double w = double(a.x()) * double(b.y()) - double(b.x()) * double(a.y());
    area2 += w;
    g += w * (a + b).cast<double>();
  }
  m.area = 0.5 * area2;
  if (area2 != 0) m.centroid = g / (3.0 * area2);
  return m;
}

}  // namespace geograsp
