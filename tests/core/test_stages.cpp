// Each stage against an oracle: PCL's implementation of the same definition,
// brute force, or geometry with a known answer.
#include <pcl/features/normal_3d.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <limits>
#include <random>
#include <set>

#include "core/clusters.hpp"
#include "core/crop.hpp"
#include "core/geometry.hpp"
#include "core/grasping_areas.hpp"
#include "core/object_axis.hpp"
#include "core/outliers.hpp"
#include "core/surface.hpp"
#include "core/table.hpp"
#include "helpers.hpp"
#include "kernels/kdtree.hpp"
#include "kernels/radix_sort.hpp"
#include "kernels/simd.hpp"
#include "kernels/view_knn.hpp"

using namespace geograsp;

namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const std::vector<Vec3>& pts) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
  for (const Vec3& p : pts) c->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return c;
}

// Points above the table of a real scene: the input of clustering.
std::vector<Vec3> above_table_points(const std::string& file) {
  test::Run r = test::run_file(test::sample(file));
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < r.loaded.cloud.size(); ++i)
    if (r.result.labels[i] >= 2) pts.push_back(r.loaded.cloud.points[i]);
  return pts;
}

std::vector<Vec3> blobs(std::uint32_t seed, int count, int per_blob) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 0.01f);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  std::vector<Vec3> pts;
  for (int b = 0; b < count; ++b) {
    const Vec3 c(u(rng), u(rng), 0.8f + u(rng));
    for (int i = 0; i < per_blob; ++i) pts.push_back(c + Vec3(g(rng), g(rng), g(rng)));
  }
  return pts;
}

}  // namespace

TEST_CASE("crop keeps finite points inside the box", "[stages]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Vec3> pts = {{0, 0, 1.0f}, {0, 0, 1.6f}, {nan, 0, 1}, {0, 0, -0.1f}, {2, 0, 1}};
  CropSettings box;
  CHECK(crop(pts, box) == std::vector<std::uint32_t>{0, 4});
  box.max_x_m = 1.0;
  CHECK(crop(pts, box) == std::vector<std::uint32_t>{0});
}

TEST_CASE("crop decides as the double bounds do, point by point", "[stages]") {
  // Bounds no float equals, whose nearest float lies below (0.7) and above (0.1) them, and floats
  // either side of them, with non-finite and out-of-range coordinates mixed in, over several runs.
  std::mt19937 rng(3);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<float> special = {0.1f,
                                      std::nextafter(0.1f, 1.0f),
                                      std::nextafter(0.1f, 0.0f),
                                      0.7f,
                                      std::nextafter(0.7f, 1.0f),
                                      std::nextafter(0.7f, 0.0f),
                                      -0.25f,
                                      nan,
                                      inf,
                                      -inf,
                                      999.0f,
                                      1001.0f,
                                      -1001.0f};
  std::uniform_int_distribution<std::size_t> pick(0, special.size() - 1);
  std::uniform_real_distribution<float> u(-1.2f, 1.8f);
  std::bernoulli_distribution use_special(0.3);
  std::vector<Vec3> pts(1000);
  for (Vec3& p : pts)
    for (int d = 0; d < 3; ++d) p[d] = use_special(rng) ? special[pick(rng)] : u(rng);
  const auto plain = [&](const CropSettings& b) {
    std::vector<std::uint32_t> kept;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Vec3& p = pts[i];
      if (!is_finite(p) || p.cwiseAbs().maxCoeff() > kMaxRange_m) continue;
      if (p.x() < b.min_x_m || p.x() > b.max_x_m || p.y() < b.min_y_m || p.y() > b.max_y_m || p.z() < b.min_z_m ||
          p.z() > b.max_z_m)
        continue;
      kept.push_back(std::uint32_t(i));
    }
    return kept;
  };
  CropSettings box;
  CHECK(crop(pts, box) == plain(box));
  box.min_x_m = 0.7, box.max_x_m = 1.5, box.min_y_m = -0.25, box.max_y_m = 0.1, box.min_z_m = -1e6;
  const std::vector<std::uint32_t> kept = crop(pts, box);
  CHECK(kept == plain(box));
  CHECK(kept.size() > 10);
  std::swap(box.min_x_m, box.min_y_m), std::swap(box.max_x_m, box.max_y_m);
  CHECK(crop(pts, box) == plain(box));
  box.min_x_m = std::numeric_limits<double>::quiet_NaN();  // a NaN bound bounds nothing
  CHECK(crop(pts, box) == plain(box));
}

