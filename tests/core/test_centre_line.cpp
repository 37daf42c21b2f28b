// The completed method's grasp line (centre_line.hpp) on constructed cross-sections:
// the cutting cloud of a standing box, a lying cylinder seen from above, a
// rotated box, and what must find no line (too wide, too low for the tips).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/centre_line.hpp"

using namespace geograsp;

namespace {

// z up; the table is z = 0.
const Plane kTable{Vec3::UnitZ(), 0.0f};

std::vector<std::uint32_t> all(const std::vector<Vec3>& p) {
  std::vector<std::uint32_t> i(p.size());
  for (std::uint32_t k = 0; k < i.size(); ++k) i[k] = k;
  return i;
}

// The outline of a w x d rectangle at height z, turned by yaw about z, centred at (cx, cy), 1 mm apart.
std::vector<Vec3> rectangle(float w, float d, float z, float yaw = 0, float cx = 0, float cy = 0) {
  std::vector<Vec3> out;
  const float c = std::cos(yaw), s = std::sin(yaw);
  auto put = [&](float x, float y) { out.emplace_back(cx + c * x - s * y, cy + s * x + c * y, z); };
  for (float x = -w / 2; x <= w / 2 + 1e-6f; x += 0.001f) put(x, -d / 2), put(x, d / 2);
  for (float y = -d / 2; y <= d / 2 + 1e-6f; y += 0.001f) put(-w / 2, y), put(w / 2, y);
  return out;
}

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::min(1.0f, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / M_PI;
}

}  // namespace

TEST_CASE("centre line: a standing box is grasped across its narrow faces, through its centre", "[centre-line]") {
  // A 60 x 100 mm box cut at 5 cm: the cutting plane is horizontal (axis z).
  const std::vector<Vec3> pts = rectangle(0.06f, 0.10f, 0.05f);
  const Vec3 c(0, 0, 0.05f);
  const CentreLine l = best_centre_line(pts, all(pts), c, Vec3::UnitZ(), Vec3::UnitY(), kTable, {});
  REQUIRE(l.found);
  CHECK(angle_deg(l.direction, Vec3::UnitX()) < 1.0);  // across the 60 mm, not the 100 mm
  CHECK((l.contacts[1] - l.contacts[0]).norm() == Approx(0.06).margin(0.002));
  CHECK(l.worst_angle_rad < 0.02);
  for (int i = 0; i < 2; ++i) CHECK(angle_deg(l.normals[i], Vec3::UnitX()) < 1.0);
  // The outward normals point away from each other.
  CHECK(l.normals[0].dot(l.normals[1]) < -0.99f);
}

TEST_CASE("centre line: a box turned 30 degrees is still grasped square to its faces", "[centre-line]") {
  const float yaw = float(30 * M_PI / 180);
  const std::vector<Vec3> pts = rectangle(0.06f, 0.10f, 0.05f, yaw);
  const CentreLine l = best_centre_line(pts, all(pts), Vec3(0, 0, 0.05f), Vec3::UnitZ(), Vec3::UnitX(), kTable, {});
  REQUIRE(l.found);
  CHECK(angle_deg(l.direction, Vec3(std::cos(yaw), std::sin(yaw), 0)) < 1.0);
  CHECK(l.worst_angle_rad < 0.02);
}

