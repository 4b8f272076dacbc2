// Internal. The compression of .scm chunks: the encoder's search for the
// smallest zlib stream, and the decoder's inflating (with libdeflate).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace scm {

// The smallest zlib stream of `raw` over deflate's strategies, and over
// ending a deflate block at each of `block_starts` or not. The coefficient
// planes are nearly memoryless: on them the run-length and plain Huffman
// strategies beat the default's string matching, which spends bits on short
// chance repeats; and each plane coded in a block of its own gets a Huffman
// table fitted to it (the normal component is spread wider than the
// tangential ones) for some 60 bytes of table. At zlib level 9, also
// libdeflate's level 12, whose optimal parsing and own block splitting win
// up to 4% on the smaller levels of smooth meshes; then a chunk of 64 KiB or
// more skips zlib's string matching, which never won there (deflate.cpp). Every variant inflates
// with the same call: the choice is the encoder's alone. The variants run
// on `threads` threads; the stream chosen does not depend on it. Throws
// Error(NumericalFailure) if zlib or libdeflate fails.
std::vector<std::uint8_t> smallest_deflate(const std::vector<std::uint8_t>& raw, int zlib_level,
                                           const std::vector<std::size_t>& block_starts, int threads);

enum class InflateResult {
  Ok,          // exactly raw_size bytes, the stream ending at the last stored byte
  BadStream,   // not a zlib stream, a bad Adler-32, or not raw_size bytes inflated
  BytesAfter,  // the stream ended before the last stored byte
};

// Inflates the zlib stream [stored, stored + stored_size) into exactly
// raw_size bytes at `out`; `unused` gets the stored bytes after the end of
// the stream. libdeflate: the same RFC 1950 checks as zlib's inflate
// (header, window, no preset dictionary, Adler-32), two to three times as
// fast. Throws std::bad_alloc if libdeflate cannot start.
InflateResult inflate_zlib(const std::uint8_t* stored, std::size_t stored_size, std::uint8_t* out, std::size_t raw_size,
                           std::size_t& unused);

}  // namespace scm