TEST_CASE("convex hull: many points sorted by their keys give the hull the comparison sort gives", "[stages]") {
  // Above a thousand points the hull sorts by integer keys; the comparison sort is the reference.
  // Repeated points, both zeros and negative coordinates are among them.
  using P2 = Eigen::Vector2f;
  std::mt19937 rng(11);
  std::normal_distribution<float> g(0.0f, 0.03f);
  std::uniform_int_distribution<int> grid(-20, 20);
  for (std::size_t n : {1023u, 1024u, 3000u}) {
    std::vector<P2> p;
    for (std::size_t i = 0; i < n; ++i) {
      if (i % 5 == 0)
        p.emplace_back(float(grid(rng)) * 0.001f, float(grid(rng)) * 0.001f);  // coarse: many repeats
      else if (i % 7 == 0)
        p.emplace_back(i % 2 ? -0.0f : 0.0f, g(rng));
      else
        p.emplace_back(g(rng), g(rng));
    }
    std::vector<P2> sorted = p;
    std::sort(sorted.begin(), sorted.end(),
              [](const P2& a, const P2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    const std::vector<P2> hull = convex_hull(p), reference = convex_hull_of_sorted(sorted);
    INFO(n << " points");
    REQUIRE(hull.size() == reference.size());
    CHECK(hull.size() >= 3);
    for (std::size_t i = 0; i < hull.size(); ++i) CHECK(hull[i] == reference[i]);
  }
}

TEST_CASE("convex hull: the points well inside the extremes' octagon leave first, and the hull stays the same",
          "[stages]") {
  // From 64 points convex_hull drops those inside the octagon of its extremes before sorting. The
  // reference is the monotone chain over all of them: a disc, a square with points along its edges
  // (collinear: no vertices), points on a circle (every one a vertex) and a thin sliver.
  using P2 = Eigen::Vector2f;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f), turn(0.0f, 6.2831853f);
  auto reference_hull = [](std::vector<P2> p) {
    std::sort(p.begin(), p.end(),
              [](const P2& a, const P2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    return convex_hull_of_sorted(p);
  };
  // Each also 1.5 m from the origin (table-plane coordinates), where a float's rounding is larger.
  for (int shape = 0; shape < 8; ++shape)
    for (std::size_t n : {63u, 64u, 200u, 2000u}) {
      std::vector<P2> p;
      const P2 far = shape >= 4 ? P2(1.5f, -1.2f) : P2(0, 0);
      for (std::size_t i = 0; i < n; ++i) {
        const float a = turn(rng), x = u(rng), y = u(rng);
        if (shape % 4 == 0)
          p.emplace_back(x, y * std::sqrt(std::max(0.0f, 1 - 400 * x * x)));
        else if (shape % 4 == 1)
          p.emplace_back(i % 3 == 0 ? 0.05f : x, i % 3 == 1 ? -0.05f : y);
        else if (shape % 4 == 2)
          p.emplace_back(0.04f * std::cos(a), 0.04f * std::sin(a));
        else
          p.emplace_back(x, 0.001f * x + 1e-5f * y);
        p.back() += far;
      }
      const std::vector<P2> hull = convex_hull(p), reference = reference_hull(p);
      INFO("shape " << shape << ", " << n << " points");
      REQUIRE(hull.size() == reference.size());
      CHECK(hull.size() >= 3);
      for (std::size_t i = 0; i < hull.size(); ++i) CHECK(hull[i] == reference[i]);
      if (shape == 2) CHECK(hull.size() > n / 2);  // on a circle most points are vertices: few may leave
    }
}

TEST_CASE("RANSAC finds a noisy plane among clutter, the same way every time", "[stages]") {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  // Plane through (0, 0.3, 1) with normal (0, -0.8, -0.6): towards the camera.
  const Vec3 n = Vec3(0, -0.8f, -0.6f).normalized(), p0(0, 0.3f, 1.0f);
  const Vec3 e1 = Vec3::UnitX(), e2 = n.cross(e1);
  std::vector<Vec3> pts;
  for (int i = 0; i < 20000; ++i) pts.push_back(p0 + u(rng) * e1 + u(rng) * e2 + noise(rng) * n);
  for (int i = 0; i < 8000; ++i) pts.push_back(Vec3(u(rng), u(rng), 1.0f + u(rng)));
  std::vector<std::uint32_t> idx(pts.size());
  std::iota(idx.begin(), idx.end(), 0u);
  TableSettings s;
  s.sample_points = 5000;
  const TableFit a = find_table(pts, idx, s), b = find_table(pts, idx, s);
  REQUIRE(a.found);
  CHECK(std::abs(a.plane.normal.dot(n)) > 0.9999f);
  CHECK(a.plane.normal.dot(n) > 0);  // oriented towards the camera at the origin
  CHECK(std::abs(a.plane.signed_distance(p0)) < 1e-3f);
  CHECK(a.inliers.size() >= 19900);
  CHECK(a.plane.normal == b.plane.normal);
  CHECK(a.inliers == b.inliers);
}

TEST_CASE("an object's face is not a table", "[stages]") {
  // A box seen corner-on, alone: its largest face is the largest plane, with the other face behind it.
  synth::Camera cam;
  cam.T_world_camera = synth::look_at({0, -0.7, 0.1}, {0, 0, 0.1});
  synth::Shape box;
  box.size_m = {0.15, 0.15, 0.2};
  box.T_world_shape.translation() = Eigen::Vector3d(0, 0, 0.1);
  box.T_world_shape.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Cloud c = synth::render(cam, {box}, nullptr);
  std::vector<std::uint32_t> idx;
  for (std::uint32_t i = 0; i < c.size(); ++i)
    if (is_finite(c.points[i])) idx.push_back(i);
  const TableFit fit = find_table(c.points, idx, {});
  CHECK_FALSE(fit.found);
  CHECK_FALSE(fit.reason.empty());
}

TEST_CASE("Euclidean clusters equal PCL's EuclideanClusterExtraction", "[stages][pcl]") {
  auto check = [](const std::vector<Vec3>& pts, double tolerance, int min_size) {
    ClusterSettings s;
    s.tolerance_m = tolerance;
    s.min_points = min_size;
    std::vector<std::uint32_t> idx(pts.size());
    std::iota(idx.begin(), idx.end(), 0u);
    const auto ours = euclidean_clusters(pts, idx, s);
    CHECK(euclidean_clusters(pts, idx, s, 2) == ours);  // shared between threads: the same clusters
    CHECK(euclidean_clusters(pts, idx, s, 3) == ours);

    auto cloud = to_pcl(pts);
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(tolerance);
    ec.setMinClusterSize(min_size);
    ec.setMaxClusterSize(int(s.max_points));
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    std::vector<pcl::PointIndices> theirs;
    ec.extract(theirs);

    std::set<std::vector<std::uint32_t>> a(ours.begin(), ours.end()), b;
    for (const auto& pi : theirs) {
      std::vector<std::uint32_t> v(pi.indices.begin(), pi.indices.end());
      std::sort(v.begin(), v.end());
      b.insert(v);
    }
    CHECK(ours.size() == theirs.size());
    CHECK(a == b);
    for (std::size_t i = 1; i < ours.size(); ++i) CHECK(ours[i - 1].size() >= ours[i].size());
  };
  SECTION("random blobs") {
    check(blobs(3, 12, 400), 0.01, 50);
  }
  SECTION("touching blobs with a loose tolerance") {
    check(blobs(5, 20, 300), 0.02, 10);
  }
  SECTION("a real scene above its table") {
    check(above_table_points("osd_learn33.pcd"), 0.01, 200);
  }
}

TEST_CASE("Euclidean clusters of an organized cloud: joining neighbouring pixels first gives the same clusters",
          "[stages]") {
  // The pipeline passes the image width (euclidean_clusters' seeding); the clusters must be those of
  // the search alone, on the whole grid with every point not on the table a candidate (the table
  // itself too, in one case: one large cluster, many pixels joined first).
  for (const char* f : {"osd_learn33.pcd", "osd_learn20.pcd", "osd_learn27_quarter.pcd"}) {
    INFO(f);
    test::Run r = test::run_file(test::sample(f));
    const Cloud& c = r.loaded.cloud;
    REQUIRE(c.organized());
    std::vector<std::uint32_t> above, all;
    for (std::uint32_t i = 0; i < c.size(); ++i) {
      if (!is_finite(c.points[i])) continue;
      all.push_back(i);
      if (r.result.labels[i] != 1) above.push_back(i);
    }
    ClusterSettings s;
    for (const auto* candidates : {&above, &all}) {
      const auto plain = euclidean_clusters(c.points, *candidates, s);
      CHECK_FALSE(plain.empty());
      CHECK(euclidean_clusters(c.points, *candidates, s, 1, c.width) == plain);
      CHECK(euclidean_clusters(c.points, *candidates, s, 3, c.width) == plain);
    }
  }
}

TEST_CASE("statistical outlier removal equals PCL's StatisticalOutlierRemoval", "[stages][pcl]") {
  auto check = [](const std::vector<Vec3>& pts, int k, double mult) {
    const auto ours = remove_statistical_outliers(pts, std::size_t(k), mult);
    auto cloud = to_pcl(pts);
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(cloud);
    sor.setMeanK(k);
    sor.setStddevMulThresh(mult);
    pcl::Indices kept;
    sor.filter(kept);
    std::vector<std::uint32_t> theirs(kept.begin(), kept.end());
    std::sort(theirs.begin(), theirs.end());
    // Both compute the same statistics; float rounding may move a point that sits
    // exactly on the threshold, so allow a handful in thousands.
    std::vector<std::uint32_t> diff;
    std::set_symmetric_difference(ours.begin(), ours.end(), theirs.begin(), theirs.end(), std::back_inserter(diff));
    CHECK(diff.size() <= pts.size() / 2000);
    CHECK(ours.size() < pts.size());  // something was removed
  };
  SECTION("blobs with scattered outliers") {
    std::vector<Vec3> pts = blobs(11, 3, 1500);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-0.4f, 0.4f);
    for (int i = 0; i < 100; ++i) pts.push_back(Vec3(u(rng), u(rng), 0.8f + u(rng)));
    check(pts, 50, 1.0);
    check(pts, 8, 0.5);
  }
  SECTION("a real object") {
    test::Run r = test::run_file(test::sample("osd_learn0.pcd"));
    std::vector<Vec3> pts;
    for (std::uint32_t i : r.result.objects.at(1).indices) pts.push_back(r.loaded.cloud.points[i]);
    check(pts, 50, 1.0);
  }
}

TEST_CASE("voxel representatives: one measured point per voxel of PCL's VoxelGrid", "[stages][pcl]") {
  const std::vector<Vec3> pts = blobs(21, 2, 2000);
  std::vector<std::uint32_t> all(pts.size());
  std::iota(all.begin(), all.end(), 0u);
  const float leaf = 0.015f;
  const auto reps = voxel_representatives(pts, all, leaf);
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  pcl::PointCloud<pcl::PointXYZ> out;
  vg.setInputCloud(to_pcl(pts));
  vg.setLeafSize(leaf, leaf, leaf);
  vg.filter(out);
  CHECK(reps.size() == out.size());
  std::set<std::tuple<int, int, int>> voxels;
  for (std::uint32_t i : reps) {
    const Vec3& p = pts[i];
    voxels.insert({int(std::floor(p.x() / leaf)), int(std::floor(p.y() / leaf)), int(std::floor(p.z() / leaf))});
  }
  CHECK(voxels.size() == reps.size());  // one per voxel
}

TEST_CASE("surface normal and Pauly curvature equal PCL's computePointNormal", "[stages][pcl]") {
  std::vector<Vec3> pts;
  // A cylinder of radius 4 cm sampled on a 2 mm grid, and a noisy plane.
  for (int a = 0; a < 120; ++a)
    for (int h = 0; h < 50; ++h)
      pts.push_back(Vec3(0.04f * std::cos(a * 0.05f), 0.002f * h, 0.8f + 0.04f * std::sin(a * 0.05f)));
  std::vector<std::uint32_t> all(pts.size());
  std::iota(all.begin(), all.end(), 0u);
  auto cloud = to_pcl(pts);
  for (std::uint32_t q : {100u, 2500u, 4000u}) {
    const SurfacePoint s = estimate_surface(pts, all, pts[q], 0.02f);
    REQUIRE(s.valid);
    pcl::Indices near;
    for (std::uint32_t i = 0; i < pts.size(); ++i)
      if ((pts[i] - pts[q]).norm() <= 0.02f) near.push_back(int(i));
    Eigen::Vector4f plane;
    float curvature = 0;
    pcl::computePointNormal(*cloud, near, plane, curvature);
    CHECK(std::abs(s.normal.dot(plane.head<3>())) == Approx(1.0f).margin(1e-4));
    CHECK(s.curvature == Approx(curvature).margin(1e-4));
    CHECK(s.curvature > 0.001f);       // curved
    CHECK(s.normal.dot(-pts[q]) > 0);  // towards the camera at the origin
  }
  // A flat patch: curvature zero, normal along z.
  std::vector<Vec3> flat;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) flat.push_back(Vec3(0.002f * i, 0.002f * j, 0.9f));
  std::vector<std::uint32_t> fi(flat.size());
  std::iota(fi.begin(), fi.end(), 0u);
  const SurfacePoint f = estimate_surface(flat, fi, flat[210], 0.01f);
  REQUIRE(f.valid);
  CHECK(f.curvature == Approx(0.0f).margin(1e-6));
  CHECK(f.normal.z() == Approx(-1.0f));
  // Too few neighbours, or collinear ones: no surface.
  const std::vector<Vec3> line = {{0, 0, 1}, {0.001f, 0, 1}, {0.002f, 0, 1}, {0.003f, 0, 1}};
  CHECK_FALSE(estimate_surface(line, {0, 1, 2, 3}, line[1], 0.01f).valid);
  CHECK_FALSE(estimate_surface(line, {0, 1}, line[0], 0.01f).valid);
}

TEST_CASE("SurfacePool keeps exactly the neighbours that (p - q).squaredNorm() <= r^2 keeps, in pool order",
          "[stages]") {
  // The pool's scan writes the squared distance as x^2 + (y^2 + z^2), the order Eigen's squaredNorm
  // adds three floats in (a test in test_convex_split.cpp holds Eigen to it): the same points on the
  // boundary, so the same normals. Checked as neighbour counts and normals on a real object against a
  // plain scan.
  const std::vector<Vec3> pts = above_table_points("osd_learn0.pcd");
  std::vector<std::uint32_t> pool;
  for (std::uint32_t i = 0; i < pts.size(); i += 2) pool.push_back(i);
  const SurfacePool surfaces(pts, pool);
  for (std::uint32_t q = 0; q < pts.size(); q += 997) {
    std::vector<std::uint32_t> near;
    for (std::uint32_t i : pool)
      if ((pts[i] - pts[q]).squaredNorm() <= 0.01f * 0.01f) near.push_back(i);
    const SurfacePoint s = surfaces.estimate(pts[q], 0.01f);
    CHECK(s.neighbours == near.size());
    if (!s.valid) continue;
    const Eigen3 e = eigen_decompose(moments(pts, &near).covariance);
    Vec3 n = e.vectors.col(0).cast<float>().normalized();
    if (n.dot(-pts[q]) < 0) n = -n;
    CHECK(s.normal == n);
  }
}

TEST_CASE("main axis by PCA, with a fixed sign", "[stages]") {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  const Vec3 table_normal(0, -1, 0);
  // A rod along (1, 0, 1)/sqrt2 lying on the table.
  const Vec3 dir = Vec3(1, 0, 1).normalized();
  std::vector<Vec3> rod;
  for (int i = 0; i < 2000; ++i)
    rod.push_back(Vec3(0, 0, 1) + dir * 0.3f * u(rng) + Vec3(0.01f * u(rng), 0.01f * u(rng), 0));
  const ObjectAxis a = object_axis(rod, table_normal);
  CHECK(test::angle_deg(a.axis.cast<double>(), dir.cast<double>()) < 1.0);
  CHECK(a.axis.x() > 0);  // lying: along +X_C
  CHECK(a.box.size_m.x() == Approx(0.3).margin(0.01));
  // Standing: the axis points up, along the table normal.
  std::vector<Vec3> post;
  for (int i = 0; i < 2000; ++i) post.push_back(Vec3(0.01f * u(rng), 0.2f * u(rng), 1 + 0.01f * u(rng)));
  const ObjectAxis b = object_axis(post, table_normal);
  CHECK(b.axis.dot(table_normal) > 0.99f);
  CHECK((b.box.axes.transpose() * b.box.axes).isApprox(Eigen::Matrix3f::Identity(), 1e-5f));
  CHECK(b.box.axes.determinant() == Approx(1.0f));
  // All points equal: degenerate.
  CHECK(object_axis(std::vector<Vec3>(10, Vec3(0, 0, 1)), table_normal).degenerate);
}

TEST_CASE("the paper's geometric rules choose the search axis", "[stages]") {
  // A cutting cloud spread along every camera axis: the extremes tell which axis was used.
  const std::vector<Vec3> cut = {{-0.1f, 0, 1}, {0.1f, 0, 1}, {0, -0.1f, 1}, {0, 0.1f, 1}, {0, 0, 0.9f}, {0, 0, 1.1f}};
  const std::vector<std::uint32_t> all = {0, 1, 2, 3, 4, 5};
  const Vec3 side_normal = Vec3(0, -0.8f, -0.6f).normalized();  // camera looking down at 37 degrees
  // Rule 1: lying along X_C -> extremes in Z_C.
  InitialPoints ip = initial_points(cut, all, Vec3::UnitX(), side_normal, 0.9f);
  CHECK(ip.rule == GraspRule::lying_along_x);
  CHECK(ip.first == 4);
  CHECK(ip.second == 5);
  // Rule 2: standing (axis along the table normal) -> extremes in X_C.
  ip = initial_points(cut, all, side_normal, side_normal, 0.9f);
  CHECK(ip.rule == GraspRule::standing_or_along_z);
  CHECK(ip.first == 0);
  CHECK(ip.second == 1);
  // Rule 2: lying along Z_C.
  ip = initial_points(cut, all, Vec3(0, 0.6f, -0.8f), side_normal, 0.9f);
  CHECK(ip.rule == GraspRule::standing_or_along_z);
  // Top view (table normal along -Z_C): along X_C -> extremes in Y_C; otherwise X_C.
  ip = initial_points(cut, all, Vec3::UnitX(), -Vec3::UnitZ(), 0.9f);
  CHECK(ip.rule == GraspRule::top_view_along_x);
  CHECK(ip.first == 2);
  CHECK(ip.second == 3);
  ip = initial_points(cut, all, Vec3::UnitY(), -Vec3::UnitZ(), 0.9f);
  CHECK(ip.rule == GraspRule::top_view_other);
  CHECK(ip.first == 0);
}

TEST_CASE("grasp-area radius follows the paper", "[stages]") {
  CHECK(area_radius(0.20f, 0.03f, 2.0f, 0.9f) == Approx(0.06f));   // r = 2 x fingertip width
  CHECK(area_radius(0.10f, 0.03f, 2.0f, 0.9f) == Approx(0.045f));  // w_obj <= 2r: 0.9 w_obj / 2
  CHECK(area_radius(0.12f, 0.03f, 2.0f, 0.9f) == Approx(0.054f));  // boundary w_obj == 2r shrinks
  const std::vector<Vec3> pts = {{0, 0, 1}, {0.01f, 0, 1}, {0.05f, 0, 1}};
  CHECK(sphere_points(pts, Vec3(0, 0, 1), 0.02f) == std::vector<std::uint32_t>{0, 1});
  Plane g = cutting_plane(Vec3(0, 0, 1), Vec3(2, 0, 0));
  CHECK(g.normal.norm() == Approx(1.0f));
  CHECK(cutting_cloud(pts, g, 0.007f) == std::vector<std::uint32_t>{0});
}

TEST_CASE("degenerate spreads cost what even ones cost: coincident and far-flung points", "[stages][bad-input]") {
  // 100k coincident points: every point's neighbours are at distance 0, nothing is an outlier.
  const std::vector<Vec3> same(100000, Vec3(0.1f, 0.2f, 0.9f));
  CHECK(remove_statistical_outliers(same, 50, 1.0).size() == same.size());
  // Two coincident heaps just over the tolerance apart are two clusters; just under, one.
  std::vector<Vec3> two(50000, Vec3(0, 0, 1));
  two.insert(two.end(), 50000, Vec3(0.0101f, 0, 1));
  std::vector<std::uint32_t> idx(two.size());
  std::iota(idx.begin(), idx.end(), 0u);
  ClusterSettings s;
  CHECK(euclidean_clusters(two, idx, s).size() == 2);
  s.tolerance_m = 0.0102;
  CHECK(euclidean_clusters(two, idx, s).size() == 1);
  // Points a kilometre and 1e30 m away do not break the search structures.
  std::vector<Vec3> far = blobs(4, 1, 500);
  far.push_back(Vec3(1000.0f, 0, 1));
  far.push_back(Vec3(1e30f, -1e30f, 1));
  std::vector<std::uint32_t> fi(far.size());
  std::iota(fi.begin(), fi.end(), 0u);
  s.tolerance_m = 0.01;
  s.min_points = 1;
  CHECK(euclidean_clusters(far, fi, s).size() >= 3);
  const auto kept = remove_statistical_outliers(far, 10, 1.0);
  CHECK(std::find(kept.begin(), kept.end(), std::uint32_t(far.size() - 1)) == kept.end());
}

TEST_CASE("outlier removal with a minimum threshold keeps a sparse face and still drops specks", "[stages]") {
  // A front face sampled every 1 mm and a top face every 2.5 mm (seen at a grazing angle), and a speck 5 cm off.
  std::vector<Vec3> pts;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) pts.emplace_back(0.001f * float(i), 0.001f * float(j), 1.0f);
  const std::size_t front = pts.size();
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 25; ++j) pts.emplace_back(0.0025f * float(i), -0.002f, 1.002f + 0.0025f * float(j));
  pts.emplace_back(0.03f, 0.03f, 0.95f);
  const auto count_top = [&](const std::vector<std::uint32_t>& kept) {
    return std::count_if(kept.begin(), kept.end(), [&](std::uint32_t i) { return i >= front && i + 1 < pts.size(); });
  };
  const auto paper = remove_statistical_outliers(pts, 50, 1.0);
  CHECK(count_top(paper) < 15 * 25 / 2);  // the relative threshold takes most of the sparse face
  const auto ours = remove_statistical_outliers(pts, 50, 1.0, 1, 0.008);
  CHECK(count_top(ours) >= 15 * 25 * 8 / 10);  // all but some of its corners
  CHECK(std::find(ours.begin(), ours.end(), std::uint32_t(pts.size() - 1)) == ours.end());  // the speck goes
  CHECK(std::is_sorted(ours.begin(), ours.end()));
}