TEST_CASE("centre line: a lying cylinder seen from above is completed down to the table", "[centre-line]") {
  // The upper 140 degrees of a 70 mm circle (all a camera above sees), in the
  // plane x = 0 (axis x); centre 35 mm above the table.
  const float r = 0.035f;
  std::vector<Vec3> pts;
  for (int k = 20; k <= 160; ++k) {
    const float a = float(k * M_PI / 180);
    pts.emplace_back(0.0f, r * std::cos(a), r + r * std::sin(a));
  }
  const Vec3 c(0, 0, r);
  const CentreLine l = best_centre_line(pts, all(pts), c, Vec3::UnitX(), Vec3::UnitY(), kTable, {});
  REQUIRE(l.found);
  // Level, through the centre, across the full diameter (where the sides meet the
  // dropped points), normals nearly horizontal (the 20 mm window takes in some of
  // the arc above the vertical side): the fingers close on the equator.
  CHECK(std::abs(l.direction.z()) < 0.01f);
  for (const Vec3& p : l.contacts) CHECK(p.z() == Approx(r).margin(1e-4));
  CHECK((l.contacts[1] - l.contacts[0]).norm() == Approx(2 * r * std::cos(float(20 * M_PI / 180))).margin(0.002));
  CHECK(l.worst_angle_rad < std::atan(0.3));
}

TEST_CASE("centre line: nothing wider than the hand, nor so low that the tips hit the table", "[centre-line]") {
  SECTION("a 200 mm square") {
    const std::vector<Vec3> pts = rectangle(0.20f, 0.20f, 0.05f);
    CHECK_FALSE(best_centre_line(pts, all(pts), Vec3(0, 0, 0.05f), Vec3::UnitZ(), Vec3::UnitX(), kTable, {}).found);
  }
  SECTION("a cross-section 8 mm above the table, fingertips of 12 mm") {
    const std::vector<Vec3> pts = rectangle(0.06f, 0.10f, 0.008f);
    CHECK_FALSE(best_centre_line(pts, all(pts), Vec3(0, 0, 0.008f), Vec3::UnitZ(), Vec3::UnitX(), kTable, {}).found);
    // Without a table nothing is in the way.
    CHECK(best_centre_line(pts, all(pts), Vec3(0, 0, 0.008f), Vec3::UnitZ(), Vec3::UnitX(), std::nullopt, {}).found);
  }
  SECTION("a vertical cross-section: steep lines are not searched") {
    // A 60 mm wide, 30 mm tall rectangle in the plane x = 0 (axis x), bottom on the table.
    std::vector<Vec3> pts;
    for (const Vec3& p : rectangle(0.06f, 0.03f, 0.0f)) pts.emplace_back(0.0f, p.x(), 0.015f + p.y());
    CentreLineSettings s;
    const CentreLine l = best_centre_line(pts, all(pts), Vec3(0, 0, 0.015f), Vec3::UnitX(), Vec3::UnitY(), kTable, s);
    REQUIRE(l.found);
    CHECK(std::asin(std::abs(double(l.direction.z()))) <= s.max_tilt_rad + 1e-6);
  }
}

TEST_CASE("centre line: a centre outside the cross-section uses the section's own centroid", "[centre-line]") {
  // Only the front arc of a standing 80 mm cylinder (the mirror found no plane)
  // and a centre 3 cm behind it.
  std::vector<Vec3> pts;
  for (int k = 200; k <= 340; ++k) {
    const float a = float(k * M_PI / 180);
    pts.emplace_back(0.04f * std::cos(a), 0.04f * std::sin(a), 0.05f);
  }
  const CentreLine l = best_centre_line(pts, all(pts), Vec3(0, 0.03f, 0.05f), Vec3::UnitZ(), Vec3::UnitX(), kTable, {});
  REQUIRE(l.found);
  for (const Vec3& p : l.contacts) CHECK(p.y() < 0.0f);  // on the arc's side, not behind it
}

