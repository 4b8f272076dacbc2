// The .scm reader: a streaming decoder of HEAD, BASE, LEVL and END
// (format-spec/README.md) that checks every size before it allocates and
// reports each fault with its class (ScmDecodeError).
#include "scm/format/scm_decode.h"

#include "format/attribute_coding.h"
#include "format/byte_layout.h"
#include "format/decode_failure.h"
#include "format/deflate.h"
#include "format/draco_base.h"
#include "format/material_chunk.h"
#include "format/prediction.h"
#include "scm/core/error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace scm {

namespace {

using E = ScmDecodeError;

// A level's stated error: NaN (unknown), or a finite distance >= 0.
double checked_error(double error, const std::string& chunk) {
  if (!std::isnan(error) && !(error >= 0.0 && std::isfinite(error)))
    decode_failure(E::InvalidValue, chunk + ": the error bound is neither unknown (NaN) nor a distance >= 0");
  return error;
}

// A level's quantization step: positive and finite.
double checked_step(double step, const std::string& chunk) {
  if (!(step > 0.0 && std::isfinite(step)))
    decode_failure(E::InvalidValue, chunk + ": the quantization step is not a positive number");
  return step;
}

// Takes the finest level back off a hierarchy that HierarchyBuilder has
// just extended (its builder cannot go on after this).
void drop_finest_level(ScmHierarchy& h) {
  h.levels.pop_back();
  ScmLevel& L = h.levels.back();
  std::fill(L.refined.begin(), L.refined.end(), 0);
  L.green_splits.reset();
  h.positions.resize(L.n_vertices);
  h.on_boundary.resize(L.n_vertices);
}

const ScmHierarchy kNoLevels;

// The HEAD payload, checked field by field against the format and `limits`.
ScmHeader decode_header(const std::uint8_t* data, std::size_t size, const ScmLimits& limits) {
  Reader r{data, size, "HEAD"};
  ScmHeader h;
  h.version_major = r.u16();
  h.version_minor = r.u16();
  if (h.version_major != kScmVersionMajor)
    decode_failure(E::UnsupportedVersion, "format version " + std::to_string(h.version_major) + "." +
                                              std::to_string(h.version_minor) + ": this reader reads version " +
                                              std::to_string(kScmVersionMajor) + ".x only");
  h.flags = r.u32();
  if (h.flags & ~(ScmHeader::kTexcoords | ScmHeader::kNormals | ScmHeader::kDracoBase | ScmHeader::kColors))
    decode_failure(E::BadHeader, "HEAD: unknown flags " + hex(h.flags));
  h.level_count = r.u32();
  h.base_vertices = r.u32();
  h.base_triangles = r.u32();
  for (int k = 0; k < 3; ++k) h.bbox_min[k] = r.f64();
  for (int k = 0; k < 3; ++k) h.bbox_max[k] = r.f64();
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(h.bbox_min[k]) || !std::isfinite(h.bbox_max[k]) || h.bbox_min[k] > h.bbox_max[k])
      decode_failure(E::InvalidValue,
                     "HEAD: the bounding box is not finite with min <= max (axis " + std::to_string(k) + ")");
  h.units = r.u8();
  const std::uint8_t coding = r.u8();
  if (coding != kPositionsLosslessXor && coding != kPositionsQuantizedXyz && coding != kPositionsQuantizedLocalFrame)
    decode_failure(E::BadHeader, "HEAD: unknown position coding " + std::to_string(coding));
  h.position_coding = coding;
  h.predictor = r.u8();
  if (h.predictor != kPredictorMidpoint && h.predictor != kPredictorButterfly)
    decode_failure(E::BadHeader, "HEAD: unknown predictor " + std::to_string(h.predictor));
  h.tangent_shift = r.u8();
  if (h.tangent_shift != 0 && coding != kPositionsQuantizedLocalFrame)
    decode_failure(E::BadHeader, "HEAD: a tangent shift (byte 71) without position coding 2");
  if (h.tangent_shift > ScmHeader::kMaxTangentShift)
    decode_failure(E::BadHeader, "HEAD: tangent shift " + std::to_string(h.tangent_shift) + " (0 to " +
                                     std::to_string(ScmHeader::kMaxTangentShift) + " allowed)");
  if (h.level_count < 1 || h.level_count > limits.max_levels)
    decode_failure(
        h.level_count < 1 ? E::BadHeader : E::LimitExceeded,
        "HEAD: " + std::to_string(h.level_count) + " levels (1 to " + std::to_string(limits.max_levels) + " allowed)");
  if (h.base_vertices < 3 || h.base_vertices > limits.max_base_vertices || h.base_triangles < 1 ||
      h.base_triangles > limits.max_base_triangles)
    decode_failure(h.base_vertices < 3 || h.base_triangles < 1 ? E::BadHeader : E::LimitExceeded,
                   "HEAD: a base mesh of " + std::to_string(h.base_vertices) + " vertices and " +
                       std::to_string(h.base_triangles) + " triangles is beyond the limits");
  return h;
}

}  // namespace

