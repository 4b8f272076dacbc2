// The .scm format: lossless round trips, progressive prefixes, corruption
// and hostile files. The chunk builder below is written from
// format-spec/README.md, independently of the encoder.
#include "scm/format/scm_file.h"
#include "scm/core/error.h"
#include "scm/format/scm_encode.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"
#include "support/robustness_record.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <zlib.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

using namespace scm;

namespace {

using Bytes = std::vector<std::uint8_t>;

ScmHierarchy remesh_of(const char* name, bool adaptive) {
  const TriangleMesh input = require_disk(read_raw_mesh(test::project_corpus_file(name)));
  RemeshOptions o;
  o.refine.levels = 3;
  o.refine.adaptive = adaptive;
  o.refine.max_error = 0.005 * bbox_diagonal(input);
  return remesh(input, o).remesh.hierarchy;
}

ScmDecoder::Status decode(const Bytes& bytes, ScmDecoder& d) { return d.feed(bytes.data(), bytes.size()); }

// Levels 0..upto of two hierarchies are the same meshes, bit for bit.
void check_same_levels(const ScmHierarchy& a, const ScmHierarchy& b, int upto) {
  REQUIRE(a.finest_level() >= upto);
  REQUIRE(b.finest_level() >= upto);
  for (int l = 0; l <= upto; ++l) {
    INFO("level " << l);
    const TriangleMesh x = a.level_mesh(l), y = b.level_mesh(l);
    CHECK(x.triangles == y.triangles);
    CHECK(x.points == y.points);
  }
}

// The end offsets of the chunks: after the magic, after each chunk.
std::vector<std::size_t> chunk_ends(const Bytes& file) {
  std::vector<std::size_t> ends;
  std::size_t at = 8;
  while (at + 16 <= file.size()) {
    std::uint32_t stored;
    std::memcpy(&stored, &file[at + 8], 4);
    at += 16 + stored + 4;
    ends.push_back(at);
  }
  return ends;
}

// A chunk built from the specification: tag, codec, 3 zero bytes, stored
// size, raw size, payload, CRC-32 of all of that.
Bytes make_chunk(const std::string& tag, const Bytes& raw, std::uint32_t claimed_raw_size, std::uint8_t codec = 0) {
  Bytes c(tag.begin(), tag.end());
  c.push_back(codec);
  c.insert(c.end(), 3, 0);
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) c.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  u32(static_cast<std::uint32_t>(raw.size()));
  u32(claimed_raw_size);
  c.insert(c.end(), raw.begin(), raw.end());
  u32(static_cast<std::uint32_t>(crc32(0L, c.data(), static_cast<uInt>(c.size()))));
  return c;
}

Bytes splice(const Bytes& file, std::size_t at, const Bytes& insert) {
  Bytes out(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(at));
  out.insert(out.end(), insert.begin(), insert.end());
  out.insert(out.end(), file.begin() + static_cast<std::ptrdiff_t>(at), file.end());
  return out;
}

// The code of the scm::Error that `f` throws.
template <class F>
ErrorCode error_code_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.code();
  }
  FAIL("no scm::Error thrown");
  return ErrorCode::Io;
}

// The bad-input classes of the hostile files' records.
const char* const kHostile = "a hostile .scm (chunks built from the spec)";
const char* const kOverLimits = "a .scm claiming more than the decoder's limits";

// What a decoder ended with, for a record: its status, and its error if any.
std::string decoder_outcome(const ScmDecoder& d) {
  const char* status = d.status() == ScmDecoder::Status::Complete   ? "Complete"
                       : d.status() == ScmDecoder::Status::NeedMore ? "NeedMore"
                                                                    : "Failed";
  if (d.error_code() == ScmDecodeError::None) return status;
  return std::string(status) + ", " + to_string(d.error_code()) + ": '" + scm::test::record_excerpt(d.error()) + "'";
}

// The levels a decoder kept, for a record.
std::string levels_kept(int finest) {
  if (finest < 0) return "no level kept";
  return finest == 0 ? "level 0 kept" : "levels 0.." + std::to_string(finest) + " kept";
}

// Counts like {"CorruptChunk": 9, "BadMagic": 2} as "9 CorruptChunk, 2 BadMagic", most first.
std::string counts_text(const std::map<std::string, std::size_t>& counts) {
  std::vector<std::pair<std::size_t, std::string>> sorted;
  for (const auto& [name, n] : counts) sorted.emplace_back(n, name);
  std::sort(sorted.rbegin(), sorted.rend());
  std::string text;
  for (const auto& [n, name] : sorted) text += (text.empty() ? "" : ", ") + std::to_string(n) + " " + name;
  return text;
}

}  // namespace

TEST_CASE("A .scm file reproduces every level exactly, uniform and adaptive", "[format]") {
  for (const char* name : {"heightfield_corners.obj", "hemisphere_cap.obj", "cone_patch.obj"})
    for (bool adaptive : {false, true})
      for (ScmPredictor predictor : {ScmPredictor::Butterfly, ScmPredictor::Midpoint}) {
        INFO(name << (adaptive ? " adaptive" : " uniform")
                  << (predictor == ScmPredictor::Butterfly ? ", butterfly" : ", midpoint"));
        const ScmHierarchy h = remesh_of(name, adaptive);
        ScmEncodeOptions o;
        o.predictor = predictor;
        for (int l = 0; l <= h.finest_level(); ++l) o.level_error.push_back(1.0 / (l + 1));
        const Bytes file = encode_scm(h, o);
        ScmDecoder d;
        REQUIRE(decode(file, d) == ScmDecoder::Status::Complete);
        CHECK(d.header().level_count == static_cast<std::uint32_t>(h.finest_level() + 1));
        check_same_levels(h, d.hierarchy(), h.finest_level());
        CHECK(d.hierarchy().on_boundary == h.on_boundary);
        CHECK(adaptivity_masks(d.hierarchy()) == adaptivity_masks(h));
        CHECK(d.level_error() == o.level_error);
        CHECK(d.header().predictor == (predictor == ScmPredictor::Butterfly ? 1 : 0));
      }
}

TEST_CASE("The encoder's threads change no byte of the file, and out of range they are refused", "[format]") {
  const ScmHierarchy h = remesh_of("hemisphere_cap.obj", true);
  ScmEncodeOptions one, three;
  one.threads = 1;
  three.threads = 3;
  CHECK(encode_scm(h, one) == encode_scm(h, three));
  CHECK(encode_scm(h, three) == encode_scm(h));
  for (int threads : {0, 65}) {
    ScmEncodeOptions bad;
    bad.threads = threads;
    CHECK(error_code_of([&] { encode_scm(h, bad); }) == ErrorCode::InvalidArgument);
  }
}

