#include "core/frame_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_set>

namespace geograsp {
namespace {

constexpr float kMaxTiltCos = 0.9659f;   // cos 15 degrees
constexpr float kAboveShare = 0.6f;
constexpr float kOriginInPlane_m = 0.02f;
constexpr float kCell_m = 0.02f;         // the plane's observed extent, in 2 cm cells
constexpr float kThroughShare = 0.5f;
constexpr std::size_t kMinOnPlane = 50;
constexpr float kMinTable_m = 0.3f;      // the plane's 5-95% extent along both of its axes, origin below
constexpr float kMinOnShare = 0.1f;
constexpr std::size_t kSamples = 4000;   // points above the plane whose rays are followed

std::uint64_t cell_key(float a, float b) {
  const auto i = std::int64_t(std::floor(a / kCell_m)), j = std::int64_t(std::floor(b / kCell_m));
  return (std::uint64_t(i) << 32) ^ (std::uint64_t(j) & 0xffffffffu);
}

}  // namespace

std::string zup_frame_evidence(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& candidates,
                               const Plane& plane, float threshold_m) {
  // Up: the plane's normal turned towards the frame's +z.
  const float sign = plane.normal.z() < 0 ? -1.0f : 1.0f;
  const Vec3 up = sign * plane.normal;
  const float offset = sign * plane.offset;
  if (!(up.z() >= kMaxTiltCos) || candidates.empty()) return {};
  const float origin_height = offset;  // up . 0 + offset

  // The plane's own axes, for its observed extent.
  const Vec3 a = up.unitOrthogonal(), b = up.cross(a);
  std::vector<float> us, vs;  // the points on it, in its axes
  std::size_t below = 0;
  std::vector<std::uint32_t> over;  // the points above it
  for (std::uint32_t i : candidates) {
    const Vec3& p = points[i];
    const float h = up.dot(p) + offset;
    if (std::abs(h) <= threshold_m)
      us.push_back(a.dot(p)), vs.push_back(b.dot(p));
    else if (h > 0)
      over.push_back(i);
    else
      ++below;
  }
  // A plane that was fitted to something: a tenth of the points, 50 at least (no fit leaves z = 0 in place).
  const std::size_t on = us.size();
  if (on < kMinOnPlane || float(on) < kMinOnShare * float(candidates.size())) return {};
  const std::size_t above = over.size();
  if (above + below == 0 || float(above) < kAboveShare * float(above + below)) return {};
  char why[200];
  if (std::abs(origin_height) <= kOriginInPlane_m) {
    std::snprintf(why, sizeof why,
                  "the largest plane is horizontal in the cloud's own frame, %.0f%% of the other points lie above it, "
                  "and the origin lies in it (%.1f cm)",
                  100.0 * double(above) / double(above + below), 100.0 * double(origin_height));
    return why;
  }
  if (origin_height > 0) return {};  // a sensor above the table, looking at it from there: a camera frame
  // Below it: an object's face seen head on from a camera (an object-only cloud) has the same
  // geometry; a table is larger than the faces of the objects a hand grasps.
  const auto spread = [](std::vector<float> x) {
    std::nth_element(x.begin(), x.begin() + std::ptrdiff_t(x.size() / 20), x.end());
    const float lo = x[x.size() / 20];
    std::nth_element(x.begin(), x.begin() + std::ptrdiff_t(x.size() - 1 - x.size() / 20), x.end());
    return x[x.size() - 1 - x.size() / 20] - lo;
  };
  if (spread(us) < kMinTable_m || spread(vs) < kMinTable_m) return {};
  std::unordered_set<std::uint64_t> extent;
  for (std::size_t k = 0; k < us.size(); ++k) extent.insert(cell_key(us[k], vs[k]));
  // The origin below: do the rays from it to the points above pass through the plane where it was seen?
  const std::size_t step = std::max<std::size_t>(1, over.size() / kSamples);
  std::size_t followed = 0, through = 0;
  for (std::size_t k = 0; k < over.size(); k += step, ++followed) {
    const Vec3& p = points[over[k]];
    const float h = up.dot(p) + offset;
    const float t = -origin_height / (h - origin_height);  // 0 at the origin, 1 at p
    const Vec3 x = t * p;
    const float u = a.dot(x), v = b.dot(x);
    bool seen = false;
    for (int du = -1; du <= 1 && !seen; ++du)
      for (int dv = -1; dv <= 1 && !seen; ++dv)
        seen = extent.count(cell_key(u + float(du) * kCell_m, v + float(dv) * kCell_m)) > 0;
    through += seen;
  }
  if (followed == 0 || float(through) < kThroughShare * float(followed)) return {};
  std::snprintf(why, sizeof why,
                "the largest plane is horizontal in the cloud's own frame, %.0f%% of the other points lie above it, "
                "and %.0f%% of them would be seen from the origin through it",
                100.0 * double(above) / double(above + below), 100.0 * double(through) / double(followed));
  return why;
}

}  // namespace geograsp
