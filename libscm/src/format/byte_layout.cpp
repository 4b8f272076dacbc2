// The byte layout of a .scm file: chunk framing, CRC-32, byte planes.
#include "format/byte_layout.h"

#include "scm/core/error.h"

#include <zlib.h>

#include <limits>

namespace scm {

void Reader::overrun(std::size_t n) const {
  decode_failure(ScmDecodeError::CorruptChunk, what_ + ": a read of " + std::to_string(n) + " bytes at byte " +
                                                   std::to_string(at_) + " of its " + std::to_string(size_) +
                                                   "-byte payload overruns it (the file is corrupt)");
}

std::uint32_t crc_of(const std::uint8_t* data, std::size_t n) {
  return static_cast<std::uint32_t>(crc32(0L, data, static_cast<uInt>(n)));
}

ChunkHeader read_chunk_header(const std::uint8_t* data) {
  Reader r{data, kChunkHeaderBytes, "a chunk header"};
  ChunkHeader c;
  c.tag.assign(reinterpret_cast<const char*>(r.take(4)), 4);
  c.codec = r.u8();
  for (std::uint8_t& b : c.reserved) b = r.u8();
  c.stored_size = r.u32();
  c.raw_size = r.u32();
  return c;
}

bool chunk_crc_matches(const std::uint8_t* data, const ChunkHeader& header) {
  const std::size_t covered = kChunkHeaderBytes + header.stored_size;
  Reader r{data, header.total(), "chunk '" + header.tag + "'", covered};
  return r.u32() == crc_of(data, covered);
}

void append_framed_chunk(std::vector<std::uint8_t>& file, const char tag[4], std::uint8_t codec,
                         const std::vector<std::uint8_t>& stored, std::size_t raw_size) {
  if (stored.size() > std::numeric_limits<std::uint32_t>::max() || raw_size > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::InvalidArgument, std::string("chunk ") + std::string(tag, 4) + " exceeds 4 GiB");
  Writer w;
  for (int i = 0; i < 4; ++i) w.u8(static_cast<std::uint8_t>(tag[i]));
  w.u8(codec);
  w.u8(0), w.u8(0), w.u8(0);
  w.u32(static_cast<std::uint32_t>(stored.size()));
  w.u32(static_cast<std::uint32_t>(raw_size));
  w.bytes.insert(w.bytes.end(), stored.begin(), stored.end());
  w.u32(crc_of(w.bytes.data(), w.bytes.size()));
  file.insert(file.end(), w.bytes.begin(), w.bytes.end());
}

void append_planes(Writer& w, const std::vector<std::uint64_t>& x, int dim, std::size_t n, int bytes_per,
                   std::vector<std::size_t>& block_starts) {
  for (int byte = 0; byte < bytes_per; ++byte)
    for (int c = 0; c < dim; ++c) {
      if (bytes_per == 8 || byte == 0 || (byte == 1 && c == 0)) block_starts.push_back(w.bytes.size());
      for (std::size_t i = 0; i < n; ++i) w.u8(static_cast<std::uint8_t>(x[dim * i + c] >> (8 * byte)));
    }
}

std::string hex(std::size_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  do s.insert(s.begin(), digits[v & 15]), v >>= 4;
  while (v);
  return "0x" + s;
}

}  // namespace scm
