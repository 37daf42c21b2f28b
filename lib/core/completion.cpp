#include "core/completion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "kernels/runs.hpp"
#include "kernels/simd.hpp"

namespace geograsp {

namespace {

using detail::kRun;

// Points go through the grid in runs, their coordinates apart, so that the divisions (the cost of
// both building and reading the grid) run in plain loops the compiler vectorizes, for AVX2 too. A
// packed division rounds as a single one does: the same cells as one point at a time.

// (x / z - u0) / cell and (y / z - v0) / cell for count <= kRun points.
GEOGRASP_AVX2_CLONES void cells_of(const float* __restrict x, const float* __restrict y, const float* __restrict z,
                                   std::size_t count, float u0, float v0, float cell, float* __restrict u,
                                   float* __restrict v) {
  for (std::size_t i = 0; i < count; ++i) {
    u[i] = (x[i] / z[i] - u0) / cell;
    v[i] = (y[i] / z[i] - v0) / cell;
  }
}

// A run of count <= kRun points, coordinates apart, and seen[i] = 1 where point i is finite and more
// than 5 cm in front of the camera (comparisons without a branch, which a NaN fails).
struct Run {
  std::size_t count = 0;
  float x[kRun], y[kRun], z[kRun], u[kRun], v[kRun];
  std::uint32_t seen[kRun];
};
void load_run(const Vec3* p, std::size_t count, Run& r) {
  constexpr float kBig = std::numeric_limits<float>::max();
  r.count = count;
  for (std::size_t i = 0; i < count; ++i) r.x[i] = p[i].x(), r.y[i] = p[i].y(), r.z[i] = p[i].z();
  const float* __restrict x = r.x, * __restrict y = r.y, * __restrict z = r.z;
  std::uint32_t* __restrict seen = r.seen;
  for (std::size_t i = 0; i < count; ++i)
    seen[i] = std::uint32_t(x[i] >= -kBig) & std::uint32_t(x[i] <= kBig) & std::uint32_t(y[i] >= -kBig) &
              std::uint32_t(y[i] <= kBig) & std::uint32_t(z[i] > 0.05f) & std::uint32_t(z[i] <= kBig);
}

}  // namespace

ViewDepth::ViewDepth(const std::vector<Vec3>& pts, float cell_rad) : cell_(cell_rad) {
  // The extent of the seen points' directions (x / z, y / z): two divisions a point.
  float u_lo = std::numeric_limits<float>::max(), v_lo = u_lo, u_hi = -u_lo, v_hi = -u_lo;
  Run r;
  std::uint32_t at[kRun];
  for (std::size_t b = 0; b < pts.size(); b += kRun) {
    load_run(pts.data() + b, std::min(kRun, pts.size() - b), r);
    for (std::size_t i = 0; i < r.count; ++i) r.u[i] = r.x[i] / r.z[i], r.v[i] = r.y[i] / r.z[i];
    const std::size_t k = detail::kept_indices(r.seen, r.count, 0, at);
    for (std::size_t j = 0; j < k; ++j) {
      const float u = r.u[at[j]], v = r.v[at[j]];
      u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u), v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
    }
  }
  // Directions beyond +-2 (63 degrees off the axis) are no camera's: clamp the grid's size.
  u_lo = std::clamp(u_lo, -2.0f, 2.0f), v_lo = std::clamp(v_lo, -2.0f, 2.0f);
  u_hi = std::clamp(u_hi, -2.0f, 2.0f), v_hi = std::clamp(v_hi, -2.0f, 2.0f);
  if (!(u_hi >= u_lo && v_hi >= v_lo)) return;  // no point, or none inside those directions
  u0_ = u_lo, v0_ = v_lo;
  width_ = int((u_hi - u_lo) / cell_) + 1, height_ = int((v_hi - v_lo) / cell_) + 1;
  cells_.assign(std::size_t(width_) * std::size_t(height_), -1.0f);
  // Each seen point's cell, as nearest_z() computes it, and the nearest z in each cell.
  const float w = float(width_), h = float(height_);
  std::uint32_t in[kRun];
  for (std::size_t b = 0; b < pts.size(); b += kRun) {
    load_run(pts.data() + b, std::min(kRun, pts.size() - b), r);
    cells_of(r.x, r.y, r.z, r.count, u0_, v0_, cell_, r.u, r.v);
    // Checked as floats: a point far outside the grid does not fit an int (found by fuzzing).
    for (std::size_t i = 0; i < r.count; ++i)
      in[i] = r.seen[i] & std::uint32_t(r.u[i] >= 0) & std::uint32_t(r.v[i] >= 0) & std::uint32_t(r.u[i] < w) &
              std::uint32_t(r.v[i] < h);
    const std::size_t k = detail::kept_indices(in, r.count, 0, at);
    for (std::size_t j = 0; j < k; ++j) {
      const std::uint32_t i = at[j];
      float& z = cells_[std::size_t(int(r.v[i])) * std::size_t(width_) + std::size_t(int(r.u[i]))];
      // Without a branch: neighbouring points share cells, and which is nearer is a coin toss.
      const float was = z;
      z = was < 0 || r.z[i] < was ? r.z[i] : was;
    }
  }
}

