// The hand against the observed scene (lib/robot/clearance.cpp): the grid's
// answers against a plain loop, and a hand that meets a neighbour, the table
// or its own object where it should.
#include <catch2/catch.hpp>
#include <climits>
#include <random>
#include <set>

#include "robot/clearance.hpp"
#include "robot/hand_pose.hpp"

using namespace geograsp;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

double segment_distance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// A box of points (its faces every `step` m), owned by `owner`.
void add_box(std::vector<Vec3>& pts, std::vector<int>& owners, const Vector3d& lo, const Vector3d& hi, int owner,
             double step = 0.004) {
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += step)
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += step)
      for (double z = lo.z(); z <= hi.z() + 1e-9; z += step) {
        const bool face = x - lo.x() < step || hi.x() - x < step || y - lo.y() < step || hi.y() - y < step ||
                          z - lo.z() < step || hi.z() - z < step;
        if (face) pts.emplace_back(float(x), float(y), float(z)), owners.push_back(owner);
      }
}

}  // namespace

TEST_CASE("clearance: the grid finds what a plain loop over the points finds", "[clearance]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.15f, 0.15f);
  std::vector<Vec3> pts;
  std::vector<int> owners;
  for (int i = 0; i < 4000; ++i) pts.emplace_back(u(rng), u(rng), 0.8f + u(rng)), owners.push_back(int(rng() % 5) - 2);
  const SceneObstacles scene(pts, owners, std::nullopt);
  // The owners other than self within the grown solid, and whether self lies within the solid grown by its
  // own margin.
  auto expect = [&](int got, int self, bool with_self, auto excess, double grown, double plain) {
    std::set<int> others;
    bool own = false;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double e = excess(pts[i].cast<double>());
      if (owners[i] != self && e <= grown) others.insert(owners[i]);
      own = own || (owners[i] == self && e <= plain);
    }
    // What the first cell holding either gives: one of the others (the cell's lowest), or self.
    if (with_self && own && got == self) return 1;
    if (!others.empty()) {
      CHECK(others.count(got) == 1);
      return 1;
    }
    CHECK(got == (with_self && own ? self : Collision::kNone));
    return 0;
  };
  int hits = 0;
  for (int k = 0; k < 200; ++k) {
    const Vector3d a(u(rng), u(rng), 0.8 + u(rng)), b = a + Vector3d(u(rng), u(rng), u(rng)) * 0.2;
    const double r = 0.002 + 0.01 * (k % 4);
    const int self = k % 3;
    const bool with_self = k % 2 == 0;
    // The object's own points within 0, 1 or 2 mm (self_margin_m) of the solid, the others' within 3 mm.
    const double own = 0.001 * (k % 3 == 0 ? 0 : k % 5 == 0 ? 1 : 2);
    hits += expect(
        scene.capsule({a, b, r}, 0.003, self, with_self, own), self, with_self,
        [&](const Vector3d& p) { return segment_distance(p, a, b); }, r + 0.003, r + own);
    SolidBox box;
    box.T_camera_box = Isometry3d(Eigen::AngleAxisd(0.1 * k, Vector3d(1, 2, 3).normalized()));
    box.T_camera_box.translation() = a;
    box.half_m = Vector3d(0.01, 0.03, 0.02) * (1 + k % 3);
    expect(
        scene.box(box, 0.003, self, with_self, own), self, with_self,
        [&](const Vector3d& p) { return ((box.T_camera_box.inverse() * p).cwiseAbs() - box.half_m).maxCoeff(); }, 0.003,
        own);
  }
  CHECK(hits > 20);   // the cases include hits
  CHECK(hits < 180);  // and misses
}

