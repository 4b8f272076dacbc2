// Internal. The bytes of a .scm file as format-spec/README.md lays them
// out, below any meaning: little-endian numbers, a writer and a
// bounds-checked reader of them, the framing of a chunk (header, payload,
// CRC-32) and the byte planes coefficients are stored in.
#pragma once

#include "format/decode_failure.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace scm {

constexpr std::uint8_t kMagic[8] = {0x89, 'S', 'C', 'M', '\r', '\n', 0x1a, '\n'};
constexpr std::size_t kChunkHeaderBytes = 16;  // tag, codec, 3 reserved, stored size, raw size
constexpr std::size_t kCrcBytes = 4;
constexpr std::size_t kHeadBytes = 72;  // the HEAD payload of version 2.0
constexpr std::uint8_t kCodecStored = 0, kCodecZlib = 1;
constexpr std::uint8_t kPositionsLosslessXor = 0;
constexpr std::uint8_t kPositionsQuantizedXyz = 1;
constexpr std::uint8_t kPositionsQuantizedLocalFrame = 2;
constexpr std::uint8_t kPredictorMidpoint = 0, kPredictorButterfly = 1;

// Signed residuals as unsigned with small magnitudes small (0, -1, 1, -2 ->
// 0, 1, 2, 3): their high bytes are then zero either side of 0.
inline std::uint32_t zigzag(std::int32_t v) {
  return (static_cast<std::uint32_t>(v) << 1) ^ static_cast<std::uint32_t>(v >> 31);
}
inline std::int32_t unzigzag(std::uint32_t u) {
  return static_cast<std::int32_t>(u >> 1) ^ -static_cast<std::int32_t>(u & 1);
}

inline std::uint64_t bits_of(double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, 8);
  return v;
}

inline double double_of(std::uint64_t v) {
  double d;
  std::memcpy(&d, &v, 8);
  return d;
}

// ---- little-endian numbers ----

struct Writer {
  std::vector<std::uint8_t> bytes;
  void u8(std::uint8_t v) { bytes.push_back(v); }
  void u16(std::uint16_t v) {
    for (int i = 0; i < 2; ++i) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double d) { u64(bits_of(d)); }
};

// Reads [p, p + size) front to back. Every read is checked against the
// bytes left: one past the end throws ScmDecodeFailure(CorruptChunk)
// naming `what` (the payload, e.g. "LEVL 3"), never reads out of bounds.
// The callers check each size against the header's counts first, so an
// overrun means sizes the checks let through and the bytes contradict.
class Reader {
 public:
  Reader(const std::uint8_t* p, std::size_t size, std::string what, std::size_t at = 0)
      : p_(p), size_(size), at_(at), what_(std::move(what)) {
    if (at > size) overrun(0);
  }
  std::size_t position() const { return at_; }
  std::size_t left() const { return size_ - at_; }
  /// The next n bytes (advancing past them).
  const std::uint8_t* take(std::size_t n) {
    if (n > size_ - at_) overrun(n);
    const std::uint8_t* q = p_ + at_;
    at_ += n;
    return q;
  }
  /// The next n bytes, not advancing.
  const std::uint8_t* peek(std::size_t n) const {
    if (n > size_ - at_) overrun(n);
    return p_ + at_;
  }
  std::uint64_t get(int n) {
    const std::uint8_t* q = take(static_cast<std::size_t>(n));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(q[i]) << (8 * i);
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::uint64_t u64() { return get(8); }
  double f64() { return double_of(u64()); }
  const std::string& what() const { return what_; }

 private:
  [[noreturn]] void overrun(std::size_t n) const;
  const std::uint8_t* p_;
  std::size_t size_, at_;
  std::string what_;
};

// ---- chunk framing ----

std::uint32_t crc_of(const std::uint8_t* data, std::size_t n);

// The 16 bytes before a chunk's payload.
struct ChunkHeader {
  std::string tag;  // 4 characters
  std::uint8_t codec = 0;
  std::uint8_t reserved[3] = {0, 0, 0};
  std::uint32_t stored_size = 0, raw_size = 0;
  std::size_t total() const { return kChunkHeaderBytes + stored_size + kCrcBytes; }
};

// The header of the chunk at `data` (kChunkHeaderBytes readable).
ChunkHeader read_chunk_header(const std::uint8_t* data);

// Whether the CRC-32 after the payload of the chunk at `data` (whole:
// header.total() bytes readable) matches its header and payload.
bool chunk_crc_matches(const std::uint8_t* data, const ChunkHeader& header);

// Appends a chunk: header, `stored` (the payload as in the file, `raw_size`
// bytes once inflated) and its CRC-32. Throws Error(InvalidArgument) for
// payloads of 4 GiB or more.
void append_framed_chunk(std::vector<std::uint8_t>& file, const char tag[4], std::uint8_t codec,
                         const std::vector<std::uint8_t>& stored, std::size_t raw_size);

// ---- byte planes ----

// Appends `dim` x `bytes_per` byte planes of n bytes, low bytes first:
// plane dim b + c holds byte b of x[dim i + c] for every i. The low byte
// planes carry nearly all the information; the higher ones are mostly zero
// and deflate codes them as long runs. `block_starts` gets where a deflate
// block is worth its own Huffman table: each low byte plane and the rest
// (quantized), every plane (lossless: the bytes of an XOR differ plane by
// plane).
void append_planes(Writer& w, const std::vector<std::uint64_t>& x, int dim, std::size_t n, int bytes_per,
                   std::vector<std::size_t>& block_starts);

// Values first .. first + count - 1 of planes written by append_planes, all
// components (out[dim j + c]): plane by plane, so each is read in order.
// `planes` holds dim x bytes_per x n bytes (the caller has checked).
inline void gather_planes(const std::uint8_t* planes, int dim, std::size_t n, int bytes_per, std::size_t first,
                          std::size_t count, std::uint64_t* out) {
  std::fill(out, out + dim * count, 0);
  for (int byte = 0; byte < bytes_per; ++byte)
    for (int c = 0; c < dim; ++c) {
      const std::uint8_t* plane = planes + (dim * byte + c) * n + first;
      for (std::size_t j = 0; j < count; ++j) out[dim * j + c] |= static_cast<std::uint64_t>(plane[j]) << (8 * byte);
    }
}

// "0x1f": for messages.
std::string hex(std::size_t v);

}  // namespace scm
