// The .scm file: a subdivision-connectivity hierarchy (refine/hierarchy.h)
// as a sequence of checksummed chunks, one per level, that can be read
// progressively: any prefix of a file that ends on a level chunk is a
// valid coarser hierarchy. The byte layout is specified in
// format-spec/README.md; this is its reference implementation.
//
// Positions are predicted from the coarser levels (the midpoint of the
// parent edge, or the butterfly stencil around it) and coded either
// losslessly (the XOR of the bits of position and prediction:
// decoded positions are bit-identical to the encoder's) or quantized (the
// residual rounded to a grid step stored per level, predicted from the
// decoded coarser positions, so every coordinate is within half a step).
#pragma once

#include "scm/core/mesh.h"
#include "scm/format/prediction.h"
#include "scm/refine/hierarchy.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace scm {

constexpr std::uint16_t kScmVersionMajor = 3;
constexpr std::uint16_t kScmVersionMinor = 0;

/// Limits every reader enforces before it allocates (format-spec/README.md).
struct ScmLimits {
  std::uint32_t max_levels = 21;                  ///< levels including the base
  std::uint32_t max_base_vertices = 1u << 24;
  std::uint32_t max_base_triangles = 1u << 25;
  std::uint64_t max_triangles_per_level = 1u << 24;  // 16.7M: above what scm-remesh makes (8.4M)
  std::uint64_t max_chunk_bytes = 1ull << 32;     ///< raw (inflated) size of one chunk
};

/// The HEAD chunk.
struct ScmHeader {
  std::uint16_t version_major = kScmVersionMajor;
  std::uint16_t version_minor = kScmVersionMinor;
  static constexpr std::uint32_t kTexcoords = 1, kNormals = 2, kDracoBase = 4;  ///< bits of flags
  std::uint32_t flags = 0;
  bool has_texcoords() const { return (flags & kTexcoords) != 0; }
  bool has_normals() const { return (flags & kNormals) != 0; }
  bool draco_base() const { return (flags & kDracoBase) != 0; }
  std::uint32_t level_count = 0;      ///< levels in the complete file, base included
  std::uint32_t base_vertices = 0;
  std::uint32_t base_triangles = 0;
  std::array<double, 3> bbox_min{}, bbox_max{};  ///< of the finest level's vertices
  std::uint8_t units = 0;             ///< 0 unknown, 1 metre, 2 centimetre, 3 millimetre, 4 inch
  std::uint8_t position_coding = 0;   ///< 0 lossless, 1 quantized, 2 quantized in local frames
  std::uint8_t predictor = 0;         ///< 0 edge midpoint, 1 butterfly
  /// Position coding 2: the two tangential frame residuals are on a step
  /// 2^tangent_shift times the level's (0 .. kMaxTangentShift); else 0.
  std::uint8_t tangent_shift = 0;
  static constexpr int kMaxTangentShift = 8;
  double diagonal() const;
};

/// How BASE stores the base mesh: grid coordinates and indices as they are,
/// or (quantized files only) as a Draco stream of the same, in the same
/// order; Smallest takes whichever deflates smaller.
enum class ScmBaseCoding { Smallest, Plain, Draco };

/// One level's new vertices as the writer is about to code them in local
/// frames (ScmEncodeOptions::place_new_vertices): new vertex i is vertex
/// hierarchy->levels[level].first_new_vertex + i.
struct ScmNewVertices {
  int level = 0;
  const ScmHierarchy* hierarchy = nullptr;
  /// What a reader will have decoded: final for every vertex of the coarser
  /// levels; the new vertices' entries are not yet meaningful.
  const std::vector<Vec3>* decoded = nullptr;
  std::size_t count = 0;
  const Vec3* predictions = nullptr;           ///< from `decoded`, per new vertex
  const CoefficientFrame* frames = nullptr;    ///< per new vertex; f[2] is the unit normal
  double step = 0.0;                           ///< the grid step of the normal residual
};

