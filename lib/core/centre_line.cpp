#include "core/centre_line.hpp"

#include "core/grasping_areas.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace geograsp {
namespace {

using P2 = Eigen::Vector2f;

float cross(const P2& o, const P2& a, const P2& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

struct Hit {
  bool found = false;
  float t = 0;   // distance from the origin along the ray
  P2 normal;     // outward, averaged over the hull's edges near the hit
  float least_cos = 1;  // between the ray and the normals of the edges within `patch` of the hit
};

// Where the ray from the origin (inside the hull) along d leaves it, and the
// hull's outward normal there: the length-weighted mean of the edge normals
// within `window` of the hit along the perimeter (one edge of a noisy hull is
// no face); and the least cosine between d and an edge normal within `patch`
// (<= window) of the hit: a corner there turns the patch's normals away.
Hit leave(const std::vector<P2>& hull, const P2& d, float window, float patch) {
  Hit hit;
  const std::size_t n = hull.size();
  for (std::size_t i = 0; i < n && !hit.found; ++i) {
    const P2 a = hull[i], b = hull[(i + 1) % n], e = b - a;
    const float den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12f) continue;
    const float t = (a.x() * e.y() - a.y() * e.x()) / den;       // along d
    const float s = (a.x() * d.y() - a.y() * d.x()) / den;       // along the edge
    if (t <= 0 || s < 0 || s > 1) continue;
    hit = {true, t, P2::Zero()};
    // Walk both ways from the hit, summing edge normals (e rotated clockwise is outward for a CCW hull).
    const P2 en = P2(e.y(), -e.x()).normalized();
    P2 sum = en * std::max(1e-6f, std::min(window, e.norm()));
    hit.least_cos = en.dot(d);
    // Both ways along the perimeter from the hit edge, `budget` of the window left: edge j starts
    // window - budget from the hit.
    const auto walk = [&](std::size_t j, std::size_t advance, float budget) {
      for (std::size_t step = 0; budget > 0 && step < n; j = (j + advance) % n, ++step) {
        const P2 f = hull[(j + 1) % n] - hull[j], fn = P2(f.y(), -f.x()).normalized();
        sum += fn * std::min(budget, f.norm());
        if (window - budget < patch) hit.least_cos = std::min(hit.least_cos, fn.dot(d));
        budget -= f.norm();
      }
    };
    walk((i + 1) % n, 1, window - (1 - s) * e.norm());    // ahead of the hit edge
    walk((i + n - 1) % n, n - 1, window - s * e.norm());  // behind it
    hit.normal = sum.normalized();
  }
  return hit;
}

// The mean position along v of the points of `cut` within `radius` (in the plane) of each contact,
// averaged over the contacts that have any (0 when neither has).
// The cutting cloud's points relative to the centre: along v, and in the plane (once for all the lines).
struct Support {
  std::vector<float> along;
  std::vector<Vec3> in_plane;
  Support(const std::vector<Vec3>& pts, const std::vector<std::uint32_t>& cut, const Vec3& centre, const Vec3& v) {
    along.reserve(cut.size()), in_plane.reserve(cut.size());
    for (std::uint32_t i : cut) {
      const Vec3 q = pts[i] - centre;
      along.push_back(q.dot(v));
      in_plane.push_back(q - along.back() * v);
    }
  }
};

double support_shift(const Support& support, const Vec3& centre, const std::array<Vec3, 2>& contacts, double radius) {
  double sum[2] = {0, 0};
  std::size_t count[2] = {0, 0};
  const float r2 = float(radius * radius);
  const Vec3 c[2] = {contacts[0] - centre, contacts[1] - centre};
  for (std::size_t i = 0; i < support.along.size(); ++i)
    for (std::size_t k = 0; k < 2; ++k)
      if ((support.in_plane[i] - c[k]).squaredNorm() < r2) sum[k] += double(support.along[i]), ++count[k];
  double shift = 0;
  int carried = 0;
  for (std::size_t k = 0; k < 2; ++k)
    if (count[k] > 0) shift += sum[k] / double(count[k]), ++carried;
  return carried > 0 ? shift / carried : 0.0;
}

// The lines of one cutting plane, lowest cost first, at most `keep`, not yet moved to their support;
// `centre` becomes the point they pass through (the cross-section's centroid when c lies outside it).
std::vector<CentreLine> plane_lines(const std::vector<Vec3>& pts, const std::vector<std::uint32_t>& cut, const Vec3& c,
                                    const Vec3& axis, const Vec3& first_direction, const std::optional<Plane>& table,
                                    const CentreLineSettings& s, double* narrowest_m, Vec3& centre) {
  std::vector<CentreLine> lines;
  centre = c;
  if (narrowest_m) *narrowest_m = 0;
  if (cut.size() < 3 || s.directions < 1) return lines;
  // Coordinates in the cutting plane, the first axis the paper's direction.
  const Vec3 v = axis.normalized();
  Vec3 e1 = first_direction - first_direction.dot(v) * v;
  e1 = e1.norm() > 1e-3f ? e1.normalized() : v.unitOrthogonal();
  const Vec3 e2 = v.cross(e1);
  // The cross-section, and (the object rests on the table) each point dropped onto it.
  std::vector<P2> section;
  section.reserve(2 * cut.size());
  // A level plane (grasp.level_lines' slices): each point dropped onto the table falls on itself.
  const bool level = table && std::abs(table->normal.dot(e1)) < 1e-6f && std::abs(table->normal.dot(e2)) < 1e-6f;
  for (std::uint32_t i : cut) {
    const Vec3 q = pts[i] - c;
    section.emplace_back(q.dot(e1), q.dot(e2));
    if (table && !level) {
      const Vec3 dropped = pts[i] - table->signed_distance(pts[i]) * table->normal - c;
      section.emplace_back(dropped.dot(e1), dropped.dot(e2));
    }
  }
  std::vector<P2> hull = convex_hull(std::move(section));
  if (hull.size() < 3) return lines;
  // A centre outside the cross-section (the front of an object the mirror did
  // not complete, seen in a slice below its top): the lines go through the
  // cross-section's own centroid instead.
  bool inside = true;
  for (std::size_t i = 0; i < hull.size(); ++i)
    inside = inside && cross(hull[i], hull[(i + 1) % hull.size()], P2::Zero()) > 0;
  if (!inside) {
    const PolygonMoments section_moments = polygon_moments(hull);
    if (!(section_moments.area > 0.5e-12)) return lines;
    const P2 shift = section_moments.centroid.cast<float>();
    for (P2& h : hull) h -= shift;
    centre = c + shift.x() * e1 + shift.y() * e2;
  }
  const float window = float(s.normal_window_m);
  const float patch = float(std::min(s.contact_patch_m, s.normal_window_m));
  const float patch_cos = float(std::cos(s.contact_max_angle_rad));
  const double tip = s.tip_radius_m, reach = 0.5 * s.max_width_m + s.tip_radius_m;
  double narrowest = 0;
  for (std::int64_t k = 0; k < s.directions; ++k) {
    const double a = M_PI * double(k) / double(s.directions);
    const P2 d2(float(std::cos(a)), float(std::sin(a)));
    const Vec3 d = d2.x() * e1 + d2.y() * e2;
    const double tilt = table ? std::abs(double(table->normal.dot(d))) : 0.0;
    if (tilt > std::sin(s.max_tilt_rad)) continue;  // too steep
    const Hit hi = leave(hull, d2, window, patch), lo = leave(hull, -d2, window, patch);
    if (!hi.found || !lo.found) continue;
    if (patch > 0 && std::min(hi.least_cos, lo.least_cos) < patch_cos) continue;  // a fingertip on a corner
    const double width = double(hi.t + lo.t);
    if (narrowest == 0 || width < narrowest) narrowest = width;
    if (width > s.max_width_m) continue;
    const Vec3 p1 = centre - lo.t * d, p2 = centre + hi.t * d;
    // Fingertips that open fully and close along the line stay above the table.
    if (table && double(table->signed_distance(0.5f * (p1 + p2))) - reach * tilt < tip) continue;
    const double worst =
        std::acos(std::clamp(double(std::min(hi.normal.dot(d2), lo.normal.dot(-d2))), -1.0, 1.0));
    CentreLine line;
    line.found = true;
    line.direction = d;
    line.contacts = {p1, p2};
    line.normals = {lo.normal.x() * e1 + lo.normal.y() * e2, hi.normal.x() * e1 + hi.normal.y() * e2};
    line.worst_angle_rad = worst;
    line.cost = worst + s.width_weight_rad_per_m * width;
    lines.push_back(line);
  }
  if (narrowest_m) *narrowest_m = narrowest;
  // Lowest cost first; of equal costs the earlier direction (the paper's first).
  std::stable_sort(lines.begin(), lines.end(), [](const CentreLine& a, const CentreLine& b) { return a.cost < b.cost; });
  if (lines.size() > std::size_t(std::max<std::int64_t>(1, s.keep))) lines.resize(std::size_t(std::max<std::int64_t>(1, s.keep)));
  return lines;
}

// The fingertips close where the surface they touch is: the line moves along the axis to the mean
// height of the cutting cloud's points that carry its contacts (in the plane, within support_radius_m
// of a contact; a contact carried only by dropped points counts 0). A step inside the slab (a neck
// above a shoulder) otherwise puts the line beside the surface, and a tip closing there meets the
// step's edge.
void move_to_support(CentreLine& line, const Support& support, const Vec3& centre, const Vec3& v,
                     const std::optional<Plane>& table, const CentreLineSettings& s) {
  const double tip = s.tip_radius_m, reach = 0.5 * s.max_width_m + s.tip_radius_m;
  const double shift = support_shift(support, centre, line.contacts, s.support_radius_m);
  const Vec3 move = float(shift) * v;
  const double tilt = table ? std::abs(double(table->normal.dot(line.direction))) : 0.0;
  const Vec3 middle = 0.5f * (line.contacts[0] + line.contacts[1]) + move;
  if (!table || double(table->signed_distance(middle)) - reach * tilt >= tip) {
    line.contacts[0] += move, line.contacts[1] += move;
    line.support_shift_m = shift;
  }
}

}  // namespace

