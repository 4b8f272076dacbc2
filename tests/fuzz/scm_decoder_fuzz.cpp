// libFuzzer target for the .scm decoder (scm::ScmDecoder, format-spec/).
//
// An input is a would-be .scm file. It is decoded twice, in one piece and in
// three, and the two decoders must agree; whatever levels were decoded are
// then checked against the invariants the format promises (format-spec/
// README.md, Part 2) and written back with encode_scm, which must give the
// same hierarchy. A violated invariant is __builtin_trap(), so libFuzzer
// reports it like a crash; so is any exception, since the decoder turns
// every fault into Status::Failed with its class (ScmDecodeError) itself.
//
// Every chunk of a .scm file has a CRC-32 and most payloads are deflated, so
// plain byte mutations almost never get past the CRC check or inflate: the
// custom mutator at the end of this file mutates one chunk's inflated
// payload, header or place and writes the file back with correct sizes,
// deflate stream and CRC. Inputs therefore stay real .scm files (the seeds in
// seeds/ are, and so is every reproducer: scm-info reads it).
//
// Built and run by scripts/fuzz.sh (clang, ASan, UBSan).
#include "scm/format/scm_file.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

namespace {

using scm::ScmDecoder;
using scm::ScmHierarchy;
using Status = scm::ScmDecoder::Status;

// Far below the format's own limits (ScmLimits{} lets a base mesh have 2^25
// triangles and a level 2^24): a server that decodes untrusted uploads would
// lower them like this, and so must the fuzzer, or a few KB of deflated
// zeros could make one execution legitimately allocate gigabytes, which
// -rss_limit_mb reports as a failure and which would hide real bugs. A
// level then refines at most 2^18 triangles (about 20 MB of coefficients),
// and no chunk may claim more than 64 MB.
scm::ScmLimits fuzz_limits() {
  scm::ScmLimits limits;
  limits.max_levels = 12;
  limits.max_base_vertices = 1u << 16;
  limits.max_base_triangles = 1u << 17;
  limits.max_triangles_per_level = 1u << 20;
  limits.max_chunk_bytes = 1u << 26;
  return limits;
}

// An invariant: on violation, stop where libFuzzer sees it (and the stack
// trace names the caller's line).
inline void require(bool ok) {
  if (!ok) __builtin_trap();
}

bool same_bits(const std::vector<scm::Vec3>& a, const std::vector<scm::Vec3>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(scm::Vec3)) == 0);
}

// ---- decoding ----

std::uint64_t fnv1a(const std::uint8_t* data, std::size_t size) {
  std::uint64_t h = 14695981039346656037ull;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 1099511628211ull;
  return h;
}

// Every piece is fed, empty ones too: a decoder must take a 0-byte feed.
void feed(ScmDecoder& d, const std::uint8_t* data, std::size_t size) { require(d.feed(data, size) == d.status()); }

ScmDecoder decode_whole(const std::uint8_t* data, std::size_t size, const scm::ScmLimits& limits) {
  ScmDecoder d(limits);
  feed(d, data, size);
  return d;
}

// The same bytes in three pieces. The cuts are derived from all the input's
// bytes, not from its first one (0x89 in every input that passes the magic),
// so every mutation moves them and, over a run, they fall everywhere: inside
// the magic, a chunk header, a payload or a CRC.
ScmDecoder decode_in_pieces(const std::uint8_t* data, std::size_t size) {
  const std::uint64_t h = fnv1a(data, size);
  const std::size_t a = h % (size + 1);
  const std::size_t b = a + (h >> 32) % (size - a + 1);
  ScmDecoder d(fuzz_limits());
  const std::size_t cuts[4] = {0, a, b, size};
  for (int i = 0; i < 3; ++i) feed(d, data + cuts[i], cuts[i + 1] - cuts[i]);
  return d;
}

// Chunk boundaries must not matter: the streaming decoder ends in the same
// state however the file arrives.
void check_same_outcome(const ScmDecoder& a, const ScmDecoder& b) {
  require(a.status() == b.status());
  require(a.error_code() == b.error_code());
  require(a.error() == b.error());
  require(a.levels_decoded() == b.levels_decoded());
  require(a.chunks().size() == b.chunks().size());
  require(same_bits(a.hierarchy().positions, b.hierarchy().positions));
}

