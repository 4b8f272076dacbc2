// The .scm writer: a hierarchy as HEAD, BASE, one LEVL per level and END
// (format-spec/README.md).
#include "scm/format/scm_encode.h"

#include "format/attribute_coding.h"
#include "format/byte_layout.h"
#include "format/deflate.h"
#include "format/draco_base.h"
#include "format/material_chunk.h"
#include "format/prediction.h"
#include "scm/core/error.h"
#include "scm/core/files.h"
#include "scm/core/geometry.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace scm {

namespace {

constexpr double kUnknownError = std::numeric_limits<double>::quiet_NaN();

// Appends a chunk of payload `raw`: deflated (the smallest stream, see
// smallest_deflate) unless zlib_level is 0, the payload is empty or
// deflating does not make it smaller.
void append_chunk(std::vector<std::uint8_t>& file, const char tag[4], const std::vector<std::uint8_t>& raw,
                  int zlib_level, int threads, const std::vector<std::size_t>& block_starts = {}) {
  std::vector<std::uint8_t> stored;
  std::uint8_t codec = kCodecStored;
  if (zlib_level > 0 && !raw.empty()) {
    stored = smallest_deflate(raw, zlib_level, block_starts, threads);
    codec = kCodecZlib;
    if (stored.size() >= raw.size()) stored = raw, codec = kCodecStored;  // incompressible: keep it plain
  } else {
    stored = raw;
  }
  append_framed_chunk(file, tag, codec, stored, raw.size());
}

double level_error(const ScmEncodeOptions& o, int l) {
  return l < static_cast<int>(o.level_error.size()) ? o.level_error[l] : kUnknownError;
}

}  // namespace

double quantization_step(const std::array<Vec3, 2>& box, int bits) {
  const Vec3 ext = box[1] - box[0];
  const double largest = std::max({ext[0], ext[1], ext[2]});
  return largest > 0.0 ? largest / static_cast<double>((1ll << bits) - 1) : 1.0;
}

std::vector<double> level_steps_from_errors(const std::vector<double>& level_rms, double floor, double fraction,
                                            double growth) {
  if (level_rms.empty()) throw Error(ErrorCode::InvalidArgument, "per-level steps need at least one level's error");
  if (!(floor > 0.0 && std::isfinite(floor)) || !(fraction > 0.0 && std::isfinite(fraction)) || !(growth >= 1.0))
    throw Error(ErrorCode::InvalidArgument, "per-level steps: the floor and fraction must be > 0, growth >= 1");
  std::vector<double> steps(level_rms.size());
  for (std::size_t k = level_rms.size(); k-- > 0;) {
    const double e = level_rms[k];
    if (!(e >= 0.0 && std::isfinite(e)))
      throw Error(ErrorCode::InvalidArgument, "per-level steps: a level's error is not a finite distance >= 0");
    double st = std::max(floor, fraction * e);
    if (k + 1 < level_rms.size()) st = std::min(st, growth * steps[k + 1]);
    steps[k] = st;
  }
  return steps;
}

bool scm_draco_available() {
#if SCM_WITH_DRACO
  return true;
#else
  return false;
#endif
}