TEST_CASE("centre line: a cutting plane beside the centre's holds where the centre's does not", "[centre-line]") {
  // A 60 x 40 mm box, 70 mm tall, with a 200 x 200 mm flange from 44 to 56 mm:
  // its centre's plane (50 mm) cuts the flange, wider than the hand in every
  // direction; 1 cm above and below, the box's faces are in reach.
  std::vector<Vec3> pts;
  for (int mm = 30; mm <= 70; ++mm) {
    const float z = float(mm) * 0.001f;
    for (const Vec3& p : mm < 44 || mm > 56 ? rectangle(0.06f, 0.04f, z) : rectangle(0.20f, 0.20f, z)) pts.push_back(p);
  }
  const Vec3 centre(0, 0, 0.05f);
  CentreLineSettings s;
  s.planes = 1;
  const CentreLine one = best_line_near(pts, centre, Vec3::UnitZ(), Vec3::UnitX(), kTable, 0.004f, s);
  CHECK_FALSE(one.found);
  CHECK(one.narrowest_m > s.max_width_m);
  s.planes = 3;
  const CentreLine three = best_line_near(pts, centre, Vec3::UnitZ(), Vec3::UnitX(), kTable, 0.004f, s);
  REQUIRE(three.found);
  CHECK(std::abs(three.offset_m) == Approx(0.01));
  CHECK(three.worst_angle_rad < 0.02);
  CHECK(angle_deg(three.direction, Vec3::UnitY()) < 1.0);  // across the 40 mm
  CHECK(three.cost == Approx(three.worst_angle_rad + s.width_weight_rad_per_m * 0.04 + s.offset_weight_rad_per_m * 0.01)
                         .margin(0.003));
  for (const Vec3& p : three.contacts) CHECK(p.z() == Approx(0.05f + float(three.offset_m)).margin(1e-4));
  CHECK(three.narrowest_m == Approx(0.04).margin(0.002));  // the narrowest over all planes
}

TEST_CASE("centre line: of equally good planes, the centre's wins", "[centre-line]") {
  std::vector<Vec3> pts;
  for (int mm = 30; mm <= 70; ++mm)
    for (const Vec3& p : rectangle(0.06f, 0.04f, float(mm) * 0.001f)) pts.push_back(p);
  CentreLineSettings s;
  s.planes = 5;
  const CentreLine l = best_line_near(pts, Vec3(0, 0, 0.05f), Vec3::UnitZ(), Vec3::UnitX(), kTable, 0.004f, s);
  REQUIRE(l.found);
  CHECK(l.offset_m == 0.0);
  // With no cost for an offset, the first of the equals still wins: the centre's.
  s.offset_weight_rad_per_m = 0;
  CHECK(best_line_near(pts, Vec3(0, 0, 0.05f), Vec3::UnitZ(), Vec3::UnitX(), kTable, 0.004f, s).offset_m == 0.0);
}

TEST_CASE("centre line: the line moves to the height of the surface that carries its contacts", "[centre-line]") {
  // A Horn's shoulder and neck: a 50 x 50 mm box up to 46 mm, a 22 x 22 mm neck above it. The centre
  // is 4 mm above the step, and the cutting slab (7 mm each way) holds the shoulder's top 3 mm: the
  // hull is the shoulder's 50 mm, whose faces lie 4-7 mm below the plane.
  std::vector<Vec3> pts;
  for (int mm = 20; mm <= 90; ++mm)
    for (const Vec3& p : rectangle(mm <= 46 ? 0.05f : 0.022f, mm <= 46 ? 0.05f : 0.022f, float(mm) * 0.001f))
      pts.push_back(p);
  const Vec3 centre(0, 0, 0.05f);
  CentreLineSettings s;
  s.planes = 1;
  s.support_radius_m = 0;
  const CentreLine in_plane = best_line_near(pts, centre, Vec3::UnitZ(), Vec3::UnitX(), kTable, 0.007f, s);
  REQUIRE(in_plane.found);
  CHECK((in_plane.contacts[1] - in_plane.contacts[0]).norm() == Approx(0.05).margin(0.002));
  for (const Vec3& p : in_plane.contacts) CHECK(p.z() == Approx(0.05f).margin(1e-5));
  CHECK(in_plane.support_shift_m == 0.0);
  s.support_radius_m = 0.005;
  const CentreLine carried = best_line_near(pts, centre, Vec3::UnitZ(), Vec3::UnitX(), kTable, 0.007f, s);
  REQUIRE(carried.found);
  // The shoulder's points in the slab are at 43-46 mm: the line goes to their middle, on the faces.
  CHECK(carried.support_shift_m == Approx(-0.0055).margin(0.0005));
  for (const Vec3& p : carried.contacts) CHECK(p.z() == Approx(0.0445f).margin(0.0005));
  CHECK((carried.contacts[1] - carried.contacts[0]).norm() == Approx(0.05).margin(0.002));
  // A section that does not change inside the slab keeps its line in the plane (to within a layer: one of
  // the slab's edge layers, 1 mm apart, may fall in or out).
  std::vector<Vec3> prism;
  for (int mm = 20; mm <= 90; ++mm)
    for (const Vec3& p : rectangle(0.05f, 0.05f, float(mm) * 0.001f)) prism.push_back(p);
  const CentreLine straight = best_line_near(prism, centre, Vec3::UnitZ(), Vec3::UnitX(), kTable, 0.007f, s);
  REQUIRE(straight.found);
  CHECK(std::abs(straight.support_shift_m) <= 0.0006);
}