TEST_CASE("k-d tree neighbours equal brute force", "[stages]") {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  std::vector<Vec3> pts;
  for (int i = 0; i < 3000; ++i) pts.push_back(Vec3(u(rng), u(rng), 1 + 0.1f * u(rng)));
  for (int i = 0; i < 200; ++i) pts.push_back(pts[std::size_t(i)]);     // duplicates
  for (int i = 0; i < 100; ++i) pts.push_back(Vec3(0.05f, u(rng), 1));  // a line
  const detail::KdTree tree(pts);
  std::vector<double> got, all;
  for (std::size_t q = 0; q < pts.size(); q += 7) {
    for (std::size_t k : {1u, 8u, 51u}) {
      tree.nearest_distances(pts[q], k, got);
      all.clear();
      for (const Vec3& p : pts) all.push_back((p.cast<double>() - pts[q].cast<double>()).squaredNorm());
      std::sort(all.begin(), all.end());
      all.resize(k);
      REQUIRE(got == all);
    }
  }
  tree.nearest_distances(Vec3(5, 5, 5), 10, got);
  CHECK(got.size() == 10);
  const detail::KdTree small(std::vector<Vec3>(3, Vec3::Zero()));
  small.nearest_distances(Vec3::Zero(), 10, got);
  CHECK(got == std::vector<double>{0, 0, 0});
}