std::vector<CentreLine> centre_lines(const std::vector<Vec3>& pts, const std::vector<std::uint32_t>& cut,
                                     const Vec3& c, const Vec3& axis, const Vec3& first_direction,
                                     const std::optional<Plane>& table, const CentreLineSettings& s,
                                     double* narrowest_m) {
  Vec3 centre;
  std::vector<CentreLine> lines = plane_lines(pts, cut, c, axis, first_direction, table, s, narrowest_m, centre);
  if (s.support_radius_m > 0 && !lines.empty()) {
    const Vec3 v = axis.normalized();
    const Support support(pts, cut, centre, v);
    for (CentreLine& line : lines) move_to_support(line, support, centre, v, table, s);
  }
  return lines;
}

CentreLine best_centre_line(const std::vector<Vec3>& pts, const std::vector<std::uint32_t>& cut, const Vec3& c,
                            const Vec3& axis, const Vec3& first_direction, const std::optional<Plane>& table,
                            const CentreLineSettings& s) {
  double narrowest = 0;
  std::vector<CentreLine> lines = centre_lines(pts, cut, c, axis, first_direction, table, s, &narrowest);
  CentreLine best = lines.empty() ? CentreLine{} : lines.front();
  best.narrowest_m = narrowest;
  return best;
}

