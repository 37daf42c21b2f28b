// Points a run at a time: short fixed-size blocks, coordinates apart, so that per-point tests
// written as plain loops without branches vectorize, and only the points that pass are handled
// one by one.
#pragma once

#include <cstddef>
#include <cstdint>

namespace geograsp::detail {

inline constexpr std::size_t kRun = 64;

/// Writes first + i for each i < count with keep[i] == 1 (keep holds 0 or 1) into out, in order;
/// returns how many. Without a branch: every slot is written, the count advances for the kept.
inline std::size_t kept_indices(const std::uint32_t* keep, std::size_t count, std::uint32_t first, std::uint32_t* out) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < count; ++i) out[n] = first + std::uint32_t(i), n += keep[i];
  return n;
}

/// The same for items[i]: writes the kept items[i] into out, in order; returns how many.
inline std::size_t kept_items(const std::uint32_t* keep, std::size_t count, const std::uint32_t* items,
                              std::uint32_t* out) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < count; ++i) out[n] = items[i], n += keep[i];
  return n;
}

}  // namespace geograsp::detail
