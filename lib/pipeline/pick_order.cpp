#include "pipeline/pick_order.hpp"

#include <algorithm>
#include <limits>

#include "core/footprints.hpp"

namespace geograsp::detail {

void pick_order(SceneResult& out, const Settings& s) {
  const std::size_t n = out.objects.size();
  // What rests on what: overlapping shadows, one lifted above the other's bottom.
  if (out.table.found && n > 1) {
    std::vector<std::vector<Eigen::Vector2f>> shadow(n);  // made when a pair needs it
    std::vector<double> lowest(n, std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < n; ++k)
      for (std::uint32_t i : out.objects[k].indices)
        lowest[k] = std::min(lowest[k], double(out.table.plane.signed_distance(out.points_camera[i])));
    auto shadow_of = [&](std::size_t k) -> const std::vector<Eigen::Vector2f>& {
      if (shadow[k].empty()) shadow[k] = table_shadow(out.points_camera, out.objects[k].indices, out.table.plane);
      return shadow[k];
    };
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b)
        if (a != b && lowest[a] >= lowest[b] + s.grasp.rests_on_lift_m && shadows_overlap(shadow_of(a), shadow_of(b)))
          out.objects[a].rests_on.push_back(int(b));
  }

  // Who may be picked: a real grasp, or blocked (picked again once what is in its way is gone).
  std::vector<int> candidates;
  for (const ObjectResult& o : out.objects) {
    const bool real = !o.grasps.empty() && !o.grasps.front().fallback;
    if (real || o.status == ObjectStatus::blocked)
      candidates.push_back(o.id);
    else
      out.not_picked.emplace_back(
          o.id, o.grasps.empty() ? std::string(to_string(o.status)) + ": no grasp"
                                 : std::string(to_string(o.status)) +
                                       ": its only grasp is a fallback, the initial points the method rejected");
  }
  // Nearest first, then each object after those it must wait for: the ones
  // resting on it, and the ones in its way. A cycle is broken nearest first.
  std::stable_sort(candidates.begin(), candidates.end(), [&](int a, int b) {
    return out.objects[std::size_t(a)].distance_to_camera_m < out.objects[std::size_t(b)].distance_to_camera_m;
  });
  auto waits_for = [&](int k) {
    std::vector<int> first;
    for (int c : candidates) {
      const ObjectResult& other = out.objects[std::size_t(c)];
      if (std::count(other.rests_on.begin(), other.rests_on.end(), k)) first.push_back(c);
    }
    // What it rests on is in its hand's way too, but stays until it is gone.
    const ObjectResult& o = out.objects[std::size_t(k)];
    for (int c : o.blocked_by)
      if (std::count(candidates.begin(), candidates.end(), c) && !std::count(o.rests_on.begin(), o.rests_on.end(), c))
        first.push_back(c);
    return first;
  };
  std::vector<bool> placed(n, false);
  while (out.pick_order.size() < candidates.size()) {
    int next = -1;
    for (int c : candidates) {
      if (placed[std::size_t(c)]) continue;
      bool free = true;
      for (int w : waits_for(c)) free = free && placed[std::size_t(w)];
      if (free) {
        next = c;
        break;
      }
    }
    // A cycle: the nearest that is left with a grasp (a blocked object's place is provisional), else the nearest.
    for (int pass = 0; pass < 2 && next < 0; ++pass)
      for (int c : candidates)
        if (!placed[std::size_t(c)] && (pass == 1 || out.objects[std::size_t(c)].status != ObjectStatus::blocked)) {
          next = c;
          break;
        }
    placed[std::size_t(next)] = true;
    out.pick_order.push_back(next);
  }
}

}  // namespace geograsp::detail