void ViewDepth::nearest_z(const float* x, const float* y, const float* z, std::size_t count, float* out) const {
  float u[kRun], v[kRun];
  for (std::size_t b = 0; b < count; b += kRun) {
    const std::size_t m = std::min(kRun, count - b);
    cells_of(x + b, y + b, z + b, m, u0_, v0_, cell_, u, v);
    for (std::size_t i = 0; i < m; ++i) {
      const float fu = u[i], fv = v[i];
      const bool inside =
          !cells_.empty() && z[b + i] > 0.05f && fu >= 0 && fv >= 0 && fu < float(width_) && fv < float(height_);
      out[b + i] = inside ? cells_[std::size_t(int(fv)) * std::size_t(width_) + std::size_t(int(fu))] : -1.0f;
    }
  }
}

namespace {

Vec3 mirror(const Vec3& p, const Vec3& n, float offset) {
  return p - 2.0f * (n.dot(p) + offset) * n;
}

// The points that decide, coordinates apart.
struct Sample {
  std::vector<float> x, y, z;
  std::size_t size() const { return x.size(); }
};

// Share of (a sample of) the mirrored points that the view contradicts; the
// count stops once the share exceeds `stop` (the caller's best so far: the
// result then only needs to be worse than it). `along` holds n.dot(p) for each
// sample point p, the same for every offset.
double contradiction(const Sample& sample, const std::vector<float>& along, const Vec3& n, float offset,
                     const ViewDepth& view, float tolerance, double stop) {
  const std::size_t count = sample.size();
  if (count == 0) return 1.0;
  const double size = double(count);
  // In whole points: a share is a count over size, and a count above the best one's is worse.
  const double most = std::round(std::min(stop, 1.0) * size);
  std::size_t bad = 0;
  // Runs of 16: long enough for vectorized loops, short enough that a hypothesis stops soon after
  // its count exceeds the best.
  constexpr std::size_t kCheck = 16;
  float qx[kCheck], qy[kCheck], qz[kCheck], z[kCheck];
  const float nx = n.x(), ny = n.y(), nz = n.z();
  for (std::size_t b = 0; b < count; b += kCheck) {
    const std::size_t m = std::min(kCheck, count - b);
    for (std::size_t i = 0; i < m; ++i) {  // mirror(), coordinate by coordinate
      const float t = 2.0f * (along[b + i] + offset);
      qx[i] = sample.x[b + i] - t * nx, qy[i] = sample.y[b + i] - t * ny, qz[i] = sample.z[b + i] - t * nz;
    }
    view.nearest_z(qx, qy, qz, m, z);
    // Nothing measured there, or measured behind it: seen through.
    for (std::size_t i = 0; i < m; ++i) bad += z[i] < 0 || z[i] > qz[i] + tolerance;
    if (double(bad) > most) break;  // (counted to the end of the run: still only worse than stop)
  }
  return double(bad) / size;
}

}  // namespace

