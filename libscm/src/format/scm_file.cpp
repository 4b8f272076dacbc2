// The .scm reader and writer; the layout is format-spec/README.md.
#include "scm/format/scm_file.h"

#include "scm/core/error.h"
#include "scm/core/files.h"
#include "scm/format/draco_base.h"
#include "scm/format/prediction.h"

#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

namespace scm {

namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'S', 'C', 'M', '\r', '\n', 0x1a, '\n'};
constexpr std::size_t kChunkHeaderBytes = 16;  // tag, codec, 3 reserved, stored size, raw size
constexpr std::size_t kCrcBytes = 4;
constexpr std::size_t kHeadBytes = 72;         // the HEAD payload of version 2.0
constexpr std::uint8_t kCodecStored = 0, kCodecZlib = 1;
constexpr std::uint8_t kPositionsLosslessXor = 0;
constexpr std::uint8_t kPositionsQuantizedXyz = 1;
constexpr std::uint8_t kPositionsQuantizedLocalFrame = 2;
constexpr std::uint8_t kPredictorMidpoint = 0, kPredictorButterfly = 1;

// Signed residuals as unsigned with small magnitudes small (0, -1, 1, -2 ->
// 0, 1, 2, 3): their high bytes are then zero either side of 0.
std::uint32_t zigzag(std::int32_t v) { return (static_cast<std::uint32_t>(v) << 1) ^ static_cast<std::uint32_t>(v >> 31); }
std::int32_t unzigzag(std::uint32_t u) { return static_cast<std::int32_t>(u >> 1) ^ -static_cast<std::int32_t>(u & 1); }
constexpr double kUnknownError = std::numeric_limits<double>::quiet_NaN();

// ---- little-endian bytes ----

struct Writer {
  std::vector<std::uint8_t> bytes;
  void u8(std::uint8_t v) { bytes.push_back(v); }
  void u16(std::uint16_t v) { for (int i = 0; i < 2; ++i) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i))); }
  void u32(std::uint32_t v) { for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i))); }
  void u64(std::uint64_t v) { for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i))); }
  void f64(double d) {
    std::uint64_t v;
    std::memcpy(&v, &d, 8);
    u64(v);
  }
};

struct Reader {
  const std::uint8_t* p;
  std::size_t size, at = 0;
  std::uint64_t get(int n) {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[at + i]) << (8 * i);
    at += n;
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::uint64_t u64() { return get(8); }
  double f64() {
    const std::uint64_t v = u64();
    double d;
    std::memcpy(&d, &v, 8);
    return d;
  }
};

std::uint64_t bits_of(double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, 8);
  return v;
}

double double_of(std::uint64_t v) {
  double d;
  std::memcpy(&d, &v, 8);
  return d;
}

std::uint32_t crc_of(const std::uint8_t* data, std::size_t n) {
  return static_cast<std::uint32_t>(crc32(0L, data, static_cast<uInt>(n)));
}

// The smallest zlib stream of `raw` over deflate's strategies, and over
// ending a deflate block at each of `block_starts` or not. The coefficient
// planes are nearly memoryless: on them the run-length and plain Huffman
// strategies beat the default's string matching, which spends bits on short
// chance repeats; and each plane coded in a block of its own gets a Huffman
// table fitted to it (the normal component is spread wider than the
// tangential ones) for some 60 bytes of table. At zlib level 9, also
// libdeflate's level 12, whose optimal parsing and own block splitting win
// up to 4% on the smaller levels of smooth meshes. Every variant inflates
// with the same call: the choice is the encoder's alone.
std::vector<std::uint8_t> smallest_deflate(const std::vector<std::uint8_t>& raw, int zlib_level,
                                           const std::vector<std::size_t>& block_starts) {
  std::vector<std::uint8_t> best;
  if (zlib_level >= 9) {
    const std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> deflater(
        libdeflate_alloc_compressor(12), libdeflate_free_compressor);
    if (!deflater) throw Error(ErrorCode::NumericalFailure, "libdeflate could not start compressing a chunk");
    best.resize(libdeflate_zlib_compress_bound(deflater.get(), raw.size()));
    best.resize(libdeflate_zlib_compress(deflater.get(), raw.data(), raw.size(), best.data(), best.size()));
    if (best.empty()) throw Error(ErrorCode::NumericalFailure, "libdeflate could not compress a chunk");
  }
  for (const int strategy : {Z_DEFAULT_STRATEGY, Z_FILTERED, Z_HUFFMAN_ONLY, Z_RLE})
    for (const bool split : {false, true}) {
      if (split && block_starts.empty()) continue;
      z_stream z{};
      if (deflateInit2(&z, zlib_level, Z_DEFLATED, 15, 9, strategy) != Z_OK)
        throw Error(ErrorCode::NumericalFailure, "zlib could not start compressing a chunk");
      std::vector<std::uint8_t> out(deflateBound(&z, static_cast<uLong>(raw.size())) + 16 * block_starts.size());
      z.next_out = out.data();
      z.avail_out = static_cast<uInt>(out.size());
      std::size_t at = 0;
      int done = Z_OK;
      std::vector<std::size_t> ends;
      if (split)
        for (const std::size_t b : block_starts)
          if (b > 0 && b < raw.size()) ends.push_back(b);
      ends.push_back(raw.size());
      for (std::size_t i = 0; i < ends.size(); ++i) {
        if (ends[i] <= at && i + 1 < ends.size()) continue;
        z.next_in = const_cast<Bytef*>(raw.data() + at);
        z.avail_in = static_cast<uInt>(ends[i] - at);
        done = deflate(&z, i + 1 < ends.size() ? Z_BLOCK : Z_FINISH);
        at = ends[i];
        if (done == Z_STREAM_ERROR || (i + 1 < ends.size() && z.avail_in != 0)) break;
      }
      out.resize(z.total_out);
      deflateEnd(&z);
      if (done != Z_STREAM_END) throw Error(ErrorCode::NumericalFailure, "zlib could not compress a chunk");
      if (best.empty() || out.size() < best.size()) best = std::move(out);
    }
  return best;
}

