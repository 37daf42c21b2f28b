// cluster.join_gap_m and cluster.join_lift_m (core/footprints.hpp): clusters whose
// shadows on the table meet without overlapping, and that touch in the view, are
// one object the view cut in two; so are clusters whose shadows overlap when one
// lies wholly above the other by join_lift_m or more. An object resting on
// another (it meets the visible top of the one below) stays apart.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <map>

#include "core/footprints.hpp"
#include "core/geometry.hpp"
#include "geograsp/config.hpp"
#include "geograsp/pipeline.hpp"
#include "helpers.hpp"

using namespace geograsp;

namespace {

using P2 = Eigen::Vector2f;

std::vector<P2> square(float x0, float y0, float side) {
  return {P2(x0, y0), P2(x0 + side, y0), P2(x0 + side, y0 + side), P2(x0, y0 + side)};
}

// Camera frame (x right, y down, z forward); the table is the plane y = 0.3 m.
const Plane kTable{Vec3(0, -1, 0), 0.3f};

// Points 2 mm apart over a0..a1 by b0..b1, placed by at(a, b).
template <class At>
std::vector<std::uint32_t> add_grid(std::vector<Vec3>& points, float a0, float a1, float b0, float b1, At at) {
  std::vector<std::uint32_t> indices;
  for (float a = a0; a <= a1 + 1e-6f; a += 0.002f)
    for (float b = b0; b <= b1 + 1e-6f; b += 0.002f) {
      indices.push_back(std::uint32_t(points.size()));
      points.push_back(at(a, b));
    }
  return indices;
}

// A horizontal rectangle (x0..x1 by z0..z1) at a height above the table.
std::vector<std::uint32_t> add_patch(std::vector<Vec3>& points, float x0, float x1, float z0, float z1, float height) {
  return add_grid(points, x0, x1, z0, z1, [&](float x, float z) { return Vec3(x, 0.3f - height, z); });
}

// A vertical rectangle facing the camera (x0..x1 at depth z, from height h0 to h1).
std::vector<std::uint32_t> add_face(std::vector<Vec3>& points, float x0, float x1, float z, float h0, float h1) {
  return add_grid(points, x0, x1, h0, h1, [&](float x, float h) { return Vec3(x, 0.3f - h, z); });
}

std::vector<std::uint32_t> both(std::vector<std::uint32_t> a, const std::vector<std::uint32_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  return a;
}

std::size_t objects_in(const std::string& sample, const std::string& join_gap, const std::string& join_lift = "0.01") {
  return test::run_file(test::source_path("data/samples/objects/" + sample),
                        {"grasp.method=completed", "cluster.method=euclidean", "cluster.join_gap_m=" + join_gap, "cluster.join_lift_m=" + join_lift})
      .result.objects.size();
}

}  // namespace

TEST_CASE("shadows: overlap and the gap between two convex polygons", "[clusters]") {
  CHECK(shadows_overlap(square(0, 0, 1), square(0.5f, 0.5f, 1)));
  CHECK_FALSE(shadows_overlap(square(0, 0, 1), square(1.003f, 0, 1)));
  CHECK(shadow_gap(square(0, 0, 1), square(1.003f, 0.2f, 1)) == Approx(0.003).margin(1e-6));
  CHECK(shadow_gap(square(0, 0, 1), square(1.5f, 1.5f, 1)) == Approx(std::sqrt(0.5)).margin(1e-6));
  // The shadow of a patch is its outline, to within a 1 mm column.
  std::vector<Vec3> points;
  const auto patch = add_patch(points, 0.0f, 0.1f, 0.6f, 0.65f, 0.03f);
  const auto shadow = table_shadow(points, patch, kTable);
  REQUIRE(shadow.size() >= 4);
  CHECK(polygon_moments(shadow).area == Approx(0.1 * 0.05).epsilon(0.02));
}

