#include "shapes/mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include "geograsp/errors.hpp"

namespace geograsp::synth {
namespace {

using Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

bool hit_aabb(const Vector3d& lo, const Vector3d& hi, const Vector3d& o, const Vector3d& inv_d, double t_max) {
  double t0 = 0, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    double n = (lo[a] - o[a]) * inv_d[a], f = (hi[a] - o[a]) * inv_d[a];
    if (n > f) std::swap(n, f);
    t0 = std::max(t0, n);
    t1 = std::min(t1, f);
    if (t0 > t1) return false;
  }
  return true;
}

double aabb_distance2(const Vector3d& lo, const Vector3d& hi, const Vector3d& p) {
  return (p.cwiseMax(lo).cwiseMin(hi) - p).squaredNorm();
}

// Moller-Trumbore.
double hit_triangle(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& o, const Vector3d& d) {
  const Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-18) return -1;
  const double inv = 1.0 / det;
  const Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0 || u > 1) return -1;
  const Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0 || u + v > 1) return -1;
  const double t = e2.dot(q) * inv;
  return t > 1e-9 ? t : -1;
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vector3d closest_on_triangle(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

Mesh Mesh::read_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the mesh");
  Mesh m;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      Vector3d v;
      if (!(s >> v.x() >> v.y() >> v.z()) || !v.allFinite()) throw InputError(path, "line " + std::to_string(n) + ": bad vertex");
      m.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string word;
      while (s >> word) {
        const int i = std::atoi(word.c_str());
        const int k = i > 0 ? i - 1 : int(m.vertices.size()) + i;
        if (k < 0 || k >= int(m.vertices.size())) throw InputError(path, "line " + std::to_string(n) + ": bad face index");
        idx.push_back(k);
      }
      for (std::size_t j = 2; j < idx.size(); ++j) m.faces.push_back({idx[0], idx[j - 1], idx[j]});
    }
  }
  if (m.faces.empty()) throw InputError(path, "no faces");
  double volume = 0;
  m.volume_centroid(&volume);
  if (volume < 0)  // wound inwards: turn every face so that normals point out
    for (auto& f : m.faces) std::swap(f[1], f[2]);
  m.build();
  return m;
}

void Mesh::build() {
  min = Vector3d::Constant(kInf), max = Vector3d::Constant(-kInf);
  for (const Vector3d& v : vertices) min = min.cwiseMin(v), max = max.cwiseMax(v);
  order_.resize(faces.size());
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.clear();
  nodes_.reserve(2 * faces.size());
  build_node(0, int(faces.size()));
}

int Mesh::build_node(int first, int count) {
  Node node;
  node.lo = Vector3d::Constant(kInf), node.hi = Vector3d::Constant(-kInf);
  for (int i = first; i < first + count; ++i)
    for (int k : faces[std::size_t(order_[std::size_t(i)])])
      node.lo = node.lo.cwiseMin(vertices[std::size_t(k)]), node.hi = node.hi.cwiseMax(vertices[std::size_t(k)]);
  const int id = int(nodes_.size());
  nodes_.push_back(node);
  if (count <= 4) {
    nodes_[std::size_t(id)].first = first, nodes_[std::size_t(id)].count = count;
    return id;
  }
  int axis = 0;
  (node.hi - node.lo).maxCoeff(&axis);
  auto centre = [&](int f) {
    const auto& t = faces[std::size_t(f)];
    return vertices[std::size_t(t[0])][axis] + vertices[std::size_t(t[1])][axis] + vertices[std::size_t(t[2])][axis];
  };
  const int mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](int a, int b) { return centre(a) < centre(b) || (centre(a) == centre(b) && a < b); });
  const int l = build_node(first, mid - first);
  const int r = build_node(mid, first + count - mid);
  nodes_[std::size_t(id)].left = l, nodes_[std::size_t(id)].right = r;
  return id;
}

double Mesh::intersect(const Vector3d& o, const Vector3d& d, Vector3d& normal) const {
  if (nodes_.empty()) return -1;
  const Vector3d inv(1.0 / d.x(), 1.0 / d.y(), 1.0 / d.z());
  double best = kInf;
  int best_face = -1;
  int stack[64], top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[std::size_t(stack[--top])];
    if (!hit_aabb(n.lo, n.hi, o, inv, best)) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const auto& f = faces[std::size_t(order_[std::size_t(i)])];
        const double t = hit_triangle(vertices[std::size_t(f[0])], vertices[std::size_t(f[1])],
                                      vertices[std::size_t(f[2])], o, d);
        if (t > 0 && t < best) best = t, best_face = order_[std::size_t(i)];
      }
    } else if (top + 2 <= 64) {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  if (best_face < 0) return -1;
  const auto& f = faces[std::size_t(best_face)];
  normal = (vertices[std::size_t(f[1])] - vertices[std::size_t(f[0])])
               .cross(vertices[std::size_t(f[2])] - vertices[std::size_t(f[0])])
               .normalized();
  return best;
}

double Mesh::distance(const Vector3d& p, Vector3d& normal) const {
  double best2 = kInf;
  int best_face = -1;
  int stack[64], top = 0;
  stack[top++] = 0;
  while (top > 0 && !nodes_.empty()) {
    const Node& n = nodes_[std::size_t(stack[--top])];
    if (aabb_distance2(n.lo, n.hi, p) >= best2) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const auto& f = faces[std::size_t(order_[std::size_t(i)])];
        const Vector3d q = closest_on_triangle(p, vertices[std::size_t(f[0])], vertices[std::size_t(f[1])],
                                               vertices[std::size_t(f[2])]);
        const double d2 = (q - p).squaredNorm();
        if (d2 < best2) best2 = d2, best_face = order_[std::size_t(i)];
      }
    } else if (top + 2 <= 64) {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  if (best_face < 0) return kInf;
  const auto& f = faces[std::size_t(best_face)];
  normal = (vertices[std::size_t(f[1])] - vertices[std::size_t(f[0])])
               .cross(vertices[std::size_t(f[2])] - vertices[std::size_t(f[0])])
               .normalized();
  return std::sqrt(best2);
}

Vector3d Mesh::volume_centroid(double* volume) const {
  double v = 0;
  Vector3d c = Vector3d::Zero();
  for (const auto& f : faces) {
    const Vector3d &a = vertices[std::size_t(f[0])], &b = vertices[std::size_t(f[1])], &d = vertices[std::size_t(f[2])];
    const double tet = a.dot(b.cross(d)) / 6.0;  // signed volume of the tetrahedron with the origin
    v += tet;
    c += tet * (a + b + d) / 4.0;
  }
  if (volume) *volume = v;
  return std::abs(v) > 1e-15 ? Vector3d(c / v) : Vector3d(0.5 * (min + max));
}

}  // namespace geograsp::synth