const char* to_string(ScmDecodeError code) {
  switch (code) {
    case E::None: return "None";
    case E::BadMagic: return "BadMagic";
    case E::UnsupportedVersion: return "UnsupportedVersion";
    case E::Unsupported: return "Unsupported";
    case E::BadHeader: return "BadHeader";
    case E::CorruptChunk: return "CorruptChunk";
    case E::Truncated: return "Truncated";
    case E::LimitExceeded: return "LimitExceeded";
    case E::MalformedHierarchy: return "MalformedHierarchy";
    case E::InvalidValue: return "InvalidValue";
    case E::TrailingBytes: return "TrailingBytes";
    case E::Spent: return "Spent";
  }
  return "?";
}

double ScmHeader::diagonal() const {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) d2 += (bbox_max[k] - bbox_min[k]) * (bbox_max[k] - bbox_min[k]);
  return std::sqrt(d2);
}

ScmDecoder::ScmDecoder(ScmLimits limits) : limits_(limits) {}

const ScmHierarchy& ScmDecoder::hierarchy() const { return builder_ ? builder_->hierarchy() : kNoLevels; }

ScmHierarchy ScmDecoder::take_hierarchy() {
  ScmHierarchy h = builder_ ? builder_->take() : ScmHierarchy{};
  builder_.reset();
  fail(E::Spent, "the decoded levels were taken out of this decoder");
  return h;
}

void ScmDecoder::fail(ScmDecodeError code, const std::string& why) {
  status_ = Status::Failed;
  error_code_ = code;
  error_ = why;
}

ScmDecoder::Status ScmDecoder::feed(const std::uint8_t* data, std::size_t size) {
  if (status_ != Status::NeedMore) {
    if (status_ == Status::Complete && size > 0)
      fail(E::TrailingBytes,
           "bytes after the END chunk at offset " + std::to_string(consumed_) + " (nothing may follow END)");
    return status_;
  }
  // Whole chunks are decoded straight from the caller's bytes; only the
  // start of an incomplete one waits in buffer_ for the rest.
  const bool buffered = !buffer_.empty();
  if (buffered) buffer_.insert(buffer_.end(), data, data + size);
  const std::uint8_t* p = buffered ? buffer_.data() : data;
  std::size_t n = buffered ? buffer_.size() : size;
  auto keep_rest = [&]() {
    if (buffered) buffer_.erase(buffer_.begin(), buffer_.begin() + (p - buffer_.data()));
    else buffer_.assign(p, p + n);
  };
  if (!has_magic_) {
    const std::size_t m = std::min(n, sizeof(kMagic));
    if (m > 0 && std::memcmp(p, kMagic, m) != 0) {
      fail(E::BadMagic, "not a .scm file: bad magic (the first 8 bytes must be 89 53 43 4d 0d 0a 1a 0a)");
      return status_;
    }
    if (n < sizeof(kMagic)) {
      keep_rest();
      return status_;
    }
    p += sizeof(kMagic), n -= sizeof(kMagic);
    consumed_ += sizeof(kMagic);
    has_magic_ = true;
  }
  try {
    while (status_ == Status::NeedMore) {
      const std::size_t used = parse_chunk(p, n);
      if (used == 0) break;
      p += used, n -= used;
    }
  } catch (const ScmDecodeFailure& e) {
    fail(e.code(), e.what());
  } catch (const Error& e) {  // a check of the library's own (none expected: each is translated where it is met)
    fail(E::MalformedHierarchy, e.what());
  }
  if (status_ == Status::Complete && n > 0)
    fail(E::TrailingBytes,
         "bytes after the END chunk at offset " + std::to_string(consumed_) + " (nothing may follow END)");
  if (status_ == Status::NeedMore) keep_rest();
  else buffer_.clear();
  return status_;
}

