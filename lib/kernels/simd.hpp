// GEOGRASP_AVX2_CLONES before a function compiles it twice, for the baseline and for AVX2, and the
// program runs the one its CPU supports (chosen once, when it loads). For plain loops the compiler
// vectorizes: each lane does the same operations in the same order as one element alone, so the
// results are the same on every CPU. Elsewhere than GCC or Clang on x86-64 Linux: the baseline only.
#pragma once

#if defined(__x86_64__) && defined(__linux__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define GEOGRASP_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef GEOGRASP_AVX2_CLONES
#define GEOGRASP_AVX2_CLONES
#endif

#include <algorithm>
#include <cstddef>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace geograsp::detail {

/// The largest ca * a[i] + sa * b[i] over i < n (n > 0). GCC vectorizes no float maximum without
/// -ffast-math, so SSE2 (every x86-64) takes four vectors at a time, four chains of maxima; each term
/// is rounded alike in a lane and alone, and the largest is exact in any order: the same everywhere.
inline float largest_combination(const float* a, const float* b, std::size_t n, float ca, float sa) {
  float best = ca * a[0] + sa * b[0];
  std::size_t i = 0;
#if defined(__SSE2__)
  const __m128 c4 = _mm_set1_ps(ca), s4 = _mm_set1_ps(sa);
  __m128 m[4] = {_mm_set1_ps(best), _mm_set1_ps(best), _mm_set1_ps(best), _mm_set1_ps(best)};
  for (; i + 16 <= n; i += 16)
    for (int l = 0; l < 4; ++l)
      m[l] = _mm_max_ps(
          m[l], _mm_add_ps(_mm_mul_ps(c4, _mm_loadu_ps(a + i + 4 * l)), _mm_mul_ps(s4, _mm_loadu_ps(b + i + 4 * l))));
  float lanes[4];
  _mm_storeu_ps(lanes, _mm_max_ps(_mm_max_ps(m[0], m[1]), _mm_max_ps(m[2], m[3])));
  best = std::max({lanes[0], lanes[1], lanes[2], lanes[3]});
#endif
  for (; i < n; ++i) best = std::max(best, ca * a[i] + sa * b[i]);
  return best;
}

}  // namespace geograsp::detail
