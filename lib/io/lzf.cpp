#include "io/lzf.hpp"

#include <cstdint>
#include <cstring>

namespace geograsp::detail {

bool lzf_decompress(const unsigned char* in, std::size_t in_len, unsigned char* out, std::size_t out_len) {
  const unsigned char* ip = in;
  const unsigned char* const in_end = in + in_len;
  unsigned char* op = out;
  unsigned char* const out_end = out + out_len;
  if (in_len == 0) return out_len == 0;
  do {
    const unsigned ctrl = *ip++;
    if (ctrl < 32) {  // a run of ctrl + 1 literal bytes
      const std::size_t len = ctrl + 1;
      if (std::size_t(out_end - op) < len || std::size_t(in_end - ip) < len) return false;
      std::memcpy(op, ip, len);
      op += len, ip += len;
    } else {  // a back-reference: len + 2 bytes from off + 1 bytes back
      std::size_t len = ctrl >> 5;
      if (ip >= in_end) return false;
      if (len == 7) {
        len += *ip++;
        if (ip >= in_end) return false;
      }
      const std::size_t off = ((std::size_t(ctrl) & 0x1f) << 8) + *ip++ + 1;
      len += 2;
      if (std::size_t(out_end - op) < len || std::size_t(op - out) < off) return false;
      const unsigned char* ref = op - off;
      if (off >= 8 && std::size_t(out_end - op) >= len + 8) {
        // 8-byte copies, each reading only bytes already written (off >= 8);
        // the last may write up to 7 bytes past the run, inside the output.
        for (std::size_t i = 0; i < len; i += 8) {
          std::uint64_t chunk;
          std::memcpy(&chunk, ref + i, 8);
          std::memcpy(op + i, &chunk, 8);
        }
      } else {
        for (std::size_t i = 0; i < len; ++i) op[i] = ref[i];
      }
      op += len;
    }
  } while (ip < in_end);
  return op == out_end;
}

}  // namespace geograsp::detail
