#include "pipeline/hand_targets.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <set>
#include <sstream>

#include "kernels/parallel.hpp"
#include "robot/arm.hpp"
#include "robot/clearance.hpp"
#include "robot/hand_pose.hpp"

namespace geograsp::detail {
namespace {

// The scene the hands must clear: every point above the table with its object
// (or none), and each object's mirrored hidden side. An organized cloud's every
// other row and column (3 mm apart at 1 m; the 4 mm margin covers the others),
// and so every fourth mirrored point: the tests scan a quarter of the points.
SceneObstacles obstacles(const SceneResult& out, const std::vector<std::uint32_t>& above, std::uint32_t width,
                         bool columns) {
  std::vector<Vec3> points;
  std::vector<int> owners;
  for (std::uint32_t i : above) {
    if (width > 0 && ((i % width) % 2 != 0 || (i / width) % 2 != 0)) continue;
    points.push_back(out.points_camera[i]);
    owners.push_back(out.labels[i] >= 2 ? int(out.labels[i] - 2) : Collision::kUnsegmented);
  }
  for (const ObjectResult& o : out.objects)
    for (std::size_t k = 0; k < o.hidden_points.size(); k += width > 0 ? 4 : 1)
      points.push_back(o.hidden_points[k]), owners.push_back(o.id);
  if (columns && out.table.found) add_support_columns(points, owners, out.table.plane);  // grasp.clearance_columns
  return SceneObstacles(points, owners, out.table.found ? std::optional<Plane>(out.table.plane) : std::nullopt);
}

struct Option {
  Grasp grasp;
  bool reachable = true;
};

bool reaches(const ArmPlan& p) {
  return p.pregrasp.reachable && p.grasp.reachable && p.lift.reachable;
}

std::string list_of(const std::vector<std::string>& what) {
  std::string out;
  for (std::size_t k = 0; k < what.size(); ++k) out += (k == 0 ? "" : k + 1 == what.size() ? " or " : ", ") + what[k];
  return out;
}

std::vector<std::string> objects_named(const std::set<int>& ids) {
  std::vector<std::string> out;
  for (int k : ids) out.push_back("object " + std::to_string(k));
  return out;
}

// Why no grasp was kept: what the hands met, and which neighbours the contact lines ran on behind.
// `squeezed`: the hand's widest opening, when every hand tested needed a wider pre-shape (squeezed to it).
std::string blocked_message(const ObjectResult& o, std::size_t tried, bool itself, const std::set<int>& met,
                            const std::set<int>& behind, std::size_t hidden, std::optional<double> squeezed) {
  std::ostringstream m;
  std::vector<std::string> what = objects_named(met);
  if (o.blocked_by_table) what.push_back("the table");
  if (itself && squeezed) {
    std::ostringstream widest;
    widest << std::fixed << std::setprecision(3) << *squeezed;
    what.push_back("the object itself (its fingers at the pre-shape, which the hand's widest opening, " + widest.str() +
                   " m, leaves less than hand.preshape_clearance_m beyond its contacts)");
  } else if (itself) {
    what.push_back("the object itself (its fingers at the pre-shape)");
  }
  if (what.empty()) what.push_back("points above the table in no object");
  if (hidden == 0) {
    m << "the hand of each of its " << tried << " grasps meets " << list_of(what);
    return m.str();
  }
  const std::string runs_on = " a contact line that runs on behind " + list_of(objects_named(behind)) +
                              " (the object may go on there)";
  if (hidden == tried) {
    m << "each of its " << tried << " grasps has" << runs_on;
    return m.str();
  }
  m << "of its " << tried << " grasps, " << hidden << (hidden == 1 ? " has" : " have") << runs_on;
  m << ", and the hand of " << (tried - hidden == 1 ? "the other one" : "each of the other " + std::to_string(tried - hidden))
    << " meets " << list_of(what);
  return m.str();
}

}  // namespace

ViewOwners objects_by_view(const SceneResult& r, float cell_rad) {
  std::vector<Vec3> points;
  std::vector<int> owners;
  for (std::size_t i = 0; i < r.labels.size() && i < r.points_camera.size(); ++i)
    if (r.labels[i] >= 2) points.push_back(r.points_camera[i]), owners.push_back(int(r.labels[i] - 2));
  return ViewOwners(points, owners, cell_rad);
}

void hand_and_arm_targets(SceneResult& out, const Settings& s, const std::vector<std::uint32_t>& above,
                          std::uint32_t width) {
  const std::size_t top_k = std::size_t(s.grasp.top_k);
  if (!s.hand.enabled) {
    for (ObjectResult& o : out.objects)
      if (o.grasps.size() > top_k) o.grasps.resize(top_k);
    return;
  }
  const bool clearance = s.grasp.clearance;
  const SceneObstacles scene = clearance ? obstacles(out, above, width, s.grasp.clearance_columns) : SceneObstacles({}, {}, std::nullopt);
  const ArmModel arm = ArmModel::from(s.arm);
  const Eigen::Isometry3d T_base_camera = to_isometry(s.arm.T_base_camera);
  const Eigen::Isometry3d T_palm_flange = to_isometry(s.hand.T_flange_palm).inverse();
  const IkOptions ik{s.arm.rest_rad, s.arm.psi_step_rad, s.arm.margin_weight};
  const bool thumb_choice = s.grasp.method == "completed" && out.table.found;

  // One grasp as a hand at one roll about the contact line (0, 45, -45, 90 ...
  // degrees; grasp.clearance tries all 8, the paper's hand pose first): the
  // thumb on either contact (ours, completed: the higher palm first).
  const int rolls = clearance ? 8 : 1;
  auto options_at = [&](const Grasp& g, const Vec3& axis, int r) {
    std::vector<Option> options;
    const double roll = (r % 2 == 1 ? 1.0 : -1.0) * double((r + 1) / 2) * M_PI / 4;
    Option first{g, true};
    first.grasp.hand = hand_pose(g.contacts, axis, out.table_normal, s.hand, s.grasp.max_amplitude_m, roll);
    options.push_back(first);
    if (!thumb_choice) return options;
    Option swapped{g, true};
    std::swap(swapped.grasp.contacts[0], swapped.grasp.contacts[1]);
    std::swap(swapped.grasp.normals[0], swapped.grasp.normals[1]);
    std::swap(swapped.grasp.curvatures[0], swapped.grasp.curvatures[1]);
    swapped.grasp.hand = hand_pose(swapped.grasp.contacts, axis, out.table_normal, s.hand, s.grasp.max_amplitude_m, roll);
    const bool higher = palm_height_m(*swapped.grasp.hand, out.table.plane, s.hand) >
                        palm_height_m(*first.grasp.hand, out.table.plane, s.hand) + 1e-6;
    options.insert(higher ? options.begin() : options.end(), swapped);
    return options;
  };
  auto plan = [&](Option& o) {
    if (!s.arm.enabled) return;
    const HandPose& h = *o.grasp.hand;
    o.grasp.arm = plan_arm(arm,
                           {T_base_camera * h.T_camera_pregrasp * T_palm_flange, T_base_camera * h.T_camera_palm * T_palm_flange,
                            T_base_camera * h.T_camera_lift * T_palm_flange},
                           ik);
    o.reachable = reaches(*o.grasp.arm);
  };

  // Ours (grasp.occlusion_reach_m): the objects' seen points by view direction, for the lines that run on
  // behind a neighbour.
  std::optional<ViewOwners> owners;
  if (clearance && s.grasp.occlusion_reach_m > 0) owners = objects_by_view(out, float(s.grasp.view_cell_rad));
  const ViewOwners* view = owners ? &*owners : nullptr;
  parallel_for(out.objects.size(), int(s.compute.threads), [&](std::size_t k) {
    ObjectResult& o = out.objects[k];
    std::vector<Grasp> kept;
    std::set<int> in_way, behind;  // what the hands met; what the contact lines ran on behind
    std::size_t hidden = 0;
    std::size_t tried = 0;
    bool itself = false;  // the fingers at the pre-shape met the object's own points
    bool roomy = false;   // some hand tested opened hand.preshape_clearance_m beyond its contacts
    std::optional<double> widest;  // the opening of the squeezed ones
    auto approach_of = [&](const HandPose& h) {  // how hand h comes in and closes (clearance.hpp)
      return Approach{s.hand.pregrasp_distance_m, s.grasp.clearance_step_m,   h.opening_m,
                      h.closing_opening_m,        s.grasp.clearance_margin_m, s.grasp.clearance_self_margin_m};
    };
    auto note = [&](const Collision& c) {  // what a hand met: the table, the object itself, or a neighbour
      if (c.with == Collision::kTable)
        o.blocked_by_table = true;
      else if (c.with == o.id)
        itself = true;
      else if (c.with >= 0)
        in_way.insert(c.with);
    };
    for (const Grasp& g : o.grasps) {
      if (kept.size() >= top_k) break;
      ++tried;
      if (view) {  // grasp.occlusion_reach_m: the object may go on behind a neighbour
        const int occluder = hidden_behind(*view, g.contacts, o.id, s.grasp.occlusion_reach_m, s.grasp.clearance_step_m,
                                           s.grasp.mirror_tolerance_m);
        if (occluder >= 0) {
          behind.insert(occluder), ++hidden, ++o.grasps_rejected;
          continue;
        }
      }
      if (!clearance) {  // the paper's: the first side, planned as it is
        Option option = options_at(g, o.axis.axis, 0).front();
        plan(option);
        kept.push_back(std::move(option.grasp));
        continue;
      }
      // The first side whose hand clears the scene and that the arm reaches; else the first that clears.
      // A side (the thumb on contact 0 or 1) whose tips on the contact line meet something fails at every
      // roll: it is tested once, and its rolls are skipped.
      auto side = [&](const Option& x) { return x.grasp.contacts[0] == g.contacts[0] ? 0 : 1; };  // the thumb's
      bool dead[2] = {false, false};
      std::vector<Option> unrolled = options_at(g, o.axis.axis, 0);
      for (const Option& option : unrolled) {
        const HandPose& h = *option.grasp.hand;
        if (h.opening_m + 1e-9 < wanted_preshape_opening_m(h.closing_opening_m, s.hand))
          widest = std::max(widest.value_or(0.0), h.opening_m);
        else
          roomy = true;
        const Collision c =
            on_line_tips_collision(scene, h.T_camera_palm, approach_of(h), s.hand, option.grasp.contacts, o.id);
        if (c) note(c), dead[side(option)] = true;
      }
      std::optional<Option> chosen;
      std::vector<Option> rolled;
      for (int r = 0; r < rolls && !(chosen && chosen->reachable) && !(dead[0] && dead[1]); ++r)
        for (Option& option : r == 0 ? unrolled : (rolled = options_at(g, o.axis.axis, r))) {
          if (dead[side(option)]) continue;
          const HandPose& h = *option.grasp.hand;
          const Collision c = first_collision(scene, h.T_camera_palm, approach_of(h), s.hand, o.id);
          if (c) {
            note(c);
            continue;
          }
          plan(option);
          if (!chosen || (option.reachable && !chosen->reachable)) chosen = option;
          if (chosen->reachable) break;
        }
      if (chosen) kept.push_back(std::move(chosen->grasp));
      else ++o.grasps_rejected;
    }
    if (clearance && kept.empty() && !o.grasps.empty()) {
      std::set<int> waits = in_way;
      waits.insert(behind.begin(), behind.end());
      o.blocked_by.assign(waits.begin(), waits.end());
      o.status = ObjectStatus::blocked;
      o.message = blocked_message(o, tried, itself, in_way, behind, hidden, roomy ? std::nullopt : widest);
    }
    o.grasps = std::move(kept);
  });
}

}  // namespace geograsp::detail