TEST_CASE("Fed byte by byte, the decoder shows each level as soon as its chunk is in", "[format]") {
  const ScmHierarchy h = remesh_of("heightfield_corners.obj", true);
  const Bytes file = encode_scm(h);
  const std::vector<std::size_t> ends = chunk_ends(file);
  REQUIRE(ends.size() == static_cast<std::size_t>(h.finest_level()) + 3);  // HEAD, BASE, levels, END
  ScmDecoder d;
  std::size_t next_end = 0;
  int expected_level = -1;
  for (std::size_t n = 0; n < file.size(); ++n) {
    const ScmDecoder::Status s = d.feed(&file[n], 1);
    if (next_end < ends.size() && n + 1 == ends[next_end]) {
      // HEAD completes no level; BASE level 0; LEVL k level k.
      if (next_end >= 1 && next_end + 1 < ends.size()) ++expected_level;
      ++next_end;
    }
    REQUIRE(s != ScmDecoder::Status::Failed);
    REQUIRE(d.levels_decoded() == expected_level);
  }
  CHECK(d.status() == ScmDecoder::Status::Complete);
  check_same_levels(h, d.hierarchy(), h.finest_level());
}

TEST_CASE("Every prefix of a file decodes to its last complete level and says it is truncated", "[format]") {
  const ScmHierarchy h = remesh_of("hemisphere_cap.obj", true);
  const Bytes file = encode_scm(h);
  const std::vector<std::size_t> ends = chunk_ends(file);
  std::size_t lengths = 0, with_levels = 0;
  for (std::size_t n = 0; n < file.size(); ++n) {
    ScmDecoder d;
    const ScmDecoder::Status s = d.feed(file.data(), n);
    INFO("prefix of " << n << " bytes");
    REQUIRE(s == ScmDecoder::Status::NeedMore);
    REQUIRE(d.error_code() == ScmDecodeError::None);  // a valid prefix is no error
    int complete = -1;                                // chunks wholly inside the prefix: HEAD, BASE (level 0), LEVL...
    for (std::size_t c = 0; c < ends.size(); ++c)
      if (ends[c] <= n && c >= 1) complete = static_cast<int>(c) - 1;
    REQUIRE(d.levels_decoded() == std::min(complete, h.finest_level()));
    if (complete >= 0) check_same_levels(h, d.hierarchy(), complete);
    ++lengths;
    if (d.levels_decoded() >= 0) ++with_levels;
  }
  test::record_robustness(
      "decoder", "a truncated .scm", "every truncation of an adaptive .scm (" + std::to_string(lengths) + " lengths)",
      "each NeedMore with no error, its last complete level decoded (" + std::to_string(with_levels) + " of " +
          std::to_string(lengths) + " hold the base or more), the true levels bit for bit; 0 crashes");
}

TEST_CASE("Every single flipped bit of a file is detected", "[format]") {
  const ScmHierarchy h = remesh_of("cone_patch.obj", true);
  const Bytes file = encode_scm(h);
  REQUIRE(file.size() < 40000);
  const std::vector<std::size_t> ends = chunk_ends(file);
  // Where byte i is: the magic, a chunk's 16-byte header, or its payload or CRC.
  auto in_chunk_header = [&](std::size_t i) {
    std::size_t start = 8;
    for (const std::size_t end : ends) {
      if (i < end) return i < start + 16;
      start = end;
    }
    return false;
  };
  std::size_t failed = 0, truncated = 0, flips = 0;
  std::map<std::string, std::size_t> codes;  // of the flips that failed
  for (std::size_t i = 0; i < file.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      ++flips;
      Bytes bad = file;
      bad[i] ^= static_cast<std::uint8_t>(1u << bit);
      ScmDecoder d;
      const ScmDecoder::Status s = decode(bad, d);
      INFO("bit " << bit << " of byte " << i << ": " << d.error());
      // Never accepted as complete; a flip that makes a chunk look longer
      // leaves the decoder waiting for bytes that never come (truncated).
      REQUIRE(s != ScmDecoder::Status::Complete);
      (s == ScmDecoder::Status::Failed ? failed : truncated) += 1;
      if (s == ScmDecoder::Status::Failed) ++codes[to_string(d.error_code())];
      // A flip in the magic is a bad magic; in a payload or a CRC, a CRC
      // mismatch; in a chunk header (tag, codec, sizes), any refusal or a
      // wait for more bytes, but never no error at all.
      if (i < 8) CHECK(d.error_code() == ScmDecodeError::BadMagic);
      else if (!in_chunk_header(i)) CHECK(d.error_code() == ScmDecodeError::CorruptChunk);
      else CHECK((s == ScmDecoder::Status::NeedMore) == (d.error_code() == ScmDecodeError::None));
      // What it did decode is the true levels, never garbage.
      if (d.levels_decoded() >= 0) check_same_levels(h, d.hierarchy(), d.levels_decoded());
    }
  WARN(file.size() * 8 << " flips: " << failed << " failed with an error, " << truncated << " truncated");
  CHECK(failed > truncated);
  test::record_robustness("decoder", "a flipped bit in a .scm",
                          "every single-bit flip of an adaptive .scm (" + std::to_string(flips) + " flips)",
                          "none accepted as complete: " + counts_text(codes) + "; " + std::to_string(truncated) +
                              " left waiting for bytes a longer-looking chunk needs; decoded levels always the true "
                              "ones; 0 crashes");
}

