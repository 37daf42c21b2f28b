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
