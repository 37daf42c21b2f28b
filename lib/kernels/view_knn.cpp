#include "kernels/view_knn.hpp"

#include "kernels/ball_scan.hpp"
#include "kernels/parallel.hpp"
#include "kernels/simd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace geograsp::detail {
namespace {
constexpr double kMinDepth = 0.05;
// Rows of cells about two points tall, columns half a point wide (over the
// extent's area): few rows to visit per query, little of each row outside the
// disc. Measured on the bundled objects (README, "Speed").
constexpr double kRowsPerPoint = 0.25, kColumnsPerRow = 4.0;
// A query's ball starts at its neighbour's k-th distance times kGrow, and the
// distances below kInner times it are taken as all among the nearest.
constexpr double kGrow = 1.1, kInner = 0.9;
constexpr std::size_t kSmallRing = 48;  // rings up to this size are selected by binning and ranking
constexpr std::size_t kPointsPerThread = 1000;  // fewer: a thread costs more than it saves

// The need smallest of r[0 .. n) (n <= kSmallRing) into out, by counting each
// one's rank: no branch to mispredict, unlike a selection algorithm on so few.
// Returns the largest of them.
double smallest_by_rank(const double* r, std::size_t n, std::size_t need, double* out) {
  std::int64_t rank[kSmallRing];
  for (std::size_t i = 0; i < n; ++i) {
    const double x = r[i];
    std::int64_t below = 0;
    for (std::size_t j = 0; j < n; ++j) below += r[j] < x;
    rank[i] = below;
  }
  std::size_t taken = 0;
  double largest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    out[taken] = r[i];
    const bool in = std::size_t(rank[i]) < need;
    taken += in;
    largest = in && r[i] > largest ? r[i] : largest;
  }
  // Ties at the boundary: the tied values are equal, any need of them will do.
  if (taken > need) {
    std::size_t keep = 0;
    std::size_t excess = taken - need;
    for (std::size_t i = 0; i < taken; ++i) {
      if (out[i] == largest && excess > 0) { --excess; continue; }
      out[keep++] = out[i];
    }
  }
  return largest;
}

// The same for values in (lo, hi]: binned first (about one value per bin), so
// only the few in the bin where the need-th falls are ranked.
double smallest_of_few(const double* r, std::size_t n, std::size_t need, double lo, double hi, double* out) {
  constexpr int kBins = 16;
  std::size_t count[kBins] = {};
  std::uint8_t bin[kSmallRing];
  const double scale = kBins / (hi - lo);
  for (std::size_t i = 0; i < n; ++i) {
    bin[i] = std::uint8_t(std::clamp(int((r[i] - lo) * scale), 0, kBins - 1));
    ++count[bin[i]];
  }
  int boundary = 0;
  std::size_t below = 0;
  while (below + count[boundary] < need) below += count[boundary++];
  double tied[kSmallRing];
  std::size_t taken = 0, n_tied = 0;
  for (std::size_t i = 0; i < n; ++i) {
    out[taken] = r[i], tied[n_tied] = r[i];
    taken += bin[i] < boundary;
    n_tied += bin[i] == boundary;
  }
  return smallest_by_rank(tied, n_tied, need - below, out + below);
}
}  // namespace

bool ViewGrid::usable(const std::vector<Vec3>& points) {
  for (const Vec3& p : points)
    if (!is_finite(p) || !(p.z() >= kMinDepth)) return false;
  return !points.empty();
}

void ViewGrid::cell_of(double x, double y, double z, double& u, double& v) const {
  u = fx_ * x / z - u0_;
  v = f_ * y / z - v0_;
}