Completion complete_by_symmetry(const std::vector<Vec3>& pts, const Vec3& c, const Vec3& table_normal,
                                const ViewDepth& view, const SymmetrySettings& s) {
  Completion out;
  out.points = pts;
  if (pts.empty() || view.empty()) return out;
  const Vec3 up = table_normal.normalized();
  // The horizontal direction away from the camera; none when looking straight down.
  const Vec3 away = c - c.dot(up) * up;
  if (away.norm() < 0.3f * c.norm()) return out;
  const Vec3 h0 = away.normalized(), side = up.cross(h0);

  // At most 400 points decide (every k-th: deterministic).
  Sample sample;
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / 400);
  for (std::size_t i = 0; i < pts.size(); i += stride) {
    sample.x.push_back(pts[i].x()), sample.y.push_back(pts[i].y()), sample.z.push_back(pts[i].z());
  }

  const float tol = float(s.tolerance_m);
  // Each point along the view and across it: how far it reaches along any plane's normal below.
  std::vector<float> ahead(pts.size()), across(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) ahead[i] = pts[i].dot(h0), across[i] = pts[i].dot(side);
  const float c_ahead = c.dot(h0), c_across = c.dot(side);
  // Too near the camera, the mirrored top and back stick out in front of the
  // object; too far, the mirrored front floats where the camera saw the table.
  // The plausible plane lies between: the least contradicted (angle, offset), on
  // a coarse grid of offsets refined around its best.
  double best = 2.0, best_t = -1;
  const int steps = s.angle_step_rad > 0 ? int(std::floor(s.max_angle_rad / s.angle_step_rad + 1e-9)) : 0;
  for (int k = -steps; k <= steps; ++k) {
    const double a = k * s.angle_step_rad;
    const float ca = float(std::cos(a)), sa = float(std::sin(a));
    const Vec3 n = (ca * h0 + sa * side).normalized();
    double angle_best = 2.0, angle_t = 0;
    // The plane lies within what the camera sees of the object along its normal, however well
    // clutter behind hides a copy farther back: the copy meets the seen points, and the object is
    // at most twice as deep as what its top or side shows. (A plane beyond them leaves a gap
    // through the object's middle, where the cutting plane then meets nothing.)
    const float reach = detail::largest_combination(ahead.data(), across.data(), pts.size(), ca, sa);
    const double max_offset = std::min(s.max_offset_m, double(reach - (ca * c_ahead + sa * c_across)));
    // n.dot(p), its terms added in Eigen's order (x + (y + z): a test holds Eigen to it).
    std::vector<float> along(sample.size());
    for (std::size_t i = 0; i < along.size(); ++i)
      along[i] = n.x() * sample.x[i] + (n.y() * sample.y[i] + n.z() * sample.z[i]);
    auto cost = [&](double t) {
      return contradiction(sample, along, n, -(n.dot(c) + float(t)), view, tol, angle_best);
    };
    const double coarse = 0.01;
    for (double t = 0; t <= max_offset + 1e-9; t += coarse) {
      const double v = cost(t);
      if (v <= angle_best) angle_best = v, angle_t = t;
    }
    const double around = angle_t;
    for (double t = std::max(0.0, around - coarse); t <= std::min(max_offset, around + coarse) + 1e-9; t += 0.002) {
      const double v = cost(t);
      if (v <= angle_best) angle_best = v, angle_t = t;
    }
    // A tie goes to the plane nearest the view direction (k = 0 first, then +-1, ...).
    const double penalised = angle_best + 0.002 * std::abs(k);
    if (penalised < best) {
      best = penalised;
      best_t = angle_t;
      out.plane.normal = n;
      out.plane.offset = -(n.dot(c) + float(angle_t));
      out.violations = angle_best;
    }
  }
  if (best_t < 0 || out.violations > s.max_violations) return out;
  out.mirrored = true;
  out.offset_m = best_t;
  out.points.reserve(2 * pts.size());
  for (const Vec3& p : pts) out.points.push_back(mirror(p, out.plane.normal, out.plane.offset));
  return out;
}