std::vector<std::uint8_t> encode_scm(const ScmHierarchy& h, const ScmEncodeOptions& options,
                                     const VertexAttributes& attributes, const ScmMaterial* material) {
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
  const bool has_colors = !attributes.colors.empty();
  if ((has_texcoords && attributes.texcoords.size() != h.positions.size()) ||
      (has_normals && attributes.normals.size() != h.positions.size()) ||
      (has_colors && attributes.colors.size() != h.positions.size()))
    throw Error(ErrorCode::InvalidArgument, "per-vertex attributes need one value per vertex of the hierarchy");
  for (const Vec2& t : attributes.texcoords)
    if (!std::isfinite(t[0]) || !std::isfinite(t[1]))
      throw Error(ErrorCode::InvalidArgument, "a texture coordinate is not finite: it cannot be written");
  for (const Vec3& n : attributes.normals)
    if (!std::isfinite(n[0]) || !std::isfinite(n[1]) || !std::isfinite(n[2]))
      throw Error(ErrorCode::InvalidArgument, "a normal is not finite: it cannot be written");
  for (const Vec4& c : attributes.colors)
    if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]) || !std::isfinite(c[3]))
      throw Error(ErrorCode::InvalidArgument, "a colour is not finite: it cannot be written");
  // The decoder rebuilds the numbering from the masks, level by level, as
  // this builder does below: it must be the one the hierarchy has.
  HierarchyBuilder canonical(h.level_mesh(0));

  std::vector<std::uint8_t> file(std::begin(kMagic), std::end(kMagic));
  const int zl = std::clamp(options.zlib_level, 0, 9);
  if (options.threads < 1 || options.threads > 64)
    throw Error(ErrorCode::InvalidArgument, "ScmEncodeOptions::threads must be in [1, 64]");
  const int threads = options.threads;

  Writer head;
  head.u16(kScmVersionMajor);
  // The lowest version that holds the file, so a file without 3.1's
  // colours and material stays readable by a 3.0 reader, byte for byte.
  head.u16(has_colors || material ? kScmVersionMinor : 0);
  head.u32((has_texcoords ? ScmHeader::kTexcoords : 0) | (has_normals ? ScmHeader::kNormals : 0) |
           (has_colors ? ScmHeader::kColors : 0));
  head.u32(static_cast<std::uint32_t>(h.levels.size()));
  head.u32(static_cast<std::uint32_t>(base.n_vertices));
  head.u32(static_cast<std::uint32_t>(base.triangles.size()));
  auto [lo, hi] = bounding_box(h.positions);
  if (options.box) {
    const auto& [box_lo, box_hi] = *options.box;
    for (int k = 0; k < 3; ++k)
      if (!(box_lo[k] <= lo[k] && hi[k] <= box_hi[k]) || !std::isfinite(box_lo[k]) || !std::isfinite(box_hi[k]))
        throw Error(ErrorCode::InvalidArgument, "the box given for the file does not contain every position");
    lo = box_lo, hi = box_hi;
  }
  for (int k = 0; k < 3; ++k) head.f64(lo[k]);
  for (int k = 0; k < 3; ++k) head.f64(hi[k]);
  const bool quantized = options.quantization_bits > 0;
  const bool local_frame = quantized && options.local_frame;
  if (options.place_new_vertices && !local_frame)
    throw Error(ErrorCode::InvalidArgument, "placing new vertices needs quantized local-frame coding");
  if (options.quantization_bits < 0 || options.quantization_bits > 30)
    throw Error(ErrorCode::InvalidArgument, "quantization bits must be in [0, 30]");
  head.u8(options.units);
  head.u8(local_frame ? kPositionsQuantizedLocalFrame : quantized ? kPositionsQuantizedXyz : kPositionsLosslessXor);
  head.u8(options.predictor == ScmPredictor::Butterfly ? kPredictorButterfly : kPredictorMidpoint);
  if (options.tangent_shift < 0 || options.tangent_shift > ScmHeader::kMaxTangentShift)
    throw Error(ErrorCode::InvalidArgument,
                "the tangent shift must be in [0, " + std::to_string(ScmHeader::kMaxTangentShift) + "]");
  const int tangent_shift = local_frame ? options.tangent_shift : 0;
  head.u8(static_cast<std::uint8_t>(tangent_shift));

  // Quantized: one grid over the bounding box, origin at its minimum. The
  // encoder predicts from the positions the decoder will have, so errors do
  // not add up level over level.
  // Each level's step: options.level_steps, or the one grid of
  // quantization_bits.
  const double grid_step = quantized ? quantization_step({lo, hi}, options.quantization_bits) : 0.0;
  if (!options.level_steps.empty()) {
    if (!quantized) throw Error(ErrorCode::InvalidArgument, "per-level steps need quantized positions");
    if (options.level_steps.size() != h.levels.size())
      throw Error(ErrorCode::InvalidArgument, "per-level steps: " + std::to_string(options.level_steps.size()) +
                                                  " given for " + std::to_string(h.levels.size()) + " levels");
    for (double st : options.level_steps)
      if (!(st > 0.0 && std::isfinite(st)))
        throw Error(ErrorCode::InvalidArgument, "a per-level step is not a positive finite distance");
  }
  auto step_of = [&](int level) { return options.level_steps.empty() ? grid_step : options.level_steps[level]; };
  double step = step_of(0);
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
  if (options.base_coding == ScmBaseCoding::Draco && !scm_draco_available())
    throw Error(ErrorCode::InvalidArgument,
                "built without Draco: this libscm cannot write a Draco-coded base mesh (use the plain coding)");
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
#if SCM_WITH_DRACO
  if (quantized && options.base_coding != ScmBaseCoding::Plain) {
    const std::vector<std::uint8_t> stream = encode_base_draco(grid, base.triangles);
    draco.u32(static_cast<std::uint32_t>(stream.size()));
    draco.bytes.insert(draco.bytes.end(), stream.begin(), stream.end());
    // Readers refuse a Draco base much longer than the plain one (parse_chunk).
    const bool fits = draco.bytes.size() <= plain.bytes.size() + 4 + 256;
    if (options.base_coding == ScmBaseCoding::Draco && !fits)
      throw Error(ErrorCode::InvalidArgument, "the Draco stream of the base mesh is too long for a .scm reader");
    draco_base = fits && (options.base_coding == ScmBaseCoding::Draco ||
                          smallest_deflate(draco.bytes, std::max(zl, 1), {}, threads).size() <
                              smallest_deflate(plain.bytes, std::max(zl, 1), {}, threads).size());
  }