ViewGrid::ViewGrid(const std::vector<Vec3>& points) : pts_(points) {
  // Image-plane extent, and scales giving about one point per cell of the
  // extent's area (capped so that outliers cannot make the grid large).
  double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
  for (const Vec3& p : points) {
    const double a = double(p.x()) / double(p.z()), b = double(p.y()) / double(p.z());
    a0 = std::min(a0, a), a1 = std::max(a1, a), b0 = std::min(b0, b), b1 = std::max(b1, b);
  }
  const double n = double(points.size());
  const double area = std::max((a1 - a0) * (b1 - b0), 1e-12);
  f_ = std::sqrt(kRowsPerPoint * n / area);
  const double max_cells = 4.0 * n + 1024.0;
  if ((a1 - a0) * f_ * kColumnsPerRow + 1 > 65536 || (b1 - b0) * f_ + 1 > 65536 ||
      ((a1 - a0) * f_ * kColumnsPerRow + 1) * ((b1 - b0) * f_ + 1) > max_cells)
    f_ = std::min(f_, std::sqrt(max_cells / kColumnsPerRow /
                                std::max(((a1 - a0) + 1e-9) * ((b1 - b0) + 1e-9), 1e-12)) * 0.5);
  fx_ = kColumnsPerRow * f_;
  u0_ = fx_ * a0, v0_ = f_ * b0;
  w_ = std::max(1, int(std::floor((a1 - a0) * fx_)) + 1);
  h_ = std::max(1, int(std::floor((b1 - b0) * f_)) + 1);
  start_.assign(std::size_t(w_) * std::size_t(h_) + 1, 0);
  std::vector<std::uint32_t> cell(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    double u, v;
    cell_of(points[i].x(), points[i].y(), points[i].z(), u, v);
    const int cu = std::clamp(int(u), 0, w_ - 1), cv = std::clamp(int(v), 0, h_ - 1);
    cell[i] = std::uint32_t(cv * w_ + cu);
    ++start_[cell[i] + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  order_.resize(points.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) order_[fill[cell[i]]++] = std::uint32_t(i);
}

void ViewGrid::neighbour_distance_sums(std::size_t k, const RootSum& root_sum, std::vector<double>& sums,
                                       std::vector<char>& answered, int threads, bool simd) const {
  const std::size_t n = pts_.size(), m = k + 1;
  sums.assign(n, 0.0);
  answered.assign(n, 0);
  // About one point per cell is the design; a cell holding many more (heaps of
  // coincident points) would make every query near it scan the heap: the
  // k-d tree answers such clouds instead.
  const std::size_t crowded = std::max<std::size_t>(4 * m, 256);
  for (std::size_t c = 0; c + 1 < start_.size(); ++c)
    if (start_[c + 1] - start_[c] > crowded) return;
  // Coordinates in double, in cell order: contiguous reads.
  std::vector<double> xs(n + kScanPadding), ys(n + kScanPadding), zs(n + kScanPadding);
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3& p = pts_[order_[j]];
    xs[j] = p.x(), ys[j] = p.y(), zs[j] = p.z();
  }
  // The queries in cell order, in one contiguous share per thread; each share
  // starts afresh, and every answer is exact, so the split changes nothing.
  const std::size_t shares = share_count(n, kPointsPerThread, threads);
  parallel_for(shares, int(shares), [&](std::size_t share) {
    answer_queries(std::uint32_t(n * share / shares), std::uint32_t(n * (share + 1) / shares), k, root_sum,
                   {xs.data(), ys.data(), zs.data()}, ball_scan(simd), sums, answered);
  });
}

void ViewGrid::answer_queries(std::uint32_t first, std::uint32_t last, std::size_t k, const RootSum& root_sum,
                              const ScanPoints& coords, BallScan scan, std::vector<double>& sums,
                              std::vector<char>& answered) const {
  const std::size_t n = pts_.size(), m = k + 1;
  // Squared distances found in the ball, split at a radius the k-th distance
  // very likely exceeds: the inner ones are (almost always) all among the k + 1
  // nearest, so only the few in the ring between need selecting.
  std::vector<double> inner(n + kScanPadding), ring(n + kScanPadding);  // a window holds at most n points
  std::vector<ScanRun> rows(static_cast<std::size_t>(h_));
  double chosen[kSmallRing];
  double previous = 0;  // the k-th distance of the previous query (0: none)
  const double wmax = double(w_) - 0.5, hmax = double(h_) - 0.5;
  for (std::uint32_t jq = first; jq < last; ++jq) {
    const double qx = coords.x[jq], qy = coords.y[jq], qz = coords.z[jq];
    double u, v;
    cell_of(qx, qy, qz, u, v);
    // Image-plane radius (rows) of the ball of radius d: gain d / (qz - d); the
    // small margin covers the rounding of u, v and of the bound itself.
    const double gain = f_ * std::sqrt(1.0 + (qx * qx + qy * qy) / (qz * qz)) * (1.0 + 1e-9);
    // A neighbour's k-th distance, a little more; or, first, the ball of m
    // points on a surface filling its cells.
    double d = previous > 0 ? kGrow * previous : std::sqrt(double(m) / 3.14159) * qz / f_;
    const double inner2 = previous > 0 ? (kInner * previous) * (kInner * previous) : 0.0;
    for (int attempt = 0; attempt < 32; ++attempt) {
      if (!(d < qz - kMinDepth / 2)) break;  // the ball reaches the camera: the k-d tree answers
      const double radius = gain * d / (qz - d) + 1e-9;
      // Cells are clamped, so truncating (instead of flooring) values that
      // are first clamped to [0, size) gives the same range of cells.
      const double r2 = radius * radius;
      const int y_lo = int(std::clamp(v - radius, 0.0, hmax)), y_hi = int(std::clamp(v + radius, 0.0, hmax));
      std::size_t n_rows = 0;
      for (int y = y_lo; y <= y_hi; ++y) {
        // The disc's half-width (columns) over this row of cells [y, y + 1).
        const double gap = std::max({0.0, double(y) - v, v - double(y + 1)});
        const double half = kColumnsPerRow * std::sqrt(std::max(0.0, r2 - gap * gap));
        const int x_lo = int(std::clamp(u - half, 0.0, wmax)), x_hi = int(std::clamp(u + half, 0.0, wmax));
        const std::size_t row = std::size_t(y) * std::size_t(w_);
        rows[n_rows++] = {start_[row + std::size_t(x_lo)], start_[row + std::size_t(x_hi) + 1]};
      }
      const double d2_max = d * d;
      const ScanSplit split =
          scan(coords, rows.data(), n_rows, {qx, qy, qz}, inner2, d2_max, inner.data(), ring.data());
      const std::size_t n_inner = split.inner, n_ring = split.ring;
      if (n_inner + n_ring < m) {  // the ball was too small: grow it as the area it covers
        d *= std::max(1.1, 1.05 * std::sqrt(double(m) / double(std::max<std::size_t>(n_inner + n_ring, 1))));
        continue;
      }
      const auto at = [](std::vector<double>& a, std::size_t i) { return a.begin() + std::ptrdiff_t(i); };
      double kth2;
      if (n_inner >= m) {  // the k-th distance is inside the inner radius
        std::nth_element(inner.begin(), at(inner, m - 1), at(inner, n_inner));
        sums[order_[jq]] = root_sum(inner.data(), m);
        kth2 = inner[m - 1];
      } else if (n_ring > kSmallRing) {
        const std::size_t need = m - n_inner;
        std::nth_element(ring.begin(), at(ring, need - 1), at(ring, n_ring));
        sums[order_[jq]] = root_sum(inner.data(), n_inner, ring.data(), need);
        kth2 = ring[need - 1];
      } else {
        const std::size_t need = m - n_inner;
        kth2 = smallest_of_few(ring.data(), n_ring, need, inner2, d2_max, chosen);
        sums[order_[jq]] = root_sum(inner.data(), n_inner, chosen, need);
      }
      answered[order_[jq]] = 1;
      previous = std::sqrt(kth2);
      break;
    }
    if (!answered[order_[jq]]) previous = 0;
  }
}

RootSum::RootSum(const std::vector<Vec3>& points, std::size_t terms) {
  // No distance exceeds the extent's diagonal; scale so that terms of them
  // stay below 2^52.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& p : points)
    if (is_finite(p)) lo = lo.cwiseMin(p.cast<double>()), hi = hi.cwiseMax(p.cast<double>());
  const double diagonal = points.empty() || !(hi.x() >= lo.x()) ? 0.0 : (hi - lo).norm();
  const double bound = std::max(diagonal, 1e-30) * double(std::max<std::size_t>(terms, 1));
  scale_ = std::ldexp(1.0, 52 - std::ilogb(bound) - 1);
}

namespace {
// Each term rounded to an integer (held exactly in a double below 2^52: adding and taking away 2^52
// rounds it) and added exactly: the partial sums' order does not matter, so the AVX2 clone's wider
// vectors give the same sum bit for bit.
GEOGRASP_AVX2_CLONES double rounded_root_sum(const double* d2, std::size_t count, double scale) {
  double t[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= count; i += 4)
    for (int l = 0; l < 4; ++l) t[l] += (std::sqrt(d2[i + l]) * scale + 0x1p52) - 0x1p52;
  for (; i < count; ++i) t[0] += (std::sqrt(d2[i]) * scale + 0x1p52) - 0x1p52;
  return (t[0] + t[1]) + (t[2] + t[3]);
}
}  // namespace

double RootSum::operator()(const double* a, std::size_t na, const double* b, std::size_t nb) const {
  // The sum stays below 2^53 (the constructor's scale).
  const double total = rounded_root_sum(a, na, scale_) + rounded_root_sum(b, nb, scale_);
  if (total < 0x1p53) return total / scale_;
  double plain = 0;  // distances off the scale (non-finite input): the plain sum, NaN or inf
  for (std::size_t i = 0; i < na; ++i) plain += std::sqrt(a[i]);
  for (std::size_t i = 0; i < nb; ++i) plain += std::sqrt(b[i]);
  return plain;
}

}  // namespace geograsp::detail
