// LZF decompression (the compression of binary_compressed PCD files), written
// for speed: copies of 8 bytes at a time where the output has room, one byte at
// a time near its end and for overlapping back-references closer than 8 bytes.
// It accepts exactly the streams liblzf's lzf_decompress() decodes to out_len
// bytes, with the same output (tests/fuzz: the "lzf" target compares the two).
#pragma once

#include <cstddef>

namespace geograsp::detail {

/// Decodes in[0 .. in_len) into out[0 .. out_len); true when the stream is well
/// formed and unpacks to exactly out_len bytes. Reads and writes nothing
/// outside the two ranges.
bool lzf_decompress(const unsigned char* in, std::size_t in_len, unsigned char* out, std::size_t out_len);

}  // namespace geograsp::detail