TEST_CASE("Hostile files are refused before anything large is allocated", "[format]") {
  const ScmHierarchy h = remesh_of("heightfield_corners.obj", false);
  const Bytes file = encode_scm(h);
  const std::vector<std::size_t> ends = chunk_ends(file);
  // Refused with `code`; the message names the chunk or field (`names`).
  // Recorded as `case_name`: a count over a limit under limits, the rest
  // under the decoder.
  auto refused = [](const std::string& case_name, const Bytes& bytes, ScmDecodeError code,
                    const std::string& names = "", const ScmLimits& limits = {}) {
    ScmDecoder d(limits);
    const ScmDecoder::Status s = d.feed(bytes.data(), bytes.size());
    INFO("expected " << to_string(code) << ", got " << to_string(d.error_code()) << ": " << d.error());
    CHECK(s == ScmDecoder::Status::Failed);
    CHECK(d.error_code() == code);
    if (!names.empty()) CHECK_THAT(d.error(), Catch::Contains(names));
    if (code == ScmDecodeError::LimitExceeded)
      test::record_robustness("limits", kOverLimits, case_name, decoder_outcome(d));
    else test::record_robustness("decoder", kHostile, case_name, decoder_outcome(d));
  };
  refused("not a .scm: 'PLY\\n'", Bytes{'P', 'L', 'Y', '\n'}, ScmDecodeError::BadMagic);
  // A HEAD announcing a huge base mesh.
  Bytes head(file.begin() + 8 + 16, file.begin() + static_cast<std::ptrdiff_t>(ends[0]) - 4);
  Bytes huge = head;
  huge[12] = huge[13] = huge[14] = huge[15] = 0x7f;  // 2.1e9 base vertices
  Bytes magic(file.begin(), file.begin() + 8);
  Bytes f1 = magic;
  const Bytes c1 = make_chunk("HEAD", huge, static_cast<std::uint32_t>(huge.size()));
  f1.insert(f1.end(), c1.begin(), c1.end());
  refused("a HEAD announcing 2.1e9 base vertices", f1, ScmDecodeError::LimitExceeded, "HEAD");
  // Version 4.0: an unknown major version.
  Bytes v2 = head;
  v2[0] = 4;
  v2[2] = 0;
  Bytes f2 = magic;
  const Bytes c2 = make_chunk("HEAD", v2, static_cast<std::uint32_t>(v2.size()));
  f2.insert(f2.end(), c2.begin(), c2.end());
  refused("version 4.0", f2, ScmDecodeError::UnsupportedVersion, "version 4.0");
  // Byte 71, the tangent shift: only with position coding 2, at most 8.
  // (This file is lossless, coding 0.)
  auto with_head_byte = [&](std::size_t at, std::uint8_t value) {
    Bytes changed = head;
    changed[at] = value;
    Bytes f = magic;
    const Bytes c = make_chunk("HEAD", changed, static_cast<std::uint32_t>(changed.size()));
    f.insert(f.end(), c.begin(), c.end());
    return f;
  };
  refused("a tangent shift in a lossless file", with_head_byte(71, 1), ScmDecodeError::BadHeader, "tangent shift");
  // The bounding box (bytes 20-67): finite, min <= max, in every coding.
  auto with_head_f64 = [&](std::size_t at, double value) {
    Bytes changed = head;
    std::memcpy(changed.data() + at, &value, 8);  // little-endian host assumed by this test
    Bytes f = magic;
    const Bytes c = make_chunk("HEAD", changed, static_cast<std::uint32_t>(changed.size()));
    f.insert(f.end(), c.begin(), c.end());
    return f;
  };
  refused("a NaN in the bounding box", with_head_f64(20, std::nan("")), ScmDecodeError::InvalidValue, "bounding box");
  refused("an Inf in the bounding box", with_head_f64(52, std::numeric_limits<double>::infinity()),
          ScmDecodeError::InvalidValue, "bounding box");
  refused("a bounding box with min > max", with_head_f64(44, -1e300), ScmDecodeError::InvalidValue, "min <= max");
  // A quantized level's bytes per coefficient: 1 to 4. (Byte 20 of a LEVL
  // payload: after level, error and step.)
  {
    ScmEncodeOptions o;
    o.quantization_bits = 12;
    o.local_frame = false;
    o.zlib_level = 0;  // stored chunks: the payload is at hand
    const Bytes quantized = encode_scm(h, o);
    const std::vector<std::size_t> q_ends = chunk_ends(quantized);
    for (const std::uint8_t k : {0, 5}) {
      Bytes payload(quantized.begin() + static_cast<std::ptrdiff_t>(q_ends[1]) + 16,
                    quantized.begin() + static_cast<std::ptrdiff_t>(q_ends[2]) - 4);
      payload[20] = k;
      Bytes f(quantized.begin(), quantized.begin() + static_cast<std::ptrdiff_t>(q_ends[1]));
      const Bytes c = make_chunk("LEVL", payload, static_cast<std::uint32_t>(payload.size()));
      f.insert(f.end(), c.begin(), c.end());
      refused("a quantized level of " + std::to_string(k) + " bytes per coefficient", f, ScmDecodeError::CorruptChunk,
              "LEVL 1");
    }
  }
  {
    Bytes coding2 = head;
    coding2[69] = 2;
    coding2[71] = ScmHeader::kMaxTangentShift + 1;
    Bytes f = magic;
    const Bytes c = make_chunk("HEAD", coding2, static_cast<std::uint32_t>(coding2.size()));
    f.insert(f.end(), c.begin(), c.end());
    refused("a tangent shift over the maximum", f, ScmDecodeError::BadHeader, "tangent shift");
  }
  // A decompression bomb: a LEVL claiming 4 GB of raw data.
  Bytes bomb(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(ends[1]));
  const Bytes c3 = make_chunk("LEVL", Bytes(100, 0), 0xffffffffu, 1);
  bomb.insert(bomb.end(), c3.begin(), c3.end());
  refused("a LEVL claiming 4 GB inflated from 100 bytes", bomb, ScmDecodeError::CorruptChunk, "LEVL");
  // A CRC mismatch.
  Bytes crc = file;
  crc[ends[1] - 1] ^= 0x40;
  refused("a CRC mismatch", crc, ScmDecodeError::CorruptChunk, "CRC-32");
  // An unknown critical chunk; an unknown ancillary one is skipped.
  refused("an unknown critical chunk", splice(file, ends[1], make_chunk("XTRA", Bytes(5, 1), 5)),
          ScmDecodeError::Unsupported, "XTRA");
  {
    ScmDecoder d;
    const Bytes with_note = splice(file, ends[1], make_chunk("note", Bytes(5, 1), 5));
    CHECK(d.feed(with_note.data(), with_note.size()) == ScmDecoder::Status::Complete);
    check_same_levels(h, d.hierarchy(), h.finest_level());
    test::record_robustness("decoder", kHostile, "an unknown ancillary chunk",
                            decoder_outcome(d) + ": skipped, every level as encoded");
  }
  // Found by the fuzzer: an empty first feed, and a base of two triangles
  // on the same three vertices (each directed edge once, yet refining both
  // would overlap their children).
  {
    ScmDecoder d;
    CHECK(d.feed(nullptr, 0) == ScmDecoder::Status::NeedMore);
    CHECK(d.feed(file) == ScmDecoder::Status::Complete);
    test::record_robustness("decoder", kHostile, "an empty first feed",
                            "NeedMore, then the whole file " + decoder_outcome(d));
  }
  {
    TriangleMesh pillow;
    pillow.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    pillow.triangles = {{0, 1, 2}, {2, 1, 0}};
    CHECK_THROWS_WITH(hierarchy_from_masks(pillow, {}), Catch::Contains("the same three vertices"));
    test::record_robustness("decoder", kHostile, "a base of two triangles on the same three vertices",
                            "refused by hierarchy_from_masks, naming 'the same three vertices'");
  }
  // Bytes after END.
  Bytes tail = file;
  tail.push_back(0);
  refused("a byte after END", tail, ScmDecodeError::TrailingBytes);
  // Rules an independent decoder written from the spec asked to be stated:
  // a tag must start with a letter; an ancillary chunk is not inflated (so
  // bad zlib inside it is no error); nothing may follow a zlib stream in
  // its payload; a stated error is NaN or a distance >= 0.
  refused("a tag not starting with a letter", splice(file, ends[1], make_chunk(" ote", Bytes(5, 1), 5)),
          ScmDecodeError::CorruptChunk);
  {
    ScmDecoder d;
    const Bytes odd = splice(file, ends[1], make_chunk("note", Bytes(5, 1), 50, 1));
    CHECK(d.feed(odd.data(), odd.size()) == ScmDecoder::Status::Complete);
    test::record_robustness("decoder", kHostile, "an ancillary chunk claiming zlib over bytes that are not",
                            decoder_outcome(d) + ": skipped unread");
  }
  {
    // The BASE payload re-deflated with a byte after the stream.
    Bytes raw(1 << 16);
    uLongf n = static_cast<uLongf>(raw.size());
    const Bytes base(file.begin() + static_cast<std::ptrdiff_t>(ends[0]) + 16,
                     file.begin() + static_cast<std::ptrdiff_t>(ends[1]) - 4);
    REQUIRE(uncompress(raw.data(), &n, base.data(), static_cast<uLong>(base.size())) == Z_OK);
    raw.resize(n);
    Bytes z(compressBound(static_cast<uLong>(raw.size())));
    uLongf zn = static_cast<uLongf>(z.size());
    REQUIRE(compress(z.data(), &zn, raw.data(), static_cast<uLong>(raw.size())) == Z_OK);
    z.resize(zn);
    z.push_back(0);
    Bytes trailing(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(ends[0]));
    const Bytes c = make_chunk("BASE", z, static_cast<std::uint32_t>(raw.size()), 1);
    trailing.insert(trailing.end(), c.begin(), c.end());
    refused("a byte after the zlib stream of BASE", trailing, ScmDecodeError::CorruptChunk, "BASE");
    // The same payload with a negative error bound (its first 8 bytes).
    const double minus_one = -1.0;
    std::memcpy(raw.data(), &minus_one, 8);
    Bytes negative(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(ends[0]));
    const Bytes c5 = make_chunk("BASE", raw, static_cast<std::uint32_t>(raw.size()));
    negative.insert(negative.end(), c5.begin(), c5.end());
    refused("a negative error bound", negative, ScmDecodeError::InvalidValue, "BASE");
  }
  // An inconsistent mask: level 1 of a base mesh with one refined triangle
  // is fine, but refining two neighbours of an unrefined one is not. Level
  // 1 refines base triangles 0 and 1 of heightfield_corners only when the
  // closure allows; build a level-1 chunk that refines every other triangle.
  const std::size_t n_base = h.levels[0].triangles.size();
  Bytes levl;
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) levl.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  u32(1);
  levl.insert(levl.end(), 8, 0);  // error 0
  std::vector<std::uint8_t> mask((n_base + 7) / 8, 0);
  for (std::size_t t = 0; t < n_base; t += 2) mask[t / 8] |= static_cast<std::uint8_t>(1u << (t % 8));
  levl.insert(levl.end(), mask.begin(), mask.end());
  Bytes f4(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(ends[1]));
  const Bytes c4 = make_chunk("LEVL", levl, static_cast<std::uint32_t>(levl.size()));
  f4.insert(f4.end(), c4.begin(), c4.end());
  ScmDecoder d;
  CHECK(d.feed(f4.data(), f4.size()) == ScmDecoder::Status::Failed);
  // Either the mask breaks the closure rule, or it is fine and the chunk
  // lacks its coefficients.
  CHECK((d.error_code() == ScmDecodeError::MalformedHierarchy || d.error_code() == ScmDecodeError::CorruptChunk));
  CHECK(d.levels_decoded() == 0);  // the base is still there
  test::record_robustness("decoder", kHostile, "a level 1 mask refining every other base triangle",
                          decoder_outcome(d) + "; " + levels_kept(d.levels_decoded()));

  // Counts beyond the limits: in HEAD, and a level that refines more than
  // a reader allows (which keeps the levels before it).
  refused("a HEAD announcing 22 levels", with_head_byte(8, 22), ScmDecodeError::LimitExceeded, "22 levels");
  refused("a HEAD announcing 0 levels", with_head_byte(8, 0), ScmDecodeError::BadHeader, "0 levels");
  {
    ScmLimits few;
    few.max_base_triangles = 4;
    refused("more base triangles than max_base_triangles (4)", file, ScmDecodeError::LimitExceeded, "HEAD", few);
    ScmLimits small;
    small.max_triangles_per_level = 4 * h.levels[0].triangles.size() - 1;
    ScmDecoder limited(small);
    CHECK(limited.feed(file) == ScmDecoder::Status::Failed);
    CHECK(limited.error_code() == ScmDecodeError::LimitExceeded);
    CHECK(limited.levels_decoded() == 0);
    test::record_robustness("limits", kOverLimits, "level 1 over max_triangles_per_level",
                            decoder_outcome(limited) + "; " + levels_kept(limited.levels_decoded()));
  }
  // Chunks out of order: a second BASE, END too early.
  {
    const Bytes base(file.begin() + static_cast<std::ptrdiff_t>(ends[0]),
                     file.begin() + static_cast<std::ptrdiff_t>(ends[1]));
    refused("a second BASE", splice(file, ends[1], base), ScmDecodeError::MalformedHierarchy, "BASE");
    Bytes early(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(ends[1]));
    const Bytes end = make_chunk("END ", {}, 0);
    early.insert(early.end(), end.begin(), end.end());
    refused("END before the levels", early, ScmDecodeError::MalformedHierarchy, "END");
  }
}

