// The byte layout of .scm chunks: the reader checks every read itself.
#include "format/byte_layout.h"

#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

using namespace scm;

namespace {

// The class of the ScmDecodeFailure that `f` throws (None if none).
template <class F>
ScmDecodeError failure_of(F f) {
  try {
    f();
  } catch (const ScmDecodeFailure& e) {
    return e.code();
  }
  return ScmDecodeError::None;
}

}  // namespace

TEST_CASE("The byte reader refuses every read past its end and names the payload", "[format]") {
  const std::vector<std::uint8_t> bytes = {1, 2, 3, 4, 5, 6, 7};
  Reader r{bytes.data(), bytes.size(), "LEVL 2"};
  CHECK(r.u32() == 0x04030201u);
  CHECK(r.left() == 3);
  CHECK(failure_of([&] { r.u32(); }) == ScmDecodeError::CorruptChunk);
  CHECK(r.position() == 4);  // a refused read consumes nothing
  CHECK(failure_of([&] { r.take(4); }) == ScmDecodeError::CorruptChunk);
  CHECK(failure_of([&] { r.peek(1u << 30); }) == ScmDecodeError::CorruptChunk);
  CHECK(r.u16() == 0x0605u);
  CHECK(r.u8() == 7);
  CHECK(failure_of([&] { r.u8(); }) == ScmDecodeError::CorruptChunk);
  CHECK(failure_of([&] { r.take(static_cast<std::size_t>(-1)); }) == ScmDecodeError::CorruptChunk);
  CHECK(r.take(0) != nullptr);
  try {
    r.f64();
    FAIL("read past the end");
  } catch (const ScmDecodeFailure& e) {
    CHECK_THAT(e.what(), Catch::Contains("LEVL 2"));
  }
  // A reader cannot start past its end either.
  CHECK(failure_of([&] { Reader{bytes.data(), bytes.size(), "BASE", 8}; }) == ScmDecodeError::CorruptChunk);
}

TEST_CASE("A framed chunk reads back with its header and a matching CRC-32", "[format]") {
  std::vector<std::uint8_t> file;
  const std::vector<std::uint8_t> payload = {9, 8, 7};
  append_framed_chunk(file, "LEVL", kCodecStored, payload, payload.size());
  REQUIRE(file.size() == kChunkHeaderBytes + payload.size() + kCrcBytes);
  const ChunkHeader c = read_chunk_header(file.data());
  CHECK(c.tag == "LEVL");
  CHECK(c.codec == kCodecStored);
  CHECK(c.stored_size == 3);
  CHECK(c.raw_size == 3);
  CHECK(c.total() == file.size());
  CHECK(chunk_crc_matches(file.data(), c));
  file[kChunkHeaderBytes + 1] ^= 1;
  CHECK_FALSE(chunk_crc_matches(file.data(), c));
}
