// The completed method's centre (completion.hpp, supported_centre): half way
// up, and across the table the centroid of the volume as a stack of shadows.
#include <catch2/catch.hpp>

#include "core/completion.hpp"

using namespace geograsp;

namespace {

const Plane kTable{Vec3::UnitZ(), 0.0f};  // z up; the table is z = 0

// Points on the surface of the box [x0, x1] x [y0, y1] x [0, z1] that a camera
// above sees: the top and the four sides, 2 mm apart.
void box_surface(std::vector<Vec3>& out, float x0, float x1, float y0, float y1, float z1) {
  const float step = 0.002f;
  for (float x = x0; x <= x1 + 1e-6f; x += step)
    for (float y = y0; y <= y1 + 1e-6f; y += step) out.emplace_back(x, y, z1);
  for (float z = 0; z <= z1 + 1e-6f; z += step) {
    for (float x = x0; x <= x1 + 1e-6f; x += step) out.emplace_back(x, y0, z), out.emplace_back(x, y1, z);
    for (float y = y0; y <= y1 + 1e-6f; y += step) out.emplace_back(x0, y, z), out.emplace_back(x1, y, z);
  }
}

}  // namespace

TEST_CASE("supported centre: a box's is its middle", "[completion]") {
  std::vector<Vec3> pts;
  box_surface(pts, -0.03f, 0.05f, -0.02f, 0.02f, 0.06f);
  const Vec3 c = supported_centre(pts, kTable, 0.005, Vec3(0.1f, 0.1f, 0.1f));
  CHECK(c.x() == Approx(0.01).margin(0.001));
  CHECK(c.y() == Approx(0.0).margin(0.001));
  CHECK(c.z() == Approx(0.03).margin(0.001));
}

TEST_CASE("supported centre: a column on a wide base is centred by volume, not by the points", "[completion]") {
  // A 120 x 20 x 20 mm base and a 10 x 10 mm column, 100 mm tall, at x = 40 mm.
  // Volumes: base 4.8e-5 m^3 at x = 0, column above the base 8e-6 m^3 at x = 40 mm:
  // the centre of mass is at x = 8e-6 x 0.04 / 5.6e-5 = 5.7 mm.
  std::vector<Vec3> pts;
  box_surface(pts, -0.06f, 0.06f, -0.01f, 0.01f, 0.02f);
  box_surface(pts, 0.035f, 0.045f, -0.005f, 0.005f, 0.10f);
  double mean_x = 0;
  for (const Vec3& p : pts) mean_x += p.x();
  mean_x /= double(pts.size());
  const Vec3 c = supported_centre(pts, kTable, 0.005, Vec3::Zero());
  CHECK(c.x() == Approx(0.0057).margin(0.0015));
  CHECK(c.z() == Approx(0.05).margin(0.001));  // half way up the top
  CHECK(std::abs(mean_x - 0.0057) > 0.005);     // the points' centroid is pulled to the column
}

TEST_CASE("supported centre: no height above the table keeps the fallback", "[completion]") {
  const std::vector<Vec3> flat = {Vec3(0, 0, 0), Vec3(0.01f, 0, 0), Vec3(0, 0.01f, 0)};
  const Vec3 fallback(0.2f, 0.3f, 0.4f);
  CHECK(supported_centre(flat, kTable, 0.005, fallback) == fallback);
  CHECK(supported_centre({}, kTable, 0.005, fallback) == fallback);
}

TEST_CASE("mirror completion: however well clutter hides a copy farther back, the plane stays within the seen object",
          "[completion]") {
  // Camera frame (y down, the table y = 0): a box's front face at z = 0.50 m and its top, 4 cm deep,
  // 6 cm above the table. A nearer surface covers every direction, so that no mirrored point is
  // ever contradicted: the farthest offset wins the tie, and before the bound along the plane's
  // normal it was 6 mm behind the top's far edge (the copy floated apart from the seen points).
  std::vector<Vec3> pts;
  for (float x = -0.04f; x <= 0.04f + 1e-6f; x += 0.002f) {
    for (float y = -0.06f; y <= 1e-6f; y += 0.002f) pts.emplace_back(x, y, 0.50f);
    for (float z = 0.50f; z <= 0.54f + 1e-6f; z += 0.002f) pts.emplace_back(x, -0.06f, z);
  }
  std::vector<Vec3> seen = pts;
  for (float x = -0.3f; x <= 0.3f; x += 0.002f)
    for (float y = -0.3f; y <= 0.3f; y += 0.002f) seen.emplace_back(x, y, 0.2f);
  const ViewDepth view(seen, 0.02f);  // cells of 4 mm at the curtain: none empty
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : pts) c += p;
  c /= float(pts.size());
  const Vec3 up(0, -1, 0);
  const Completion done = complete_by_symmetry(pts, c, up, view, SymmetrySettings{});
  INFO("violations " << done.violations << " offset " << done.offset_m);
  REQUIRE(done.mirrored);
  CHECK(done.violations == 0.0);
  const Vec3& n = done.plane.normal;
  float far = -1e9f;
  for (const Vec3& p : pts) far = std::max(far, n.dot(p));
  const float plane_at = -done.plane.offset;  // n . p on the plane
  CHECK(plane_at <= far + 1e-5f);
  // The farthest the bound allows (2 mm steps): the copy meets the seen top at its far edge.
  CHECK(plane_at >= far - 0.002f - 1e-5f);
  CHECK(std::abs(n.dot(up)) < 1e-5f);
}