TEST_CASE("clearance: a hand meets a neighbour, the table and its own object where they are", "[clearance]") {
  // A 6 cm box standing on a table (camera frame, table normal towards the camera -y), grasped across x
  // half way up.
  const Plane table{Vec3(0, -1, 0), 0.05f};  // the table at y = 0.05, points above it have y < 0.05
  std::vector<Vec3> pts;
  std::vector<int> owners;
  add_box(pts, owners, {-0.03, -0.07, 0.77}, {0.03, 0.05, 0.83}, 0);
  const std::array<Vec3, 2> contacts = {Vec3(-0.03f, -0.01f, 0.8f), Vec3(0.03f, -0.01f, 0.8f)};
  const Settings s;
  const HandPose h = hand_pose(contacts, Vec3(0, -1, 0), table.normal, s.hand, s.grasp.max_amplitude_m);
  const Approach approach{s.hand.pregrasp_distance_m, 0.01, h.opening_m, h.closing_opening_m, 0.004};
  {
    const SceneObstacles scene(pts, owners, table);
    CHECK_FALSE(first_collision(scene, h.T_camera_palm, approach, s.hand, 0));
    // Not with fingers that open no wider than the box: they start inside it.
    Approach tight = approach;
    tight.preshape_opening_m = tight.closing_opening_m - 0.02;
    const Collision c = first_collision(scene, h.T_camera_palm, tight, s.hand, 0);
    CHECK(c.with == 0);
    // The least pre-shape opening whose fingers clear the box (bisection, 0.1 mm): with
    // grasp.clearance_self_margin_m 2 mm they must open wider (by a little more than 2 mm: the links
    // nearest the box are not square to the opening).
    auto least_opening = [&](double self_margin_m) {
      Approach a = approach;
      a.self_margin_m = self_margin_m;
      double lo = approach.closing_opening_m - 0.02, hi = approach.closing_opening_m + 0.05;
      while (hi - lo > 1e-4) {
        a.preshape_opening_m = 0.5 * (lo + hi);
        (first_collision(scene, h.T_camera_palm, a, s.hand, 0) ? lo : hi) = a.preshape_opening_m;
      }
      return hi;
    };
    const double plain = least_opening(0), kept_off = least_opening(0.002);
    CHECK(plain > approach.closing_opening_m);  // the tips start outside the box
    CHECK(kept_off - plain > 0.001);            // 2.7 mm when this was written
    CHECK(kept_off - plain < 0.01);
  }
  // A neighbour 5 mm beside the box on the thumb's side: the thumb's tip has no room.
  std::vector<Vec3> with_neighbour = pts;
  std::vector<int> neighbour_owners = owners;
  add_box(with_neighbour, neighbour_owners, {-0.09, -0.07, 0.77}, {-0.035, 0.05, 0.83}, 1);
  {
    const SceneObstacles scene(with_neighbour, neighbour_owners, table);
    const Collision c = first_collision(scene, h.T_camera_palm, approach, s.hand, 0);
    REQUIRE(c);
    CHECK(c.with == 1);
    // The same neighbour 10 cm away is no obstacle.
    std::vector<Vec3> far = with_neighbour;
    for (std::size_t i = 0; i < far.size(); ++i)
      if (neighbour_owners[i] == 1) far[i].x() -= 0.1f;
    CHECK_FALSE(first_collision(SceneObstacles(far, neighbour_owners, table), h.T_camera_palm, approach, s.hand, 0));
  }
  // A table 2 cm below the contacts: the fingertips (12 mm) fit above it, the palm's edge does not.
  {
    const Plane high{Vec3(0, -1, 0), 0.01f};  // at y = 0.01
    const Collision c = first_collision(SceneObstacles(pts, owners, high), h.T_camera_palm, approach, s.hand, 0);
    REQUIRE(c);
    CHECK(c.with == Collision::kTable);
  }
}

TEST_CASE("support columns: what a seen top hides stands down to the table, on its footprint's rim", "[clearance]") {
  // Only the top face of a 6 x 6 cm box 12 cm tall is seen (a neighbour in front hides its sides).
  const Plane table{Vec3(0, -1, 0), 0.05f};  // the table at y = 0.05; 12 cm above it: y = -0.07
  std::vector<Vec3> pts;
  std::vector<int> owners;
  add_box(pts, owners, {-0.03, -0.07, 0.77}, {0.03, -0.07, 0.83}, 2, 0.002);  // 2 mm apart, as a sensor at 1 m
  pts.emplace_back(0.0f, -0.2f, 0.8f), owners.push_back(Collision::kUnsegmented);  // stands no column
  const std::size_t seen = pts.size();
  std::vector<Vec3> columns = pts;
  std::vector<int> column_owners = owners;
  const std::size_t added = add_support_columns(columns, column_owners, table);
  REQUIRE(added == columns.size() - seen);
  CHECK(added > 0);
  float lowest = 1;
  for (std::size_t i = seen; i < columns.size(); ++i) {
    CHECK(column_owners[i] == 2);
    const float h = table.signed_distance(columns[i]);
    CHECK(h > 0.0f);
    CHECK(h < 0.12f);
    lowest = std::min(lowest, h);
    // On the rim: within a cell (and its diagonal) of the footprint's edge.
    const float inside = std::min(0.03f - std::abs(columns[i].x()), 0.03f - std::abs(columns[i].z() - 0.8f));
    CHECK(inside < 0.0075f);
    CHECK(inside > -0.0075f);
  }
  CHECK(lowest <= 0.0101f);
  // A fingertip beside the box half way down: clear of the seen top alone, not of its columns.
  const Capsule tip{Vector3d(0.04, -0.01, 0.8), Vector3d(0.04, -0.01, 0.8), 0.012};
  CHECK(SceneObstacles(pts, owners, table).capsule(tip, 0.004, 0, false) == Collision::kNone);
  CHECK(SceneObstacles(columns, column_owners, table).capsule(tip, 0.004, 0, false) == 2);
  // The same run gives the same columns.
  std::vector<Vec3> again = pts;
  std::vector<int> again_owners = owners;
  add_support_columns(again, again_owners, table);
  CHECK(again == columns);
  // Points 10^5 m away (a hostile cloud) stand none, and allocate nothing for their footprint.
  std::vector<Vec3> far = {Vec3(1e5f, -0.1f, 0.8f), Vec3(-1e5f, -0.1f, 0.8f)};
  std::vector<int> far_owners = {0, 0};
  CHECK(add_support_columns(far, far_owners, table) == 0);
}

