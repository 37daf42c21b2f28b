// The outlier filter's inner loop: squared distances from a query to the
// points of a window (runs of the cell order), split at two radii. A scalar
// version and, where the processor has them, an AVX2 one (four distances per
// instruction) and an AVX-512 one (eight); all do the same operations in the
// same order, so their results are the same bit for bit (tested).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace geograsp::detail {

/// Coordinates in cell order, each array readable kScanPadding entries past its end.
struct ScanPoints {
  const double *x, *y, *z;
};
/// Points [begin, end) of the cell order.
struct ScanRun {
  std::uint32_t begin, end;
};
struct ScanQuery {
  double x, y, z;
};
struct ScanSplit {
  std::size_t inner, ring;
};
constexpr std::size_t kScanPadding = 8;

/// Squared distances d2 from q to the points of the runs: those with
/// d2 <= inner2 into inner, those with inner2 < d2 <= outer2 into ring, in
/// the order of the runs. Each output needs room for its count plus kScanPadding.
using BallScan = ScanSplit (*)(const ScanPoints& p, const ScanRun* runs, std::size_t n_runs, const ScanQuery& q,
                               double inner2, double outer2, double* inner, double* ring);

ScanSplit ball_scan_scalar(const ScanPoints& p, const ScanRun* runs, std::size_t n_runs, const ScanQuery& q,
                           double inner2, double outer2, double* inner, double* ring);
/// Every version this processor runs, named, slowest first: scalar, then AVX2 and AVX-512 where it has them.
std::vector<std::pair<const char*, BallScan>> ball_scans();
/// The fastest version this processor runs (ball_scans()'s last); the scalar one when `allow_simd` is false.
BallScan ball_scan(bool allow_simd = true);

}  // namespace geograsp::detail