void append_chunk(std::vector<std::uint8_t>& file, const char tag[4], const std::vector<std::uint8_t>& raw,
                  int zlib_level, const std::vector<std::size_t>& block_starts = {}) {
  std::vector<std::uint8_t> stored;
  std::uint8_t codec = kCodecStored;
  if (zlib_level > 0 && !raw.empty()) {
    stored = smallest_deflate(raw, zlib_level, block_starts);
    codec = kCodecZlib;
    if (stored.size() >= raw.size()) stored = raw, codec = kCodecStored;  // incompressible: keep it plain
  } else {
    stored = raw;
  }
  if (stored.size() > std::numeric_limits<std::uint32_t>::max() ||
      raw.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::InvalidArgument, std::string("chunk ") + std::string(tag, 4) + " exceeds 4 GiB");
  Writer w;
  for (int i = 0; i < 4; ++i) w.u8(static_cast<std::uint8_t>(tag[i]));
  w.u8(codec);
  w.u8(0), w.u8(0), w.u8(0);
  w.u32(static_cast<std::uint32_t>(stored.size()));
  w.u32(static_cast<std::uint32_t>(raw.size()));
  w.bytes.insert(w.bytes.end(), stored.begin(), stored.end());
  w.u32(crc_of(w.bytes.data(), w.bytes.size()));
  file.insert(file.end(), w.bytes.begin(), w.bytes.end());
}

double level_error(const ScmEncodeOptions& o, int l) {
  return l < static_cast<int>(o.level_error.size()) ? o.level_error[l] : kUnknownError;
}

// ---- per-vertex attributes (texture coordinates, normals) ----

// The bytes of the attribute sections that HEAD's flags announce, for n
// vertices (BASE: the base vertices; LEVL: the new ones): per attribute of
// d components, 8 d n lossless, a step and 4 d n quantized.
std::size_t attribute_section_bytes(const ScmHeader& h, std::size_t n) {
  const bool quantized = h.position_coding != kPositionsLosslessXor;
  auto one = [&](bool present, std::size_t d) -> std::size_t {
    return !present ? 0 : quantized ? 8 + 4 * d * n : 8 * d * n;
  };
  return one(h.has_texcoords(), 2) + one(h.has_normals(), 3);
}

// Appends `dim` x `bytes_per` byte planes of n bytes, low bytes first:
// plane dim b + c holds byte b of x[dim i + c] for every i. The low byte
// planes carry nearly all the information; the higher ones are mostly zero
// and deflate codes them as long runs. `block_starts` gets where a deflate
// block is worth its own Huffman table: each low byte plane and the rest
// (quantized), every plane (lossless: the bytes of an XOR differ plane by
// plane).
void append_planes(Writer& w, const std::vector<std::uint64_t>& x, int dim, std::size_t n, int bytes_per,
                   std::vector<std::size_t>& block_starts) {
  for (int byte = 0; byte < bytes_per; ++byte)
    for (int c = 0; c < dim; ++c) {
      if (bytes_per == 8 || byte == 0 || (byte == 1 && c == 0)) block_starts.push_back(w.bytes.size());
      for (std::size_t i = 0; i < n; ++i) w.u8(static_cast<std::uint8_t>(x[dim * i + c] >> (8 * byte)));
    }
}

// Values first .. first + count - 1 of planes written by append_planes, all
// components (out[dim j + c]): plane by plane, so each is read in order.
void gather_planes(const std::uint8_t* planes, int dim, std::size_t n, int bytes_per, std::size_t first,
                   std::size_t count, std::uint64_t* out) {
  std::fill(out, out + dim * count, 0);
  for (int byte = 0; byte < bytes_per; ++byte)
    for (int c = 0; c < dim; ++c) {
      const std::uint8_t* plane = planes + (dim * byte + c) * n + first;
      for (std::size_t j = 0; j < count; ++j) out[dim * j + c] |= static_cast<std::uint64_t>(plane[j]) << (8 * byte);
    }
}

// Writes one attribute of the base vertices, keeping what the decoder will
// have in `decoded`: the values (lossless) or, quantized, the step and the
// grid coordinates round(value / step).
template <class V>
void write_attribute_base(Writer& w, const std::vector<V>& values, std::vector<V>& decoded, std::size_t n,
                          double step) {
  constexpr int dim = V::size_;
  if (step > 0.0) w.f64(step);
  for (std::size_t v = 0; v < n; ++v)
    for (int c = 0; c < dim; ++c) {
      if (!(step > 0.0)) {
        w.f64(values[v][c]);
        continue;
      }
      const double q = std::nearbyint(values[v][c] / step);
      if (!(std::abs(q) < 2147483647.0)) throw Error(ErrorCode::InvalidArgument, "an attribute overflows its grid");
      w.u32(static_cast<std::uint32_t>(static_cast<std::int32_t>(q)));
      decoded[v][c] = q * step;
    }
}

// Writes one attribute of the new vertices of `L`: residuals against the
// midpoint of the parent edge's decoded values, in byte planes as the
// positions; `block_starts` gets where its planes begin.
template <class V>
void write_attribute_level(Writer& w, const std::vector<V>& values, std::vector<V>& decoded, const ScmLevel& L,
                           double step, std::vector<std::size_t>& block_starts) {
  constexpr int dim = V::size_;
  const bool quantized = step > 0.0;
  const std::size_t n_new = L.n_vertices - L.first_new_vertex;
  std::vector<std::uint64_t> x(dim * n_new);
  if (quantized) w.f64(step);
  for (std::size_t i = 0; i < n_new; ++i) {
    const std::size_t v = L.first_new_vertex + i;
    const auto [a, b] = L.parent_edge[i];
    for (int c = 0; c < dim; ++c) {
      const double pred = 0.5 * (decoded[a][c] + decoded[b][c]);
      if (!quantized) {
        x[dim * i + c] = bits_of(values[v][c]) ^ bits_of(pred);
        continue;
      }
      const double q = std::nearbyint((values[v][c] - pred) / step);
      if (!(std::abs(q) < 2147483647.0)) throw Error(ErrorCode::InvalidArgument, "an attribute overflows its grid");
      x[dim * i + c] = zigzag(static_cast<std::int32_t>(q));
      decoded[v][c] = pred + q * step;
    }
  }
  append_planes(w, x, dim, n_new, quantized ? 4 : 8, block_starts);
}