TEST_CASE("image-plane grid k-NN sums equal the k-d tree's, or decline", "[stages]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  auto check = [&](const std::vector<Vec3>& pts, bool all_answered) {
    REQUIRE(detail::ViewGrid::usable(pts));
    const detail::ViewGrid grid(pts);
    const detail::KdTree tree(pts);
    const detail::RootSum root_sum(pts, 51);
    std::vector<double> b;
    // The outlier filter's sums (visited cell by cell, with carried bounds): bit for bit the k-d tree's.
    std::vector<double> sums;
    std::vector<char> answered;
    grid.neighbour_distance_sums(50, root_sum, sums, answered);
    // The scalar distance scan gives the same sums as the SIMD one (where this processor has it).
    std::vector<double> scalar_sums;
    std::vector<char> scalar_answered;
    grid.neighbour_distance_sums(50, root_sum, scalar_sums, scalar_answered, 1, false);
    REQUIRE(scalar_answered == answered);
    REQUIRE(scalar_sums == sums);
    std::size_t unanswered = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!answered[i]) {
        ++unanswered;
        continue;
      }
      tree.nearest_distances(pts[i], 51, b);
      REQUIRE(sums[i] == root_sum(b.data(), b.size()));
      double plain = 0;
      for (std::size_t j = 1; j < b.size(); ++j) plain += std::sqrt(b[j]);
      REQUIRE(sums[i] == Approx(plain).epsilon(1e-12));
    }
    if (all_answered) CHECK(unanswered == 0);
  };
  // A surface seen from 1 m, with duplicates and a line.
  std::vector<Vec3> pts;
  for (int i = 0; i < 3000; ++i) pts.push_back(Vec3(u(rng), u(rng), 1 + 0.1f * u(rng)));
  for (int i = 0; i < 200; ++i) pts.push_back(pts[std::size_t(i)]);
  for (int i = 0; i < 100; ++i) pts.push_back(Vec3(0.05f, u(rng), 1));
  check(pts, true);
  // Far-flung outliers, points near the camera and far off axis: still exact.
  pts.push_back(Vec3(40, -30, 2));
  pts.push_back(Vec3(0.001f, 0, 0.06f));
  pts.push_back(Vec3(-3, 3, 0.5f));
  check(pts, false);
  // A real object.
  const test::Run run = test::run_file(test::sample("osd_learn33.pcd"), {"hand.enabled=false"});
  std::vector<Vec3> object;
  for (std::uint32_t i : run.result.objects.at(1).indices) object.push_back(run.loaded.cloud.points[i]);
  check(object, true);
  CHECK_FALSE(detail::ViewGrid::usable({Vec3(0, 0, 1), Vec3(0, 0, 0.01f)}));  // too near the camera
}

