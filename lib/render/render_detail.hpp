// What the picture and the annotated PLY share (render.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include "render/render.hpp"

namespace geograsp::detail {

/// Each point's colour, 0xRRGGBB: table grey, object k colours::object(k), other
/// points inside the crop box light grey; -1 (left out) outside the box unless labelled.
std::vector<std::int64_t> point_colours(const SceneResult& result);

}  // namespace geograsp::detail