template <class V>
void read_attribute_base(Reader& r, std::vector<V>& out, std::size_t n, bool quantized, const char* what) {
  constexpr int dim = V::size_;
  const double step = quantized ? r.f64() : 0.0;
  if (quantized && !(step > 0.0 && std::isfinite(step)))
    throw Error(ErrorCode::InvalidGeometry, std::string("BASE: the ") + what + " step is not a positive number");
  out.resize(n);
  for (V& value : out)
    for (int c = 0; c < dim; ++c) {
      value[c] = quantized ? static_cast<double>(static_cast<std::int32_t>(r.u32())) * step : r.f64();
      if (!std::isfinite(value[c]))
        throw Error(ErrorCode::InvalidGeometry, std::string("BASE: a vertex's ") + what + " is not finite");
    }
}

template <class V>
void read_attribute_level(Reader& r, std::vector<V>& out, const ScmLevel& L, bool quantized, const char* what) {
  constexpr int dim = V::size_;
  const std::size_t n_new = L.n_vertices - L.first_new_vertex;
  const double step = quantized ? r.f64() : 0.0;
  if (quantized && !(step > 0.0 && std::isfinite(step)))
    throw Error(ErrorCode::InvalidGeometry, std::string("LEVL: the ") + what + " step is not a positive number");
  const int bytes_per = quantized ? 4 : 8;
  out.resize(L.n_vertices);
  std::vector<std::uint64_t> x(dim * n_new);
  gather_planes(r.p + r.at, dim, n_new, bytes_per, 0, n_new, x.data());
  for (std::size_t i = 0; i < n_new; ++i) {
    const auto [a, b] = L.parent_edge[i];
    V& value = out[L.first_new_vertex + i];
    for (int c = 0; c < dim; ++c) {
      const std::uint64_t coefficient = x[dim * i + c];
      const double pred = 0.5 * (out[a][c] + out[b][c]);
      value[c] = quantized ? pred + static_cast<double>(unzigzag(static_cast<std::uint32_t>(coefficient))) * step
                           : double_of(bits_of(pred) ^ coefficient);
      if (!std::isfinite(value[c]))
        throw Error(ErrorCode::InvalidGeometry, std::string("LEVL: a vertex's ") + what + " is not finite");
    }
  }
  r.at += static_cast<std::size_t>(dim * bytes_per) * n_new;
}

// A level's stated error: NaN (unknown), or a finite distance >= 0.
double checked_error(double error, const std::string& chunk) {
  if (!std::isnan(error) && !(error >= 0.0 && std::isfinite(error)))
    throw Error(ErrorCode::InvalidGeometry, chunk + ": the error bound is neither unknown (NaN) nor a distance >= 0");
  return error;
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

std::string hex(std::size_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  do s.insert(s.begin(), digits[v & 15]), v >>= 4;
  while (v);
  return "0x" + s;
}

}  // namespace

double ScmHeader::diagonal() const {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) d2 += (bbox_max[k] - bbox_min[k]) * (bbox_max[k] - bbox_min[k]);
  return std::sqrt(d2);
}

