// A cloud in a z-up frame read as a camera's (no VIEWPOINT, input.frame =
// camera) is refused with what to set, not grasped as one whole-scene object.
#include <catch2/catch.hpp>

#include "core/frame_check.hpp"
#include "geograsp/config.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/io.hpp"
#include "geograsp/pipeline.hpp"
#include "helpers.hpp"

using namespace geograsp;

namespace {

SceneResult run(const LoadedCloud& l, const Settings& s) { return compute_grasps(l.cloud, camera_frame(l, s.input), s); }

// The cloud moved into a z-up frame: +z along its table's normal (up), the origin
// `below_m` under the table, beneath the scene.
LoadedCloud into_zup(const LoadedCloud& camera, const Plane& table, float below_m) {
  const Vec3 up = table.normal;  // towards the camera: up
  const Vec3 x = up.unitOrthogonal(), y = up.cross(x);
  Vec3 centre = Vec3::Zero();
  std::size_t n = 0;
  for (const Vec3& p : camera.cloud.points)
    if (is_finite(p)) centre += p, ++n;
  centre /= float(n);
  const Vec3 origin = centre - (table.signed_distance(centre) + below_m) * up;  // below_m under the table
  LoadedCloud out = camera;
  for (Vec3& p : out.cloud.points)
    if (is_finite(p)) p = Vec3(x.dot(p - origin), y.dot(p - origin), up.dot(p - origin));
  return out;
}

}  // namespace

TEST_CASE("a z-up cloud without its camera pose is refused, naming input.frame and input.T_zup_camera",
          "[frames][bad-input]") {
  const LoadedCloud haf = read_cloud(test::sample("haf_table1_zup.pcd"));
  Settings plain;
  CHECK_THROWS_WITH(run(haf, plain), Catch::Contains("z-up frame") && Catch::Contains("input.frame=zup") &&
                                         Catch::Contains("input.T_zup_camera") && Catch::Contains("origin lies in it"));
  Settings zup;
  apply_config_file(zup, test::source_path("config/haf-zup.json"));
  const SceneResult ok = run(haf, zup);
  CHECK(ok.table_source == "ransac");
  CHECK(ok.objects.size() >= 2);

  // A camera cloud with its table moved into a z-up frame: refused whether the origin
  // is in the table (seen edge on) or under it (seen through it); above it, a camera could be there.
  const LoadedCloud osd = read_cloud(test::sample("osd_learn33.pcd"));
  const SceneResult seen = run(osd, plain);
  REQUIRE(seen.table.found);
  CHECK_THROWS_WITH(run(into_zup(osd, seen.table.plane, 0.0f), plain), Catch::Contains("origin lies in it"));
  CHECK_THROWS_WITH(run(into_zup(osd, seen.table.plane, 0.4f), plain), Catch::Contains("seen from the origin through it"));
  // The same cloud seen from its own camera, and an object without a table, are grasped as before.
  CHECK_NOTHROW(run(read_cloud(test::sample("milk.pcd")), plain));
}

TEST_CASE("the z-up evidence needs a horizontal plane with the points above it", "[frames]") {
  std::vector<Vec3> pts;
  std::vector<std::uint32_t> all;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) pts.emplace_back(0.01f * float(i), 0.01f * float(j), 0.0f);  // a table in z = 0
  for (int k = 0; k < 300; ++k) pts.emplace_back(0.001f * float(k % 50), 0.002f * float(k % 30), 0.05f + 0.0005f * float(k));
  for (std::uint32_t i = 0; i < pts.size(); ++i) all.push_back(i);
  Plane table;
  table.normal = Vec3(0, 0, 1), table.offset = 0;
  CHECK_FALSE(zup_frame_evidence(pts, all, table, 0.005f).empty());  // the origin in the table
  table.offset = -0.3f;  // a plane at z = 0.3 m: every point lies below it
  CHECK(zup_frame_evidence(pts, all, table, 0.005f).empty());
  Plane wall;
  wall.normal = Vec3(1, 0, 0), wall.offset = 0;  // vertical: not a table
  CHECK(zup_frame_evidence(pts, all, wall, 0.005f).empty());
}