std::vector<CentreLine> lines_near(const std::vector<Vec3>& pts, const Vec3& centre, const Vec3& axis,
                                   const Vec3& first_direction, const std::optional<Plane>& table,
                                   float cutting_distance_m, const CentreLineSettings& s, double* narrowest_m) {
  struct Slab {
    std::vector<std::uint32_t> cut;
    Vec3 centre;  // the lines' (plane_lines)
  };
  std::vector<Slab> slabs;
  std::vector<std::pair<CentreLine, std::size_t>> lines;  // with its slab
  const Vec3 v = axis.normalized();
  double narrowest = 0;
  for (std::int64_t k = 0; k < std::max<std::int64_t>(1, s.planes); ++k) {
    // 0, +step, -step, +2 step ...: the centre's plane first, and it wins ties.
    const double offset = (k % 2 == 1 ? 1.0 : -1.0) * double((k + 1) / 2) * s.plane_step_m;
    const Vec3 c = centre + float(offset) * v;
    Slab slab{cutting_cloud(pts, cutting_plane(c, v), cutting_distance_m), c};
    double plane_narrowest = 0;
    for (CentreLine& line : plane_lines(pts, slab.cut, c, v, first_direction, table, s, &plane_narrowest, slab.centre)) {
      line.cost += s.offset_weight_rad_per_m * std::abs(offset);
      line.offset_m = offset;
      lines.emplace_back(line, slabs.size());
    }
    slabs.push_back(std::move(slab));
    if (plane_narrowest > 0 && (narrowest == 0 || plane_narrowest < narrowest)) narrowest = plane_narrowest;
  }
  std::stable_sort(lines.begin(), lines.end(), [](const auto& a, const auto& b) { return a.first.cost < b.first.cost; });
  if (lines.size() > std::size_t(std::max<std::int64_t>(1, s.keep))) lines.resize(std::size_t(std::max<std::int64_t>(1, s.keep)));
  // Only the lines kept move to their support (the move leaves the cost as it is): each slab's
  // support is gathered once, when one of its lines is kept.
  std::vector<std::optional<Support>> supports(slabs.size());
  const Vec3 u = v.normalized();  // as plane_lines' own axis (normalized again: the same bits as before)
  std::vector<CentreLine> out;
  out.reserve(lines.size());
  for (auto& [line, k] : lines) {
    if (s.support_radius_m > 0) {
      if (!supports[k]) supports[k].emplace(pts, slabs[k].cut, slabs[k].centre, u);
      move_to_support(line, *supports[k], slabs[k].centre, u, table, s);
    }
    line.narrowest_m = narrowest;
    out.push_back(line);
  }
  if (narrowest_m) *narrowest_m = narrowest;
  return out;
}

CentreLine best_line_near(const std::vector<Vec3>& pts, const Vec3& centre, const Vec3& axis,
                          const Vec3& first_direction, const std::optional<Plane>& table, float cutting_distance_m,
                          const CentreLineSettings& s) {
  double narrowest = 0;
  const std::vector<CentreLine> lines =
      lines_near(pts, centre, axis, first_direction, table, cutting_distance_m, s, &narrowest);
  CentreLine best = lines.empty() ? CentreLine{} : lines.front();
  best.narrowest_m = narrowest;
  return best;
}

}  // namespace geograsp