namespace {

constexpr double kOverhangWindow_m = 0.02;  // supported_centre: a slice's own volume, the points this far above it
constexpr float kProbeDrop_m = 0.02f;       // probes this far below the lowest seen points
constexpr float kLowestBand_m = 0.01f;      // the seen points this near the lowest are probed
constexpr float kSeenPast_m = 0.01f;        // the camera sees past a probe: its surface this far beyond
constexpr float kCarrier_m = 0.02f;         // a surface at most this far in front of a probe: what carries the object

// A column's lowest and highest t2 (at its middle, u) among a shadow's or a slice's extremes, when it has any
// point: the hull of a shadow passes through those extremes (to within a column at its two ends).
void add_column(std::vector<Eigen::Vector2f>& extremes, float u, float lo, float hi) {
  if (!(lo <= hi)) return;
  extremes.emplace_back(u, lo);
  if (hi > lo) extremes.emplace_back(u, hi);
}

// supported_centre's grid: per slice (height) and column (along t1), the lowest and highest t2.
struct SliceGrid {
  const std::vector<float>& lo;
  const std::vector<float>& hi;
  int slices, columns;
  float thickness, u_lo, width;

  // True when no point lies in slices [first, first + window).
  bool empty_from(int first, int window) const {
    for (int k = first; k < std::min(slices, first + window); ++k)
      for (int j = 0; j < columns; ++j)
        if (lo[std::size_t(k) * std::size_t(columns) + std::size_t(j)] <=
            hi[std::size_t(k) * std::size_t(columns) + std::size_t(j)])
          return false;
    return true;
  }

  // The height of the centroid of the slices' own volume: each slice the hull of the points of it and of the
  // window - 1 slices above it.
  std::optional<double> volume_height(int window) const {
    using P2 = Eigen::Vector2f;
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<P2> extremes;
    double volume = 0, moment = 0;
    for (int k = 0; k < slices; ++k) {
      extremes.clear();
      for (int j = 0; j < columns; ++j) {
        float a = inf, b = -inf;
        for (int q = k; q < std::min(slices, k + window); ++q) {
          const std::size_t cell = std::size_t(q) * std::size_t(columns) + std::size_t(j);
          a = std::min(a, lo[cell]), b = std::max(b, hi[cell]);
        }
        add_column(extremes, u_lo + (float(j) + 0.5f) * width, a, b);
      }
      const std::vector<P2> hull = convex_hull_of_sorted(extremes);
      if (hull.size() < 3) continue;
      const double area = polygon_moments(hull).area;
      volume += area;
      moment += area * (double(k) + 0.5) * double(thickness);
    }
    return volume > 0 ? std::optional<double>(moment / volume) : std::nullopt;
  }
};

// True when nothing stands in front of most points kProbeDrop_m below the lowest seen ones (those within
// kLowestBand_m of the lowest): the camera sees past them (what was seen ends above empty space), or sees a
// surface at most kCarrier_m in front of them (what was seen rests on it). A neighbour that hides the
// object's lower half stands further in front.
bool open_below(const std::vector<Vec3>& pts, std::size_t seen, const Plane& table, const ViewDepth& view) {
  float lowest = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < seen; ++i) lowest = std::min(lowest, table.signed_distance(pts[i]));
  const Vec3 down = -table.normal.normalized();
  std::size_t probes = 0, open = 0;
  for (std::size_t i = 0; i < seen; ++i) {
    if (table.signed_distance(pts[i]) > lowest + kLowestBand_m) continue;
    const Vec3 probe = pts[i] + kProbeDrop_m * down;
    ++probes;
    const float z = view.nearest_z(probe);
    open += z > probe.z() + kSeenPast_m || (z > 0 && z >= probe.z() - kCarrier_m);
  }
  return probes > 0 && 2 * open >= probes;
}

}  // namespace

