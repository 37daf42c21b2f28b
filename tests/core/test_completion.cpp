// The completed method's centre (completion.hpp, supported_centre): half way
// up, and across the table the centroid of the volume as a stack of shadows;
// the seen volume's height where what is seen is held over what it hides.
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

namespace {

// A camera 0.6 m in front of and 0.6 m above the table's origin, looking at it (45 degrees down):
// world (z up, the table z = 0) to camera (x right, y down, z forward).
struct Camera45 {
  Eigen::Matrix3f R;  // camera from world
  Vec3 t;
  Camera45() {
    const Vec3 eye(0, -0.6f, 0.6f), at(0, 0, 0.05f);
    const Vec3 z = (at - eye).normalized(), x = z.cross(Vec3::UnitZ()).normalized(), y = z.cross(x);
    R.row(0) = x, R.row(1) = y, R.row(2) = z;
    t = -(R * eye);
  }
  Vec3 camera(const Vec3& w) const { return R * w + t; }
  Vec3 world(const Vec3& c) const { return R.transpose() * (c - t); }
  Plane table() const {
    const Vec3 n = R * Vec3::UnitZ();
    return Plane{n, -n.dot(t)};
  }
};

// A 115 x 37 x 51 mm body held 9 cm above the table (a drill's body over its grip, which it hides):
// its front (towards the camera, y = -0.0185) and top seen, its back the mirror image of its front.
void held_body(std::vector<Vec3>& seen, std::vector<Vec3>& back) {
  const float step = 0.002f;
  for (float x = -0.0575f; x <= 0.0575f; x += step)
    for (float z = 0.09f; z <= 0.141f; z += step) seen.emplace_back(x, -0.0185f, z), back.emplace_back(x, 0.0185f, z);
  for (float x = -0.0575f; x <= 0.0575f; x += step)
    for (float y = -0.0185f; y <= 0.0185f; y += step) seen.emplace_back(x, y, 0.141f);
}

}  // namespace

TEST_CASE("supported centre: what is held over a part it hides has its centre in itself, not in the air below",
          "[completion]") {
  const Camera45 cam;
  std::vector<Vec3> seen, back;
  held_body(seen, back);
  std::vector<Vec3> scene;  // the table the camera sees, then the body
  for (float x = -0.3f; x <= 0.3f; x += 0.002f)
    for (float y = -0.3f; y <= 0.4f; y += 0.002f) scene.push_back(cam.camera(Vec3(x, y, 0)));
  std::vector<Vec3> object;
  for (const Vec3& p : seen) object.push_back(cam.camera(p));
  for (const Vec3& p : back) object.push_back(cam.camera(p));
  scene.insert(scene.end(), object.begin(), object.end());
  const Plane table = cam.table();
  const Vec3 fallback = cam.camera(Vec3(0, 0, 0.1f));

  // The centre (world frame) with the camera seeing the scene and, before the body, a wall x0..x1 wide at
  // y, from the table up to z1 (none when x1 < x0).
  auto centre_seeing = [&](float x0, float x1, float y, float z1) {
    std::vector<Vec3> seen_points = scene;
    for (float x = x0; x <= x1; x += 0.002f)
      for (float z = 0; z <= z1; z += 0.002f) seen_points.push_back(cam.camera(Vec3(x, y, z)));
    const ViewDepth view(seen_points, 0.003f);
    return cam.world(supported_centre(object, table, 0.005, fallback, &view, seen.size()));
  };
  // Half way up its top (7 cm) is air: below the body the camera sees the table.
  const Vec3 half = cam.world(supported_centre(object, table, 0.005, fallback));
  CHECK(half.z() == Approx(0.0705).margin(0.003));
  const Vec3 held = centre_seeing(0, -1, 0, 0);
  CHECK(held.z() > 0.09f);  // inside the body: its slices from 2 cm below it up (10.5 cm)
  CHECK(held.z() == Approx(0.1055).margin(0.004));
  CHECK(held.x() == Approx(half.x()).margin(1e-4));  // across the table as before
  CHECK(held.y() == Approx(half.y()).margin(1e-4));

  // A neighbour 4 cm in front hides the space below the body: the body may stand on the table behind it.
  // (A surface within 2 cm in front of the probes would be what the body rests on, and count as open.)
  const Vec3 kept = centre_seeing(-0.1f, 0.1f, -0.06f, 0.12f);
  CHECK(kept.z() == Approx(half.z()).margin(1e-4));

  // What carries it seen right below (a box under it, its front 1 cm in front of the body's): the centre
  // rises into the body as over empty space.
  const Vec3 on = centre_seeing(-0.06f, 0.06f, -0.0285f, 0.09f);
  CHECK(on.z() == Approx(held.z()).margin(1e-4));

  // Something of the object half way up (its grip seen): half way up, whatever the view says.
  std::vector<Vec3> with_grip = object;
  for (float z = 0; z <= 0.09f; z += 0.002f) with_grip.insert(with_grip.begin(), cam.camera(Vec3(0.03f, -0.0185f, z)));
  const std::size_t seen_grip = seen.size() + std::size_t(with_grip.size() - object.size());
  const ViewDepth view(scene, 0.003f);
  const Vec3 grip = cam.world(supported_centre(with_grip, table, 0.005, fallback, &view, seen_grip));
  CHECK(grip.z() == Approx(0.0705).margin(0.003));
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