/// Moves new vertices before they are coded: `targets` holds the
/// hierarchy's positions of the level's new vertices and gets the ones to
/// code. A target on the normal line of its prediction (prediction + t f[2])
/// codes with both tangential residuals zero: a normal mesh (format/normal_lift.h).
using ScmVertexPlacement = std::function<void(const ScmNewVertices& level, std::vector<Vec3>& targets)>;

struct ScmEncodeOptions {
  /// zlib level of every compressed chunk (0-9).
  int zlib_level = 9;
  /// Per level (base first): the largest distance of the input from that
  /// level's mesh, absolute; NaN or missing entries are written as unknown.
  std::vector<double> level_error;
  std::uint8_t units = 0;
  /// 0: lossless. 1-30: quantized on a grid of 2^bits - 1 steps over the
  /// largest extent of the bounding box (what Draco's -qp means), the same
  /// step on every level; each coordinate is then within half a step.
  int quantization_bits = 0;
  /// Quantized only: code each residual in the local frame of its parent
  /// edge (along it, across it, along the coarser normal) instead of x, y,
  /// z (position coding 2; up to 13% smaller on the corpus, the default).
  /// Each frame coordinate is then within half a step, so each position
  /// within sqrt(3)/2 steps. false: x, y, z (position coding 1).
  bool local_frame = true;
  /// Local frame only: the residuals along and across the parent edge on a
  /// grid 2^tangent_shift times coarser than the normal one (0 ..
  /// ScmHeader::kMaxTangentShift). A tangential error moves a vertex along
  /// the surface rather than off it, so it costs little distance to the
  /// surface and saves about tangent_shift bits per tangential residual
  /// (the normal-mesh idea; MPEG V-DMC quantizes its displacements'
  /// tangential components coarser for the same reason). Each position is
  /// then within sqrt(2 * 4^tangent_shift + 1)/2 steps of the original.
  int tangent_shift = 0;
  /// Quantized only: texture coordinates on a grid of 2^bits - 1 steps over
  /// their largest extent, normals' components on one of 2^bits - 1 steps
  /// over [-1, 1] (Draco's defaults are 10 and 8; ours err on the fine side).
  int texcoord_bits = 12;
  int normal_bits = 10;
  ScmBaseCoding base_coding = ScmBaseCoding::Smallest;
  /// Butterfly: 3-31% smaller than the midpoint on the corpus (format-spec).
  ScmPredictor predictor = ScmPredictor::Butterfly;
  /// Local frames only: where set, called once per level before its new
  /// vertices are coded, with the predictions and frames from the decoded
  /// coarser levels (closed loop). The file then holds the moved vertices;
  /// the hierarchy is left as it was.
  ScmVertexPlacement place_new_vertices;
};

/// The complete file for `h`. Throws Error(InvalidArgument) for a hierarchy
/// beyond the limits of ScmLimits{} or with non-finite positions.
/// `attributes`, when not empty, are per vertex of `h` (finest numbering) and
/// are stored level by level beside the positions, predicted by the midpoint
/// of the parent edge and coded as the positions are (lossless, or quantized
/// with their own steps).
std::vector<std::uint8_t> encode_scm(const ScmHierarchy& h, const ScmEncodeOptions& options = {},
                                     const VertexAttributes& attributes = {});

/// encode_scm, written atomically (temporary file, then rename).
void write_scm(const std::string& path, const ScmHierarchy& h, const ScmEncodeOptions& options = {},
               const VertexAttributes& attributes = {});

/// What a file has told so far.
struct ScmChunkInfo {
  std::string tag;
  std::size_t offset = 0;       ///< of the chunk's first byte in the file
  std::size_t file_bytes = 0;   ///< header + payload + CRC
  std::size_t raw_bytes = 0;    ///< payload after inflating
  int level = -1;               ///< the level it completes, -1 for none
};

