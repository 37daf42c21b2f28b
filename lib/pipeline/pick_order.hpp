// The clear-the-table order (paper: nearest object first), and ours around
// it: an object resting on another is picked before the one below it, a
// blocked object after the objects in its way (but the one it rests on), and
// an object whose only grasp
// is a fallback (a grasp the method itself rejected), or that has none, is
// left out with the reason.
#pragma once

#include "geograsp/pipeline.hpp"

namespace geograsp::detail {

/// Sets each object's rests_on, result.pick_order and result.not_picked. An
/// object rests on another when their shadows on the table overlap and its
/// lowest point lies grasp.rests_on_lift_m or more above the other's.
void pick_order(SceneResult& result, const Settings& settings);

}  // namespace geograsp::detail
