// Grasps in clutter (issue 34) on shipped data: the bundled clutter set
// (data/samples/clutter), a stack of OSD boxes, a flat thing.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdio>

#include "eval/truth.hpp"
#include "pipeline/hand_targets.hpp"
#include "helpers.hpp"

using namespace geograsp;

namespace {

std::string clutter(int k) {
  char name[64];
  std::snprintf(name, sizeof name, "data/samples/clutter/clutter_%03d.pcd", k);
  return test::source_path(name);
}

std::ptrdiff_t position(const std::vector<int>& order, int id) {
  const auto it = std::find(order.begin(), order.end(), id);
  return it == order.end() ? -1 : it - order.begin();
}

}  // namespace

TEST_CASE("clutter: blocked objects and the pick order's rules on the bundled clutter set", "[clutter][pick]") {
  int blocked = 0, waits = 0;
  for (int k = 0; k < 12; ++k) {
    const test::Run r = test::run_file(clutter(k));
    const SceneResult& out = r.result;
    INFO(clutter(k));
    for (const ObjectResult& o : out.objects) {
      INFO("object " << o.id << " " << to_string(o.status) << ": " << o.message);
      if (o.status == ObjectStatus::blocked) {
        ++blocked;
        CHECK(o.grasps.empty());
        CHECK((!o.blocked_by.empty() || o.blocked_by_table || o.message.find("itself") != std::string::npos));
        CHECK(std::find(o.blocked_by.begin(), o.blocked_by.end(), o.id) == o.blocked_by.end());
        CHECK(o.grasps_rejected > 0);
      } else {
        CHECK(o.blocked_by.empty());
      }
      const std::ptrdiff_t at = position(out.pick_order, o.id);
      const bool real = !o.grasps.empty() && !o.grasps.front().fallback;
      // In the order: a real grasp, or blocked; every other object is left out, with its reason.
      CHECK((at >= 0) == (real || o.status == ObjectStatus::blocked));
      const bool listed = std::any_of(out.not_picked.begin(), out.not_picked.end(),
                                      [&](const auto& p) { return p.first == o.id; });
      CHECK(listed == (at < 0));
      // A blocked object after what is in its way (unless that is blocked too: a cycle, broken nearest
      // first); one that rests on another before it.
      for (int b : o.blocked_by)
        if (position(out.pick_order, b) >= 0 && out.objects[std::size_t(b)].status != ObjectStatus::blocked &&
            std::find(o.rests_on.begin(), o.rests_on.end(), b) == o.rests_on.end()) {
          CHECK(position(out.pick_order, b) < at);
          ++waits;
        }
      for (int b : o.rests_on)
        if (at >= 0 && position(out.pick_order, b) >= 0 && o.status != ObjectStatus::blocked)
          CHECK(at < position(out.pick_order, b));
    }
    CHECK(out.pick_order.size() + out.not_picked.size() == out.objects.size());
  }
  CHECK(blocked > 0);  // the set shows it
  CHECK(waits > 0);
}

TEST_CASE("clutter: grasps whose hand clears the observed scene clear the true one more often", "[clutter][truth]") {
  // The same scenes with grasp.clearance off (each object's best grasp, the paper's hand pose) and on.
  int collided[2] = {0, 0}, given[2] = {0, 0}, succeeded[2] = {0, 0};
  for (int k = 0; k < 12; ++k)
    for (int on = 0; on < 2; ++on) {
      const test::Run r = test::run_file(clutter(k), {on ? "grasp.clearance=true" : "grasp.clearance=false"});
      const std::string truth = truth_path_for(clutter(k));
      const nlohmann::json t = score_against_truth(truth, r.loaded.cloud, r.result, r.settings);
      for (const auto& o : t["objects"]) {
        given[on] += o["grasp_given"].get<bool>();
        collided[on] += !o["collision"].is_null();
        succeeded[on] += o["success"].get<bool>();
        // Success counts collisions; without them it can only be as high or higher.
        if (o["success"].get<bool>()) CHECK(o["success_without_collisions"].get<bool>());
      }
    }
  INFO("collided " << collided[0] << " -> " << collided[1] << ", given " << given[0] << " -> " << given[1]
                   << ", succeeded " << succeeded[0] << " -> " << succeeded[1]);
  CHECK(collided[1] * 2 < collided[0]);  // at least halved
  CHECK(succeeded[1] > succeeded[0]);
  CHECK(given[1] < given[0]);  // some objects are blocked instead
}