std::vector<std::uint8_t> encode_scm(const ScmHierarchy& h, const ScmEncodeOptions& options,
                                     const VertexAttributes& attributes) {
  const ScmLimits limits;
  if (h.levels.empty() || h.levels.size() > limits.max_levels)
    throw Error(ErrorCode::InvalidArgument, "a .scm file holds 1 to " + std::to_string(limits.max_levels) +
                                                " levels, the hierarchy has " + std::to_string(h.levels.size()));
  const ScmLevel& base = h.levels[0];
  if (base.n_vertices > limits.max_base_vertices || base.triangles.size() > limits.max_base_triangles)
    throw Error(ErrorCode::InvalidArgument, "the base mesh exceeds the .scm limits");
  for (const Vec3& p : h.positions)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw Error(ErrorCode::InvalidArgument, "a vertex position is not finite: it cannot be written");
  const bool has_texcoords = !attributes.texcoords.empty(), has_normals = !attributes.normals.empty();
  if ((has_texcoords && attributes.texcoords.size() != h.positions.size()) ||
      (has_normals && attributes.normals.size() != h.positions.size()))
    throw Error(ErrorCode::InvalidArgument, "per-vertex attributes need one value per vertex of the hierarchy");
  for (const Vec2& t : attributes.texcoords)
    if (!std::isfinite(t[0]) || !std::isfinite(t[1]))
      throw Error(ErrorCode::InvalidArgument, "a texture coordinate is not finite: it cannot be written");
  for (const Vec3& n : attributes.normals)
    if (!std::isfinite(n[0]) || !std::isfinite(n[1]) || !std::isfinite(n[2]))
      throw Error(ErrorCode::InvalidArgument, "a normal is not finite: it cannot be written");
  // The decoder rebuilds the numbering from the masks, level by level, as
  // this builder does below: it must be the one the hierarchy has.
  HierarchyBuilder canonical(h.level_mesh(0));

  std::vector<std::uint8_t> file(std::begin(kMagic), std::end(kMagic));
  const int zl = std::clamp(options.zlib_level, 0, 9);

  Writer head;
  head.u16(kScmVersionMajor);
  head.u16(kScmVersionMinor);
  head.u32((has_texcoords ? ScmHeader::kTexcoords : 0) | (has_normals ? ScmHeader::kNormals : 0));
  head.u32(static_cast<std::uint32_t>(h.levels.size()));
  head.u32(static_cast<std::uint32_t>(base.n_vertices));
  head.u32(static_cast<std::uint32_t>(base.triangles.size()));
  Vec3 lo = h.positions.empty() ? Vec3(0, 0, 0) : h.positions[0], hi = lo;
  for (const Vec3& p : h.positions) lo.minimize(p), hi.maximize(p);
  for (int k = 0; k < 3; ++k) head.f64(lo[k]);
  for (int k = 0; k < 3; ++k) head.f64(hi[k]);
  const bool quantized = options.quantization_bits > 0;
  const bool local_frame = quantized && options.local_frame;
  if (options.place_new_vertices && !local_frame)
    throw Error(ErrorCode::InvalidArgument, "placing new vertices needs quantized local-frame coding");
  if (options.quantization_bits < 0 || options.quantization_bits > 30)
    throw Error(ErrorCode::InvalidArgument, "quantization bits must be in [0, 30]");
  head.u8(options.units);
  head.u8(local_frame ? kPositionsQuantizedLocalFrame
                      : quantized ? kPositionsQuantizedXyz : kPositionsLosslessXor);
  head.u8(options.predictor == ScmPredictor::Butterfly ? kPredictorButterfly : kPredictorMidpoint);
  if (options.tangent_shift < 0 || options.tangent_shift > ScmHeader::kMaxTangentShift)
    throw Error(ErrorCode::InvalidArgument, "the tangent shift must be in [0, " +
                                                std::to_string(ScmHeader::kMaxTangentShift) + "]");
  const int tangent_shift = local_frame ? options.tangent_shift : 0;
  head.u8(static_cast<std::uint8_t>(tangent_shift));

  // Quantized: one grid over the bounding box, origin at its minimum. The
  // encoder predicts from the positions the decoder will have, so errors do
  // not add up level over level.
  double step = 0.0;
  if (quantized) {
    const Vec3 ext = hi - lo;
    const double largest = std::max({ext[0], ext[1], ext[2]});
    step = largest > 0.0 ? largest / static_cast<double>((1ll << options.quantization_bits) - 1) : 1.0;
  }
  std::vector<Vec3> decoded = h.positions;
  auto quantize = [&](double value, double origin) {
    const double q = std::nearbyint((value - origin) / step);
    if (!(std::abs(q) < 2147483647.0)) throw Error(ErrorCode::InvalidArgument, "a residual overflows 32 bits");
    return static_cast<std::int32_t>(q);
  };

  // The base mesh: plain (grid coordinates or doubles, then indices) or,
  // quantized, as a Draco stream of the same grid coordinates and triangles
  // in the same order (format/draco_base.h), whichever is smaller deflated
  // unless the options insist.
  if (options.base_coding == ScmBaseCoding::Draco && !quantized)
    throw Error(ErrorCode::InvalidArgument, "a Draco-coded base mesh needs quantized positions");
  std::vector<GridPoint> grid(base.n_vertices);
  Writer b;
  b.f64(level_error(options, 0));
  if (quantized) b.f64(step);
  Writer plain, draco;
  for (std::size_t v = 0; v < base.n_vertices; ++v)
    for (int k = 0; k < 3; ++k) {
      if (!quantized) {
        plain.f64(h.positions[v][k]);
        continue;
      }
      grid[v][k] = quantize(h.positions[v][k], lo[k]);
      plain.u32(static_cast<std::uint32_t>(grid[v][k]));
      decoded[v][k] = lo[k] + static_cast<double>(grid[v][k]) * step;
    }
  for (const Triangle& t : base.triangles)
    for (int k = 0; k < 3; ++k) plain.u32(static_cast<std::uint32_t>(t[k]));
  bool draco_base = false;
  if (quantized && options.base_coding != ScmBaseCoding::Plain) {
    const std::vector<std::uint8_t> stream = encode_base_draco(grid, base.triangles);
    draco.u32(static_cast<std::uint32_t>(stream.size()));
    draco.bytes.insert(draco.bytes.end(), stream.begin(), stream.end());
    // Readers refuse a Draco base much longer than the plain one (parse_chunk).
    const bool fits = draco.bytes.size() <= plain.bytes.size() + 4 + 256;
    if (options.base_coding == ScmBaseCoding::Draco && !fits)
      throw Error(ErrorCode::InvalidArgument, "the Draco stream of the base mesh is too long for a .scm reader");
    draco_base = fits && (options.base_coding == ScmBaseCoding::Draco ||
                          smallest_deflate(draco.bytes, std::max(zl, 1), {}).size() <
                              smallest_deflate(plain.bytes, std::max(zl, 1), {}).size());
  }
  const std::vector<std::uint8_t>& mesh_bytes = draco_base ? draco.bytes : plain.bytes;
  b.bytes.insert(b.bytes.end(), mesh_bytes.begin(), mesh_bytes.end());
  if (draco_base) head.bytes[4] |= static_cast<std::uint8_t>(ScmHeader::kDracoBase);  // flags, little-endian
  append_chunk(file, "HEAD", head.bytes, 0);
  // Attributes on grids of their own: texture coordinates 2^bits - 1 steps
  // over their largest extent, unit normals' components over [-1, 1].
  if (options.quantization_bits > 0 && (options.texcoord_bits < 1 || options.texcoord_bits > 30 ||
                                        options.normal_bits < 1 || options.normal_bits > 30))
    throw Error(ErrorCode::InvalidArgument, "texture coordinate and normal bits must be in [1, 30]");
  double uv_step = 0.0, normal_step = 0.0;
  if (quantized && has_texcoords) {
    Vec2 uv_lo = attributes.texcoords[0], uv_hi = uv_lo;
    for (const Vec2& t : attributes.texcoords) uv_lo.minimize(t), uv_hi.maximize(t);
    const double extent = std::max(uv_hi[0] - uv_lo[0], uv_hi[1] - uv_lo[1]);
    uv_step = extent > 0.0 ? extent / static_cast<double>((1ll << options.texcoord_bits) - 1) : 1.0;
  }
  if (quantized && has_normals) normal_step = 2.0 / static_cast<double>((1ll << options.normal_bits) - 1);
  VertexAttributes decoded_attributes = attributes;
  if (has_texcoords)
    write_attribute_base(b, attributes.texcoords, decoded_attributes.texcoords, base.n_vertices, uv_step);
  if (has_normals) write_attribute_base(b, attributes.normals, decoded_attributes.normals, base.n_vertices, normal_step);
  append_chunk(file, "BASE", b.bytes, zl);

  for (int l = 1; l <= h.finest_level(); ++l) {
    const ScmLevel& coarse = h.levels[l - 1];
    const ScmLevel& L = h.levels[l];
    const std::size_t n_new = L.n_vertices - L.first_new_vertex;
    std::vector<std::uint64_t> x(3 * n_new);
    canonical.add_level(coarse.refined);
    if (canonical.hierarchy().levels[l].parent_edge != L.parent_edge)
      throw Error(ErrorCode::InvalidArgument, "the hierarchy is not in the canonical numbering of its masks");
    // Predictions and frames from the coarser levels' decoded positions, all
    // final by now, by the same bulk calls the decoder makes.
    std::vector<NewVertexNeighbours> neighbours(n_new);
    canonical.new_vertex_neighbours(0, n_new, neighbours.data());
    std::vector<Vec3> predictions(n_new);
    predict_new_vertices(decoded, n_new, L.parent_edge.data(), neighbours.data(), options.predictor,
                         predictions.data());
    std::vector<CoefficientFrame> frames;
    if (local_frame) {
      frames.resize(n_new);
      coefficient_frames(decoded, coarse.triangles, n_new, neighbours.data(), L.parent_edge.data(), frames.data());
    }
    std::vector<Vec3> targets(h.positions.begin() + static_cast<std::ptrdiff_t>(L.first_new_vertex),
                              h.positions.begin() + static_cast<std::ptrdiff_t>(L.n_vertices));
    if (options.place_new_vertices) {
      const ScmNewVertices level{l, &h, &decoded, n_new, predictions.data(), frames.data(), step};
      options.place_new_vertices(level, targets);
      if (targets.size() != n_new) throw Error(ErrorCode::InvalidArgument, "the vertex placement changed the vertex count");
      for (const Vec3& t : targets)
        if (!std::isfinite(t[0]) || !std::isfinite(t[1]) || !std::isfinite(t[2]))
          throw Error(ErrorCode::InvalidArgument, "the vertex placement gave a non-finite position");
    }
    for (std::size_t i = 0; i < n_new; ++i) {
      const Vec3& pred = predictions[i];
      const std::size_t v = L.first_new_vertex + i;
      if (local_frame) {
        const CoefficientFrame& f = frames[i];
        const Vec3 d = targets[i] - pred;
        std::int32_t q[3];
        for (int j = 0; j < 3; ++j) {
          const double on_axis = OpenMesh::dot(d, f[j]);
          q[j] = quantize(j < 2 ? std::ldexp(on_axis, -tangent_shift) : on_axis, 0.0);
          x[3 * i + j] = zigzag(q[j]);
        }
        double r[3];
        frame_residuals(q, tangent_shift, r);
        decoded[v] = from_frame(pred, f, r, step);
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        if (quantized) {
          const std::int32_t q = quantize(h.positions[v][k], pred[k]);
          x[3 * i + k] = zigzag(q);
          decoded[v][k] = pred[k] + static_cast<double>(q) * step;
        } else {
          x[3 * i + k] = bits_of(h.positions[v][k]) ^ bits_of(pred[k]);
        }
      }
    }
    // Quantized: as few byte planes as hold every zigzagged residual of the
    // level (the finest levels' residuals are a few steps: one or two).
    int bytes_per = 8;
    if (quantized) {
      const std::uint64_t largest = x.empty() ? 0 : *std::max_element(x.begin(), x.end());
      bytes_per = 1;
      while (bytes_per < 4 && (largest >> (8 * bytes_per)) != 0) ++bytes_per;
    }
    Writer w;
    w.u32(static_cast<std::uint32_t>(l));
    w.f64(level_error(options, l));
    if (quantized) {
      w.f64(step);
      w.u8(static_cast<std::uint8_t>(bytes_per));
    }
    std::vector<std::uint8_t> mask((coarse.refined.size() + 7) / 8, 0);
    for (std::size_t t = 0; t < coarse.refined.size(); ++t)
      if (coarse.refined[t]) mask[t / 8] |= static_cast<std::uint8_t>(1u << (t % 8));
    w.bytes.insert(w.bytes.end(), mask.begin(), mask.end());
    std::vector<std::size_t> planes;
    append_planes(w, x, 3, n_new, bytes_per, planes);
    if (has_texcoords)
      write_attribute_level(w, attributes.texcoords, decoded_attributes.texcoords, L, uv_step, planes);
    if (has_normals) write_attribute_level(w, attributes.normals, decoded_attributes.normals, L, normal_step, planes);
    append_chunk(file, "LEVL", w.bytes, zl, planes);
  }
  append_chunk(file, "END ", {}, 0);
  return file;
}