TEST_CASE("read_scm reports each class of fault in its code", "[format]") {
  const ScmHierarchy h = remesh_of("heightfield_corners.obj", true);
  const Bytes file = encode_scm(h);
  const std::vector<std::size_t> ends = chunk_ends(file);
  const test::TempDir scratch("scm_codes_");
  const std::string path = scratch.file("f.scm");
  auto read_bytes = [&](const Bytes& bytes) {
    std::FILE* out = std::fopen(path.c_str(), "wb");
    REQUIRE(out);
    // fwrite of no bytes from an empty vector's null data() is undefined (UBSan says so).
    REQUIRE((bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size()));
    std::fclose(out);
    return read_scm(path);
  };
  const ScmFile whole = read_bytes(file);
  CHECK(whole.status == ScmDecoder::Status::Complete);
  CHECK(whole.error_code == ScmDecodeError::None);
  // An empty file is no prefix of a .scm file: bad magic, not truncated.
  const ScmFile empty = read_bytes(Bytes{});
  CHECK(empty.status == ScmDecoder::Status::Failed);
  CHECK(empty.error_code == ScmDecodeError::BadMagic);
  // What read_scm said of a damaged file, and the levels it kept.
  const char* const damaged = "a damaged .scm read with read_scm";
  auto said = [](const ScmFile& f) {
    return std::string(to_string(f.error_code)) +
           (f.error.empty() ? "" : ": '" + scm::test::record_excerpt(f.error) + "'") + "; " +
           levels_kept(f.hierarchy.finest_level());
  };
  test::record_robustness("decoder", damaged, "an empty file", said(empty));
  // Every other prefix: Truncated, with the levels it holds.
  std::size_t lengths = 0, truncated = 0;
  for (std::size_t n = 1; n < file.size(); n += 7) {
    INFO("prefix of " << n << " bytes");
    const ScmFile f = read_bytes(Bytes(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(n)));
    CHECK(f.status == ScmDecoder::Status::NeedMore);
    CHECK(f.error_code == ScmDecodeError::Truncated);
    ++lengths;
    if (f.error_code == ScmDecodeError::Truncated) ++truncated;
  }
  test::record_robustness("decoder", damaged,
                          "every 7th truncation of an adaptive .scm (" + std::to_string(lengths) + " lengths)",
                          std::to_string(truncated) + " of " + std::to_string(lengths) +
                              " reported as Truncated with the levels they hold; 0 crashes");
  const ScmFile cut = read_bytes(Bytes(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(ends[2])));
  CHECK(cut.error_code == ScmDecodeError::Truncated);
  CHECK(cut.hierarchy.finest_level() == 1);
  test::record_robustness("decoder", damaged, "cut after LEVL 1", said(cut));
  Bytes extra = file;
  extra.push_back(0);
  const ScmFile trailing = read_bytes(extra);
  CHECK(trailing.status == ScmDecoder::Status::Failed);
  CHECK(trailing.error_code == ScmDecodeError::TrailingBytes);
  CHECK(trailing.hierarchy.finest_level() == h.finest_level());  // every level is still there
  test::record_robustness("decoder", damaged, "a byte after END", said(trailing));
  Bytes flipped = file;
  flipped[ends[3] - 9] ^= 1;  // in the payload of LEVL 2
  const ScmFile corrupt = read_bytes(flipped);
  CHECK(corrupt.error_code == ScmDecodeError::CorruptChunk);
  CHECK(corrupt.hierarchy.finest_level() == 1);
  CHECK_THAT(corrupt.error, Catch::Contains("LEVL"));
  test::record_robustness("decoder", damaged, "a flipped bit in the payload of LEVL 2", said(corrupt));
  const ScmFile ply = read_bytes(Bytes{'P', 'L', 'Y'});
  CHECK(ply.error_code == ScmDecodeError::BadMagic);
  test::record_robustness("decoder", damaged, "not a .scm: 'PLY'", said(ply));
}

