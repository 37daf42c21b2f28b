#include "core/convex_split.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "core/clusters.hpp"
#include "kernels/disjoint_sets.hpp"
#include "kernels/parallel.hpp"
#include "kernels/simd.hpp"

namespace geograsp {

using detail::DisjointSets;

using Step = std::array<int, 2>;  // (du, dv) on the image grid
constexpr std::array<Step, 4> kFourNeighbours = {Step{1, 0}, Step{-1, 0}, Step{0, 1}, Step{0, -1}};
constexpr std::array<Step, 2> kForward = {Step{1, 0}, Step{0, 1}};  // each 4-neighbour pair once
constexpr std::array<Step, 4> kAcross = {Step{1, 0}, Step{0, 1}, Step{1, 1}, Step{1, -1}};  // boundary directions

namespace {

// One cluster on its bounding box of the image grid: every step of the split reads and writes the
// patch's arrays only, so clusters split on their own (on compute.threads threads) in arrays that stay
// small. Cells are numbered row by row as the image is, so ordering cells orders pixels.
struct Patch {
  int u0 = 0, v0 = 0, w = 0, h = 0;  // the box: columns u0 .. u0 + w - 1, rows v0 .. v0 + h - 1
  std::uint32_t width = 0;           // the image's
  std::vector<std::uint32_t> cells;  // the cluster's cells, ascending
  std::vector<char> in;              // cell -> in the cluster
  std::vector<Vec3> p;               // cell -> its point (the cluster's cells only)
  std::vector<std::uint8_t> next;    // cell -> its 4-neighbours in the cluster: 1 right, 2 left, 4 down, 8 up

  Patch(const std::vector<Vec3>& pts, std::uint32_t image_width, const std::vector<std::uint32_t>& pixels)
      : width(image_width) {
    if (pixels.empty()) return;
    int u_hi = 0, v_hi = 0;
    u0 = v0 = std::numeric_limits<int>::max();
    for (std::uint32_t i : pixels) {
      const int u = int(i % width), v = int(i / width);
      u0 = std::min(u0, u), u_hi = std::max(u_hi, u), v0 = std::min(v0, v), v_hi = std::max(v_hi, v);
    }
    w = u_hi - u0 + 1, h = v_hi - v0 + 1;
    in.assign(std::size_t(w) * std::size_t(h), 0);
    p.resize(in.size());
    cells.reserve(pixels.size());
    for (std::uint32_t i : pixels) {
      const std::uint32_t c = cell(i);
      cells.push_back(c), in[c] = 1, p[c] = pts[i];
    }
    next.assign(in.size(), 0);
    for (std::uint32_t c : cells) {
      const int cu = column(c), cv = row(c);
      next[c] =
          std::uint8_t((cu + 1 < w && in[c + 1] ? 1 : 0) | (cu > 0 && in[c - 1] ? 2 : 0) |
                       (cv + 1 < h && in[c + std::uint32_t(w)] ? 4 : 0) | (cv > 0 && in[c - std::uint32_t(w)] ? 8 : 0));
    }
  }
  std::uint32_t cell(std::uint32_t pixel) const {
    return std::uint32_t(int(pixel / width) - v0) * std::uint32_t(w) + std::uint32_t(int(pixel % width) - u0);
  }
  std::uint32_t pixel(std::uint32_t c) const {
    return std::uint32_t(v0 + int(c) / w) * width + std::uint32_t(u0 + int(c) % w);
  }
  int column(std::uint32_t c) const { return int(c % std::uint32_t(w)); }
  int row(std::uint32_t c) const { return int(c / std::uint32_t(w)); }
  // The cell one step (du, dv) from cluster cell c (a 4-neighbour: one of du, dv is +-1, the other 0)
  // when it is in the cluster, or -1.
  std::int64_t same(std::uint32_t c, int du, int dv) const {
    const int bit = du > 0 ? 1 : du < 0 ? 2 : dv > 0 ? 4 : 8;
    return (next[c] & bit) ? std::int64_t(c) + std::int64_t(dv) * w + du : -1;
  }
};

// The most frequent value of v (ties: the smallest); v not empty.
std::size_t most_frequent(std::vector<std::size_t> v) {
  std::sort(v.begin(), v.end());
  std::size_t best = v[0], best_count = 0;
  for (std::size_t a = 0; a < v.size();) {
    std::size_t e = a;
    while (e < v.size() && v[e] == v[a]) ++e;
    if (e - a > best_count) best_count = e - a, best = v[a];
    a = e;
  }
  return best;
}

// A piece's points dropped onto the table, in square cells of `radius_m`: whether a point of the
// table lies under the piece (one of its points within radius_m of it across the table's normal).
class Overhang {
 public:
  Overhang(const std::vector<Vec3>& p, const std::vector<std::uint32_t>& members, const Vec3& normal, float radius_m)
      : n_(normal), r_(radius_m) {
    e1_ = n_.unitOrthogonal(), e2_ = n_.cross(e1_);
    cells_.reserve(members.size());
    for (std::uint32_t i : members) {
      const Eigen::Vector2f q(e1_.dot(p[i]), e2_.dot(p[i]));
      cells_.push_back({key(q), q});
    }
    std::sort(cells_.begin(), cells_.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
  }
  bool covers(const Vec3& table_point) const {
    const Eigen::Vector2f q(e1_.dot(table_point), e2_.dot(table_point));
    const std::int64_t cx = cell(q.x()), cy = cell(q.y());
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::uint64_t k = pack(cx + dx, cy + dy);
        auto it = std::lower_bound(cells_.begin(), cells_.end(), k, [](const Entry& e, std::uint64_t v) { return e.key < v; });
        for (; it != cells_.end() && it->key == k; ++it)
          if ((it->q - q).squaredNorm() < r_ * r_) return true;
      }
    return false;
  }