TEST_CASE("join_by_shadows: parts whose shadows meet join, stacked objects and distant ones stay apart", "[clusters]") {
  std::vector<Vec3> points;
  // A body (top 6 cm high) and, beyond it, its legs (3 cm high), whose shadow starts 3 mm further on: in the
  // view the body hides where they join, and 3 cm separate their points. One object.
  const auto body = add_patch(points, -0.03f, 0.03f, 0.60f, 0.68f, 0.06f);
  const auto legs = add_patch(points, -0.03f, 0.03f, 0.683f, 0.74f, 0.03f);
  // 3 cm beyond the legs, another object: apart.
  const auto other = add_patch(points, -0.03f, 0.03f, 0.77f, 0.82f, 0.05f);
  // A box resting on a plate (its shadow inside the plate's; its front face reaches down to the plate's top): apart.
  const auto plate = add_patch(points, 0.15f, 0.27f, 0.60f, 0.70f, 0.01f);
  const auto box = both(add_patch(points, 0.18f, 0.23f, 0.62f, 0.67f, 0.04f), add_face(points, 0.18f, 0.23f, 0.62f, 0.012f, 0.038f));
  // Two objects whose shadows are 3 mm apart, 2 and 8 cm high: they do not touch in the view. Apart.
  const auto low = add_patch(points, -0.20f, -0.15f, 0.60f, 0.65f, 0.02f);
  const auto high = add_patch(points, -0.147f, -0.10f, 0.60f, 0.65f, 0.08f);
  const std::vector<std::vector<std::uint32_t>> clusters = {body, legs, other, plate, box, low, high};

  CHECK(touch_in_view(points, body, legs));
  CHECK_FALSE(touch_in_view(points, low, high));
  // 3 mm apart; each shadow to within half a millimetre (its outermost columns at their middles).
  CHECK(shadow_gap(table_shadow(points, low, kTable), table_shadow(points, high, kTable)) ==
        Approx(0.0035).margin(6e-4));
  const auto kept = join_by_shadows(points, clusters, kTable, 0.0, 0.01);
  CHECK(kept.size() == clusters.size());
  const auto joined = join_by_shadows(points, clusters, kTable, 0.005, 0.01);
  REQUIRE(joined.size() == clusters.size() - 1);
  const std::vector<std::uint32_t> body_and_legs = both(body, legs);
  bool found = false;
  for (const auto& c : joined) {
    CHECK(std::is_sorted(c.begin(), c.end()));
    found = found || c == body_and_legs;
  }
  CHECK(found);
  for (std::size_t k = 1; k < joined.size(); ++k) CHECK(joined[k - 1].size() >= joined[k].size());
  CHECK(join_by_shadows(points, clusters, kTable, 0.002, 0.01).size() == clusters.size());  // 3 mm: beyond 2 mm
}

TEST_CASE("join_by_shadows: a part held over another, the surface between them hidden, joins", "[clusters]") {
  std::vector<Vec3> points;
  // A figure's body, its front face up to 6 cm (above that its head hides it), and the head over it, whose
  // visible surface starts 8 cm up: their shadows overlap, the head's lowest point 2 cm above the body's highest.
  const auto body = both(add_patch(points, -0.03f, 0.03f, 0.62f, 0.66f, 0.06f),
                         add_face(points, -0.03f, 0.03f, 0.62f, 0.01f, 0.06f));
  const auto head = both(add_patch(points, -0.04f, 0.04f, 0.60f, 0.68f, 0.12f),
                         add_face(points, -0.04f, 0.04f, 0.60f, 0.08f, 0.12f));
  const std::vector<std::vector<std::uint32_t>> clusters = {body, head};
  REQUIRE(shadows_overlap(table_shadow(points, body, kTable), table_shadow(points, head, kTable)));
  REQUIRE(touch_in_view(points, body, head));
  const auto joined = join_by_shadows(points, clusters, kTable, 0.005, 0.01);
  REQUIRE(joined.size() == 1);
  CHECK(joined[0] == both(body, head));
  CHECK(join_by_shadows(points, clusters, kTable, 0.005, 0.025).size() == 2);  // 2 cm: below a 2.5 cm lift
  CHECK(join_by_shadows(points, clusters, kTable, 0.005, 0.0).size() == 2);    // off
  CHECK(join_by_shadows(points, clusters, kTable, 0.0, 0.01).size() == 2);     // join_gap_m = 0: all off
}