// What the decoder says about itself must add up.
void check_state(const ScmDecoder& d) {
  const int n = d.levels_decoded();
  const scm::ScmLimits limits = fuzz_limits();
  require(d.hierarchy().finest_level() == n);
  require(d.level_error().size() == static_cast<std::size_t>(n + 1));
  // A failure has a class and a message; a valid prefix or file neither.
  if (d.status() == Status::Failed) require(!d.error().empty() && d.error_code() != scm::ScmDecodeError::None);
  else require(d.error_code() == scm::ScmDecodeError::None && d.error().empty());
  // The decoder never reports what only read_scm knows, nor its own spent state.
  require(d.error_code() != scm::ScmDecodeError::Truncated && d.error_code() != scm::ScmDecodeError::Spent);
  if (n >= 0) require(d.has_header());
  if (d.has_header()) {
    require(d.header().level_count >= 1 && d.header().level_count <= limits.max_levels);
    require(static_cast<std::uint32_t>(n + 1) <= d.header().level_count);
  }
  if (d.status() == Status::Complete) require(static_cast<std::uint32_t>(n + 1) == d.header().level_count);
  // The chunks read so far tile the file from the magic on, and each level
  // was completed by exactly one of them, in order.
  std::size_t offset = 8;
  int levels = 0;
  for (const scm::ScmChunkInfo& c : d.chunks()) {
    require(c.offset == offset);
    offset += c.file_bytes;
    if (c.level >= 0) require(c.level == levels++);
  }
  require(levels == n + 1);
}

// ---- the decoded levels ----

// Level l's own bookkeeping and how it nests in level l-1.
void check_level_structure(const ScmHierarchy& h, int l) {
  const scm::ScmLevel& L = h.levels[l];
  require(L.refined.size() == L.triangles.size());
  require(L.first_new_vertex <= L.n_vertices && L.n_vertices <= h.positions.size());
  for (const scm::Triangle& t : L.triangles)
    for (int v : t) require(v >= 0 && static_cast<std::size_t>(v) < L.n_vertices);
  // The finest level refines nothing: a level's mask is in the next LEVL.
  if (l == h.finest_level()) require(std::count(L.refined.begin(), L.refined.end(), 1) == 0);
  if (l == 0) {
    require(L.first_new_vertex == 0 && L.parent_edge.empty());
    return;
  }
  require(L.parent_edge.size() == L.n_vertices - L.first_new_vertex);
  const scm::ScmLevel& coarse = h.levels[l - 1];
  require(L.first_new_vertex == coarse.n_vertices);
  const auto refined = static_cast<std::size_t>(std::count(coarse.refined.begin(), coarse.refined.end(), 1));
  require(refined > 0 && L.triangles.size() == 4 * refined);
  for (const auto& e : L.parent_edge)
    require(e[0] >= 0 && e[0] < e[1] && static_cast<std::size_t>(e[1]) < coarse.n_vertices);
}

// level_mesh(l): over vertices [0, n_vertices(l)), no degenerate triangle,
// and manifold and consistently oriented: every directed edge used once.
void check_level_mesh(const ScmHierarchy& h, int l, const scm::TriangleMesh& m) {
  const std::size_t n = h.levels[l].n_vertices;
  require(m.points.size() == n);
  std::vector<std::uint64_t> directed;
  directed.reserve(3 * m.triangles.size());
  for (const scm::Triangle& t : m.triangles) {
    for (int v : t) require(v >= 0 && static_cast<std::size_t>(v) < n);
    require(t[0] != t[1] && t[1] != t[2] && t[2] != t[0]);
    for (int j = 0; j < 3; ++j)
      directed.push_back(static_cast<std::uint64_t>(t[j]) << 32 | static_cast<std::uint32_t>(t[(j + 1) % 3]));
  }
  std::sort(directed.begin(), directed.end());
  require(std::adjacent_find(directed.begin(), directed.end()) == directed.end());
}

// leaf_triangles(l) lists the same triangles as level_mesh(l), each with a
// red triangle it can come from.
void check_leaves(const ScmHierarchy& h, int l, const scm::TriangleMesh& m) {
  const std::vector<scm::LeafTriangle> leaves = h.leaf_triangles(l);
  require(leaves.size() == m.triangles.size());
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    const scm::LeafTriangle& t = leaves[i];
    require(t.vertices == m.triangles[i]);
    require(t.level >= 0 && t.level <= l);
    require(t.red >= 0 && static_cast<std::size_t>(t.red) < h.levels[t.level].triangles.size());
    require(t.green_half >= -1 && t.green_half <= 1);
    if (t.level == l) require(t.green_half == -1);
  }
}

void check_hierarchy(const ScmHierarchy& h) {
  if (h.levels.empty()) return;
  require(h.positions.size() == h.levels.back().n_vertices);
  for (const scm::Vec3& p : h.positions) require(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));
  for (int l = 0; l <= h.finest_level(); ++l) {
    check_level_structure(h, l);
    const scm::TriangleMesh m = h.level_mesh(l);
    check_level_mesh(h, l, m);
    check_leaves(h, l, m);
  }
}

