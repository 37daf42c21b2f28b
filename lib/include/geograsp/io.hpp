// Cloud files: PCD (ascii, binary, binary_compressed) and PLY (ascii, binary
// little/big endian). The readers check every header value against the file
// size before allocating, so a hostile header costs nothing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geograsp/cloud.hpp"

namespace geograsp {

struct ReadLimits {
  std::int64_t max_points = 4'000'000;
};

/// Reads a .pcd or .ply file (chosen by content, not by name). Throws InputError.
LoadedCloud read_cloud(const std::string& path, const ReadLimits& limits = {});

/// Parses a cloud held in memory; `name` is used in error messages only.
LoadedCloud parse_cloud(const std::string& bytes, const std::string& name, const ReadLimits& limits = {});

/// Writes `cloud` (its coordinates, colours if any) with one label per point as a
/// binary_compressed PCD, keeping the image grid of organized clouds. The file
/// is written to a temporary name and renamed, so it is never left half-written.
void write_labelled_pcd(const std::string& path, const Cloud& cloud, const std::vector<std::uint32_t>& labels);

/// Writes `text` to `path` through a temporary file and a rename.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace geograsp