TEST_CASE("join_by_shadows on shipped data: a Creeper lying and a Bunny standing are one object each", "[clusters]") {
  // Only grasp.method = completed joins: the paper's method keeps the paper's clusters.
  CHECK(test::run_file(test::source_path("data/samples/objects/creeper_lying_x.pcd"), {"grasp.method=paper", "cluster.method=euclidean"})
            .result.objects.size() == 2);
  // Euclidean clusters cut both: the Creeper's legs beyond its body, the Bunny's ear behind its head.
  CHECK(objects_in("creeper_lying_x.pcd", "0") == 2);
  CHECK(objects_in("creeper_lying_x.pcd", "0.005") == 1);
  CHECK(objects_in("bunny_standing.pcd", "0") == 2);
  CHECK(objects_in("bunny_standing.pcd", "0.005") == 1);
  // The Creeper standing, turned 225 degrees: its head hides the top of its body; their shadows overlap.
  CHECK(objects_in("creeper_standing_yaw225.pcd", "0.005", "0") == 2);
  CHECK(objects_in("creeper_standing_yaw225.pcd", "0.005") == 1);
}

// Per labelled OSD object (labels 20 and up, each one object), the best IoU of a found object.
std::map<std::uint32_t, double> best_iou_per_label(const test::Run& r) {
  return test::best_iou_per_label(r.loaded.cloud.labels, r.result.objects, 20);
}

TEST_CASE("join_by_shadows on shipped data: a box resting on a flat object stays apart from it (osd_learn19)", "[clusters]") {
  // OSD labels them as two objects. Their shadows overlap and the box meets the flat object's visible top,
  // so neither rule joins them, and the convex split does not cut the flat object.
  for (const std::string method : {"euclidean", "convex"}) {
    INFO(method);
    const test::Run r = test::run_file(test::sample("osd_learn19.pcd"), {"cluster.method=" + method});
    REQUIRE(r.loaded.cloud.labels.size() == r.loaded.cloud.size());
    const auto best = best_iou_per_label(r);
    REQUIRE(best.size() == 2);
    CHECK(r.result.objects.size() == 2);
    for (const auto& [label, iou] : best) {
      INFO("OSD object " << label);
      CHECK(iou > 0.8);
    }
  }
}

TEST_CASE("the default segmentation finds every labelled object of the shipped OSD scenes", "[clusters]") {
  // Touching and stacked objects (osd_learn20's boxes, osd_learn33's mugs) and flat things 4-11 mm tall
  // lying on the table (osd_learn40's), which the paper's 1 cm table threshold takes for table.
  std::size_t matched = 0, total = 0, matched_paper = 0;
  for (const char* name : {"osd_learn0.pcd", "osd_learn19.pcd", "osd_learn20.pcd", "osd_learn28.pcd",
                           "osd_learn33.pcd", "osd_learn40.pcd"}) {
    INFO(name);
    const auto best = best_iou_per_label(test::run_file(test::sample(name)));
    for (const auto& [label, iou] : best) {
      INFO("OSD object " << label << ", IoU " << iou);
      CHECK(iou >= 0.5);
      matched += iou >= 0.5, ++total;
    }
    for (const auto& [label, iou] : best_iou_per_label(test::run_file(test::sample(name), {}, "config/paper.json")))
      matched_paper += iou >= 0.5;
  }
  CHECK(total == 22);
  CHECK(matched == total);
  CHECK(matched_paper < matched);  // the paper's Euclidean clusters merge osd_learn20's boxes, among others
}