TEST_CASE("clearance: the tips on the contact line answer for every roll of the hand about it", "[clearance]") {
  // The Allegro's thumb tip at the pre-shape lies on the contact line, so turning the hand about that line
  // leaves it in place; the index and middle tips turn with the hand.
  const Plane table{Vec3(0, -1, 0), 0.05f};
  std::vector<Vec3> pts;
  std::vector<int> owners;
  add_box(pts, owners, {-0.03, -0.07, 0.77}, {0.03, 0.05, 0.83}, 0);
  const std::array<Vec3, 2> contacts = {Vec3(-0.03f, -0.01f, 0.8f), Vec3(0.03f, -0.01f, 0.8f)};
  const Settings s;
  auto at_roll = [&](int r) {
    const double roll = (r % 2 == 1 ? 1.0 : -1.0) * double((r + 1) / 2) * M_PI / 4;
    return hand_pose(contacts, Vec3(0, -1, 0), table.normal, s.hand, s.grasp.max_amplitude_m, roll);
  };
  const HandPose h0 = at_roll(0);
  const Approach approach{s.hand.pregrasp_distance_m, 0.01, h0.opening_m, h0.closing_opening_m, 0.004, 0.002};
  Vector3d thumb = Vector3d::Zero(), index = Vector3d::Zero();
  for (const FingerSolid& f : hand_solid(h0.T_camera_palm, h0.opening_m, s.hand).fingers) {
    if (std::string(f.name) == "thumb") thumb = f.tip;
    if (std::string(f.name) == "index") index = f.tip;
  }
  REQUIRE(thumb != Vector3d::Zero());
  REQUIRE(index != Vector3d::Zero());
  for (int r = 1; r < 8; ++r)
    for (const FingerSolid& f : hand_solid(at_roll(r).T_camera_palm, h0.opening_m, s.hand).fingers)
      if (std::string(f.name) == "thumb") CHECK((f.tip - thumb).norm() < 1e-6);
  // A neighbour's point where the thumb's tip is: every roll meets it, and so does the one test.
  std::vector<Vec3> at_thumb = pts;
  std::vector<int> at_thumb_owners = owners;
  at_thumb.push_back(thumb.cast<float>()), at_thumb_owners.push_back(1);
  const SceneObstacles thumb_scene(at_thumb, at_thumb_owners, table);
  CHECK(on_line_tips_collision(thumb_scene, h0.T_camera_palm, approach, s.hand, contacts, 0).with == 1);
  for (int r = 0; r < 8; ++r) CHECK(first_collision(thumb_scene, at_roll(r).T_camera_palm, approach, s.hand, 0));
  // One where the index tip is (off the line) is not the thumb's: the test passes, and the roll that put
  // the index there meets it.
  std::vector<Vec3> at_index = pts;
  std::vector<int> at_index_owners = owners;
  at_index.push_back(index.cast<float>()), at_index_owners.push_back(1);
  const SceneObstacles index_scene(at_index, at_index_owners, table);
  CHECK_FALSE(on_line_tips_collision(index_scene, h0.T_camera_palm, approach, s.hand, contacts, 0));
  CHECK(first_collision(index_scene, h0.T_camera_palm, approach, s.hand, 0).with == 1);
  // The box alone: neither meets anything.
  const SceneObstacles alone(pts, owners, table);
  CHECK_FALSE(on_line_tips_collision(alone, h0.T_camera_palm, approach, s.hand, contacts, 0));
  CHECK_FALSE(first_collision(alone, h0.T_camera_palm, approach, s.hand, 0));
}