// Whatever the decoder accepts, the encoder writes, and that file decodes
// (under the format's own limits, which encode_scm writes to) to the same
// hierarchy.
void check_round_trip(const ScmDecoder& d) {
  const ScmHierarchy& h = d.hierarchy();
  scm::ScmEncodeOptions options;
  options.zlib_level = 0;  // stored chunks: the round trip checks the layout, not zlib
  options.level_error = d.level_error();
  const std::vector<std::uint8_t> file = scm::encode_scm(h, options);
  const ScmDecoder again = decode_whole(file.data(), file.size(), scm::ScmLimits{});
  require(again.status() == Status::Complete);
  require(again.levels_decoded() == d.levels_decoded());
  require(same_bits(again.hierarchy().positions, h.positions));
  for (int l = 0; l <= h.finest_level(); ++l) require(again.hierarchy().levels[l].triangles == h.levels[l].triangles);
}

// After END nothing may follow, and a failed decoder keeps what it had.
void check_after_end(ScmDecoder& d) {
  if (d.status() != Status::Complete) return;
  const int n = d.levels_decoded();
  require(d.feed(nullptr, 0) == Status::Complete);
  const std::uint8_t extra = 0;
  require(d.feed(&extra, 1) == Status::Failed);
  require(d.error_code() == scm::ScmDecodeError::TrailingBytes);
  require(d.levels_decoded() == n && !d.error().empty());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ScmDecoder whole = decode_whole(data, size, fuzz_limits());
  const ScmDecoder pieces = decode_in_pieces(data, size);
  check_same_outcome(whole, pieces);
  check_state(whole);
  check_hierarchy(whole.hierarchy());
  if (whole.levels_decoded() >= 0) check_round_trip(whole);
  check_after_end(whole);
  return 0;
}

// ---------------------------------------------------------------------------
// The structure-aware mutator.

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

constexpr std::size_t kMagicBytes = 8, kChunkHeaderBytes = 16, kCrcBytes = 4;
constexpr std::uint8_t kCodecZlib = 1;
constexpr std::uint32_t kMaxInflated = 1u << 22;  // larger payloads are mutated as stored bytes
constexpr unsigned kRawOneIn = 4;                 // one mutation in 4 is libFuzzer's own, on the bytes as they are

std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// A chunk as it is in the file: the 16 header bytes and the stored payload.
struct Chunk {
  std::vector<std::uint8_t> header, payload;
};

// The magic (whatever it is), the complete chunks, and the bytes after the
// last complete chunk (a truncated one, or garbage).
struct Layout {
  std::vector<std::uint8_t> magic, tail;
  std::vector<Chunk> chunks;
};

Layout parse(const std::uint8_t* data, std::size_t size) {
  Layout f;
  const std::size_t m = std::min(size, kMagicBytes);
  f.magic.assign(data, data + m);
  std::size_t at = m;
  while (size - at >= kChunkHeaderBytes) {
    const std::uint64_t stored = get_u32(data + at + 8);
    if (size - at < kChunkHeaderBytes + kCrcBytes || size - at - kChunkHeaderBytes - kCrcBytes < stored) break;
    Chunk c;
    c.header.assign(data + at, data + at + kChunkHeaderBytes);
    c.payload.assign(data + at + kChunkHeaderBytes, data + at + kChunkHeaderBytes + stored);
    f.chunks.push_back(std::move(c));
    at += kChunkHeaderBytes + stored + kCrcBytes;
  }
  f.tail.assign(data + at, data + size);
  return f;
}

std::uint32_t crc_of(const Chunk& c) {
  uLong crc = crc32(0L, c.header.data(), static_cast<uInt>(c.header.size()));
  return static_cast<std::uint32_t>(crc32(crc, c.payload.data(), static_cast<uInt>(c.payload.size())));
}

// The layout as bytes, every chunk with the CRC of its bytes as they are now.
std::vector<std::uint8_t> serialize(const Layout& f) {
  std::vector<std::uint8_t> out(f.magic);
  for (const Chunk& c : f.chunks) {
    out.insert(out.end(), c.header.begin(), c.header.end());
    out.insert(out.end(), c.payload.begin(), c.payload.end());
    std::uint8_t crc[4];
    put_u32(crc, crc_of(c));
    out.insert(out.end(), crc, crc + 4);
  }
  out.insert(out.end(), f.tail.begin(), f.tail.end());
  return out;
}