TEST_CASE("too_flat: a thing lower than twice the tip radius gets no grasp, and says how high it is", "[clutter]") {
  // The toothpaste on its back is 25 mm high: the Allegro's 12 mm tips close on it (24 mm), 20 mm tips do not.
  const std::string path = test::source_path("data/samples/objects/toothpaste_on_back.pcd");
  const test::Run allegro = test::run_file(path);
  REQUIRE(allegro.result.objects.size() == 1);
  CHECK(allegro.result.objects[0].status != ObjectStatus::too_flat);
  const test::Run big = test::run_file(path, {"hand.tip_radius_m=0.02"});
  REQUIRE(big.result.objects.size() == 1);
  const ObjectResult& o = big.result.objects[0];
  CHECK(o.status == ObjectStatus::too_flat);
  CHECK(o.height_m > 0.02);
  CHECK(o.height_m < 0.04);
  CHECK(o.grasps.empty());
  CHECK_THAT(o.message, Catch::Contains("above the table"));
  CHECK(big.result.pick_order.empty());
  REQUIRE(big.result.not_picked.size() == 1);
  CHECK_THAT(big.result.not_picked[0].second, Catch::Contains("too_flat"));
  // Without the clearance choice (the paper's), nothing is too flat.
  const test::Run paper = test::run_file(path, {"hand.tip_radius_m=0.02", "grasp.clearance=false"});
  CHECK(paper.result.objects[0].status != ObjectStatus::too_flat);
}

TEST_CASE("pick order: a box resting on another is picked before it", "[clutter][pick]") {
  // OSD learn20: stacked boxes.
  const test::Run r = test::run_file(test::sample("osd_learn20.pcd"));
  int resting = 0;
  for (const ObjectResult& o : r.result.objects)
    for (int below : o.rests_on) {
      ++resting;
      const std::ptrdiff_t a = position(r.result.pick_order, o.id), b = position(r.result.pick_order, below);
      INFO("object " << o.id << " rests on " << below);
      if (a >= 0 && b >= 0) CHECK(a < b);
      // Its lowest point is above the other's.
      CHECK(r.result.objects[std::size_t(below)].height_m > 0);
    }
  CHECK(resting > 0);
}

TEST_CASE("level lines: objects no hand across the axis clears get one from a level slice", "[clutter][truth]") {
  // The same scenes with grasp.level_lines off and on: the objects blocked without it and given a grasp
  // with it are held along a level line (parallel to the table), and more objects succeed against the truth.
  int unblocked = 0, succeeded[2] = {0, 0};
  for (int k = 0; k < 12; ++k) {
    test::Run runs[2] = {test::run_file(clutter(k), {"grasp.level_lines=false"}), test::run_file(clutter(k))};
    const std::string truth = truth_path_for(clutter(k));
    for (int on = 0; on < 2; ++on) {
      const nlohmann::json t = score_against_truth(truth, runs[on].loaded.cloud, runs[on].result, runs[on].settings);
      for (const auto& o : t["objects"]) succeeded[on] += o["success"].get<bool>();
    }
    const SceneResult &off = runs[0].result, &with = runs[1].result;
    REQUIRE(off.objects.size() == with.objects.size());
    for (std::size_t i = 0; i < off.objects.size(); ++i) {
      INFO(clutter(k) << " object " << i);
      if (off.objects[i].status != ObjectStatus::blocked) {
        // An object some hand across its axis already cleared keeps that grasp.
        CHECK(with.objects[i].status == off.objects[i].status);
        if (!off.objects[i].grasps.empty() && !with.objects[i].grasps.empty())
          CHECK(with.objects[i].grasps[0].contacts[0].isApprox(off.objects[i].grasps[0].contacts[0]));
        continue;
      }
      if (with.objects[i].grasps.empty()) continue;
      ++unblocked;
      const Grasp& g = with.objects[i].grasps[0];
      const Vec3 line = (g.contacts[1] - g.contacts[0]).normalized();
      CHECK(std::abs(line.dot(with.table.plane.normal)) < 0.2);
    }
  }
  INFO("unblocked " << unblocked << ", succeeded " << succeeded[0] << " -> " << succeeded[1]);
  CHECK(unblocked > 0);
  CHECK(succeeded[1] > succeeded[0]);
}

