// Stable LSD radix sort of 64-bit keys carrying 32-bit values, a byte a pass; a pass whose byte is the
// same for every key is skipped (keys of nearby cells share their high bytes). About twice as fast as
// std::sort from a thousand keys: no branch to mispredict. Equal keys keep their input order, so sorting
// (key, index) pairs built in index order gives what std::sort of the pairs gives.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace geograsp::detail {

inline void radix_sort(std::vector<std::uint64_t>& key, std::vector<std::uint32_t>& value) {
  const std::size_t n = key.size();
  if (n < 2) return;
  std::vector<std::uint64_t> key2(n);
  std::vector<std::uint32_t> value2(n);
  for (int shift = 0; shift < 64; shift += 8) {
    std::uint32_t start[257] = {};
    for (std::size_t i = 0; i < n; ++i) ++start[((key[i] >> shift) & 255) + 1];
    if (start[((key[0] >> shift) & 255) + 1] == n) continue;  // one digit for all: the order stands
    for (int d = 0; d < 256; ++d) start[d + 1] += start[d];
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t to = start[(key[i] >> shift) & 255]++;
      key2[to] = key[i], value2[to] = value[i];
    }
    key.swap(key2), value.swap(value2);
  }
}

}  // namespace geograsp::detail