// The inflated payload of a zlib chunk, or false when it does not inflate
// (then its stored bytes are mutated as they are).
bool inflate_payload(const Chunk& c, std::vector<std::uint8_t>& raw) {
  const std::uint32_t raw_size = get_u32(c.header.data() + 12);
  if (raw_size > kMaxInflated) return false;
  raw.resize(raw_size);
  uLongf n = raw_size;
  if (uncompress(raw.data(), &n, c.payload.data(), static_cast<uLong>(c.payload.size())) != Z_OK) return false;
  raw.resize(n);
  return true;
}

void deflate_payload(Chunk& c, const std::vector<std::uint8_t>& raw) {
  uLongf n = compressBound(static_cast<uLong>(raw.size()));
  c.payload.resize(n);
  compress2(c.payload.data(), &n, raw.data(), static_cast<uLong>(raw.size()), Z_BEST_SPEED);
  c.payload.resize(n);
}

std::vector<std::uint8_t> mutated(std::vector<std::uint8_t> bytes, std::size_t max_size) {
  const std::size_t old = bytes.size();
  bytes.resize(std::max<std::size_t>(max_size, 1));
  bytes.resize(LLVMFuzzerMutate(bytes.data(), old, bytes.size()));
  return bytes;
}

// Mutates the payload as the decoder sees it (inflated), then stores it
// back with the chunk's codec and both sizes set to match.
void mutate_payload(Chunk& c, std::size_t budget) {
  std::vector<std::uint8_t> raw;
  const bool zlib = c.header[4] == kCodecZlib && inflate_payload(c, raw);
  if (!zlib) {
    c.payload = mutated(c.payload, c.payload.size() + budget);
    put_u32(c.header.data() + 8, static_cast<std::uint32_t>(c.payload.size()));
    if (c.header[4] != kCodecZlib) put_u32(c.header.data() + 12, static_cast<std::uint32_t>(c.payload.size()));
    return;
  }
  // Deflate makes runs of bytes cheap: the inflated size may grow further.
  raw = mutated(raw, std::min<std::size_t>(raw.size() + 8 * budget, kMaxInflated));
  deflate_payload(c, raw);
  put_u32(c.header.data() + 8, static_cast<std::uint32_t>(c.payload.size()));
  put_u32(c.header.data() + 12, static_cast<std::uint32_t>(raw.size()));
}

// Stored <-> zlib, the content unchanged.
void toggle_codec(Chunk& c) {
  std::vector<std::uint8_t> raw;
  if (c.header[4] == kCodecZlib) {
    if (!inflate_payload(c, raw)) return;
    c.payload = raw;
    c.header[4] = 0;
  } else {
    raw = c.payload;
    deflate_payload(c, raw);
    c.header[4] = kCodecZlib;
  }
  put_u32(c.header.data() + 8, static_cast<std::uint32_t>(c.payload.size()));
  put_u32(c.header.data() + 12, static_cast<std::uint32_t>(raw.size()));
}

// The 16 header bytes (tag, codec, reserved, sizes): libFuzzer's mutations
// on them, the length kept.
void mutate_header(Chunk& c) {
  const std::vector<std::uint8_t> m = mutated(c.header, kChunkHeaderBytes);
  std::copy(m.begin(), m.end(), c.header.begin());
}

// Drops, duplicates or swaps chunks: missing, repeated and reordered levels.
void mutate_order(Layout& f, std::minstd_rand& rng) {
  const std::size_t i = rng() % f.chunks.size();
  switch (rng() % 3) {
    case 0: f.chunks.erase(f.chunks.begin() + static_cast<std::ptrdiff_t>(i)); break;
    case 1: f.chunks.insert(f.chunks.begin() + static_cast<std::ptrdiff_t>(i), f.chunks[i]); break;
    default: std::swap(f.chunks[i], f.chunks[(i + 1) % f.chunks.size()]); break;
  }
}

void mutate_layout(Layout& f, std::size_t budget, std::minstd_rand& rng) {
  Chunk& c = f.chunks[rng() % f.chunks.size()];
  switch (rng() % 8) {
    case 0: mutate_header(c); break;
    case 1: toggle_codec(c); break;
    case 2: mutate_order(f, rng); break;
    default: mutate_payload(c, budget); break;
  }
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  std::minstd_rand rng(seed);
  Layout f = parse(data, size);
  if (rng() % kRawOneIn == 0 || f.chunks.empty() || max_size < size) return LLVMFuzzerMutate(data, size, max_size);
  mutate_layout(f, max_size - size, rng);
  const std::vector<std::uint8_t> out = serialize(f);
  if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::copy(out.begin(), out.end(), data);
  return out.size();
}