TEST_CASE("The reference files in tests/data decode to their expected meshes", "[format]") {
  const std::string dir = std::string(SCM_TEST_DATA) + "/scm/";
  // Lossless adaptive; quantized in local frames with a tangent shift; 3.1
  // with baked texture coordinates, normals, colours and a material.
  for (const std::string name : {"heightfield_corners_2pct", "heightfield_corners_q11_t1", "textured_cap_q12"}) {
    const ScmFile f = read_scm(dir + name + ".scm");
    REQUIRE(f.status == ScmDecoder::Status::Complete);
    if (name == "textured_cap_q12") {
      CHECK(f.header.version_minor == 1);
      CHECK(f.header.has_colors());
      CHECK(f.attributes.colors.size() == f.hierarchy.positions.size());
      REQUIRE(f.material.has_value());
      REQUIRE(f.material->material.base_color.present());
      // The image is the one the textured OBJ of a level refers to.
      const std::string png = test::read_bytes(dir + name + "_level0_basecolor.png");
      CHECK(f.material->images[0].bytes == std::vector<std::uint8_t>(png.begin(), png.end()));
    }
    for (int l = 0; l <= f.hierarchy.finest_level(); ++l) {
      INFO(name << " level " << l);
      const RawMesh expected = read_raw_mesh(dir + name + "_level" + std::to_string(l) + ".obj");
      const TriangleMesh got = f.hierarchy.level_mesh(l);
      REQUIRE(got.points.size() == expected.points.size());
      for (std::size_t v = 0; v < got.points.size(); ++v) CHECK(got.points[v] == expected.points[v]);
      REQUIRE(got.triangles.size() == expected.faces.size());
      for (std::size_t t = 0; t < got.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) CHECK(got.triangles[t][k] == expected.faces[t][k]);
    }
  }
}

TEST_CASE("A quantized .scm file keeps every coordinate within half a step", "[format]") {
  for (bool adaptive : {false, true})
    for (bool local_frame : {false, true})
      for (ScmPredictor predictor : {ScmPredictor::Butterfly, ScmPredictor::Midpoint})
        for (int bits : {8, 12, 16}) {
          INFO((adaptive ? "adaptive" : "uniform")
               << ", " << bits << " bits" << (local_frame ? ", local frame" : "")
               << (predictor == ScmPredictor::Butterfly ? ", butterfly" : ", midpoint"));
          const ScmHierarchy h = remesh_of("heightfield_corners.obj", adaptive);
          ScmEncodeOptions o;
          o.quantization_bits = bits;
          o.local_frame = local_frame;
          o.predictor = predictor;
          const Bytes file = encode_scm(h, o);
          ScmDecoder d;
          REQUIRE(decode(file, d) == ScmDecoder::Status::Complete);
          const ScmHierarchy& q = d.hierarchy();
          REQUIRE(q.finest_level() == h.finest_level());
          CHECK(adaptivity_masks(q) == adaptivity_masks(h));
          for (int l = 0; l <= h.finest_level(); ++l) CHECK(q.level_mesh(l).triangles == h.level_mesh(l).triangles);
          // The step: the largest extent over 2^bits - 1, the same on every level.
          const double step = d.level_step()[0];
          double largest = 0.0;
          for (int k = 0; k < 3; ++k) largest = std::max(largest, d.header().bbox_max[k] - d.header().bbox_min[k]);
          CHECK(step == Approx(largest / ((1 << bits) - 1)));
          // Half a step per coordinate of the frame: in x, y, z directly; in a
          // local frame, sqrt(3)/2 steps in length.
          double worst = 0.0, worst_length = 0.0;
          for (std::size_t v = 0; v < h.positions.size(); ++v) {
            worst_length = std::max(worst_length, (q.positions[v] - h.positions[v]).norm());
            for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(q.positions[v][k] - h.positions[v][k]));
          }
          if (local_frame) CHECK(worst_length <= std::sqrt(0.75) * step * (1 + 1e-9));
          else CHECK(worst <= 0.5 * step * (1 + 1e-9));
          CHECK(worst > 0.0);
          CHECK(d.header().position_coding == (local_frame ? 2 : 1));
          // Fewer bits, fewer bytes than lossless.
          CHECK(file.size() < encode_scm(h).size());
          // Each level stores as few byte planes as its residuals need: its raw
          // size is 21 + mask + 3 k N with k the bytes of its largest zigzag
          // value, and the finest level's are a few steps, so k < 4 there.
          for (const ScmChunkInfo& c : d.chunks()) {
            if (c.tag != "LEVL") continue;
            const ScmLevel& L = q.levels[c.level];
            const std::size_t n_new = L.n_vertices - L.first_new_vertex;
            const std::size_t mask = (q.levels[c.level - 1].triangles.size() + 7) / 8;
            const std::size_t k = (c.raw_bytes - 21 - mask) / (3 * n_new);
            CHECK(c.raw_bytes == 21 + mask + 3 * k * n_new);
            CHECK((k >= 1 && k <= 4));
            if (c.level == q.finest_level() && bits <= 12) CHECK(k < 4);
          }
        }
}