void write_scm(const std::string& path, const ScmHierarchy& h, const ScmEncodeOptions& options,
               const VertexAttributes& attributes) {
  write_file_atomically(path, encode_scm(h, options, attributes));
}

// ---------------------------------------------------------------------------
// Decoding

ScmDecoder::ScmDecoder(ScmLimits limits) : limits_(limits) {}

const ScmHierarchy& ScmDecoder::hierarchy() const { return builder_ ? builder_->hierarchy() : kNoLevels; }

ScmHierarchy ScmDecoder::take_hierarchy() {
  ScmHierarchy h = builder_ ? builder_->take() : ScmHierarchy{};
  builder_.reset();
  fail("the decoded levels were taken out of this decoder");
  return h;
}

void ScmDecoder::fail(const std::string& why) {
  status_ = Status::Failed;
  error_ = why;
}

ScmDecoder::Status ScmDecoder::feed(const std::uint8_t* data, std::size_t size) {
  if (status_ != Status::NeedMore) {
    if (status_ == Status::Complete && size > 0)
      fail("bytes after the END chunk at offset " + std::to_string(consumed_));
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
      fail("not a .scm file: bad magic (the first 8 bytes must be 89 53 43 4d 0d 0a 1a 0a)");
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
  } catch (const Error& e) {
    fail(e.what());
  }
  if (status_ == Status::Complete && n > 0)
    fail("bytes after the END chunk at offset " + std::to_string(consumed_));
  if (status_ == Status::NeedMore) keep_rest();
  else buffer_.clear();
  return status_;
}