Vec3 supported_centre(const std::vector<Vec3>& pts, const Plane& table, double slice_m, const Vec3& fallback,
                      const ViewDepth* view, std::size_t seen) {
  using P2 = Eigen::Vector2f;
  const Vec3 n = table.normal.normalized(), t1 = n.unitOrthogonal(), t2 = n.cross(t1);
  float top = 0, u_lo = std::numeric_limits<float>::max(), u_hi = -u_lo;
  for (const Vec3& p : pts) {
    top = std::max(top, table.signed_distance(p));
    u_lo = std::min(u_lo, p.dot(t1)), u_hi = std::max(u_hi, p.dot(t1));
  }
  if (!(top > 0) || !(slice_m > 0)) return fallback;
  Vec3 c = fallback - (table.signed_distance(fallback) - 0.5f * top) * n;  // half way up
  // A grid of slices (height) by columns (along t1), both slice_m wide; each
  // cell keeps the lowest and highest t2 of its points. The hull of a shadow
  // passes through those extremes (to within a column at its two ends).
  const int slices = std::clamp(int(std::ceil(double(top) / slice_m)), 1, 256);
  const int columns = std::clamp(int(double(u_hi - u_lo) / slice_m) + 1, 1, 256);
  const float thickness = top / float(slices), width = std::max((u_hi - u_lo) / float(columns), 1e-6f);
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> lo(std::size_t(slices) * std::size_t(columns), inf), hi(lo.size(), -inf);
  for (const Vec3& p : pts) {
    const int k = std::clamp(int(table.signed_distance(p) / thickness), 0, slices - 1);
    const int j = std::clamp(int((p.dot(t1) - u_lo) / width), 0, columns - 1);
    const std::size_t cell = std::size_t(k) * std::size_t(columns) + std::size_t(j);
    lo[cell] = std::min(lo[cell], p.dot(t2)), hi[cell] = std::max(hi[cell], p.dot(t2));
  }
  // From the top down, each shadow is the one above it and the slice's points.
  std::vector<float> shadow_lo(std::size_t(columns), inf), shadow_hi(std::size_t(columns), -inf);
  std::vector<P2> extremes;
  double volume = 0;
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  for (int k = slices - 1; k >= 0; --k) {
    extremes.clear();
    for (int j = 0; j < columns; ++j) {
      const std::size_t cell = std::size_t(k) * std::size_t(columns) + std::size_t(j);
      shadow_lo[std::size_t(j)] = std::min(shadow_lo[std::size_t(j)], lo[cell]);
      shadow_hi[std::size_t(j)] = std::max(shadow_hi[std::size_t(j)], hi[cell]);
      add_column(extremes, u_lo + (float(j) + 0.5f) * width, shadow_lo[std::size_t(j)], shadow_hi[std::size_t(j)]);
    }
    const std::vector<P2> hull = convex_hull_of_sorted(extremes);
    if (hull.size() < 3) continue;
    const PolygonMoments m = polygon_moments(hull);
    volume += m.area;
    weighted += m.area * m.centroid;
  }
  if (!(volume > 0)) return c;
  const Eigen::Vector2d g = weighted / volume;
  const Vec3 centre = c + (float(g.x()) - c.dot(t1)) * t1 + (float(g.y()) - c.dot(t2)) * t2;
  if (!view || seen == 0) return centre;
  const SliceGrid grid{lo, hi, slices, columns, thickness, u_lo, width};
  const int window = std::max(1, int(std::lround(kOverhangWindow_m / double(thickness))));
  if (!grid.empty_from(std::clamp(int(0.5f * top / thickness), 0, slices - 1), window) ||
      !open_below(pts, std::min(seen, pts.size()), table, *view))
    return centre;
  const std::optional<double> height = grid.volume_height(window);
  return height ? Vec3(centre - (table.signed_distance(centre) - float(*height)) * n) : centre;
}

}  // namespace geograsp