TEST_CASE("A step per level keeps each level's coordinates within half its own step", "[format]") {
  for (bool local_frame : {false, true}) {
    INFO((local_frame ? "local frame" : "xyz"));
    const ScmHierarchy h = remesh_of("heightfield_corners.obj", false);
    ScmEncodeOptions o;
    o.quantization_bits = 16;
    o.local_frame = local_frame;
    // Coarse levels on coarse grids, doubling per level as the schedule does.
    for (int l = 0; l <= h.finest_level(); ++l) o.level_steps.push_back(1e-3 * std::ldexp(1.0, h.finest_level() - l));
    const Bytes file = encode_scm(h, o);
    ScmDecoder d;
    REQUIRE(decode(file, d) == ScmDecoder::Status::Complete);
    REQUIRE(d.level_step() == o.level_steps);
    const ScmHierarchy& q = d.hierarchy();
    for (int l = 0; l <= h.finest_level(); ++l) {
      const ScmLevel& L = q.levels[l];
      double worst = 0.0;
      for (std::size_t v = l == 0 ? 0 : L.first_new_vertex; v < L.n_vertices; ++v)
        worst = std::max(worst, (q.positions[v] - h.positions[v]).norm());
      INFO("level " << l << ": worst " << worst << ", step " << o.level_steps[l]);
      CHECK(worst <= std::sqrt(0.75) * o.level_steps[l] * (1 + 1e-9));
    }
    // Coarser grids on the coarse levels, fewer bytes than the finest step everywhere.
    ScmEncodeOptions one = o;
    one.level_steps.assign(o.level_steps.size(), o.level_steps.back());
    CHECK(file.size() < encode_scm(h, one).size());
  }
  // Refused: a count that does not match, a step that is not positive, lossless positions.
  const ScmHierarchy h = remesh_of("heightfield_corners.obj", false);
  ScmEncodeOptions bad;
  bad.quantization_bits = 12;
  bad.level_steps = {1e-3};
  CHECK_THROWS_AS(encode_scm(h, bad), Error);
  bad.level_steps.assign(h.levels.size(), 1e-3);
  bad.level_steps[1] = 0.0;
  CHECK_THROWS_AS(encode_scm(h, bad), Error);
  bad.level_steps.assign(h.levels.size(), 1e-3);
  bad.quantization_bits = 0;
  CHECK_THROWS_AS(encode_scm(h, bad), Error);
}

TEST_CASE("Per-level steps from the levels' errors: a fraction of each, doubling at most per level", "[format]") {
  // Errors falling by 4 per level: the doubling cap binds below the finest.
  const std::vector<double> rms{1.6, 0.4, 0.1, 0.025};
  const std::vector<double> steps = level_steps_from_errors(rms, 1e-4, 0.5);
  REQUIRE(steps.size() == 4);
  CHECK(steps[3] == Approx(0.0125));
  CHECK(steps[2] == Approx(0.025));
  CHECK(steps[1] == Approx(0.05));
  CHECK(steps[0] == Approx(0.1));
  // Errors falling slowly: each level's own fraction.
  const std::vector<double> slow = level_steps_from_errors({0.3, 0.2, 0.15}, 1e-4, 0.5);
  CHECK(slow[0] == Approx(0.15));
  CHECK(slow[1] == Approx(0.1));
  CHECK(slow[2] == Approx(0.075));
  // The floor: no step below the grid.
  CHECK(level_steps_from_errors({0.0, 0.0}, 0.01, 0.5) == std::vector<double>{0.01, 0.01});
  CHECK_THROWS_AS(level_steps_from_errors({}, 0.01), Error);
  CHECK_THROWS_AS(level_steps_from_errors({0.1}, 0.0), Error);
  CHECK_THROWS_AS(level_steps_from_errors({std::nan("")}, 0.01), Error);
}

TEST_CASE("Every deflated chunk is a zlib stream zlib inflates, no longer than zlib's own level 9", "[format]") {
  // The writer keeps the smallest of several compressors (zlib's
  // strategies and libdeflate): whichever wins, any RFC 1950 inflater must
  // read it, and it may not lose to plain compress2.
  for (bool quantized : {false, true})
    for (bool adaptive : {false, true}) {
      INFO((quantized ? "11 bits" : "lossless") << (adaptive ? ", adaptive" : ", uniform"));
      ScmEncodeOptions o;
      o.quantization_bits = quantized ? 11 : 0;
      o.local_frame = quantized;
      const Bytes file = encode_scm(remesh_of("heightfield_corners.obj", adaptive), o);
      ScmDecoder d;
      REQUIRE(decode(file, d) == ScmDecoder::Status::Complete);
      int deflated = 0;
      for (const ScmChunkInfo& c : d.chunks()) {
        if (file[c.offset + 4] != 1) continue;
        ++deflated;
        INFO("chunk " << c.tag << " at " << c.offset);
        const std::uint8_t* stored = file.data() + c.offset + 16;
        const std::size_t stored_size = c.file_bytes - 20;
        Bytes raw(c.raw_bytes + 1);
        uLongf n = static_cast<uLongf>(raw.size());
        REQUIRE(uncompress(raw.data(), &n, stored, static_cast<uLong>(stored_size)) == Z_OK);
        REQUIRE(n == c.raw_bytes);
        Bytes plain(compressBound(static_cast<uLong>(n)));
        uLongf plain_size = static_cast<uLongf>(plain.size());
        REQUIRE(compress2(plain.data(), &plain_size, raw.data(), n, 9) == Z_OK);
        CHECK(stored_size <= plain_size);
      }
      CHECK(deflated >= 2);  // BASE and at least one LEVL
    }
}