/// A streaming decoder: feed it bytes as they arrive; after each call the
/// levels decoded so far are available, and a level is never shown before
/// its chunk has been checked. Once an error is found the decoder stops and
/// keeps what it had.
class ScmDecoder {
 public:
  enum class Status {
    NeedMore,  ///< a valid prefix: more bytes will complete more levels
    Complete,  ///< the END chunk was read: every level is there
    Failed,    ///< the bytes are not a valid .scm file (see error())
  };

  explicit ScmDecoder(ScmLimits limits = {});

  /// Appends bytes and decodes every chunk they complete.
  Status feed(const std::uint8_t* data, std::size_t size);
  Status feed(const std::vector<std::uint8_t>& bytes) { return feed(bytes.data(), bytes.size()); }

  Status status() const { return status_; }
  const std::string& error() const { return error_; }
  bool has_header() const { return has_header_; }
  const ScmHeader& header() const { return header_; }
  /// The finest level decoded so far (-1: not even the base).
  int levels_decoded() const { return hierarchy().finest_level(); }
  /// The hierarchy of the levels decoded so far, with final positions.
  const ScmHierarchy& hierarchy() const;
  /// Per decoded level, its error as the file states it (NaN: unknown).
  const std::vector<double>& level_error() const { return level_error_; }
  /// Per decoded level, its quantization step (0: lossless).
  const std::vector<double>& level_step() const { return level_step_; }
  /// The per-vertex attributes the header announces, for every vertex of
  /// the levels decoded so far (each empty when absent).
  const VertexAttributes& attributes() const { return attributes_; }
  const std::vector<ScmChunkInfo>& chunks() const { return chunks_; }
  /// Moves the decoded levels and attributes out (read_scm, without a
  /// copy); the decoder is then spent: it holds no levels and takes no bytes.
  ScmHierarchy take_hierarchy();
  VertexAttributes take_attributes() { return std::move(attributes_); }

 private:
  // A chunk's payload after inflating: bytes the decoder owns for as long
  // as the chunk is being decoded.
  struct Payload {
    const std::uint8_t* bytes;
    std::size_t n;
    const std::uint8_t* data() const { return bytes; }
    std::size_t size() const { return n; }
    std::uint8_t operator[](std::size_t i) const { return bytes[i]; }
  };
  // Decodes the chunk at the start of [data, data + size): its size, or 0
  // if it is not complete yet.
  std::size_t parse_chunk(const std::uint8_t* data, std::size_t size);
  void decode_header(Payload raw);
  void decode_base(Payload raw);
  void decode_level(Payload raw);
  void decode_positions(Payload raw, std::size_t at, double step, int coefficient_bytes);
  void fail(const std::string& why);

  ScmLimits limits_;
  Status status_ = Status::NeedMore;
  std::string error_;
  std::vector<std::uint8_t> buffer_;  // bytes fed but not yet consumed (an incomplete chunk)
  std::size_t consumed_ = 0;          // bytes of the file consumed before buffer_
  bool has_magic_ = false, has_header_ = false;
  ScmHeader header_;
  // The levels shown, numbered and positioned; it holds a level only once
  // its chunk has been checked and decoded whole.
  std::unique_ptr<HierarchyBuilder> builder_;
  std::vector<double> level_error_;
  std::vector<double> level_step_;
  VertexAttributes attributes_;
  std::vector<ScmChunkInfo> chunks_;
};

/// Reads a whole file. The result's status says whether it was complete;
/// a truncated file gives its complete levels and Status::NeedMore. Throws
/// Error(Io) when the file cannot be read.
struct ScmFile {
  ScmDecoder::Status status = ScmDecoder::Status::NeedMore;
  std::string error;  ///< for Failed and, for NeedMore, what was missing
  ScmHeader header;
  ScmHierarchy hierarchy;
  std::vector<double> level_error;
  std::vector<double> level_step;
  VertexAttributes attributes;
  std::vector<ScmChunkInfo> chunks;
  std::size_t file_bytes = 0;
};
ScmFile read_scm(const std::string& path, const ScmLimits& limits = {});

}  // namespace scm
