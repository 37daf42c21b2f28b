#include "view_knn.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace geograsp::detail {
namespace {
constexpr double kMinDepth = 0.05;
}

bool ViewGrid::usable(const std::vector<Vec3>& points) {
  for (const Vec3& p : points)
    if (!is_finite(p) || !(p.z() >= kMinDepth)) return false;
  return !points.empty();
}

void ViewGrid::cell_of(const Vec3& p, double& u, double& v) const {
  u = f_ * double(p.x()) / double(p.z()) - u0_;
  v = f_ * double(p.y()) / double(p.z()) - v0_;
}

ViewGrid::ViewGrid(const std::vector<Vec3>& points) : pts_(points) {
  // Image-plane extent, and a scale giving about one point per cell of the
  // extent's area (capped so that outliers cannot make the grid large).
  double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
  for (const Vec3& p : points) {
    const double a = double(p.x()) / double(p.z()), b = double(p.y()) / double(p.z());
    a0 = std::min(a0, a), a1 = std::max(a1, a), b0 = std::min(b0, b), b1 = std::max(b1, b);
  }
  const double n = double(points.size());
  const double area = std::max((a1 - a0) * (b1 - b0), 1e-12);
  f_ = std::sqrt(n / area);
  const double max_cells = 4.0 * n + 1024.0;
  if ((a1 - a0) * f_ + 1 > 65536 || (b1 - b0) * f_ + 1 > 65536 || ((a1 - a0) * f_ + 1) * ((b1 - b0) * f_ + 1) > max_cells)
    f_ = std::min(f_, std::sqrt(max_cells / std::max(((a1 - a0) + 1e-9) * ((b1 - b0) + 1e-9), 1e-12)) * 0.5);
  u0_ = f_ * a0, v0_ = f_ * b0;
  w_ = std::max(1, int(std::floor((a1 - a0) * f_)) + 1);
  h_ = std::max(1, int(std::floor((b1 - b0) * f_)) + 1);
  start_.assign(std::size_t(w_) * std::size_t(h_) + 1, 0);
  std::vector<std::uint32_t> cell(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    double u, v;
    cell_of(points[i], u, v);
    const int cu = std::clamp(int(u), 0, w_ - 1), cv = std::clamp(int(v), 0, h_ - 1);
    cell[i] = std::uint32_t(cv * w_ + cu);
    ++start_[cell[i] + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  order_.resize(points.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) order_[fill[cell[i]]++] = std::uint32_t(i);
}

void ViewGrid::neighbour_distance_sums(std::size_t k, std::vector<double>& sums, std::vector<char>& answered) const {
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
  std::vector<double> xs(n), ys(n), zs(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3& p = pts_[order_[j]];
    xs[j] = p.x(), ys[j] = p.y(), zs[j] = p.z();
  }
  std::vector<double> cand;
  int r = 1;
  double cutoff = 0;  // squared-distance bound carried over from the previous query (0: none yet)
  for (int cv = 0; cv < h_; ++cv)
    for (int cu = 0; cu < w_; ++cu) {
      const std::size_t cell = std::size_t(cv) * std::size_t(w_) + std::size_t(cu);
      for (std::uint32_t jq = start_[cell]; jq < start_[cell + 1]; ++jq) {
        const double qx = xs[jq], qy = ys[jq], qz = zs[jq];
        const double slope = 1.0 + std::max(std::abs(qx), std::abs(qy)) / qz;
        bool done = false;
        for (int attempt = 0; attempt < 8 && !done; ++attempt) {
          cand.clear();
          const int u_lo = std::max(0, cu - r), u_hi = std::min(w_ - 1, cu + r);
          const int v_lo = std::max(0, cv - r), v_hi = std::min(h_ - 1, cv + r);
          const bool whole = u_lo == 0 && v_lo == 0 && u_hi == w_ - 1 && v_hi == h_ - 1;
          const double c = cutoff > 0 ? cutoff : std::numeric_limits<double>::infinity();
          for (int y = v_lo; y <= v_hi; ++y) {
            const std::size_t row = std::size_t(y) * std::size_t(w_);
            const std::uint32_t e = start_[row + std::size_t(u_hi) + 1];
            for (std::uint32_t j = start_[row + std::size_t(u_lo)]; j < e; ++j) {
              const double dx = xs[j] - qx, dy = ys[j] - qy, dz = zs[j] - qz;
              const double d2 = dx * dx + dy * dy + dz * dz;
              if (d2 <= c) cand.push_back(d2);
            }
          }
          if (cand.size() < m) {
            if (whole && cutoff == 0) {  // fewer points than m in all: every one of them
              std::sort(cand.begin(), cand.end());
              double sum = 0;
              for (std::size_t i = 1; i < cand.size(); ++i) sum += std::sqrt(cand[i]);
              sums[order_[jq]] = sum, answered[order_[jq]] = 1;
              done = true;
            } else if (cutoff > 0) {
              cutoff = 0;  // the carried bound was too tight: read the window in full
            } else {
              r = std::min(2 * r, 4096);
            }
            continue;
          }
          std::nth_element(cand.begin(), cand.begin() + std::ptrdiff_t(m - 1), cand.end());
          const double dk = std::sqrt(cand[m - 1]);
          if (!whole) {
            if (dk >= qz - kMinDepth / 2) break;  // the ball reaches the camera: the k-d tree answers
            const double reach = f_ * dk * slope / (qz - dk);
            if (reach > double(r)) {
              if (reach > 4096) break;
              r = int(std::ceil(reach)) + 1;
              cutoff = 0;
              continue;
            }
          }
          cand.resize(m);
          std::sort(cand.begin(), cand.end());
          double sum = 0;
          for (std::size_t i = 1; i < m; ++i) sum += std::sqrt(cand[i]);
          sums[order_[jq]] = sum, answered[order_[jq]] = 1;
          // The next query is a neighbour: start from this radius and bound (with room).
          const double next = f_ * dk * slope / (qz - dk);  // inf or NaN for far-flung points
          r = next < 4096 ? std::max(1, int(std::ceil(next)) + 1) : 4096;
          cutoff = 1.5 * cand[m - 1];
          done = true;
        }
        if (!done) cutoff = 0;
      }
    }
}

}  // namespace geograsp::detail