TEST_CASE("A tangent shift codes the tangential residuals on a coarser step, within its bound", "[format]") {
  for (bool adaptive : {false, true}) {
    const ScmHierarchy h = remesh_of("heightfield_corners.obj", adaptive);
    ScmEncodeOptions o;
    o.quantization_bits = 12;
    o.local_frame = true;
    const Bytes unshifted = encode_scm(h, o);
    std::size_t previous_size = unshifted.size();
    double previous_worst = 0.0;
    for (int shift = 0; shift <= 3; ++shift) {
      INFO((adaptive ? "adaptive" : "uniform") << ", tangent shift " << shift);
      o.tangent_shift = shift;
      const Bytes file = encode_scm(h, o);
      if (shift == 0) CHECK(file == unshifted);  // the default is no shift
      ScmDecoder d;
      REQUIRE(decode(file, d) == ScmDecoder::Status::Complete);
      CHECK(d.header().tangent_shift == shift);
      const ScmHierarchy& q = d.hierarchy();
      CHECK(adaptivity_masks(q) == adaptivity_masks(h));
      // Half a step along the normal, half of 2^shift steps along each
      // tangent: |error| <= sqrt(2 4^shift + 1) / 2 steps.
      const double step = d.level_step()[0];
      const double tangential = std::ldexp(step, shift);
      const double bound = 0.5 * std::sqrt(2 * tangential * tangential + step * step);
      double worst = 0.0;
      for (std::size_t v = 0; v < h.positions.size(); ++v)
        worst = std::max(worst, (q.positions[v] - h.positions[v]).norm());
      CHECK(worst <= bound * (1 + 1e-9));
      // Each shift uses its coarser grid (errors beyond the previous bound's
      // reach are there) and pays fewer bytes for it.
      if (shift > 0) {
        CHECK(worst > previous_worst);
        CHECK(file.size() < previous_size);
      }
      previous_worst = worst;
      previous_size = file.size();
    }
    o.tangent_shift = ScmHeader::kMaxTangentShift + 1;
    CHECK_THROWS_AS(encode_scm(h, o), Error);
  }
}

TEST_CASE("Every disk of the shared corpus round-trips through .scm, uniform and adaptive", "[format][corpus]") {
  for (const std::string& name : test::shared_disk_meshes()) {
    const auto path = test::shared_corpus_file(name);
    SKIP_WITHOUT_SHARED_CORPUS(path, name);
    const TriangleMesh input = require_disk(read_raw_mesh(*path));
    for (bool adaptive : {false, true}) {
      INFO(name << (adaptive ? " adaptive at 0.5%" : " uniform level 4"));
      RemeshOptions o;
      o.refine.levels = 4;
      o.refine.adaptive = adaptive;
      o.refine.max_error = 0.005 * bbox_diagonal(input);
      const ScmHierarchy h = remesh(input, o).remesh.hierarchy;
      ScmDecoder lossless;
      const Bytes file = encode_scm(h);
      REQUIRE(decode(file, lossless) == ScmDecoder::Status::Complete);
      check_same_levels(h, lossless.hierarchy(), h.finest_level());
      ScmEncodeOptions q;
      q.quantization_bits = 14;
      q.local_frame = false;  // x, y, z: each coordinate within half a step
      ScmDecoder quantized;
      const Bytes qfile = encode_scm(h, q);
      REQUIRE(decode(qfile, quantized) == ScmDecoder::Status::Complete);
      const double step = quantized.level_step()[0];
      double worst = 0.0;
      for (std::size_t v = 0; v < h.positions.size(); ++v)
        for (int k = 0; k < 3; ++k)
          worst = std::max(worst, std::abs(quantized.hierarchy().positions[v][k] - h.positions[v][k]));
      CHECK(worst <= 0.5 * step * (1 + 1e-9));
      WARN(name << (adaptive ? " adaptive" : " uniform") << ": " << h.positions.size() << " vertices, " << file.size()
                << " bytes lossless, " << qfile.size() << " bytes at 14 bits");
    }
  }
}

namespace {

// Attributes that are smooth functions of position, so midpoint prediction
// has something to predict; normals of unit length.
VertexAttributes attributes_of(const ScmHierarchy& h) {
  VertexAttributes a;
  for (const Vec3& p : h.positions) {
    a.texcoords.push_back(Vec2(0.01 * p[0] + 0.3, 0.02 * p[1] - 0.001 * p[2]));
    a.normals.push_back(Vec3(std::sin(0.05 * p[0]), std::cos(0.05 * p[0]), 0.2).normalized());
  }
  return a;
}

}  // namespace

TEST_CASE("Per-vertex attributes come back with their levels, exact or within half a step", "[format]") {
  for (bool adaptive : {false, true}) {
    const ScmHierarchy h = remesh_of("heightfield_corners.obj", adaptive);
    const VertexAttributes a = attributes_of(h);
    INFO((adaptive ? "adaptive" : "uniform"));
    // Lossless: bit for bit.
    ScmDecoder lossless;
    const Bytes file = encode_scm(h, {}, a);
    REQUIRE(decode(file, lossless) == ScmDecoder::Status::Complete);
    CHECK(lossless.header().has_texcoords());
    CHECK(lossless.header().has_normals());
    check_same_levels(h, lossless.hierarchy(), h.finest_level());
    CHECK(lossless.attributes().texcoords == a.texcoords);
    CHECK(lossless.attributes().normals == a.normals);
    // Quantized: within half of each attribute's step, per component.
    ScmEncodeOptions o;
    o.quantization_bits = 12;
    o.local_frame = false;
    o.texcoord_bits = 10;
    o.normal_bits = 8;
    ScmDecoder quantized;
    const Bytes qfile = encode_scm(h, o, a);
    REQUIRE(decode(qfile, quantized) == ScmDecoder::Status::Complete);
    double uv_lo[2] = {1e300, 1e300}, uv_hi[2] = {-1e300, -1e300};
    for (const Vec2& t : a.texcoords)
      for (int c = 0; c < 2; ++c) uv_lo[c] = std::min(uv_lo[c], t[c]), uv_hi[c] = std::max(uv_hi[c], t[c]);
    const double uv_step = std::max(uv_hi[0] - uv_lo[0], uv_hi[1] - uv_lo[1]) / 1023.0;
    const double normal_step = 2.0 / 255.0;
    double uv_worst = 0.0, normal_worst = 0.0;
    REQUIRE(quantized.attributes().texcoords.size() == h.positions.size());
    for (std::size_t v = 0; v < h.positions.size(); ++v) {
      for (int c = 0; c < 2; ++c)
        uv_worst = std::max(uv_worst, std::abs(quantized.attributes().texcoords[v][c] - a.texcoords[v][c]));
      for (int c = 0; c < 3; ++c)
        normal_worst = std::max(normal_worst, std::abs(quantized.attributes().normals[v][c] - a.normals[v][c]));
    }
    CHECK(uv_worst <= 0.5 * uv_step * (1 + 1e-9));
    CHECK(uv_worst > 0.0);
    CHECK(normal_worst <= 0.5 * normal_step * (1 + 1e-9));
    // Attributes cost bytes, and fewer when quantized.
    CHECK(file.size() > encode_scm(h).size());
    CHECK(qfile.size() < file.size());
    // A prefix: the attributes of exactly the levels it holds.
    const std::vector<std::size_t> ends = chunk_ends(qfile);
    for (std::size_t cut = 2; cut < ends.size(); ++cut) {
      ScmDecoder d;
      d.feed(qfile.data(), ends[cut - 1]);
      const std::size_t n = d.hierarchy().positions.size();
      CHECK(d.attributes().texcoords.size() == n);
      CHECK(d.attributes().normals.size() == n);
      for (std::size_t v = 0; v < n; ++v) CHECK(d.attributes().texcoords[v] == quantized.attributes().texcoords[v]);
    }
  }
}

