// A triangle mesh (a disk, or any manifold, oriented surface through charts:
// remesh.h, remesh_surface) as read to the bytes of its .scm file: the file
// scm-remesh writes, with the same options, byte for byte. remesh() makes the
// hierarchy; this adds what makes the file useful to a reader: the input's
// texture coordinates and normals carried onto the remesh, optionally normal
// lifting (format/normal_lift.h), and every level's error bound, measured on
// the levels as a reader decodes them.
//
//   scm::RemeshToScmOptions o;
//   o.encode.quantization_bits = 12;
//   const scm::RemeshToScmResult r = scm::remesh_to_scm(scm::read_raw_mesh("in.obj"), o);
//   scm::write_file_atomically("out.scm", r.bytes);  // scm/core/files.h
#pragma once

#include "scm/core/error.h"
#include "scm/core/mesh.h"
#include "scm/format/normal_lift.h"
#include "scm/format/scm_file.h"
#include "scm/remesh.h"
#include "scm/texture/bake.h"
#include "scm/topology/validate.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace scm {

/// How the input's texture reaches the remesh.
enum class TextureTransfer {
  /// Bake where the input has a textured material and per-corner texture
  /// coordinates (glTF); else Interpolate where it has texture coordinates
  /// without a seam; else None.
  Auto,
  /// Re-bake the material's textures over the remesh's own MIPS domain
  /// (texture/bake.h): new TEXCOORD_0 and new images, seams or not.
  Bake,
  /// Interpolate the input's texture coordinates and keep its material and
  /// images: refused where the coordinates have a seam.
  Interpolate,
  /// No texture coordinates and no material.
  None,
};

struct RemeshToScmOptions {
  /// The remesh (remesh.h); its progress callback also gets the stages
  /// after it ("level errors").
  RemeshOptions remesh;
  /// How the file codes the hierarchy. level_error and place_new_vertices
  /// are remesh_to_scm's to fill: leave them empty. tangent_shift: see
  /// tangent_shift below.
  ScmEncodeOptions encode;
  /// Carry the input's texture coordinates, normals and colours, where it
  /// has them, onto the remesh (lift/attributes.h) and into the file.
  bool attributes = true;
  /// Turn faces stored against their neighbours' orientation before
  /// validation (topology/orientation.h); a non-orientable input is still
  /// refused. Off: such an input is refused, naming a face to turn.
  bool fix_orientation = false;
  /// Textures (with attributes on): baked, interpolated or dropped. A
  /// surface remeshed through charts is not baked (Auto interpolates or
  /// drops; Bake is refused).
  TextureTransfer texture = TextureTransfer::Auto;
  BakeOptions bake;
  /// Normal lifting (format/normal_lift.h): new vertices from level 2 on
  /// move to where the normal line of their prediction meets the input.
  /// Needs quantized positions in local frames and uniform refinement.
  bool normal_lift = false;
  NormalLiftOptions normal_lift_options;
  /// Replaces encode.tangent_shift when set. Unset: 2 with normal_lift (a
  /// lifted vertex has slid along the surface by far more than a tangential
  /// step, so the residuals of those it could not move need no finer grid),
  /// else encode.tangent_shift.
  std::optional<int> tangent_shift;
  /// > 0: the file ends at the first level whose error (as the file states
  /// it: the largest distance of the input from the level) is within this
  /// fraction of the bounding-box diagonal; finer levels are not written
  /// (with a note; a note too when no level reaches it). In (0, 1].
  double target_error_relative = 0.0;
  /// > 0: the file holds the most levels that fit in this many bytes
  /// (finest levels dropped first, with a note); Error(InvalidArgument)
  /// when not even the base mesh fits. Applied after target_error_relative.
  std::size_t max_bytes = 0;
  /// > 0, quantized only: a grid step per level from that level's own
  /// error instead of one step for all (format/scm_encode.h:
  /// level_steps_from_errors): this fraction of the level's symmetric RMS
  /// distance from the input, at most twice the next finer level's step,
  /// never below the quantization_bits grid. 0: one step.
  double level_step_fraction = 0.0;
  /// > 0: adaptive refinement (remesh.refine.adaptive) to an error bound of
  /// this fraction of the input's bounding-box diagonal, which replaces
  /// remesh.refine.max_error; in (0, 1]. 0: remesh.refine as given.
  double max_error_relative = 0.0;
  /// Called once the input has passed require_manifold, before the remesh: lets
  /// a caller report the input before the long work.
  std::function<void(const TopologyReport&)> validated;
};