TEST_CASE("each SIMD distance scan finds what the scalar one does, in the same order", "[stages]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::size_t n = 64;
  std::vector<double> x(n + detail::kScanPadding), y(x), z(x);
  for (std::size_t i = 0; i < n; ++i) x[i] = u(rng), y[i] = u(rng), z[i] = u(rng);
  x[5] = x[6], y[5] = y[6], z[5] = z[6];  // a tie
  const detail::ScanPoints p{x.data(), y.data(), z.data()};
  const detail::BallScan scalar = detail::ball_scan(false);
  const auto versions = detail::ball_scans();  // the scalar one, then those this processor runs
  REQUIRE(versions.front().second == scalar);
  std::vector<double> in_a(n + detail::kScanPadding), ring_a(in_a), in_b(in_a), ring_b(in_a);
  for (int t = 0; t < 500; ++t) {
    // Runs of every length 0-17 at any start (the last reaching the array's end), radii around the points.
    std::vector<detail::ScanRun> runs;
    for (int r = 0; r < 4; ++r) {
      const std::uint32_t len = std::uint32_t(rng() % 18), begin = std::uint32_t(rng() % (n - len + 1));
      runs.push_back({begin, begin + len});
    }
    if (t % 7 == 0) runs.push_back({std::uint32_t(n - 3), std::uint32_t(n)});
    const detail::ScanQuery q{x[rng() % n], y[rng() % n], 0.5 * u(rng)};
    const auto d2_of = [&](std::uint32_t j) {
      const double dx = x[j] - q.x, dy = y[j] - q.y, dz = z[j] - q.z;
      return dx * dx + dy * dy + dz * dz;
    };
    double outer2 = 2 * (u(rng) + 1), inner2 = t % 5 == 0 ? 0.0 : outer2 * (u(rng) + 1) / 2;
    // Radii exactly at the distances of points the runs hold: a point on either is inside (d2 <= r^2).
    if (t % 3 == 0 && runs[0].end > runs[0].begin && runs[1].end > runs[1].begin)
      inner2 = d2_of(runs[0].begin), outer2 = std::max(inner2, d2_of(runs[1].end - 1));
    const detail::ScanSplit b = scalar(p, runs.data(), runs.size(), q, inner2, outer2, in_b.data(), ring_b.data());
    std::size_t total = 0;  // every point of the runs within the outer radius, once
    for (const detail::ScanRun& r : runs)
      for (std::uint32_t j = r.begin; j < r.end; ++j) total += d2_of(j) <= outer2;
    REQUIRE(b.inner + b.ring == total);
    for (const auto& [name, simd] : versions) {
      INFO("version " << name);
      const detail::ScanSplit a = simd(p, runs.data(), runs.size(), q, inner2, outer2, in_a.data(), ring_a.data());
      REQUIRE(a.inner == b.inner);
      REQUIRE(a.ring == b.ring);
      REQUIRE(std::equal(in_a.begin(), in_a.begin() + std::ptrdiff_t(a.inner), in_b.begin()));
      REQUIRE(std::equal(ring_a.begin(), ring_a.begin() + std::ptrdiff_t(a.ring), ring_b.begin()));
    }
  }
}

