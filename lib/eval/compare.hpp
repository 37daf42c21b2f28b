// Regression against golden JSON: two geograsp/1 documents (or two batch
// results, record by record) compared field by field with tolerances by
// kind, objects matched by id or, when the segmentation changed, by their
// boxes. geograsp-cli compare and the project's own golden test use it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace geograsp {

struct CompareTolerances {
  double m = 1e-4;     ///< positions, widths, distances (keys ending _m, contacts, centroids, translations)
  double rad = 1e-4;   ///< angles and directions (keys ending _rad, normals, axes, quaternions, rotations)
  double rank = 1e-4;  ///< equation (1)'s rank and its terms (rank, r1, r2, terms)
  double other = 1e-4; ///< any other non-integer number (integers, strings and booleans must be equal)
  /// Fields left out (by default the measured times, which differ on every run):
  /// a name without a dot matches that key at any depth
  /// ("timings_ms", "config"); a dotted path matches that field and all below
  /// it, array positions left out ("objects.grasps.arm", "input.path").
  std::vector<std::string> ignore = {"timings_ms", "time_ms"};
};

struct Difference {
  std::string cloud;   ///< the record's input path ("" for a single document given as such)
  std::string object;  ///< "object 3" (golden id), or "" for scene-level fields
  std::string field;   ///< e.g. "grasps[0].contacts[1][2]"
  nlohmann::json golden, now;  ///< the two values (null when absent)
  double delta = 0;            ///< |golden - now| for numbers, else 0
  double tolerance = 0;        ///< the tolerance that applied (0: must be equal)
  std::string kind;            ///< "m", "rad", "rank", "other", "exact", "missing", "extra"
};

struct Comparison {
  std::size_t clouds = 0;            ///< records compared
  std::size_t clouds_differing = 0;  ///< of which with at least one difference
  std::vector<Difference> differences;
  bool equal() const { return differences.empty(); }
};

/// One document against another (a geograsp/1 document, or {"clouds": [...]}
/// of several, matched by input path).
Comparison compare_documents(const nlohmann::json& golden, const nlohmann::json& now,
                             const CompareTolerances& tolerances = {});

/// Batch records (JSON Lines, one per cloud), matched by input path, then
/// (another dataset root) by their batch index, then by position; a record
/// left over on either side is a difference. A different input.path is a
/// difference too unless ignored ("input.path").
Comparison compare_records(const std::vector<nlohmann::json>& golden, const std::vector<nlohmann::json>& now,
                           const CompareTolerances& tolerances = {});

/// One line per difference, as geograsp-cli compare prints them.
std::string describe(const Difference& d);

}  // namespace geograsp