struct RemeshToScmResult {
  /// The complete .scm file.
  std::vector<std::uint8_t> bytes;
  /// The input after require_manifold (unreferenced vertices dropped) and what
  /// validation found.
  TriangleMesh input;
  TopologyReport report;
  /// The remesh as remesh() returned it (its hierarchy is the paper's, not
  /// the lifted one the file holds with normal_lift).
  RemeshResult remesh;
  /// The options the remesh ran with (max_error_relative resolved to an
  /// absolute remesh.refine.max_error).
  RemeshOptions remesh_options;
  /// Per remesh vertex, the input's attributes (empty without them, or with
  /// attributes = false); the file holds these, re-interpolated where
  /// normal lifting moved a vertex.
  VertexAttributes attributes;
  /// Per level, base first: the largest distance of the input from the level
  /// as the file holds it (decoded when quantized), absolute; in the file.
  std::vector<double> level_error;
  /// Quantized files only: the hierarchy as a reader decodes it (with
  /// normal_lift: the lifted levels); else empty.
  ScmHierarchy decoded;
  /// normal_lift only: what the lifting did on each level from level 1 on.
  std::vector<NormalLiftLevel> normal_lift;
  /// The tangent shift the file was coded with.
  int tangent_shift = 0;
  /// What was done with the input's texture (never Auto), and the material
  /// the file holds with its images (baked, or the input's), if any.
  TextureTransfer texture = TextureTransfer::None;
  std::optional<Material> material;
  std::vector<Image> images;
  /// Faces fix_orientation turned (0 without it).
  std::size_t reoriented_faces = 0;
  /// What was left out and why (e.g. texture coordinates with a seam and no
  /// texture to bake), for the tools to say.
  std::vector<std::string> notes;
};

/// Where remesh_to_scm failed; RemeshToScmError::stage() tells.
enum class RemeshToScmStage {
  Options,     ///< the options: Error(InvalidArgument)
  Input,       ///< require_manifold refused the input (InvalidTopology, InvalidGeometry), or its
               ///< attributes do not match its points (InvalidArgument, disk_attributes)
  Remesh,      ///< remesh() failed: Error(NumericalFailure, or InvalidArgument for options out of range)
  Attributes,  ///< the attributes could not be carried onto the remesh, or a texture request does
               ///< not fit the input (InvalidArgument: nothing to bake, a seam to interpolate across)
  Texture,     ///< baking the textures failed
  Encode,      ///< normal lifting, measuring or encoding the file
};

/// An Error (code and message as the failing step raised it) that also
/// says at which stage it was raised.
class RemeshToScmError : public Error {
 public:
  RemeshToScmError(RemeshToScmStage stage, const Error& e) : Error(e), stage_(stage) {}
  RemeshToScmStage stage() const { return stage_; }

 private:
  RemeshToScmStage stage_;
};

/// Throws Error(InvalidArgument) saying what to change when the options do
/// not go together: normal_lift needs quantized positions
/// (encode.quantization_bits > 0) in local frames and uniform refinement; a
/// tangent shift (0-8) needs quantized local frames; a Draco-coded base
/// needs quantized positions and a build with Draco; max_error_relative is in [0, 1]; level_error
/// and place_new_vertices are left empty; the bake options are in range. The ranges remesh() and
/// encode_scm() check themselves are checked when they run.
void check_remesh_to_scm_options(const RemeshToScmOptions& options);

/// Validates `input` (require_manifold), remeshes it (remesh_surface), carries its attributes
/// onto the remesh, and, with normal_lift, lifts the new vertices; measures
/// every level's error (one_sided_distance from the input, on the levels as
/// decoded when quantized) and encodes the file. Deterministic: the same
/// input and options give the same bytes.
/// Throws RemeshToScmError (an Error) naming the stage; options are checked
/// first (check_remesh_to_scm_options), before any work.
RemeshToScmResult remesh_to_scm(const RawMesh& input, const RemeshToScmOptions& options = {});

/// The first half of remesh_to_scm, for callers that want meshes rather
/// than a file: validates, remeshes and carries the attributes; bytes,
/// level_error, decoded and normal_lift stay empty. The options are checked
/// as remesh_to_scm checks them.
RemeshToScmResult remesh_disk(const RawMesh& input, const RemeshToScmOptions& options = {});

}  // namespace scm