TEST_CASE("distance sums do not depend on the order of their terms", "[stages]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.2f, 0.2f);
  std::vector<Vec3> pts;
  for (int i = 0; i < 500; ++i) pts.push_back(Vec3(u(rng), u(rng), 1 + u(rng)));
  const detail::RootSum root_sum(pts, 51);
  std::vector<double> d2;
  for (int i = 0; i < 51; ++i) d2.push_back((pts[std::size_t(i)] - pts[0]).cast<double>().squaredNorm());
  const double forward = root_sum(d2.data(), d2.size());
  double plain = 0;
  for (double x : d2) plain += std::sqrt(x);
  CHECK(forward == Approx(plain).epsilon(1e-12));
  for (int t = 0; t < 20; ++t) {
    std::shuffle(d2.begin(), d2.end(), rng);
    REQUIRE(root_sum(d2.data(), d2.size()) == forward);
    REQUIRE(root_sum(d2.data(), 20, d2.data() + 20, 31) == forward);
  }
  // Off the scale (a non-finite distance): the plain sum, not a wrapped integer.
  d2.push_back(std::numeric_limits<double>::infinity());
  CHECK(std::isinf(root_sum(d2.data(), d2.size())));
}

TEST_CASE("one thread or two: the same result", "[stages]") {
  // milk is one object: its outlier filter is shared between the threads. The convex split runs its
  // clusters on the threads (gpd's mug: on the grid an unorganized cloud is projected onto).
  for (const std::string name :
       {"osd_learn33.pcd", "osd_learn40.pcd", "osd_learn20.pcd", "milk.pcd", "gpd_table_mug.pcd"}) {
    const test::Run one = test::run_file(test::sample(name), {"compute.threads=1", "output.timings=false"});
    const test::Run two = test::run_file(test::sample(name), {"compute.threads=2", "output.timings=false"});
    REQUIRE(one.result.objects.size() == two.result.objects.size());
    for (std::size_t k = 0; k < one.result.objects.size(); ++k) {
      const auto &a = one.result.objects[k], &b = two.result.objects[k];
      CHECK(a.indices == b.indices);
      REQUIRE(a.grasps.size() == b.grasps.size());
      for (std::size_t g = 0; g < a.grasps.size(); ++g) {
        CHECK(a.grasps[g].contacts == b.grasps[g].contacts);
        CHECK(a.grasps[g].score.rank == b.grasps[g].score.rank);
        CHECK(a.grasps[g].arm->grasp.q == b.grasps[g].arm->grasp.q);
      }
    }
    CHECK(one.result.pick_order == two.result.pick_order);
  }
  // The outlier filter on 1 to 4 threads, object by object.
  const test::Run run = test::run_file(test::sample("osd_learn33.pcd"), {"hand.enabled=false"});
  for (const ObjectResult& o : run.result.objects) {
    std::vector<Vec3> object;
    for (std::uint32_t i : o.indices) object.push_back(run.loaded.cloud.points[i]);
    const auto kept = remove_statistical_outliers(object, 50, 1.0, 1);
    for (int threads : {2, 3, 4}) CHECK(remove_statistical_outliers(object, 50, 1.0, threads) == kept);
  }
}

