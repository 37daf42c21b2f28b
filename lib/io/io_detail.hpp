// Helpers shared by the PCD and PLY readers.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/io.hpp"
#include "geograsp/rosbag.hpp"

namespace geograsp::detail {

LoadedCloud parse_pcd(std::string_view bytes, const std::string& name, const ReadLimits& limits);
LoadedCloud parse_ply(std::string_view bytes, const std::string& name, const ReadLimits& limits);
/// scan_bag on bytes in memory (the fuzz target); throws std::invalid_argument for no bag.
BagContents scan_bag_bytes(std::string_view bytes, const std::string& topic, std::uint64_t every);
/// A listed message's bytes from a bag in memory (its chunk decompressed); false when they cannot be had.
bool bag_message_bytes(std::string_view bytes, const BagMessage& message, std::string& out);

/// Splits on spaces and tabs.
inline std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

/// Reads lines of a header from `pos`, stripping "\r"; false at the end of the bytes.
inline bool next_line(std::string_view bytes, std::size_t& pos, std::string_view& line) {
  if (pos >= bytes.size()) return false;
  std::size_t end = bytes.find('\n', pos);
  const std::size_t stop = end == std::string::npos ? bytes.size() : end;
  line = std::string_view(bytes).substr(pos, stop - pos);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos = end == std::string::npos ? bytes.size() : end + 1;
  return true;
}

/// A whole word as an unsigned integer; false for signs, garbage or overflow.
inline bool parse_uint(std::string_view w, std::uint64_t& v) {
  if (w.empty()) return false;
  auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  return ec == std::errc() && p == w.data() + w.size();
}

inline bool parse_double(std::string_view w, double& v) {
  if (w.empty()) return false;
  const char* b = w.data();
  if (*b == '+') ++b;  // from_chars rejects a leading '+'
  auto [p, ec] = std::from_chars(b, w.data() + w.size(), v);
  return ec == std::errc() && p == w.data() + w.size();
}

/// Reads a little-endian scalar of `size` bytes and type kind ('F', 'I', 'U') as double.
inline double read_scalar(const unsigned char* p, int size, char kind, bool swap = false) {
  unsigned char b[8];
  std::memcpy(b, p, std::size_t(size));
  if (swap)
    for (int i = 0; i < size / 2; ++i) std::swap(b[i], b[size - 1 - i]);
  switch (kind) {
    case 'F':
      if (size == 4) {
        float f;
        std::memcpy(&f, b, 4);
        return f;
      }
      {
        double d;
        std::memcpy(&d, b, 8);
        return d;
      }
    case 'I':
      switch (size) {
        case 1: {
          std::int8_t v;
          std::memcpy(&v, b, 1);
          return v;
        }
        case 2: {
          std::int16_t v;
          std::memcpy(&v, b, 2);
          return v;
        }
        case 4: {
          std::int32_t v;
          std::memcpy(&v, b, 4);
          return v;
        }
        default: {
          std::int64_t v;
          std::memcpy(&v, b, 8);
          return double(v);
        }
      }
    default:
      switch (size) {
        case 1: return b[0];
        case 2: {
          std::uint16_t v;
          std::memcpy(&v, b, 2);
          return v;
        }
        case 4: {
          std::uint32_t v;
          std::memcpy(&v, b, 4);
          return v;
        }
        default: {
          std::uint64_t v;
          std::memcpy(&v, b, 8);
          return double(v);
        }
      }
  }
}

/// The raw 32 bits at p (colours are stored as packed bits).
inline std::uint32_t read_bits32(const unsigned char* p, bool swap = false) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  if (swap) v = __builtin_bswap32(v);
  return v;
}

inline std::string quote(std::string_view s, std::size_t max = 40) {
  std::string out;
  for (char c : s.substr(0, max)) out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > max) out += "...";
  return "'" + out + "'";
}

}  // namespace geograsp::detail