std::size_t ScmDecoder::parse_chunk(const std::uint8_t* data, std::size_t size) {
  if (size < kChunkHeaderBytes) return 0;
  Reader r{data, size};
  const std::string tag(reinterpret_cast<const char*>(data), 4);
  r.at = 4;
  const std::uint8_t codec = r.u8();
  const std::uint8_t reserved[3] = {r.u8(), r.u8(), r.u8()};
  const std::uint32_t stored_size = r.u32(), raw_size = r.u32();
  const std::string where = "chunk '" + tag + "' at offset " + std::to_string(consumed_);
  auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  for (char c : tag)
    if (!(letter(c) || c == ' ') || !letter(tag[0]))
      throw Error(ErrorCode::InvalidGeometry, where + ": not a chunk tag (file corrupt or not .scm)");
  if (codec > kCodecZlib) throw Error(ErrorCode::InvalidGeometry, where + ": unknown codec " + std::to_string(codec));
  if (reserved[0] || reserved[1] || reserved[2])
    throw Error(ErrorCode::InvalidGeometry, where + ": reserved header bytes are not zero");
  if (codec == kCodecStored && stored_size != raw_size)
    throw Error(ErrorCode::InvalidGeometry, where + ": stored chunk with different stored and raw sizes");

  // Every size is checked against what the chunk can hold before anything
  // is allocated or inflated (no decompression bombs).
  const bool critical = tag[0] >= 'A' && tag[0] <= 'Z';
  std::uint64_t max_raw = limits_.max_chunk_bytes;
  if (!has_header_ && tag != "HEAD") throw Error(ErrorCode::InvalidGeometry, where + ": the first chunk must be HEAD");
  if (tag == "HEAD") {
    if (has_header_) throw Error(ErrorCode::InvalidGeometry, where + ": a second HEAD");
    if (codec != kCodecStored) throw Error(ErrorCode::InvalidGeometry, where + ": HEAD must be stored (codec 0)");
    if (raw_size < kHeadBytes || raw_size > 4096)
      throw Error(ErrorCode::InvalidGeometry, where + ": HEAD of " + std::to_string(raw_size) + " bytes");
    max_raw = raw_size;
  } else if (tag == "BASE") {
    if (levels_decoded() >= 0) throw Error(ErrorCode::InvalidGeometry, where + ": a second BASE");
    const bool quantized = header_.position_coding != kPositionsLosslessXor;
    const std::uint64_t attributes = attribute_section_bytes(header_, header_.base_vertices);
    const std::uint64_t expect =
        (quantized ? 16 + 12ull * header_.base_vertices : 8 + 24ull * header_.base_vertices) +
        12ull * header_.base_triangles + attributes;
    // A Draco stream of the base: its own length is checked once read;
    // here, that it is no longer than the plain coding plus Draco's headers.
    if (header_.draco_base()) {
      if (raw_size < 20 + attributes || raw_size > expect + 4 + 256)
        throw Error(ErrorCode::InvalidGeometry, where + ": " + std::to_string(raw_size) +
                                                     " bytes cannot hold a Draco base of the header's counts");
      max_raw = raw_size;
    } else if (raw_size != expect)
      throw Error(ErrorCode::InvalidGeometry, where + ": " + std::to_string(raw_size) + " bytes, the header's " +
                                                   "counts need " + std::to_string(expect));
  } else if (tag == "LEVL") {
    if (levels_decoded() < 0) throw Error(ErrorCode::InvalidGeometry, where + ": a level before BASE");
    const std::uint64_t n_red = hierarchy().levels.back().triangles.size();
    // Level number, error, mask, and at most three new vertices per refined triangle.
    const std::uint64_t fixed = header_.position_coding != kPositionsLosslessXor ? 21 : 12;
    max_raw = fixed + (n_red + 7) / 8 + 72 * n_red + attribute_section_bytes(header_, 3 * n_red);
    if (raw_size > max_raw || raw_size < fixed + (n_red + 7) / 8)
      throw Error(ErrorCode::InvalidGeometry, where + ": " + std::to_string(raw_size) + " bytes cannot be level " +
                                                   std::to_string(levels_decoded() + 1) + " of " +
                                                   std::to_string(n_red) + " parent triangles");
  } else if (tag == "END ") {
    if (raw_size != 0) throw Error(ErrorCode::InvalidGeometry, where + ": END must be empty");
  } else if (critical) {
    throw Error(ErrorCode::InvalidGeometry,
                where + ": unknown critical chunk (a reader of version 3.0 cannot skip chunks whose tag starts "
                        "with a capital letter)");
  }
  if (raw_size > max_raw || stored_size > max_raw + max_raw / 16 + 1024)
    throw Error(ErrorCode::InvalidGeometry, where + ": sizes beyond the limits");

  const std::size_t total = kChunkHeaderBytes + stored_size + kCrcBytes;
  if (size < total) return 0;  // the rest has not arrived yet
  r.at = kChunkHeaderBytes + stored_size;
  const std::uint32_t crc = r.u32();
  if (crc != crc_of(data, kChunkHeaderBytes + stored_size))
    throw Error(ErrorCode::InvalidGeometry, where + ": CRC-32 mismatch (the file is corrupt)");

  ScmChunkInfo info{tag, consumed_, total, raw_size, -1};
  if (!critical) {  // ancillary: checked and skipped, never inflated
    chunks_.push_back(info);
    consumed_ += total;
    return total;
  }
  // Stored payloads are read where they are; inflated ones go to a buffer
  // that is written once (not zeroed first).
  const std::uint8_t* stored = data + kChunkHeaderBytes;
  std::unique_ptr<std::uint8_t[]> inflated;
  if (codec != kCodecStored) {
    inflated.reset(new std::uint8_t[std::max<std::size_t>(raw_size, 1)]);
    // libdeflate: the same RFC 1950 checks as zlib's inflate (header,
    // window, no preset dictionary, Adler-32), two to three times as fast.
    const std::unique_ptr<libdeflate_decompressor, void (*)(libdeflate_decompressor*)> inflater(
        libdeflate_alloc_decompressor(), libdeflate_free_decompressor);
    if (!inflater) throw std::bad_alloc();
    std::size_t consumed = 0;
    const libdeflate_result z = libdeflate_zlib_decompress_ex(inflater.get(), stored, stored_size, inflated.get(),
                                                              raw_size, &consumed, nullptr);
    if (z != LIBDEFLATE_SUCCESS)
      throw Error(ErrorCode::InvalidGeometry, where + ": the zlib data does not inflate to its stated size");
    if (consumed != stored_size)
      throw Error(ErrorCode::InvalidGeometry, where + ": " + std::to_string(stored_size - consumed) +
                                                   " bytes after the end of the zlib stream");
  }

  const Payload raw{codec == kCodecStored ? stored : inflated.get(), raw_size};
  if (tag == "HEAD") decode_header(raw);
  else if (tag == "BASE") decode_base(raw), info.level = 0;
  else if (tag == "LEVL") decode_level(raw), info.level = levels_decoded();
  else if (tag == "END ") {
    if (levels_decoded() + 1 != static_cast<int>(header_.level_count))
      throw Error(ErrorCode::InvalidGeometry, where + ": END after " + std::to_string(levels_decoded() + 1) +
                                                   " levels, the header announces " +
                                                   std::to_string(header_.level_count));
    status_ = Status::Complete;
  }
  chunks_.push_back(info);
  consumed_ += total;
  return total;
}

