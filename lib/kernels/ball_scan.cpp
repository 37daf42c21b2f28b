#include "kernels/ball_scan.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define GEOGRASP_AVX2 1
#endif

namespace geograsp::detail {

ScanSplit ball_scan_scalar(const ScanPoints& p, const ScanRun* runs, std::size_t n_runs, const ScanQuery& q,
                           double inner2, double outer2, double* inner, double* ring) {
  std::size_t n_inner = 0, n_ring = 0;
  for (std::size_t r = 0; r < n_runs; ++r)
    for (std::uint32_t j = runs[r].begin; j < runs[r].end; ++j) {
      const double dx = p.x[j] - q.x, dy = p.y[j] - q.y, dz = p.z[j] - q.z;
      const double d2 = dx * dx + dy * dy + dz * dz;
      const bool in_ball = d2 <= outer2, in_inner = in_ball && d2 <= inner2;
      inner[n_inner] = d2, ring[n_ring] = d2;  // kept by counting it: no branch
      n_inner += in_inner;
      n_ring += in_ball && !in_inner;
    }
  return {n_inner, n_ring};
}

#ifdef GEOGRASP_AVX2
namespace {

// For each 4-bit mask of lanes: the 32-bit lane indices that move the chosen
// doubles to the front, and how many there are.
struct Compaction {
  alignas(32) std::int32_t lanes[16][8];
  std::uint32_t count[16];
};
constexpr Compaction make_compaction() {
  Compaction c{};
  for (int mask = 0; mask < 16; ++mask) {
    int n = 0;
    for (int lane = 0; lane < 4; ++lane)
      if (mask >> lane & 1) c.lanes[mask][2 * n] = 2 * lane, c.lanes[mask][2 * n + 1] = 2 * lane + 1, ++n;
    for (int k = 2 * n; k < 8; ++k) c.lanes[mask][k] = k;
    c.count[mask] = std::uint32_t(n);
  }
  return c;
}
constexpr Compaction kCompaction = make_compaction();

__attribute__((target("avx2"))) inline void append(double* out, std::size_t& n, __m256d values, int mask) {
  const __m256i lanes = _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompaction.lanes[mask]));
  _mm256_storeu_pd(out + n, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(values), lanes)));
  n += kCompaction.count[mask];
}

__attribute__((target("avx2"))) ScanSplit ball_scan_avx2(const ScanPoints& p, const ScanRun* runs, std::size_t n_runs,
                                                         const ScanQuery& q, double inner2, double outer2,
                                                         double* inner, double* ring) {
  const __m256d qx = _mm256_set1_pd(q.x), qy = _mm256_set1_pd(q.y), qz = _mm256_set1_pd(q.z);
  const __m256d in2 = _mm256_set1_pd(inner2), out2 = _mm256_set1_pd(outer2);
  std::size_t n_inner = 0, n_ring = 0;
  for (std::size_t r = 0; r < n_runs; ++r)
    for (std::uint32_t j = runs[r].begin; j < runs[r].end; j += 4) {
      // The same operations as the scalar version, lane by lane.
      const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(p.x + j), qx);
      const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(p.y + j), qy);
      const __m256d dz = _mm256_sub_pd(_mm256_loadu_pd(p.z + j), qz);
      const __m256d d2 =
          _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
      const std::uint32_t left = runs[r].end - j;
      const int valid = left >= 4 ? 15 : (1 << left) - 1;  // lanes past the run's end are not its points
      const int in_ball = _mm256_movemask_pd(_mm256_cmp_pd(d2, out2, _CMP_LE_OQ)) & valid;
      const int in_inner = _mm256_movemask_pd(_mm256_cmp_pd(d2, in2, _CMP_LE_OQ)) & in_ball;
      append(inner, n_inner, d2, in_inner);
      append(ring, n_ring, d2, in_ball & ~in_inner);
    }
  return {n_inner, n_ring};
}

// The same with AVX-512: eight distances per instruction, the chosen ones moved to the front by the
// processor's own compression.
__attribute__((target("avx512f,popcnt"))) ScanSplit ball_scan_avx512(const ScanPoints& p, const ScanRun* runs,
                                                                     std::size_t n_runs, const ScanQuery& q,
                                                                     double inner2, double outer2, double* inner,
                                                                     double* ring) {
  const __m512d qx = _mm512_set1_pd(q.x), qy = _mm512_set1_pd(q.y), qz = _mm512_set1_pd(q.z);
  const __m512d in2 = _mm512_set1_pd(inner2), out2 = _mm512_set1_pd(outer2);
  std::size_t n_inner = 0, n_ring = 0;
  for (std::size_t r = 0; r < n_runs; ++r)
    for (std::uint32_t j = runs[r].begin; j < runs[r].end; j += 8) {
      const __m512d dx = _mm512_sub_pd(_mm512_loadu_pd(p.x + j), qx);
      const __m512d dy = _mm512_sub_pd(_mm512_loadu_pd(p.y + j), qy);
      const __m512d dz = _mm512_sub_pd(_mm512_loadu_pd(p.z + j), qz);
      const __m512d d2 =
          _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
      const std::uint32_t left = runs[r].end - j;
      const __mmask8 valid = __mmask8(left >= 8 ? 0xFF : (1u << left) - 1);
      const __mmask8 in_ball = _mm512_mask_cmp_pd_mask(valid, d2, out2, _CMP_LE_OQ);
      const __mmask8 in_inner = _mm512_mask_cmp_pd_mask(in_ball, d2, in2, _CMP_LE_OQ);
      const __mmask8 in_ring = __mmask8(in_ball & ~in_inner);
      _mm512_storeu_pd(inner + n_inner, _mm512_maskz_compress_pd(in_inner, d2));
      _mm512_storeu_pd(ring + n_ring, _mm512_maskz_compress_pd(in_ring, d2));
      n_inner += std::size_t(__builtin_popcount(in_inner)), n_ring += std::size_t(__builtin_popcount(in_ring));
    }
  return {n_inner, n_ring};
}

}  // namespace
#endif

std::vector<std::pair<const char*, BallScan>> ball_scans() {
  std::vector<std::pair<const char*, BallScan>> out = {{"scalar", ball_scan_scalar}};
#ifdef GEOGRASP_AVX2
  if (__builtin_cpu_supports("avx2")) out.emplace_back("avx2", ball_scan_avx2);
  if (__builtin_cpu_supports("avx512f")) out.emplace_back("avx512", ball_scan_avx512);
#endif
  return out;
}

BallScan ball_scan(bool allow_simd) {
  return allow_simd ? ball_scans().back().second : ball_scan_scalar;
}

}  // namespace geograsp::detail