TEST_CASE("largest_combination: the largest ca a[i] + sa b[i], the vectors and the tail alike", "[kernels]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (std::size_t n = 1; n <= 70; ++n) {
    std::vector<float> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) a[i] = u(rng), b[i] = u(rng);
    for (std::size_t peak : {std::size_t(0), n / 2, n - 1}) {  // the largest first, inside, in the tail
      a[peak] = 5.0f;
      const float ca = 0.8f, sa = -0.6f;
      float plain = ca * a[0] + sa * b[0];
      for (std::size_t i = 0; i < n; ++i) plain = std::max(plain, ca * a[i] + sa * b[i]);
      INFO("n " << n << ", the largest at " << peak);
      CHECK(detail::largest_combination(a.data(), b.data(), n, ca, sa) == plain);
      CHECK(plain >= ca * 5.0f - 0.6f);
    }
  }
}

TEST_CASE("radix_sort: the order std::stable_sort gives (key, then input order), all bytes and few", "[kernels]") {
  std::mt19937_64 rng(3);
  for (const std::uint64_t mask : {~std::uint64_t(0), std::uint64_t(0xff00ff), std::uint64_t(3) << 40}) {
    for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(2), std::size_t(300), std::size_t(5000)}) {
      std::vector<std::uint64_t> key(n);
      std::vector<std::uint32_t> value(n);
      for (std::size_t i = 0; i < n; ++i) key[i] = rng() & mask, value[i] = std::uint32_t(i);
      std::vector<std::pair<std::uint64_t, std::uint32_t>> expected(n);
      for (std::size_t i = 0; i < n; ++i) expected[i] = {key[i], value[i]};
      std::stable_sort(expected.begin(), expected.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      detail::radix_sort(key, value);
      INFO("n " << n << ", mask " << mask);
      REQUIRE(key.size() == n);
      bool same = true;
      for (std::size_t i = 0; i < n; ++i) same = same && key[i] == expected[i].first && value[i] == expected[i].second;
      CHECK(same);
    }
  }
}