std::size_t ScmDecoder::parse_chunk(const std::uint8_t* data, std::size_t size) {
  if (size < kChunkHeaderBytes) return 0;
  const ChunkHeader c = read_chunk_header(data);
  const std::string& tag = c.tag;
  const std::uint32_t stored_size = c.stored_size, raw_size = c.raw_size;
  const std::string where = "chunk '" + tag + "' at offset " + std::to_string(consumed_);
  auto letter = [](char ch) { return (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z'); };
  for (char ch : tag)
    if (!(letter(ch) || ch == ' ') || !letter(tag[0]))
      decode_failure(E::CorruptChunk, where + ": not a chunk tag (file corrupt or not .scm)");
  if (c.codec > kCodecZlib) decode_failure(E::CorruptChunk, where + ": unknown codec " + std::to_string(c.codec));
  if (c.reserved[0] || c.reserved[1] || c.reserved[2])
    decode_failure(E::CorruptChunk, where + ": reserved header bytes are not zero");
  if (c.codec == kCodecStored && stored_size != raw_size)
    decode_failure(E::CorruptChunk, where + ": stored chunk with different stored and raw sizes");

  // Every size is checked against what the chunk can hold before anything
  // is allocated or inflated (no decompression bombs).
  const bool critical = tag[0] >= 'A' && tag[0] <= 'Z';
  std::uint64_t max_raw = limits_.max_chunk_bytes;
  if (!has_header_ && tag != "HEAD") decode_failure(E::BadHeader, where + ": the first chunk must be HEAD");
  if (tag == "HEAD") {
    if (has_header_) decode_failure(E::BadHeader, where + ": a second HEAD");
    if (c.codec != kCodecStored) decode_failure(E::BadHeader, where + ": HEAD must be stored (codec 0)");
    if (raw_size < kHeadBytes || raw_size > 4096)
      decode_failure(E::BadHeader, where + ": HEAD of " + std::to_string(raw_size) + " bytes (72 to 4096 allowed)");
    max_raw = raw_size;
  } else if (tag == "BASE") {
    if (levels_decoded() >= 0) decode_failure(E::MalformedHierarchy, where + ": a second BASE");
    const bool quantized = header_.position_coding != kPositionsLosslessXor;
    const std::uint64_t attributes = attribute_section_bytes(header_, header_.base_vertices);
    const std::uint64_t expect = (quantized ? 16 + 12ull * header_.base_vertices : 8 + 24ull * header_.base_vertices) +
                                 12ull * header_.base_triangles + attributes;
    // A Draco stream of the base: its own length is checked once read;
    // here, that it is no longer than the plain coding plus Draco's headers.
    if (header_.draco_base()) {
      if (raw_size < 20 + attributes || raw_size > expect + 4 + 256)
        decode_failure(E::CorruptChunk, where + ": " + std::to_string(raw_size) +
                                            " bytes cannot hold a Draco base of the header's counts");
      max_raw = std::min<std::uint64_t>(max_raw, raw_size);
    } else if (raw_size != expect) {
      decode_failure(E::CorruptChunk, where + ": " + std::to_string(raw_size) + " bytes, the header's " +
                                          "counts need " + std::to_string(expect));
    }
  } else if (tag == "LEVL") {
    if (levels_decoded() < 0) decode_failure(E::MalformedHierarchy, where + ": a level before BASE");
    const std::uint64_t n_red = hierarchy().levels.back().triangles.size();
    // Level number, error, mask, and at most three new vertices per refined triangle.
    const std::uint64_t fixed = header_.position_coding != kPositionsLosslessXor ? 21 : 12;
    const std::uint64_t most = fixed + (n_red + 7) / 8 + 72 * n_red + attribute_section_bytes(header_, 3 * n_red);
    if (raw_size > most || raw_size < fixed + (n_red + 7) / 8)
      decode_failure(E::CorruptChunk, where + ": " + std::to_string(raw_size) + " bytes cannot be level " +
                                          std::to_string(levels_decoded() + 1) + " of " + std::to_string(n_red) +
                                          " parent triangles");
    max_raw = std::min<std::uint64_t>(max_raw, most);
  } else if (tag == "mtrl") {
    max_raw = std::min<std::uint64_t>(max_raw, kMaxMaterialChunkBytes);
  } else if (tag == "END ") {
    if (raw_size != 0) decode_failure(E::CorruptChunk, where + ": END must be empty");
  } else if (critical) {
    decode_failure(E::Unsupported,
                   where +
                       ": unknown critical chunk (a reader of version 3.0 cannot skip chunks whose tag starts "
                       "with a capital letter; a newer reader may read this file)");
  }
  if (raw_size > max_raw || stored_size > max_raw + max_raw / 16 + 1024)
    decode_failure(raw_size > limits_.max_chunk_bytes ? E::LimitExceeded : E::CorruptChunk,
                   where + ": sizes beyond the limits (raw " + std::to_string(raw_size) + ", stored " +
                       std::to_string(stored_size) + " bytes)");

  const std::size_t total = c.total();
  if (size < total) return 0;  // the rest has not arrived yet
  if (!chunk_crc_matches(data, c)) decode_failure(E::CorruptChunk, where + ": CRC-32 mismatch (the file is corrupt)");

  ScmChunkInfo info{tag, consumed_, total, raw_size, -1};
  if (!critical && tag != "mtrl") {  // unknown ancillary: checked and skipped, never inflated
    chunks_.push_back(info);
    consumed_ += total;
    return total;
  }
  // Stored payloads are read where they are; inflated ones go to a buffer
  // that is written once (not zeroed first).
  const std::uint8_t* stored = data + kChunkHeaderBytes;
  std::unique_ptr<std::uint8_t[]> inflated;
  if (c.codec != kCodecStored) {
    inflated.reset(new std::uint8_t[std::max<std::size_t>(raw_size, 1)]);
    std::size_t unused = 0;
    switch (inflate_zlib(stored, stored_size, inflated.get(), raw_size, unused)) {
      case InflateResult::Ok: break;
      case InflateResult::BadStream:
        decode_failure(E::CorruptChunk, where + ": the zlib data does not inflate to its stated size");
      case InflateResult::BytesAfter:
        decode_failure(E::CorruptChunk,
                       where + ": " + std::to_string(unused) + " bytes after the end of the zlib stream");
    }
  }

  const Payload raw{c.codec == kCodecStored ? stored : inflated.get(), raw_size};
  if (tag == "HEAD") {
    header_ = decode_header(raw.data(), raw.size(), limits_);
    has_header_ = true;
  } else if (tag == "BASE") {
    decode_base(raw), info.level = 0;
  } else if (tag == "LEVL") {
    decode_level(raw), info.level = levels_decoded();
  } else if (tag == "mtrl") {
    if (material_) decode_failure(E::CorruptChunk, where + ": a second material chunk");
    material_ = decode_material_chunk(raw.data(), raw.size());
  } else if (tag == "END ") {
    if (levels_decoded() + 1 != static_cast<int>(header_.level_count))
      decode_failure(E::MalformedHierarchy, where + ": END after " + std::to_string(levels_decoded() + 1) +
                                                " levels, the header announces " + std::to_string(header_.level_count));
    status_ = Status::Complete;
  }
  chunks_.push_back(info);
  consumed_ += total;
  return total;
}

void ScmDecoder::decode_base(Payload raw) {
  Reader r{raw.data(), raw.size(), "BASE"};
  const double error = checked_error(r.f64(), "BASE");
  const bool quantized = header_.position_coding != kPositionsLosslessXor;
  const double step = quantized ? checked_step(r.f64(), "BASE") : 0.0;
  TriangleMesh base;
  if (header_.draco_base()) {
    if (!quantized) decode_failure(E::BadHeader, "BASE: a Draco-coded base needs quantized positions (HEAD flags)");
#if SCM_WITH_DRACO
    const std::uint32_t n = r.u32();
    if (n > r.left()) decode_failure(E::CorruptChunk, "BASE: the Draco stream overruns the chunk");
    const DracoGridBase d = decode_base_draco(r.take(n), n, header_.base_vertices, header_.base_triangles);
    base.points.resize(header_.base_vertices);
    for (std::size_t v = 0; v < base.points.size(); ++v)
      for (int k = 0; k < 3; ++k)
        base.points[v][k] = header_.bbox_min[k] + static_cast<double>(d.grid_points[v][k]) * step;
    base.triangles = d.triangles;  // indices checked by decode_base_draco
    for (const Vec3& p : base.points)
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        decode_failure(E::InvalidValue, "BASE: a vertex position is not finite");
    const std::size_t attributes = attribute_section_bytes(header_, header_.base_vertices);
    if (r.left() != attributes)
      decode_failure(E::CorruptChunk, "BASE: " + std::to_string(raw.size()) + " bytes, the Draco stream and " +
                                          "attributes need " + std::to_string(r.position() + attributes));
#else
    decode_failure(E::Unsupported,
                   "BASE: the base mesh is a Draco stream, and this libscm was built without Draco "
                   "(rebuild it with Draco to read this file)");
#endif
  } else {
    base.points.resize(header_.base_vertices);  // the chunk's size was checked against the counts
    for (Vec3& p : base.points)
      for (int k = 0; k < 3; ++k) {
        p[k] =
            quantized ? header_.bbox_min[k] + static_cast<double>(static_cast<std::int32_t>(r.u32())) * step : r.f64();
        if (!std::isfinite(p[k])) decode_failure(E::InvalidValue, "BASE: a vertex position is not finite");
      }
    base.triangles.resize(header_.base_triangles);
    for (Triangle& t : base.triangles)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = r.u32();
        if (v >= header_.base_vertices)
          decode_failure(E::MalformedHierarchy, "BASE: a triangle names vertex " + std::to_string(v) + " of " +
                                                    std::to_string(header_.base_vertices));
        t[k] = static_cast<int>(v);
      }
  }
  if (header_.has_texcoords())
    read_attribute_base(r, attributes_.texcoords, base.points.size(), quantized, "texture coordinate");
  if (header_.has_normals()) read_attribute_base(r, attributes_.normals, base.points.size(), quantized, "normal");
  if (header_.has_colors()) read_attribute_base(r, attributes_.colors, base.points.size(), quantized, "colour");
  try {
    builder_ = std::make_unique<HierarchyBuilder>(base);  // checks it is manifold and oriented
  } catch (const Error& e) {
    decode_failure(E::MalformedHierarchy, std::string("BASE: not a base mesh a hierarchy can start from: ") + e.what());
  }
  level_error_.push_back(error);
  level_step_.push_back(step);
}

void ScmDecoder::decode_level(Payload raw) {
  Reader r{raw.data(), raw.size(), "LEVL " + std::to_string(levels_decoded() + 1)};
  const int l = static_cast<int>(r.u32());
  if (l != levels_decoded() + 1)
    decode_failure(E::MalformedHierarchy, "LEVL: level " + std::to_string(l) + " where level " +
                                              std::to_string(levels_decoded() + 1) + " comes next");
  if (l >= static_cast<int>(header_.level_count))
    decode_failure(E::MalformedHierarchy, "LEVL: level " + std::to_string(l) + " beyond the header's " +
                                              std::to_string(header_.level_count) + " levels");
  const std::string name = "LEVL " + std::to_string(l);
  const double error = checked_error(r.f64(), name);
  const bool quantized = header_.position_coding != kPositionsLosslessXor;
  const double step = quantized ? checked_step(r.f64(), name) : 0.0;
  const int coefficient_bytes = quantized ? r.u8() : 8;  // lossless: the 8 bytes of an XOR
  if (coefficient_bytes < 1 || coefficient_bytes > (quantized ? 4 : 8))
    decode_failure(E::CorruptChunk,
                   name + ": " + std::to_string(coefficient_bytes) + " bytes per coefficient (1 to 4 allowed)");
  const std::size_t n_red = hierarchy().levels.back().triangles.size();
  const std::uint8_t* bits = r.take((n_red + 7) / 8);
  std::vector<unsigned char> mask(n_red);
  std::size_t n_refined = 0;
  for (std::size_t t = 0; t < n_red; ++t) {
    mask[t] = (bits[t / 8] >> (t % 8)) & 1u;
    n_refined += mask[t];
  }
  for (std::size_t t = n_red; t < 8 * ((n_red + 7) / 8); ++t)
    if ((bits[t / 8] >> (t % 8)) & 1u)
      decode_failure(E::MalformedHierarchy, name + ": padding bits of the mask are set");
  if (4 * n_refined > limits_.max_triangles_per_level)
    decode_failure(E::LimitExceeded, name + ": " + std::to_string(4 * n_refined) + " triangles, beyond the limit of " +
                                         std::to_string(limits_.max_triangles_per_level));

  try {
    builder_->add_level(mask);  // refuses before it changes anything
  } catch (const Error& e) {
    decode_failure(E::MalformedHierarchy, name + ": inconsistent adaptivity mask: " + e.what());
  }
  // The builder now holds level l, its new vertices at their parents'
  // midpoints; they are decoded in place (predictions only read coarser
  // vertices), and until all of them have passed, a failure takes the
  // level back off: a level is never shown before it is whole.
  ScmHierarchy& next = builder_->hierarchy();
  try {
    decode_positions(raw, r.position(), step, coefficient_bytes);
  } catch (...) {
    drop_finest_level(next);
    if (header_.has_texcoords()) attributes_.texcoords.resize(next.positions.size());
    if (header_.has_normals()) attributes_.normals.resize(next.positions.size());
    if (header_.has_colors()) attributes_.colors.resize(next.positions.size());
    throw;
  }
  level_error_.push_back(error);
  level_step_.push_back(step);
}

void ScmDecoder::decode_positions(Payload raw, std::size_t at, double step, int bytes_per) {
  ScmHierarchy& next = builder_->hierarchy();
  const int l = next.finest_level();
  const std::string name = "LEVL " + std::to_string(l);
  const bool quantized = header_.position_coding != kPositionsLosslessXor;
  const bool local_frame = header_.position_coding == kPositionsQuantizedLocalFrame;
  const ScmPredictor predictor =
      header_.predictor == kPredictorButterfly ? ScmPredictor::Butterfly : ScmPredictor::Midpoint;
  const ScmLevel& L = next.levels.back();
  const std::size_t n_new = L.n_vertices - L.first_new_vertex;
  Reader r{raw.data(), raw.size(), name, at};
  const std::size_t expect = r.position() + 3 * bytes_per * n_new + attribute_section_bytes(header_, n_new);
  if (raw.size() != expect)
    decode_failure(E::CorruptChunk,
                   name + ": " + std::to_string(raw.size()) + " bytes, its mask needs " + std::to_string(expect));
  std::vector<Vec3>& positions = next.positions;
  const std::vector<Triangle>& coarse = next.levels[l - 1].triangles;
  const std::uint8_t* planes = r.take(3 * bytes_per * n_new);
  // A block at a time: predictions (and frames) in loops of their own,
  // which only read the coarser levels, then the residuals added.
  constexpr std::size_t kBlock = 256;
  std::array<Vec3, kBlock> predictions;
  std::array<CoefficientFrame, kBlock> frames;
  std::array<std::uint64_t, 3 * kBlock> x;  // the block's coefficients
  std::array<NewVertexNeighbours, kBlock> neighbours;
  for (std::size_t first = 0; first < n_new; first += kBlock) {
    const std::size_t count = std::min(kBlock, n_new - first);
    builder_->new_vertex_neighbours(first, count, neighbours.data());
    gather_planes(planes, 3, n_new, bytes_per, first, count, x.data());
    auto coefficient = [&](std::size_t j, int k) { return x[3 * j + k]; };
    predict_new_vertices(positions, count, L.parent_edge.data() + first, neighbours.data(), predictor,
                         predictions.data());
    Vec3* out = positions.data() + L.first_new_vertex + first;
    if (local_frame) {
      coefficient_frames(positions, coarse, count, neighbours.data(), L.parent_edge.data() + first, frames.data());
      for (std::size_t j = 0; j < count; ++j) {
        std::int32_t q[3];
        for (int k = 0; k < 3; ++k) q[k] = unzigzag(static_cast<std::uint32_t>(coefficient(j, k)));
        double residual[3];
        frame_residuals(q, header_.tangent_shift, residual);
        out[j] = from_frame(predictions[j], frames[j], residual, step);
      }
    } else if (quantized) {
      for (std::size_t j = 0; j < count; ++j)
        for (int k = 0; k < 3; ++k)
          out[j][k] =
              predictions[j][k] + static_cast<double>(unzigzag(static_cast<std::uint32_t>(coefficient(j, k)))) * step;
    } else {
      for (std::size_t j = 0; j < count; ++j)
        for (int k = 0; k < 3; ++k) out[j][k] = double_of(bits_of(predictions[j][k]) ^ coefficient(j, k));
    }
    // One check per block, without a branch per coordinate (hence & on
    // integers, not &&).
    unsigned finite = 1;
    for (std::size_t j = 0; j < count; ++j)
      for (int k = 0; k < 3; ++k) finite &= static_cast<unsigned>(std::isfinite(out[j][k]));
    if (finite == 0) decode_failure(E::InvalidValue, name + ": a vertex position is not finite");
  }
  if (header_.has_texcoords()) read_attribute_level(r, attributes_.texcoords, L, quantized, "texture coordinate");
  if (header_.has_normals()) read_attribute_level(r, attributes_.normals, L, quantized, "normal");
  if (header_.has_colors()) read_attribute_level(r, attributes_.colors, L, quantized, "colour");
}

ScmFile read_scm(const std::string& path, const ScmLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::Io, "cannot open " + path);
  ScmDecoder d(limits);
  ScmFile out;
  std::vector<std::uint8_t> block(1 << 16);
  // On past END too: the decoder refuses any byte after it (TrailingBytes).
  while (in && d.status() != ScmDecoder::Status::Failed) {
    in.read(reinterpret_cast<char*>(block.data()), static_cast<std::streamsize>(block.size()));
    const std::size_t n = static_cast<std::size_t>(in.gcount());
    out.file_bytes += n;
    d.feed(block.data(), n);
  }
  if (in.bad()) throw Error(ErrorCode::Io, "cannot read " + path);
  out.status = d.status();
  out.error_code = d.error_code();
  out.error = d.error();
  if (out.status == ScmDecoder::Status::NeedMore && out.file_bytes == 0) {
    // Not a prefix of anything: no byte says this was meant to be a .scm file.
    out.status = ScmDecoder::Status::Failed;
    out.error_code = ScmDecodeError::BadMagic;
    out.error = "the file is empty (0 bytes)";
  } else if (out.status == ScmDecoder::Status::NeedMore) {
    out.error_code = ScmDecodeError::Truncated;
    out.error = d.levels_decoded() < 0
                    ? "truncated: the file ends after " + std::to_string(out.file_bytes) +
                          " bytes, before its base mesh is complete"
                    : "truncated: the file ends after level " + std::to_string(d.levels_decoded()) + " of " +
                          std::to_string(d.header().level_count - 1) + "; the levels before are complete";
  }
  out.header = d.header();
  out.hierarchy = d.take_hierarchy();
  out.level_error = d.level_error();
  out.level_step = d.level_step();
  out.attributes = d.take_attributes();
  out.material = d.material();
  out.chunks = d.chunks();
  return out;
}

}  // namespace scm
