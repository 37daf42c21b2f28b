#include "core/table.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace geograsp {
namespace {

// The points that score hypotheses, one array per axis: each hypothesis is
// scored in one vectorized pass.
struct Sample {
  std::vector<float> x, y, z;
  std::size_t size() const { return x.size(); }
};

// Inliers of `plane` in the sample, counted.
std::size_t count_inliers(const Sample& s, const Plane& plane, float threshold) {
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) n += std::abs(plane.signed_distance(s.x[i], s.y[i], s.z[i])) <= threshold;
  return n;
}

// Inliers of `plane` among points[set], collected.
std::vector<std::uint32_t> inliers_of(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& set,
                                      const Plane& plane, float threshold) {
  std::vector<std::uint32_t> in;
  for (std::uint32_t i : set)
    if (std::abs(plane.signed_distance(points[i])) <= threshold) in.push_back(i);
  return in;
}

// Least-squares plane through points[set]: the normal is the direction of least variance.
bool fit_plane(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& set, Plane& plane) {
  if (set.size() < 3) return false;
  const Moments m = moments(points, &set);
  const Eigen3 e = eigen_decompose(m.covariance);
  if (!(e.values(1) > 0.0)) return false;  // collinear
  const Eigen::Vector3d n = e.vectors.col(0).normalized();
  plane.normal = n.cast<float>();
  plane.offset = float(-n.dot(m.mean));
  return true;
}

void face_camera(Plane& plane) {
  // The camera sits at the origin: its side of the plane has normal . 0 + offset > 0.
  if (plane.offset < 0) {
    plane.normal = -plane.normal;
    plane.offset = -plane.offset;
  }
}

}  // namespace

TableFit find_table(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& candidates,
                    const TableSettings& s, const std::optional<Vec3>& up) {
  TableFit fit;
  const std::size_t n = candidates.size();
  if (n < 3) {
    fit.reason = "fewer than 3 points to fit a plane";
    return fit;
  }
  const float threshold = float(s.distance_threshold_m);

  // Hypotheses are scored on an evenly strided subset: deterministic, and
  // spread over the image for organized clouds.
  Sample sample;
  const std::size_t m = std::min<std::size_t>(n, std::size_t(s.sample_points));
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3& p = points[candidates[(i * n) / m]];
    sample.x.push_back(p.x()), sample.y.push_back(p.y()), sample.z.push_back(p.z());
  }

  std::mt19937 rng(static_cast<std::uint32_t>(s.seed));  // the standard fixes mt19937's sequence
  auto draw = [&]() {
    const std::size_t i = rng() % sample.size();
    return Vec3(sample.x[i], sample.y[i], sample.z[i]);
  };

  Plane best;
  std::size_t best_count = 0;
  double needed = double(s.max_iterations);
  const std::size_t max_attempts = std::size_t(s.max_iterations) * 10;  // bounds degenerate draws too
  std::size_t attempts = 0;
  while (fit.iterations < std::size_t(s.max_iterations) && double(fit.iterations) < needed &&
         attempts++ < max_attempts) {
    const Vec3 a = draw();
    const Vec3 b = draw();
    const Vec3 c = draw();
    const Vec3 normal = (b - a).cross(c - a);
    const float len = normal.norm();
    if (!(len > 1e-12f) || !std::isfinite(len)) continue;  // repeated or collinear sample
    ++fit.iterations;
    Plane h;
    h.normal = normal / len;
    h.offset = -h.normal.dot(a);
    const std::size_t count = count_inliers(sample, h, threshold);
    if (count > best_count) {  // strict: ties keep the first hypothesis found
      best_count = count;
      best = h;
      const double w = double(count) / double(sample.size());
      const double miss = 1.0 - w * w * w;
      needed = miss <= 0.0 ? 0.0 : std::min(double(s.max_iterations), std::log(1.0 - s.probability) / std::log(miss));
    }
  }
  if (best_count < 3) {
    fit.reason = "no plane: the points are collinear or repeated";
    return fit;
  }

  // Refine on all candidates: least squares over the inliers, then the inliers of the refined plane.
  std::vector<std::uint32_t> in = inliers_of(points, candidates, best, threshold);
  Plane refined = best;
  if (fit_plane(points, in, refined)) {
    std::vector<std::uint32_t> in2 = inliers_of(points, candidates, refined, threshold);
    if (in2.size() >= in.size()) {
      best = refined;
      in.swap(in2);
    }
  }
  face_camera(best);
  fit.plane = best;
  fit.inliers = std::move(in);
  std::size_t above = 0;
  for (std::uint32_t i : candidates) {
    const float d = best.signed_distance(points[i]);
    fit.below += d < -threshold;
    above += d > threshold;
  }

  const double share = double(fit.inliers.size()) / double(n);
  // Tilt: from up when it is known, else from the camera's Y-Z plane.
  const double tilt = up ? std::acos(std::clamp(double(best.normal.dot(up->normalized())), -1.0, 1.0))
                         : std::asin(std::clamp(double(std::abs(best.normal.x())), 0.0, 1.0));
  if (share < s.min_inlier_fraction) {
    fit.reason = "the largest plane holds " + std::to_string(int(std::lround(share * 100))) +
                 "% of the points, fewer than table.min_inlier_fraction";
  } else if (tilt > s.max_tilt_rad) {
    fit.reason = "the largest plane is tilted " + std::to_string(int(std::lround(tilt * 180.0 / M_PI))) +
                 " degrees from up: a wall or a face of an object, not a table";
  } else if (double(fit.below) > s.max_below_fraction * double(n)) {
    fit.reason = "the largest plane has " + std::to_string(int(std::lround(100.0 * double(fit.below) / double(n)))) +
                 "% of the points behind it: a face of an object, not a table";
  } else if (fit.below > above && double(fit.below) > s.face_below_fraction * double(n)) {
    fit.reason = "the largest plane has more points behind it (" +
                 std::to_string(int(std::lround(100.0 * double(fit.below) / double(n)))) + "%) than in front (" +
                 std::to_string(int(std::lround(100.0 * double(above) / double(n)))) +
                 "%): a face of an object, not a table";
  } else {
    fit.found = true;
  }
  return fit;
}

std::vector<std::uint32_t> above_plane(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& candidates,
                                       const Plane& plane, float min_height_m) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i : candidates)
    if (plane.signed_distance(points[i]) > min_height_m) out.push_back(i);
  return out;
}

}  // namespace geograsp
