// Writing a .scm file (format/scm_file.h tells what the file is): the
// options, the hook that lets a writer move new vertices before they are
// coded, and encode_scm / write_scm.
#pragma once

#include "scm/core/mesh.h"
#include "scm/format/scm_header.h"
#include "scm/format/scm_material.h"
#include "scm/refine/hierarchy.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace scm {

/// How a new vertex is predicted (its coefficient is the difference).
enum class ScmPredictor {
  /// The midpoint of its parent edge (a, b): exact for planes.
  Midpoint,
  /// The interpolating butterfly of Dyn, Levin and Gregory (w = 1/16),
  ///   (a + b)/2 + (c + d)/8 - (e1 + e2 + e3 + e4)/16,
  /// where its whole stencil (HierarchyBuilder::new_vertex_stencil) is at
  /// the coarser level, the midpoint elsewhere: exact for cubic surfaces
  /// over a regular grid, so on smooth surfaces the residuals shrink by
  /// about 8 per level instead of 4.
  Butterfly,
};

/// The local frame of a new vertex's residual (position coding 2): three
/// orthonormal axes, along the parent edge, across it, along the normal.
using CoefficientFrame = std::array<Vec3, 3>;

/// How BASE stores the base mesh: grid coordinates and indices as they are,
/// or (quantized files only) as a Draco stream of the same, in the same
/// order; Smallest takes whichever deflates smaller. A library built
/// without Draco (scm_draco_available() false) writes Smallest as Plain and
/// refuses Draco with Error(InvalidArgument).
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
  const Vec3* predictions = nullptr;         ///< from `decoded`, per new vertex
  const CoefficientFrame* frames = nullptr;  ///< per new vertex; f[2] is the unit normal
  double step = 0.0;                         ///< the grid step of the normal residual
};

/// Moves new vertices before they are coded: `targets` holds the
/// hierarchy's positions of the level's new vertices and gets the ones to
/// code. A target on the normal line of its prediction (prediction + t f[2])
/// codes with both tangential residuals zero: a normal mesh (format/normal_lift.h).
using ScmVertexPlacement = std::function<void(const ScmNewVertices& level, std::vector<Vec3>& targets)>;

struct ScmEncodeOptions {
  /// zlib level of every compressed chunk (0-9).
  int zlib_level = 9;
  /// Threads that try the deflate variants of a chunk at once (1 .. 64);
  /// the file does not depend on it.
  int threads = 2;
  /// Per level (base first): the largest distance of the input from that
  /// level's mesh, absolute; NaN or missing entries are written as unknown.
  std::vector<double> level_error;
  std::uint8_t units = 0;
  /// 0: lossless. 1-30: quantized on a grid of 2^bits - 1 steps over the
  /// largest extent of the bounding box (what Draco's -qp means), the same
  /// step on every level; each coordinate is then within half a step.
  int quantization_bits = 0;
  /// Quantized only: the grid step of each level's positions (base first,
  /// one per level, absolute, > 0), instead of the one step of
  /// quantization_bits on every level (the format stores a step per level).
  /// Each coordinate of a level is then within half its own step; a
  /// vertex keeps its level's error on every finer level.
  std::vector<double> level_steps;
  /// The box the header states and the quantization grid spans (its
  /// minimum is the grid's origin, its largest extent over 2^bits - 1 the
  /// step); unset: the box of the positions. Set it to write some levels of
  /// a hierarchy on the grid of the whole (a file that ends early keeps the
  /// coarse levels' positions bit for bit). Must contain every position.
  std::optional<std::array<Vec3, 2>> box;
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
  /// Quantized only: colour components on a grid of 2^bits - 1 steps over
  /// [0, 1] (8: the precision of an 8-bit colour).
  int color_bits = 8;
  ScmBaseCoding base_coding = ScmBaseCoding::Smallest;
  /// Butterfly: 3-31% smaller than the midpoint on the corpus (docs/design/prediction.md).
  ScmPredictor predictor = ScmPredictor::Butterfly;
  /// Local frames only: where set, called once per level before its new
  /// vertices are coded, with the predictions and frames from the decoded
  /// coarser levels (closed loop). The file then holds the moved vertices;
  /// the hierarchy is left as it was.
  ScmVertexPlacement place_new_vertices;
};

/// The grid step of `bits` quantization bits over `box` (core/geometry.h:
/// bounding_box): its largest extent over 2^bits - 1, what Draco's -qp
/// means; 1 for a box of no extent.
double quantization_step(const std::array<Vec3, 2>& box, int bits);

/// Per-level steps (ScmEncodeOptions::level_steps) from each level's own
/// approximation error: `level_rms[l]` is level l's RMS distance from the
/// surface it stands for, unquantized, base first. Level l's step is
/// `fraction` times its error (a uniform step s adds about s/2 of RMS, so
/// 0.5 costs a level about 3% of its distance), but at most `growth` times
/// the next finer level's step: a vertex keeps its level's error on every
/// finer level, where a quarter as many vertices of each coarser level
/// share the surface, and a step that doubles per level coarser adds the
/// same to the finest level's error from every level. No step is below
/// `floor` (> 0). Throws Error(InvalidArgument) for an empty list, a
/// negative or non-finite error, or parameters out of range.
std::vector<double> level_steps_from_errors(const std::vector<double>& level_rms, double floor, double fraction = 0.5,
                                            double growth = 2.0);

/// The complete file for `h`. Throws Error(InvalidArgument) for a hierarchy
/// beyond the limits of ScmLimits{} or with non-finite positions, or for
/// options outside their ranges; Error(NumericalFailure) if zlib, libdeflate
/// or libdraco fails.
/// `attributes`, when not empty, are per vertex of `h` (finest numbering) and
/// are stored level by level beside the positions, predicted by the midpoint
/// of the parent edge and coded as the positions are (lossless, or quantized
/// with their own steps).
/// `material`, when given, is stored in an `mtrl` chunk right after BASE (so
/// a progressive reader has the textures before the finer levels); its
/// texture slots use the file's texture coordinates. Throws
/// Error(InvalidArgument) for a material the chunk cannot hold.
std::vector<std::uint8_t> encode_scm(const ScmHierarchy& h, const ScmEncodeOptions& options = {},
                                     const VertexAttributes& attributes = {}, const ScmMaterial* material = nullptr);

/// encode_scm, written atomically (temporary file, then rename).
void write_scm(const std::string& path, const ScmHierarchy& h, const ScmEncodeOptions& options = {},
               const VertexAttributes& attributes = {}, const ScmMaterial* material = nullptr);

/// Whether this build of the library codes base meshes with Draco
/// (ScmBaseCoding::Draco, and reading files whose BASE is a Draco stream).
bool scm_draco_available();

}  // namespace scm