TEST_CASE("support columns: with each object standing down to the table, fewer grasps given collide", "[clutter][truth]") {
  // grasp.clearance_columns off and on: of the grasps given, fewer meet the true scene, more succeed.
  int given[2] = {0, 0}, collided[2] = {0, 0}, succeeded[2] = {0, 0};
  for (int k = 0; k < 12; ++k)
    for (int on = 0; on < 2; ++on) {
      const test::Run r = test::run_file(clutter(k), {on ? "grasp.clearance_columns=true" : "grasp.clearance_columns=false"});
      const nlohmann::json t = score_against_truth(truth_path_for(clutter(k)), r.loaded.cloud, r.result, r.settings);
      for (const auto& o : t["objects"]) {
        if (!o["grasp_given"].get<bool>()) continue;
        ++given[on];
        collided[on] += !o["collision"].is_null();
        succeeded[on] += o["success"].get<bool>();
      }
    }
  INFO("given " << given[0] << " -> " << given[1] << ", collided " << collided[0] << " -> " << collided[1]
                << ", succeeded " << succeeded[0] << " -> " << succeeded[1]);
  CHECK(collided[1] < collided[0]);
  CHECK(double(succeeded[1]) / given[1] > double(succeeded[0]) / given[0]);
}

TEST_CASE("occlusion: no grasp whose contact line runs on behind a neighbour, and more of those given succeed",
          "[clutter][truth]") {
  // grasp.occlusion_reach_m off and on (the default, 3 cm) on the first 12 clutter scenes.
  int given[2] = {0, 0}, succeeded[2] = {0, 0};
  for (int k = 0; k < 12; ++k) {
    const test::Run runs[2] = {test::run_file(clutter(k), {"grasp.occlusion_reach_m=0"}), test::run_file(clutter(k))};
    for (int on = 0; on < 2; ++on) {
      const nlohmann::json t = score_against_truth(truth_path_for(clutter(k)), runs[on].loaded.cloud, runs[on].result,
                                                   runs[on].settings);
      for (const auto& o : t["objects"]) {
        given[on] += o["grasp_given"].get<bool>();
        succeeded[on] += o["success"].get<bool>();
      }
    }
    const SceneResult& r = runs[1].result;
    const ViewOwners view = detail::objects_by_view(r, float(runs[1].settings.grasp.view_cell_rad));
    for (const ObjectResult& o : r.objects) {
      for (const Grasp& g : o.grasps) {
        INFO(clutter(k) << " object " << o.id);
        CHECK(hidden_behind(view, g.contacts, o.id, 0.03, 0.01, 0.01) == -1);
      }
    }
  }
  INFO("given " << given[0] << " -> " << given[1] << ", succeeded " << succeeded[0] << " -> " << succeeded[1]);
  CHECK(given[1] < given[0]);  // some objects wait for the neighbour that hides them
  CHECK(succeeded[1] > succeeded[0]);
  CHECK(double(succeeded[1]) / given[1] > double(succeeded[0]) / given[0]);
}

TEST_CASE("blocked: a wide box the hand can only just open around says so", "[clutter]") {
  // osd_learn33's object 1 is 17.5 cm across where it is grasped: the Allegro's widest pre-shape, 0.202 m,
  // starts its fingers 1.5 mm beyond the touch, inside grasp.clearance_self_margin_m. Its message names the
  // squeeze; without the margin it has a grasp.
  const test::Run r = test::run_file(test::sample("osd_learn33.pcd"));
  REQUIRE(r.result.objects.size() == 8);
  const ObjectResult& box = r.result.objects[1];
  INFO(box.message);
  CHECK(box.status == ObjectStatus::blocked);
  CHECK(box.message.find("the object itself") != std::string::npos);
  CHECK(box.message.find("widest opening, 0.202 m") != std::string::npos);
  // The bowl (object 0) is blocked too, but some of its hands open fully: no squeeze in its message.
  CHECK(r.result.objects[0].status == ObjectStatus::blocked);
  CHECK(r.result.objects[0].message.find("widest opening") == std::string::npos);
  const test::Run plain = test::run_file(test::sample("osd_learn33.pcd"), {"grasp.clearance_self_margin_m=0"});
  CHECK(plain.result.objects[1].status == ObjectStatus::ok);
}