#endif  // without Draco, Smallest is Plain
  const std::vector<std::uint8_t>& mesh_bytes = draco_base ? draco.bytes : plain.bytes;
  b.bytes.insert(b.bytes.end(), mesh_bytes.begin(), mesh_bytes.end());
  if (draco_base) head.bytes[4] |= static_cast<std::uint8_t>(ScmHeader::kDracoBase);  // flags, little-endian
  append_chunk(file, "HEAD", head.bytes, 0, threads);
  // Attributes on grids of their own: texture coordinates 2^bits - 1 steps
  // over their largest extent, unit normals' components over [-1, 1].
  if (options.quantization_bits > 0 &&
      (options.texcoord_bits < 1 || options.texcoord_bits > 30 || options.normal_bits < 1 || options.normal_bits > 30 ||
       options.color_bits < 1 || options.color_bits > 30))
    throw Error(ErrorCode::InvalidArgument, "texture coordinate, normal and colour bits must be in [1, 30]");
  double uv_step = 0.0, normal_step = 0.0, color_step = 0.0;
  if (quantized && has_texcoords) {
    Vec2 uv_lo = attributes.texcoords[0], uv_hi = uv_lo;
    for (const Vec2& t : attributes.texcoords) uv_lo.minimize(t), uv_hi.maximize(t);
    const double extent = std::max(uv_hi[0] - uv_lo[0], uv_hi[1] - uv_lo[1]);
    uv_step = extent > 0.0 ? extent / static_cast<double>((1ll << options.texcoord_bits) - 1) : 1.0;
  }
  if (quantized && has_normals) normal_step = 2.0 / static_cast<double>((1ll << options.normal_bits) - 1);
  if (quantized && has_colors) color_step = 1.0 / static_cast<double>((1ll << options.color_bits) - 1);
  VertexAttributes decoded_attributes = attributes;
  if (has_texcoords)
    write_attribute_base(b, attributes.texcoords, decoded_attributes.texcoords, base.n_vertices, uv_step);
  if (has_normals)
    write_attribute_base(b, attributes.normals, decoded_attributes.normals, base.n_vertices, normal_step);
  if (has_colors) write_attribute_base(b, attributes.colors, decoded_attributes.colors, base.n_vertices, color_step);
  append_chunk(file, "BASE", b.bytes, zl, threads);
  // Stored: PNG and JPEG are compressed already.
  if (material) append_chunk(file, "mtrl", encode_material_chunk(*material), 0, threads);

  for (int l = 1; l <= h.finest_level(); ++l) {
    step = step_of(l);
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
      if (targets.size() != n_new)
        throw Error(ErrorCode::InvalidArgument, "the vertex placement changed the vertex count");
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
    if (has_texcoords) write_attribute_level(w, attributes.texcoords, decoded_attributes.texcoords, L, uv_step, planes);
    if (has_normals) write_attribute_level(w, attributes.normals, decoded_attributes.normals, L, normal_step, planes);
    if (has_colors) write_attribute_level(w, attributes.colors, decoded_attributes.colors, L, color_step, planes);
    append_chunk(file, "LEVL", w.bytes, zl, threads, planes);
  }
  append_chunk(file, "END ", {}, 0, threads);
  return file;
}

void write_scm(const std::string& path, const ScmHierarchy& h, const ScmEncodeOptions& options,
               const VertexAttributes& attributes, const ScmMaterial* material) {
  write_file_atomically(path, encode_scm(h, options, attributes, material));
}

}  // namespace scm