void ScmDecoder::decode_header(Payload raw) {
  Reader r{raw.data(), raw.size()};
  ScmHeader h;
  h.version_major = r.u16();
  h.version_minor = r.u16();
  if (h.version_major != kScmVersionMajor)
    throw Error(ErrorCode::InvalidGeometry, "format version " + std::to_string(h.version_major) + "." +
                                                std::to_string(h.version_minor) + ": this reader reads version " +
                                                std::to_string(kScmVersionMajor) + ".x only");
  h.flags = r.u32();
  if (h.flags & ~(ScmHeader::kTexcoords | ScmHeader::kNormals | ScmHeader::kDracoBase))
    throw Error(ErrorCode::InvalidGeometry, "HEAD: unknown flags " + hex(h.flags));
  h.level_count = r.u32();
  h.base_vertices = r.u32();
  h.base_triangles = r.u32();
  for (int k = 0; k < 3; ++k) h.bbox_min[k] = r.f64();
  for (int k = 0; k < 3; ++k) h.bbox_max[k] = r.f64();
  h.units = r.u8();
  const std::uint8_t coding = r.u8();
  if (coding != kPositionsLosslessXor && coding != kPositionsQuantizedXyz &&
      coding != kPositionsQuantizedLocalFrame)
    throw Error(ErrorCode::InvalidGeometry, "HEAD: unknown position coding " + std::to_string(coding));
  h.position_coding = coding;
  h.predictor = r.u8();
  if (h.predictor != kPredictorMidpoint && h.predictor != kPredictorButterfly)
    throw Error(ErrorCode::InvalidGeometry, "HEAD: unknown predictor " + std::to_string(h.predictor));
  h.tangent_shift = r.u8();
  if (h.tangent_shift != 0 && coding != kPositionsQuantizedLocalFrame)
    throw Error(ErrorCode::InvalidGeometry, "HEAD: a tangent shift (byte 71) without position coding 2");
  if (h.tangent_shift > ScmHeader::kMaxTangentShift)
    throw Error(ErrorCode::InvalidGeometry, "HEAD: tangent shift " + std::to_string(h.tangent_shift) + " (0 to " +
                                                std::to_string(ScmHeader::kMaxTangentShift) + " allowed)");
  if (h.level_count < 1 || h.level_count > limits_.max_levels)
    throw Error(ErrorCode::InvalidGeometry, "HEAD: " + std::to_string(h.level_count) + " levels (1 to " +
                                                std::to_string(limits_.max_levels) + " allowed)");
  if (h.base_vertices < 3 || h.base_vertices > limits_.max_base_vertices || h.base_triangles < 1 ||
      h.base_triangles > limits_.max_base_triangles)
    throw Error(ErrorCode::InvalidGeometry, "HEAD: a base mesh of " + std::to_string(h.base_vertices) +
                                                " vertices and " + std::to_string(h.base_triangles) +
                                                " triangles is beyond the limits");
  header_ = h;
  has_header_ = true;
}

void ScmDecoder::decode_base(Payload raw) {
  Reader r{raw.data(), raw.size()};
  const double error = checked_error(r.f64(), "BASE");
  const bool quantized = header_.position_coding != kPositionsLosslessXor;
  const double step = quantized ? r.f64() : 0.0;
  if (quantized && !(step > 0.0 && std::isfinite(step)))
    throw Error(ErrorCode::InvalidGeometry, "BASE: the quantization step is not a positive number");
  TriangleMesh base;
  if (header_.draco_base()) {
    if (!quantized) throw Error(ErrorCode::InvalidGeometry, "BASE: a Draco-coded base needs quantized positions");
    const std::uint32_t n = r.u32();
    if (n > raw.size() - r.at) throw Error(ErrorCode::InvalidGeometry, "BASE: the Draco stream overruns the chunk");
    const DracoGridBase d = decode_base_draco(raw.data() + r.at, n, header_.base_vertices, header_.base_triangles);
    r.at += n;
    base.points.resize(header_.base_vertices);
    for (std::size_t v = 0; v < base.points.size(); ++v)
      for (int k = 0; k < 3; ++k)
        base.points[v][k] = header_.bbox_min[k] + static_cast<double>(d.grid_points[v][k]) * step;
    base.triangles = d.triangles;  // indices checked by decode_base_draco
    for (const Vec3& p : base.points)
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        throw Error(ErrorCode::InvalidGeometry, "BASE: a vertex position is not finite");
    const std::size_t attributes = attribute_section_bytes(header_, header_.base_vertices);
    if (raw.size() != r.at + attributes)
      throw Error(ErrorCode::InvalidGeometry, "BASE: " + std::to_string(raw.size()) + " bytes, the Draco stream and " +
                                                  "attributes need " + std::to_string(r.at + attributes));
  } else {
    base.points.resize(header_.base_vertices);
    for (Vec3& p : base.points)
      for (int k = 0; k < 3; ++k) {
        p[k] = quantized ? header_.bbox_min[k] + static_cast<double>(static_cast<std::int32_t>(r.u32())) * step
                         : r.f64();
        if (!std::isfinite(p[k])) throw Error(ErrorCode::InvalidGeometry, "BASE: a vertex position is not finite");
      }
    base.triangles.resize(header_.base_triangles);
    for (Triangle& t : base.triangles)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = r.u32();
        if (v >= header_.base_vertices)
          throw Error(ErrorCode::InvalidTopology, "BASE: a triangle names vertex " + std::to_string(v) + " of " +
                                                      std::to_string(header_.base_vertices));
        t[k] = static_cast<int>(v);
      }
  }
  if (header_.has_texcoords()) read_attribute_base(r, attributes_.texcoords, base.points.size(), quantized, "texture coordinate");
  if (header_.has_normals()) read_attribute_base(r, attributes_.normals, base.points.size(), quantized, "normal");
  builder_ = std::make_unique<HierarchyBuilder>(base);  // checks it is manifold and oriented
  level_error_.push_back(error);
  level_step_.push_back(step);
}