 private:
  struct Entry {
    std::uint64_t key;
    Eigen::Vector2f q;
  };
  // Cells of points within 1e4 m (the clusters' are: the crop box holds them) fit 2 x 32 bits.
  std::int64_t cell(float c) const { return std::int64_t(std::floor(std::clamp(c / r_, -1e9f, 1e9f))); }
  static std::uint64_t pack(std::int64_t x, std::int64_t y) {
    return (std::uint64_t(std::uint32_t(std::int32_t(x))) << 32) | std::uint64_t(std::uint32_t(std::int32_t(y)));
  }
  std::uint64_t key(const Eigen::Vector2f& q) const { return pack(cell(q.x()), cell(q.y())); }
  Vec3 n_, e1_, e2_;
  float r_;
  std::vector<Entry> cells_;
};

// Pieces of the split that cannot stand alone join a piece they touch, up to three passes:
// - one resting on a piece (its lowest points within cluster.tolerance_m of that piece's highest)
//   when that piece's top (its highest tolerance_m) is less than top_face_share a face parallel to
//   the table (normals within top_face_rad): objects stand on faces, a figure's head on its body
//   meets none;
// - one that hangs: its lowest points hang_lift_m or more above the lowest of a piece it touches, it
//   rests on none, and below its lower edge the camera sees the table in 3 or more columns and a
//   quarter or more of them (a nearer surface may hide what holds it up, any object seen there may
//   carry it), and the table it sees there lies under itself in less than overhang_share of those
//   columns (a point of the piece within overhang_radius_m across the table: a lying ball or can,
//   or a box beside a can, rests on the table its own body hides): a mug's handle;
// - one that touches no other piece on the grid (unseen pixels between them) hangs as above from the
//   nearest piece (centroids) its lowest points lie hang_lift_m or more above, and its own object's
//   farther surface below its edge counts as the table: a bunny's head hides where it meets its body.
// Heights are 2nd and 98th percentiles (without strays). The image's down must be the table's down
// (normal.y < -0.3 in the camera frame, y down); otherwise nothing joins. `pts` is the whole grid:
// below a piece's edge the view may meet anything.
void rejoin_unsupported(const std::vector<Vec3>& pts, std::uint32_t height, const Patch& patch, DisjointSets& sets,
                        const std::vector<Vec3>& normal, const Support& support, const ClusterSettings& s) {
  if (!(support.table.normal.y() < -0.3f) || patch.cells.empty()) return;
  // A cluster the split left whole has nothing to join (most of them): found before any allocation.
  const std::uint32_t first_root = sets.find(patch.cells.front());
  if (std::all_of(patch.cells.begin(), patch.cells.end(), [&](std::uint32_t i) { return sets.find(i) == first_root; }))
    return;
  const int H = int(height);
  const float tol = float(s.tolerance_m), cos_face = float(std::cos(s.top_face_rad));
  std::vector<std::int64_t> slot(patch.in.size(), -1);      // a piece's root -> its index (this pass)
  std::vector<std::uint32_t> piece_of(patch.in.size(), 0);  // a cell's piece (this pass)
  for (int pass = 0; pass < 3; ++pass) {
    // The cluster's pieces, each with its cells in raster order, and its lowest and highest points;
    // a cluster the split left whole has nothing to join.
    std::vector<std::uint32_t> roots;
    std::vector<std::vector<std::uint32_t>> members;
    for (std::uint32_t i : patch.cells) {
      const std::uint32_t root = sets.find(i);
      if (slot[root] < 0 || slot[root] >= std::int64_t(roots.size()) || roots[std::size_t(slot[root])] != root)
        slot[root] = std::int64_t(roots.size()), roots.push_back(root), members.emplace_back();
      piece_of[i] = std::uint32_t(slot[root]);
      members[std::size_t(slot[root])].push_back(i);
    }
    if (roots.size() < 2) break;
    const auto piece = [&](std::size_t i) { return std::size_t(piece_of[i]); };
    std::vector<float> low(roots.size()), high(roots.size());
    for (std::size_t k = 0; k < roots.size(); ++k) {
      std::vector<float> hs;
      hs.reserve(members[k].size());
      for (std::uint32_t i : members[k]) hs.push_back(support.table.signed_distance(patch.p[i]));
      const std::size_t a = hs.size() / 50, b = hs.size() - 1 - hs.size() / 50;
      std::nth_element(hs.begin(), hs.begin() + std::ptrdiff_t(a), hs.end());
      low[k] = hs[a];
      std::nth_element(hs.begin(), hs.begin() + std::ptrdiff_t(b), hs.end());
      high[k] = hs[b];
    }
    std::vector<Vec3> centroid(roots.size(), Vec3::Zero());
    for (std::size_t k = 0; k < roots.size(); ++k) {
      for (std::uint32_t i : members[k]) centroid[k] += patch.p[i];
      centroid[k] /= float(members[k].size());
    }
    const auto top_is_face = [&](std::size_t k) {
      std::size_t band = 0, face = 0;
      for (std::uint32_t i : members[k]) {
        if (support.table.signed_distance(patch.p[i]) < high[k] - tol) continue;
        ++band;
        face += normal[i].dot(support.table.normal) >= cos_face;
      }
      return double(face) >= s.top_face_share * double(band);
    };
    std::vector<std::array<std::size_t, 3>> joins;  // (size, piece, the piece it joins)
    for (std::size_t k = 0; k < roots.size(); ++k) {
      const auto& px = members[k];
      std::vector<std::size_t> rests_on, hangs_from;  // one entry per contact
      const auto contact = [&](std::size_t other) {
        if (std::int64_t(members[other].size()) < s.min_points) return;  // a stray the output drops
        if (double(low[k]) >= double(high[other]) - s.tolerance_m)
          rests_on.push_back(other);
        else if (double(low[k]) >= double(low[other]) + s.hang_lift_m)
          hangs_from.push_back(other);
      };
      bool touches = false;
      for (std::uint32_t i : px) {
        for (const auto& dir : kFourNeighbours) {
          const std::int64_t j = patch.same(i, dir[0], dir[1]);
          if (j < 0 || piece(std::size_t(j)) == k) continue;
          touches = true;
          contact(piece(std::size_t(j)));
        }
      }
      // A piece that meets none (what holds it is hidden behind it: a bunny's head in front of
      // its body) may hang from the nearest piece (centroids) it floats above.
      if (!touches && rests_on.empty() && hangs_from.empty()) {
        double best = std::numeric_limits<double>::max();
        for (std::size_t q = 0; q < roots.size(); ++q) {
          if (q == k || std::int64_t(members[q].size()) < s.min_points ||
              !(double(low[k]) >= double(low[q]) + s.hang_lift_m))
            continue;
          const double d = (centroid[k] - centroid[q]).squaredNorm();
          if (d < best) best = d, hangs_from.assign(1, q);
        }
      }
      if (!rests_on.empty()) {
        const std::size_t under = most_frequent(rests_on);
        if (!top_is_face(under)) joins.push_back({px.size(), k, under});
        continue;
      }
      if (hangs_from.empty()) continue;
      // Each column's lowest cell, and what the view meets below it.
      std::vector<std::int64_t> bottom(std::size_t(patch.w), -1);
      for (std::uint32_t i : px) {
        std::int64_t& b = bottom[std::size_t(patch.column(i))];
        b = std::max(b, std::int64_t(i));
      }
      std::size_t open = 0, seen = 0, under = 0;
      std::optional<Overhang> overhang;  // made at the first open column (cluster.overhang_radius_m > 0)
      for (std::int64_t b : bottom) {
        if (b < 0) continue;
        const Vec3& pb = patch.p[std::size_t(b)];
        const int cu = patch.column(std::uint32_t(b)), cv = patch.row(std::uint32_t(b)), v = patch.v0 + cv;
        for (int step = 1; step <= 3 && v + step < H; ++step) {
          const std::size_t j = std::size_t(v + step) * patch.width + std::size_t(patch.u0 + cu);
          const Vec3& pj = pts[j];
          // The cell below, when the patch holds it and it is the cluster's.
          const std::size_t cj = std::size_t(b) + std::size_t(step) * std::size_t(patch.w);
          const bool own = cv + step < patch.h && patch.in[cj];
          if (!is_finite(pj) || (own && piece(cj) == k)) continue;
          ++seen;
          // Open: the table, or for a piece that meets none its own object's farther surface.
          const bool is_open = !(pj.norm() < pb.norm() - tol) &&
                  ((!touches && own) || double(support.table.signed_distance(pj)) < support.table_threshold_m);
          open += is_open;
          if (is_open && s.overhang_radius_m > 0) {
            if (!overhang) overhang.emplace(patch.p, px, support.table.normal, float(s.overhang_radius_m));
            under += overhang->covers(pj);
          }
          break;
        }
      }
      const bool rests_hidden = overhang && double(under) >= s.overhang_share * double(open);
      if (open >= 3 && 4 * open >= seen && !rests_hidden) joins.push_back({px.size(), k, most_frequent(hangs_from)});
    }
    if (joins.empty()) break;
    std::sort(joins.begin(), joins.end());  // smallest first
    for (const auto& [size, k, into] : joins) sets.unite(sets.find(roots[k]), sets.find(roots[into]));
  }
}

// sum[x] = the sum of in[dv * stride + x + du] over dv, then du (each < span), added in that order
// from +0, for x < n: each cell adds the same terms in the same order as a loop over its own window,
// one shifted row at a time in loops the compiler vectorizes (for AVX2 too: GEOGRASP_AVX2_CLONES).
GEOGRASP_AVX2_CLONES void window_sums(const float* in, std::size_t stride, int span, int n, float* __restrict sum) {
  std::fill(sum, sum + n, 0.0f);
  for (int dv = 0; dv < span; ++dv)
    for (int du = 0; du < span; ++du) {
      const float* row = in + std::size_t(dv) * stride + std::size_t(du);
      for (int x = 0; x < n; ++x) sum[x] += row[x];
    }
}

// One row of the boundary test, for one direction: the planes (usable, normal x y z, point x y z) k
// pixels before and after each cell. hit[x] becomes 1 where the two normals are usable, turn by more
// than the tolerance (dot below cos_max) and towards each other ((na - nb).(pa - pb) < 0). Each dot
// product adds its terms in Eigen's own order for three floats (x0 y0 + (x1 y1 + x2 y2)), so the
// decisions are those of na.dot(nb) one cell at a time; the loop vectorizes (for AVX2 too).
struct BoundaryRow {
  const float* before[7];
  const float* after[7];
};
GEOGRASP_AVX2_CLONES void boundary_row(const BoundaryRow& r, std::size_t count, float cos_max,
                                       std::int32_t* __restrict hit) {
  const float *ua = r.before[0], *ub = r.after[0];
  const float *ax = r.before[1], *ay = r.before[2], *az = r.before[3];
  const float *bx = r.after[1], *by = r.after[2], *bz = r.after[3];
  const float *pax = r.before[4], *pay = r.before[5], *paz = r.before[6];
  const float *pbx = r.after[4], *pby = r.after[5], *pbz = r.after[6];
  for (std::size_t x = 0; x < count; ++x) {
    const float dot = ax[x] * bx[x] + (ay[x] * by[x] + az[x] * bz[x]);
    const float towards = (ax[x] - bx[x]) * (pax[x] - pbx[x]) +
                          ((ay[x] - by[x]) * (pay[x] - pby[x]) + (az[x] - bz[x]) * (paz[x] - pbz[x]));
    // Without a branch, in lanes as wide as the floats': the loop vectorizes.
    hit[x] |= std::int32_t(ua[x] * ub[x] > 0) & std::int32_t(!(dot >= cos_max)) & std::int32_t(towards < 0);
  }
}

// The cos of factor times a cluster's roughness: the median turn between the normals k pixels before
// and after its cells, along rows and columns, in every other row (from a histogram of the dot
// products, bins 1/2048 wide); 1 when no cell has both. `planes` are the boundary test's: use, then
// the normals' x, y and z, each gplane long, rows gw wide, g cells of padding; lo, hi each row's first
// and last cell.
float roughness_cos(const float* planes, std::size_t gplane, int gw, int g, int k, const std::vector<int>& lo,
                    const std::vector<int>& hi, double factor) {
  constexpr int kBins = 4096;
  std::vector<std::uint32_t> histogram(kBins, 0);
  const std::size_t w = std::size_t(gw);
  std::vector<float> along(w), across(w);
  std::size_t pairs = 0;
  const float *use = planes, *nx = use + gplane, *ny = nx + gplane, *nz = ny + gplane;
  const std::ptrdiff_t h_off = k, v_off = std::ptrdiff_t(k) * gw;
  for (std::size_t cv = 0; cv < lo.size(); cv += 2) {
    const int a = lo[cv], n_row = hi[cv] - a + 1;
    if (n_row <= 0) continue;
    const std::ptrdiff_t base = std::ptrdiff_t(cv + std::size_t(g)) * gw + a + g;
    // Dot products where both normals are usable, 2 (out of range) elsewhere: a loop that vectorizes.
    for (int x = 0; x < n_row; ++x) {
      const std::ptrdiff_t at = base + x;
      const std::ptrdiff_t l = at - h_off, r = at + h_off, u = at - v_off, d = at + v_off;
      const float dh = nx[l] * nx[r] + (ny[l] * ny[r] + nz[l] * nz[r]);
      const float dv = nx[u] * nx[d] + (ny[u] * ny[d] + nz[u] * nz[d]);
      along[std::size_t(x)] = use[l] * use[r] > 0 ? dh : 2.0f;
      across[std::size_t(x)] = use[u] * use[d] > 0 ? dv : 2.0f;
    }
    for (const std::vector<float>* dots : {&along, &across})
      for (int x = 0; x < n_row; ++x) {
        const float dot = (*dots)[std::size_t(x)];
        if (!(dot <= 1.5f)) continue;  // no pair there (2), or a NaN normal
        ++histogram[std::size_t(std::clamp(int((dot + 1.0f) * (kBins / 2)), 0, kBins - 1))];
        ++pairs;
      }
  }
  if (pairs == 0) return 1.0f;
  // The median's bin, counted from the largest dot products (the smallest turns).
  std::size_t seen = 0;
  int bin = kBins - 1;
  for (; bin > 0 && 2 * (seen + histogram[std::size_t(bin)]) <= pairs; --bin) seen += histogram[std::size_t(bin)];
  const double turn = std::acos(std::clamp(double(bin) / (kBins / 2) - 1.0, -1.0, 1.0));
  return float(std::cos(std::min(M_PI, factor * turn)));
}

// One cluster's pieces (pixel indices, each ascending), before the size limits.
std::vector<std::vector<std::uint32_t>> split_cluster(const std::vector<Vec3>& pts, std::uint32_t width,
                                                      std::uint32_t height, const std::vector<std::uint32_t>& pixels,
                                                      const ClusterSettings& s, const Support* support) {
  const Patch patch(pts, width, pixels);
  const std::vector<std::uint32_t>& c = patch.cells;
  const std::vector<Vec3>& p = patch.p;
  const std::size_t cells = patch.in.size();
  const auto same = [&](std::uint32_t i, int du, int dv) { return patch.same(i, du, dv); };
  const auto column = [&](std::uint32_t i) { return patch.column(i); };
  const auto row = [&](std::uint32_t i) { return patch.row(i); };
  const int step = 1, r = int(s.normal_window_px) / 2, k = int(s.normal_step_px);
  const float cos_max = float(std::cos(s.concavity_rad)), tol2 = float(s.tolerance_m * s.tolerance_m);
  auto joined = [&](std::uint32_t i, std::int64_t j) {
    return j >= 0 && (p[i] - p[std::size_t(j)]).squaredNorm() <= tol2;
  };
  const std::size_t min_points = std::size_t(std::max<std::int64_t>(1, s.min_points));
  std::vector<Vec3> normal(cells, Vec3::Zero());
  std::vector<char> boundary(cells, 0);
  std::vector<std::uint32_t> size(cells, 0);  // by root
  DisjointSets sets(cells);

  // Normals: central differences across one pixel (raw), averaged over a window. The raw normals go
  // straight into zero-padded planes, one per coordinate, which the window's sums read.
  const int W = patch.w, Hh = patch.h, pw = W + 2 * r;
  const std::size_t plane = std::size_t(pw) * std::size_t(Hh + 2 * r);
  std::vector<float> padded(3 * plane, 0.0f);                        // raw x, y, z planes
  std::vector<int> lo(std::size_t(Hh), W), hi(std::size_t(Hh), -1);  // each row's first and last cell
  for (std::uint32_t i : c) {
    const int cu = column(i), cv = row(i);
    lo[std::size_t(cv)] = std::min(lo[std::size_t(cv)], cu), hi[std::size_t(cv)] = std::max(hi[std::size_t(cv)], cu);
    const std::int64_t a = same(i, step, 0), b = same(i, -step, 0), d = same(i, 0, step), e = same(i, 0, -step);
    const Vec3 dx = (a >= 0 ? p[std::size_t(a)] : p[i]) - (b >= 0 ? p[std::size_t(b)] : p[i]);
    const Vec3 dy = (d >= 0 ? p[std::size_t(d)] : p[i]) - (e >= 0 ? p[std::size_t(e)] : p[i]);
    if ((a < 0 && b < 0) || (d < 0 && e < 0)) continue;
    Vec3 across = dx.cross(dy);
    if (!(across.squaredNorm() > 0)) continue;
    across.normalize();
    const Vec3 raw = across.dot(p[i]) > 0 ? Vec3(-across) : across;  // towards the camera
    const std::size_t at = std::size_t(cv + r) * std::size_t(pw) + std::size_t(cu + r);
    for (int k3 = 0; k3 < 3; ++k3) padded[std::size_t(k3) * plane + at] = raw[k3];
  }
  // The window's sums, a row of cells at a time over the padded planes, one coordinate at a time
  // (window_sums). Cells outside the cluster, and cells without a raw normal, add +0, which changes no
  // sum (one that starts at +0 is never -0).
  std::vector<float> sums(3 * std::size_t(W));
  for (int cv = 0; cv < Hh; ++cv) {
    const int a = lo[std::size_t(cv)], n_row = hi[std::size_t(cv)] - a + 1;
    if (n_row <= 0) continue;
    // Padded row cv + dv is the patch's row cv + dv - r; padded column a + x + du its column a + x + du - r.
    for (int d = 0; d < 3; ++d)
      window_sums(padded.data() + std::size_t(d) * plane + std::size_t(cv) * std::size_t(pw) + std::size_t(a),
                  std::size_t(pw), 2 * r + 1, n_row, sums.data() + std::size_t(d) * std::size_t(W));
    for (int x = 0; x < n_row; ++x) {
      const std::size_t i = std::size_t(cv) * std::size_t(W) + std::size_t(a + x);
      if (!patch.in[i]) continue;
      const Vec3 sum(sums[std::size_t(x)], sums[std::size_t(W + x)], sums[std::size_t(2 * W + x)]);
      if (sum.squaredNorm() > 0) normal[i] = sum.normalized();
    }
  }

  // Boundary cells: the normals k pixels before and after turn towards each other by more than the tolerance.
  // A row at a time over zero-padded planes of the normals and the points, coordinates apart (boundary_row).
  {
    const int g = std::max(k, 0), gw = W + 2 * g;
    const std::size_t gplane = std::size_t(gw) * std::size_t(Hh + 2 * g);
    std::vector<float> planes(7 * gplane, 0.0f);
    float* use = planes.data();  // 1: a cluster cell with a normal
    for (std::uint32_t i : c) {
      const std::size_t at = std::size_t(row(i) + g) * std::size_t(gw) + std::size_t(column(i) + g);
      use[at] = normal[i].isZero() ? 0.0f : 1.0f;
      for (int d = 0; d < 3; ++d)
        planes[std::size_t(1 + d) * gplane + at] = normal[i][d], planes[std::size_t(4 + d) * gplane + at] = p[i][d];
    }
    // A boundary must also turn by more than roughness_factor times the cluster's own roughness.
    const float cos_cluster =
        s.roughness_factor > 0
            ? std::min(cos_max, roughness_cos(planes.data(), gplane, gw, g, k, lo, hi, s.roughness_factor))
            : cos_max;
    std::vector<std::int32_t> hit(static_cast<std::size_t>(W));
    for (int cv = 0; cv < Hh; ++cv) {
      const int a = lo[std::size_t(cv)], n_row = hi[std::size_t(cv)] - a + 1;
      if (n_row <= 0) continue;
      std::fill(hit.begin(), hit.begin() + n_row, 0);
      const std::size_t base = std::size_t(cv + g) * std::size_t(gw) + std::size_t(a + g);
      for (const auto& dir : kAcross) {
        const std::ptrdiff_t off = std::ptrdiff_t(k) * (dir[0] + std::ptrdiff_t(dir[1]) * gw);
        BoundaryRow rows;
        for (int q = 0; q < 7; ++q) {
          rows.before[q] = planes.data() + std::size_t(q) * gplane + std::ptrdiff_t(base) - off;
          rows.after[q] = planes.data() + std::size_t(q) * gplane + std::ptrdiff_t(base) + off;
        }
        boundary_row(rows, std::size_t(n_row), cos_cluster, hit.data());
      }
      for (int x = 0; x < n_row; ++x) {
        const std::size_t i = std::size_t(cv) * std::size_t(W) + std::size_t(a + x);
        if (patch.in[i] && hit[std::size_t(x)]) boundary[i] = 1;
      }
    }
  }

  // Regions: 4-connected, depth-continuous cells off the boundary.
  for (std::uint32_t i : c) {
    if (boundary[i]) continue;
    for (const auto& dir : kForward) {
      const std::int64_t j = same(i, dir[0], dir[1]);
      if (j >= 0 && !boundary[std::size_t(j)] && joined(i, j)) sets.unite(i, std::uint32_t(j));
    }
  }
  // Boundary cells join the region next to them, growing out from the regions a ring at a time. Each
  // joins the set of its lowest-numbered neighbour in the ring before that it is depth-continuous with:
  // what visiting that ring's cells in order and claiming their unplaced neighbours gives, found from
  // the few unplaced cells instead of from every cell of the ring.
  std::vector<std::uint32_t> ring_of(cells, 0);  // the ring a cell was placed in (1: the regions), 0: none yet
  std::vector<std::uint32_t> pending;            // the boundary cells not placed yet
  for (std::uint32_t i : c)
    if (boundary[i])
      pending.push_back(i);
    else
      ring_of[i] = 1;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> claims;  // (cell, the neighbour it joins)
  for (std::uint32_t ring = 1; !pending.empty(); ++ring) {
    claims.clear();
    std::size_t still = 0;
    for (std::uint32_t j : pending) {
      std::int64_t by = -1;
      for (const auto& dir : kFourNeighbours) {
        const std::int64_t i = same(j, dir[0], dir[1]);
        if (i >= 0 && ring_of[std::size_t(i)] == ring && (by < 0 || i < by) && joined(std::uint32_t(i), j)) by = i;
      }
      if (by >= 0)
        claims.emplace_back(j, std::uint32_t(by));
      else
        pending[still++] = j;
    }
    if (claims.empty()) break;
    pending.resize(still);
    for (const auto& [j, i] : claims) ring_of[j] = ring + 1, sets.unite(sets.find(i), j);
  }
  // Small regions join the neighbour they touch most (same cluster, depth-continuous), smallest first.
  std::vector<std::uint32_t> root_of(c.size());
  for (int pass = 0; pass < 3; ++pass) {
    for (std::size_t a = 0; a < c.size(); ++a) root_of[a] = sets.find(c[a]), size[root_of[a]] = 0;
    for (std::uint32_t ri : root_of) ++size[ri];
    std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts;  // (small region, neighbour region)
    for (std::size_t a = 0; a < c.size(); ++a) {
      const std::uint32_t i = c[a], ri = root_of[a];
      if (size[ri] >= min_points) continue;
      for (const auto& dir : kFourNeighbours) {
        const std::int64_t j = same(i, dir[0], dir[1]);
        if (!joined(i, j)) continue;
        const std::uint32_t rj = sets.find(std::uint32_t(j));
        if (rj != ri) contacts.emplace_back(ri, rj);
      }
    }
    if (contacts.empty()) break;
    std::sort(contacts.begin(), contacts.end());
    // For each small region (ascending by root), the neighbour with the most contacts (ties: the larger, then
    // the lower root).
    for (std::size_t a = 0; a < contacts.size();) {
      std::size_t b = a;
      std::uint32_t best = contacts[a].second, best_count = 0;
      while (b < contacts.size() && contacts[b].first == contacts[a].first) {
        std::size_t e = b;
        while (e < contacts.size() && contacts[e] == contacts[b]) ++e;
        const std::uint32_t count = std::uint32_t(e - b), rj = contacts[b].second;
        if (count > best_count || (count == best_count && size[rj] > size[best])) best = rj, best_count = count;
        b = e;
      }
      sets.unite(contacts[a].first, best);
      a = b;
    }
  }

  if (support) rejoin_unsupported(pts, height, patch, sets, normal, *support, s);

  // The regions, each as pixels in ascending order.
  std::vector<std::vector<std::uint32_t>> pieces;
  std::vector<std::int64_t> slot(cells, -1);  // a region's root -> its index in pieces
  for (std::uint32_t i : c) {
    const std::uint32_t root = sets.find(i);
    if (slot[root] < 0) slot[root] = std::int64_t(pieces.size()), pieces.emplace_back();
    pieces[std::size_t(slot[root])].push_back(patch.pixel(i));
  }
  return pieces;
}

}  // namespace

std::vector<std::vector<std::uint32_t>> split_concave(const std::vector<Vec3>& pts, std::uint32_t width,
                                                      std::uint32_t height,
                                                      const std::vector<std::vector<std::uint32_t>>& clusters,
                                                      const ClusterSettings& s, const Support* support, int threads) {
  if (height <= 1 || std::size_t(width) * height != pts.size() || clusters.empty()) return clusters;
  // Each cluster on its own (on compute.threads threads): the result does not depend on the order or
  // the number of threads.
  std::vector<std::vector<std::vector<std::uint32_t>>> pieces(clusters.size());
  detail::parallel_for(clusters.size(), threads, [&](std::size_t ci) {
    pieces[ci] = split_cluster(pts, width, height, clusters[ci], s, support);
  });
  // Regions as clusters, sizes as euclidean_clusters', largest first, ties by first index. A cluster
  // whose pieces are all too small stays whole: the split never loses an object the clusters found.
  std::vector<std::vector<std::uint32_t>> out;
  for (std::size_t ci = 0; ci < clusters.size(); ++ci) {
    const std::size_t before = out.size();
    for (auto& piece : pieces[ci])
      if (within_size_limits(piece.size(), s)) out.push_back(std::move(piece));
    if (out.size() == before && within_size_limits(clusters[ci].size(), s)) out.push_back(clusters[ci]);
  }
  order_largest_first(out);
  return out;
}

std::vector<std::vector<std::uint32_t>> split_concave_projected(const std::vector<Vec3>& pts,
                                                                const std::vector<std::vector<std::uint32_t>>& clusters,
                                                                const ClusterSettings& s, const Support* support,
                                                                int threads) {
  const double cell_rad = s.convex_cell_rad;
  if (clusters.empty() || !(cell_rad > 0)) return clusters;
  // The clusters' points on an image grid of cell_rad cells seen from the origin (the camera), the
  // nearest point of each cell kept: the organized split's neighbours.
  const double big = std::numeric_limits<double>::max();
  // (u, v) in cells, false for a point the camera cannot have seen.
  const auto project = [&](const Vec3& p, double& u, double& v) {
    if (!(p.z() > 0)) return false;
    u = double(p.x()) / double(p.z()) / cell_rad, v = double(p.y()) / double(p.z()) / cell_rad;
    return std::abs(u) < 1e6 && std::abs(v) < 1e6;
  };
  double u_lo = big, v_lo = big, u_hi = -big, v_hi = -big, u = 0, v = 0;
  std::size_t count = 0;
  for (const auto& c : clusters)
    for (std::uint32_t i : c) {
      if (!project(pts[i], u, v)) continue;
      u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u), v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
      ++count;
    }
  if (count == 0) return clusters;
  const double w = std::floor(u_hi) - std::floor(u_lo) + 1, h = std::floor(v_hi) - std::floor(v_lo) + 1;
  if (!(w * h <= 16.0 * 1024 * 1024) || h < 2) return clusters;  // a grid this large is no camera's
  const std::uint32_t W = std::uint32_t(w), H = std::uint32_t(h);
  const double u0 = std::floor(u_lo), v0 = std::floor(v_lo);
  constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> kept(std::size_t(W) * H, kEmpty);  // the cell's nearest point
  std::vector<std::uint32_t> cell_of(pts.size(), kEmpty);
  for (const auto& c : clusters)
    for (std::uint32_t i : c) {
      const Vec3& p = pts[i];
      if (!project(p, u, v)) continue;
      const std::size_t cell = std::size_t(std::floor(v) - v0) * W + std::size_t(std::floor(u) - u0);
      cell_of[i] = std::uint32_t(cell);
      std::uint32_t& k = kept[cell];
      if (k == kEmpty || p.z() < pts[k].z() || (p.z() == pts[k].z() && i < k)) k = i;
    }
  const Vec3 nan = Vec3::Constant(std::numeric_limits<float>::quiet_NaN());
  std::vector<Vec3> grid(kept.size(), nan);
  std::vector<std::int32_t> cluster_of(pts.size(), -1);
  for (std::size_t c = 0; c < clusters.size(); ++c)
    for (std::uint32_t i : clusters[c]) cluster_of[i] = std::int32_t(c);
  std::vector<std::vector<std::uint32_t>> grid_clusters(clusters.size());
  std::size_t cells = 0;
  for (std::size_t cell = 0; cell < kept.size(); ++cell)
    if (kept[cell] != kEmpty) {
      grid[cell] = pts[kept[cell]];
      grid_clusters[std::size_t(cluster_of[kept[cell]])].push_back(std::uint32_t(cell));
      ++cells;
    }
  // The rest of the cloud (the table, what lies beyond) in the cells no cluster holds, the nearest
  // point of each: what the view sees past a piece, for the support test.
  if (support)
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (cluster_of[i] >= 0 || !project(pts[i], u, v)) continue;
      const double cu = std::floor(u) - u0, cv = std::floor(v) - v0;
      if (cu < 0 || cv < 0 || cu >= w || cv >= h) continue;
      const std::size_t cell = std::size_t(cv) * W + std::size_t(cu);
      if (kept[cell] != kEmpty) continue;
      Vec3& g = grid[cell];
      if (!(g.z() <= pts[i].z())) g = pts[i];  // NaN (empty) or farther
    }
  // Sizes in cells: the split's small-region rule with min_points scaled to cells; the clusters' own size
  // limits apply to the points afterwards.
  ClusterSettings in_cells = s;
  in_cells.min_points = std::max<std::int64_t>(1, std::llround(double(s.min_points) * double(cells) / double(count)));
  in_cells.max_points = std::numeric_limits<std::int64_t>::max();
  const auto pieces = split_concave(grid, W, H, grid_clusters, in_cells, support, threads);
  std::vector<std::int32_t> piece_of_cell(kept.size(), -1);
  for (std::size_t k = 0; k < pieces.size(); ++k)
    for (std::uint32_t cell : pieces[k]) piece_of_cell[cell] = std::int32_t(k);
  // Each point follows its cell; one whose cell fell in no piece, or that has no cell, stays with the
  // largest piece of its cluster (or its cluster, when the split kept none of it).
  std::vector<std::vector<std::uint32_t>> out(pieces.size());
  std::vector<std::int32_t> largest(clusters.size(), -1);
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const std::size_t c = std::size_t(cluster_of[kept[pieces[k][0]]]);
    if (largest[c] < 0) largest[c] = std::int32_t(k);  // pieces come largest first
  }
  std::vector<std::vector<std::uint32_t>> rest(clusters.size());
  for (std::size_t c = 0; c < clusters.size(); ++c)
    for (std::uint32_t i : clusters[c]) {
      const std::int32_t k = cell_of[i] == kEmpty ? -1 : piece_of_cell[cell_of[i]];
      if (k >= 0)
        out[std::size_t(k)].push_back(i);
      else if (largest[c] >= 0)
        out[std::size_t(largest[c])].push_back(i);
      else
        rest[c].push_back(i);
    }
  for (auto& r : rest)
    if (!r.empty()) out.push_back(std::move(r));
  for (auto& c : out) std::sort(c.begin(), c.end());
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](const std::vector<std::uint32_t>& c) { return !within_size_limits(c.size(), s); }),
            out.end());
  order_largest_first(out);
  return out;
}

}  // namespace geograsp
