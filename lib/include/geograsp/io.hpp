// Cloud files: PCD (ascii, binary, binary_compressed) and PLY (ascii, binary
// little/big endian). The readers check every header value against the file
// size before allocating, so a hostile header costs nothing.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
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

/// Reads a .pcd or .ply from an open descriptor to its end (a pipe: standard
/// input), no more bytes than a file of limits.max_points could hold; `name`
/// (e.g. "standard input") starts the messages. Throws InputError.
LoadedCloud read_cloud_from(int fd, const std::string& name, const ReadLimits& limits = {});

/// Writes `cloud` (its coordinates, colours if any) with one label per point as a
/// binary_compressed PCD, keeping the image grid of organized clouds, through
/// write_output().
void write_labelled_pcd(const std::string& path, const Cloud& cloud, const std::vector<std::uint32_t>& labels);

/// Writes `text` to `path` without harming what the path names. A regular file or
/// a new path is replaced atomically (a temporary file beside it, fsync, rename;
/// its permissions kept, and its owner when running as root), so it is never left
/// half-written. A symlink is followed and its target written by the same rules.
/// Character devices (`/dev/null`), FIFOs and Unix sockets are written in place;
/// "-", /dev/stdout, /dev/stderr and /dev/fd/N through the process's descriptor.
/// Directories and block devices are refused. Throws InputError naming the path.
void write_output(const std::string& path, std::string_view text);

/// Opens `path` for a stream that grows as results arrive (batch's JSON Lines):
/// "-" and /dev/stdout are standard output; a symlink is followed, devices and
/// FIFOs are opened in place; directories, block devices and sockets are refused.
/// Regular files are truncated unless `append`. Throws InputError naming the path.
std::FILE* open_output_stream(const std::string& path, bool append);

/// True when `path` names a regular file (through symlinks), not "-" or a device.
bool is_regular_file(const std::string& path);

}  // namespace geograsp