void ScmDecoder::decode_level(Payload raw) {
  Reader r{raw.data(), raw.size()};
  const int l = static_cast<int>(r.u32());
  if (l != levels_decoded() + 1)
    throw Error(ErrorCode::InvalidGeometry, "LEVL: level " + std::to_string(l) + " where level " +
                                                std::to_string(levels_decoded() + 1) + " comes next");
  if (l >= static_cast<int>(header_.level_count))
    throw Error(ErrorCode::InvalidGeometry, "LEVL: level " + std::to_string(l) + " beyond the header's " +
                                                std::to_string(header_.level_count) + " levels");
  const double error = checked_error(r.f64(), "LEVL " + std::to_string(l));
  const bool quantized = header_.position_coding != kPositionsLosslessXor;
  const double step = quantized ? r.f64() : 0.0;
  if (quantized && !(step > 0.0 && std::isfinite(step)))
    throw Error(ErrorCode::InvalidGeometry, "LEVL " + std::to_string(l) + ": the quantization step is not positive");
  const int coefficient_bytes = quantized ? r.u8() : 8;  // lossless: the 8 bytes of an XOR
  if (coefficient_bytes < 1 || coefficient_bytes > (quantized ? 4 : 8))
    throw Error(ErrorCode::InvalidGeometry, "LEVL " + std::to_string(l) + ": " + std::to_string(coefficient_bytes) +
                                                " bytes per coefficient (1 to 4 allowed)");
  const std::size_t n_red = hierarchy().levels.back().triangles.size();
  std::vector<unsigned char> mask(n_red);
  std::size_t n_refined = 0;
  for (std::size_t t = 0; t < n_red; ++t) {
    mask[t] = (raw[r.at + t / 8] >> (t % 8)) & 1u;
    n_refined += mask[t];
  }
  for (std::size_t t = n_red; t < 8 * ((n_red + 7) / 8); ++t)
    if ((raw[r.at + t / 8] >> (t % 8)) & 1u)
      throw Error(ErrorCode::InvalidGeometry, "LEVL " + std::to_string(l) + ": padding bits of the mask are set");
  r.at += (n_red + 7) / 8;
  if (4 * n_refined > limits_.max_triangles_per_level)
    throw Error(ErrorCode::InvalidGeometry, "LEVL " + std::to_string(l) + ": beyond the triangle limit");

  try {
    builder_->add_level(mask);  // refuses before it changes anything
  } catch (const Error& e) {
    throw Error(ErrorCode::InvalidTopology, "LEVL " + std::to_string(l) + ": inconsistent adaptivity mask: " + e.what());
  }
  // The builder now holds level l, its new vertices at their parents'
  // midpoints; they are decoded in place (predictions only read coarser
  // vertices), and until all of them have passed, a failure takes the
  // level back off: a level is never shown before it is whole.
  ScmHierarchy& next = builder_->hierarchy();
  try {
    decode_positions(raw, r.at, step, coefficient_bytes);
  } catch (const Error&) {
    drop_finest_level(next);
    if (header_.has_texcoords()) attributes_.texcoords.resize(next.positions.size());
    if (header_.has_normals()) attributes_.normals.resize(next.positions.size());
    throw;
  }
  level_error_.push_back(error);
  level_step_.push_back(step);
}

void ScmDecoder::decode_positions(Payload raw, std::size_t at, double step, int bytes_per) {
  ScmHierarchy& next = builder_->hierarchy();
  const int l = next.finest_level();
  const bool quantized = header_.position_coding != kPositionsLosslessXor;
  const bool local_frame = header_.position_coding == kPositionsQuantizedLocalFrame;
  const ScmPredictor predictor =
      header_.predictor == kPredictorButterfly ? ScmPredictor::Butterfly : ScmPredictor::Midpoint;
  const ScmLevel& L = next.levels.back();
  const std::size_t n_new = L.n_vertices - L.first_new_vertex;
  Reader r{raw.data(), raw.size(), at};
  const std::size_t expect = r.at + 3 * bytes_per * n_new + attribute_section_bytes(header_, n_new);
  if (raw.size() != expect) {
    throw Error(ErrorCode::InvalidGeometry, "LEVL " + std::to_string(l) + ": " + std::to_string(raw.size()) +
                                                " bytes, its mask needs " + std::to_string(expect));
  }
  std::vector<Vec3>& positions = next.positions;
  const std::vector<Triangle>& coarse = next.levels[l - 1].triangles;
  const std::uint8_t* planes = raw.data() + r.at;
  auto not_finite = [&]() {
    return Error(ErrorCode::InvalidGeometry, "LEVL " + std::to_string(l) + ": a vertex position is not finite");
  };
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
          out[j][k] = predictions[j][k] +
                      static_cast<double>(unzigzag(static_cast<std::uint32_t>(coefficient(j, k)))) * step;
    } else {
      for (std::size_t j = 0; j < count; ++j)
        for (int k = 0; k < 3; ++k) out[j][k] = double_of(bits_of(predictions[j][k]) ^ coefficient(j, k));
    }
    // One check per block, without a branch per coordinate (hence & on
    // integers, not &&).
    unsigned finite = 1;
    for (std::size_t j = 0; j < count; ++j)
      for (int k = 0; k < 3; ++k) finite &= static_cast<unsigned>(std::isfinite(out[j][k]));
    if (finite == 0) throw not_finite();
  }
  r.at += 3 * bytes_per * n_new;
  if (header_.has_texcoords()) read_attribute_level(r, attributes_.texcoords, L, quantized, "texture coordinate");
  if (header_.has_normals()) read_attribute_level(r, attributes_.normals, L, quantized, "normal");
}

ScmFile read_scm(const std::string& path, const ScmLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::Io, "cannot open " + path);
  ScmDecoder d(limits);
  ScmFile out;
  std::vector<std::uint8_t> block(1 << 16);
  while (in && d.status() == ScmDecoder::Status::NeedMore) {
    in.read(reinterpret_cast<char*>(block.data()), static_cast<std::streamsize>(block.size()));
    const std::size_t n = static_cast<std::size_t>(in.gcount());
    out.file_bytes += n;
    d.feed(block.data(), n);
  }
  if (in.bad()) throw Error(ErrorCode::Io, "cannot read " + path);
  // Bytes after END are reported by feed; read them to know.
  if (d.status() == ScmDecoder::Status::Complete && in.peek() != std::char_traits<char>::eof()) {
    const std::uint8_t extra = 0;
    d.feed(&extra, 1);
  }
  out.status = d.status();
  out.error = d.error();
  if (out.status == ScmDecoder::Status::NeedMore)
    out.error = "truncated: the file ends after level " + std::to_string(d.levels_decoded()) +
                (d.has_header() ? " of " + std::to_string(d.header().level_count - 1) : std::string(" (no header)"));
  out.header = d.header();
  out.hierarchy = d.take_hierarchy();
  out.level_error = d.level_error();
  out.level_step = d.level_step();
  out.attributes = d.take_attributes();
  out.chunks = d.chunks();
  return out;
}

}  // namespace scm