TEST_CASE("Attributes that do not fit the hierarchy are refused before anything is written", "[format]") {
  const ScmHierarchy h = remesh_of("heightfield_corners.obj", false);
  VertexAttributes a = attributes_of(h);
  a.texcoords.pop_back();
  CHECK(error_code_of([&] { encode_scm(h, {}, a); }) == ErrorCode::InvalidArgument);
  a = attributes_of(h);
  a.normals[3][1] = std::nan("");
  CHECK(error_code_of([&] { encode_scm(h, {}, a); }) == ErrorCode::InvalidArgument);
}

TEST_CASE("Every single flipped bit of a file with attributes is detected", "[format]") {
  const ScmHierarchy h = remesh_of("tiny_square.obj", false);
  ScmEncodeOptions o;
  o.quantization_bits = 10;
  o.local_frame = false;
  const Bytes file = encode_scm(h, o, attributes_of(h));
  ScmDecoder whole;
  REQUIRE(decode(file, whole) == ScmDecoder::Status::Complete);
  std::size_t complete = 0, flips = 0;
  for (std::size_t bit = 0; bit < 8 * file.size(); ++bit) {
    ++flips;
    Bytes flipped = file;
    flipped[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    ScmDecoder d;
    if (decode(flipped, d) == ScmDecoder::Status::Complete) ++complete;
  }
  CHECK(complete == 0);
  test::record_robustness(
      "decoder", "a flipped bit in a .scm",
      "every single-bit flip of a quantized .scm with attributes (" + std::to_string(flips) + " flips)",
      std::to_string(complete) + " decoded as complete; 0 crashes");
}

TEST_CASE("A Draco-coded base mesh decodes to the same hierarchy as the plain one", "[format]") {
  if (!scm_draco_available()) {
    // A library built without Draco: Smallest is Plain, Draco is refused.
    const ScmHierarchy h = remesh_of("heightfield_corners.obj", true);
    ScmEncodeOptions plain, draco, smallest;
    plain.quantization_bits = draco.quantization_bits = smallest.quantization_bits = 12;
    plain.base_coding = ScmBaseCoding::Plain;
    draco.base_coding = ScmBaseCoding::Draco;
    CHECK(encode_scm(h, smallest) == encode_scm(h, plain));
    CHECK(error_code_of([&] { encode_scm(h, draco); }) == ErrorCode::InvalidArgument);
    return;
  }
  for (const char* name : {"heightfield_corners.obj", "cone_patch.obj"}) {
    INFO(name);
    const ScmHierarchy h = remesh_of(name, true);
    ScmEncodeOptions plain, draco, smallest;
    plain.quantization_bits = draco.quantization_bits = smallest.quantization_bits = 12;
    plain.local_frame = draco.local_frame = smallest.local_frame = false;
    plain.base_coding = ScmBaseCoding::Plain;
    draco.base_coding = ScmBaseCoding::Draco;
    const Bytes a = encode_scm(h, plain), b = encode_scm(h, draco), c = encode_scm(h, smallest);
    ScmDecoder da, db, dc;
    REQUIRE(decode(a, da) == ScmDecoder::Status::Complete);
    REQUIRE(decode(b, db) == ScmDecoder::Status::Complete);
    REQUIRE(decode(c, dc) == ScmDecoder::Status::Complete);
    CHECK_FALSE(da.header().draco_base());
    CHECK(db.header().draco_base());
    CHECK(db.hierarchy().positions == da.hierarchy().positions);
    CHECK(adaptivity_masks(db.hierarchy()) == adaptivity_masks(da.hierarchy()));
    for (int l = 0; l <= h.finest_level(); ++l)
      CHECK(db.hierarchy().level_mesh(l).triangles == h.level_mesh(l).triangles);
    // Smallest is the smaller of the two.
    CHECK(c.size() == std::min(a.size(), b.size()));
    // Only the base differs: every later chunk is the same bytes.
    CHECK(b.size() - chunk_ends(b)[1] == a.size() - chunk_ends(a)[1]);
    // Every flipped bit of the Draco chunk is caught.
    const std::vector<std::size_t> ends = chunk_ends(b);
    std::size_t complete = 0, flips = 0, past_header = 0, corrupt = 0;
    for (std::size_t bit = 8 * ends[0]; bit < 8 * ends[1]; ++bit) {
      ++flips;
      Bytes flipped = b;
      flipped[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      ScmDecoder d;
      if (decode(flipped, d) != ScmDecoder::Status::Failed) ++complete;
      // Past the chunk header, only the CRC-32 can tell.
      if (bit >= 8 * (ends[0] + 16)) {
        CHECK(d.error_code() == ScmDecodeError::CorruptChunk);
        ++past_header;
        if (d.error_code() == ScmDecodeError::CorruptChunk) ++corrupt;
      }
    }
    CHECK(complete == 0);
    test::record_robustness("decoder", "a flipped bit in a .scm",
                            std::string("every single-bit flip of the Draco BASE chunk of ") + name + " (" +
                                std::to_string(flips) + " flips)",
                            std::to_string(flips - complete) + " of " + std::to_string(flips) +
                                " Failed; past the chunk header " + std::to_string(corrupt) + " of " +
                                std::to_string(past_header) + " CorruptChunk (the CRC-32); 0 crashes");
  }
  ScmEncodeOptions lossless;
  lossless.base_coding = ScmBaseCoding::Draco;
  CHECK(error_code_of([&] { encode_scm(remesh_of("tiny_square.obj", false), lossless); }) ==
        ErrorCode::InvalidArgument);
}