TEST_CASE("centre line: no fingertip on a box's corner (grasp.line_contact_patch_m)", "[centre-line]") {
  // A 60 x 60 mm box, lines every 5 degrees from its diagonal, all of them kept but for the test: the
  // diagonal (corner to corner) is among them. With a patch, a line whose contact lies within 4 mm
  // (along the outline) of a corner is not kept, and the face-on lines are.
  const std::vector<Vec3> pts = rectangle(0.06f, 0.06f, 0.05f);
  const Vec3 c(0, 0, 0.05f);
  // How far a contact is from the nearest corner, along the outline: the smaller of its distances to the
  // two corners of the face it lies on.
  auto from_corner = [](const Vec3& p) {
    const float x = std::abs(p.x()), y = std::abs(p.y());
    return x > y ? 0.03f - y : 0.03f - x;
  };
  CentreLineSettings s;
  s.keep = 36;
  s.directions = 36;
  s.width_weight_rad_per_m = 0;
  s.contact_patch_m = 0;
  const std::vector<CentreLine> plain = centre_lines(pts, all(pts), c, Vec3::UnitZ(), Vec3(1, 1, 0), kTable, s);
  float nearest_plain = 1;
  for (const CentreLine& l : plain)
    for (const Vec3& p : l.contacts) nearest_plain = std::min(nearest_plain, from_corner(p));
  CHECK(nearest_plain < 0.002f);  // without the test a diagonal is among them

  s.contact_patch_m = 0.004;
  const std::vector<CentreLine> patched = centre_lines(pts, all(pts), c, Vec3::UnitZ(), Vec3(1, 1, 0), kTable, s);
  REQUIRE(!patched.empty());
  CHECK(patched.size() < plain.size());
  for (const CentreLine& l : patched)
    for (const Vec3& p : l.contacts) CHECK(from_corner(p) > 0.0035f);
  const Vec3 best = patched.front().direction;
  CHECK(std::min(angle_deg(best, Vec3::UnitX()), angle_deg(best, Vec3::UnitY())) < 1.0);  // face on
  // A circle has no corner: its lines all stay.
  std::vector<Vec3> disc;
  for (int k = 0; k < 360; ++k)
    disc.emplace_back(0.03f * std::cos(float(k * M_PI / 180)), 0.03f * std::sin(float(k * M_PI / 180)), 0.05f);
  s.contact_patch_m = 0;
  const std::size_t all_lines = centre_lines(disc, all(disc), c, Vec3::UnitZ(), Vec3(1, 1, 0), kTable, s).size();
  s.contact_patch_m = 0.004;
  CHECK(centre_lines(disc, all(disc), c, Vec3::UnitZ(), Vec3(1, 1, 0), kTable, s).size() == all_lines);
}
