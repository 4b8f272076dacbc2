#include "scm/remesh_to_scm.h"

#include "core/parallel.h"

#include "scm/core/geometry.h"
#include "scm/lift/attributes.h"
#include "scm/metrics/distance.h"
#include "scm/texture/bake.h"
#include "scm/topology/orientation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

namespace scm {

namespace {

[[noreturn]] void refuse(const std::string& why) {
  throw RemeshToScmError(RemeshToScmStage::Options, Error(ErrorCode::InvalidArgument, why));
}

// Runs one stage, tagging the Error it raises with the stage.
template <class F>
auto at_stage(RemeshToScmStage stage, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const RemeshToScmError&) {
    throw;
  } catch (const Error& e) {
    throw RemeshToScmError(stage, e);
  }
}

std::string percent_of(double distance, double diagonal) {
  char text[48];
  std::snprintf(text, sizeof text, "%.3g%% of the diagonal", 100.0 * distance / (diagonal > 0.0 ? diagonal : 1.0));
  return text;
}

// The note on the levels that fold, or "" when none does.
std::string fold_note(const std::vector<FoldCount>& folds) {
  std::string folded;
  for (std::size_t l = 0; l < folds.size(); ++l)
    if (folds[l].total() > 0)
      folded += (folded.empty() ? "" : ", ") + std::string("level ") + std::to_string(l) + ": " +
                std::to_string(folds[l].turned_over) + " turned over, " + std::to_string(folds[l].zero_area) +
                " without area";
  if (folded.empty()) return folded;
  return "the remesh folds (" + folded +
         "): an edge across a notch of the boundary, or a long thin or sharply pointed part of the domain; --param "
         "harmonic maps the boundary onto a circle, which removes thin parts";
}

// The result as if the remesh had ended at level `last`: what the file
// holds, and the rest of the result agreeing with it.
void truncate_to_level(RemeshToScmResult& out, int last) {
  RefinedRemesh& r = out.remesh.remesh;
  r.hierarchy = coarsest_levels(r.hierarchy, last);
  const std::size_t n = r.hierarchy.positions.size();
  r.levels.resize(last + 1);
  r.locations.resize(n);
  r.boundary_s.resize(n);
  out.attributes = first_vertices(out.attributes, n);
  out.level_error.resize(last + 1);
  // The remesh's own figures now describe the level the file ends at.
  r.error_bound = out.level_error[last];
  r.over_bound_at_max_level = 0;
  if (!out.decoded.levels.empty()) out.decoded = coarsest_levels(out.decoded, last);
  if (out.normal_lift.size() > static_cast<std::size_t>(last)) out.normal_lift.resize(last);
  // The fold note names only the levels the file keeps.
  std::vector<FoldCount>& folds = out.remesh.folds;
  if (folds.size() > static_cast<std::size_t>(last) + 1) {
    const std::string before = fold_note(folds);
    folds.resize(last + 1);
    const std::string after = fold_note(folds);
    const auto note = std::find(out.notes.begin(), out.notes.end(), before);
    if (note != out.notes.end() && after.empty()) out.notes.erase(note);
    else if (note != out.notes.end()) *note = after;
  }
}

int effective_tangent_shift(const RemeshToScmOptions& o) {
  if (o.tangent_shift) return *o.tangent_shift;
  return o.normal_lift ? 2 : o.encode.tangent_shift;
}

}  // namespace

void check_remesh_to_scm_options(const RemeshToScmOptions& o) {
  const bool quantized = o.encode.quantization_bits > 0;
  const bool adaptive = o.remesh.refine.adaptive || o.max_error_relative > 0.0;
  if (!(o.max_error_relative >= 0.0 && o.max_error_relative <= 1.0))
    refuse("the relative error bound must be in (0, 1] (a fraction of the bounding-box diagonal), or 0 for none");
  if (!o.encode.level_error.empty() || o.encode.place_new_vertices)
    refuse(
        "level errors and vertex placement are remesh_to_scm's to fill: leave encode.level_error and "
        "encode.place_new_vertices empty");
  if (o.normal_lift && (!quantized || !o.encode.local_frame))
    refuse("normal lifting needs quantized positions (quantization bits) coded in local frames");
  // Adaptive refinement checked the paper's vertices against the bound;
  // moved ones can miss it (face.obj at 0.2%: 1.45% after lifting).
  if (o.normal_lift && adaptive)
    refuse(
        "normal lifting moves the vertices that the error bound was checked on, so the bound would not hold: "
        "use it with uniform refinement");
  if (o.max_error_relative > 0.0 && o.remesh.refine.target_triangles > 0)
    refuse("give a bound (the relative error) or a triangle budget, not both");
  if (!(o.target_error_relative >= 0.0 && o.target_error_relative <= 1.0))
    refuse("the target error must be in (0, 1] (a fraction of the bounding-box diagonal), or 0 for none");
  if (!(o.level_step_fraction >= 0.0 && o.level_step_fraction <= 16.0))
    refuse("the per-level step fraction must be in [0, 16] (0: one step for all levels)");
  if (o.level_step_fraction > 0.0 && !quantized)
    refuse("a step per level needs quantized positions (quantization bits): their grid is the finest step");
  const int shift = effective_tangent_shift(o);
  if (shift < 0 || shift > ScmHeader::kMaxTangentShift)
    refuse("the tangent shift must be in [0, " + std::to_string(ScmHeader::kMaxTangentShift) + "], got " +
           std::to_string(shift));
  if (shift > 0 && (!quantized || !o.encode.local_frame))
    refuse("a tangent shift needs quantized positions (quantization bits) coded in local frames");
  if (o.encode.base_coding == ScmBaseCoding::Draco && !quantized)
    refuse(
        "a Draco-coded base mesh needs quantized positions (quantization bits): Draco codes grid coordinates, "
        "not doubles");
  try {
    check_bake_options(o.bake);
  } catch (const Error& e) {
    refuse(e.what());
  }
  if (o.encode.base_coding == ScmBaseCoding::Draco && !scm_draco_available())
    refuse(
        "a Draco-coded base mesh needs a libscm built with Draco (SCM_WITH_DRACO=ON); choose the plain or "
        "smallest base coding");
}

namespace {

[[noreturn]] void refuse_texture(const std::string& why) {
  throw RemeshToScmError(RemeshToScmStage::Attributes, Error(ErrorCode::InvalidArgument, why));
}

bool textured(const RawMesh& raw) {
  for (const Material& m : raw.materials)
    if (m.has_texture()) return !raw.corner_texcoords.empty() && !raw.images.empty();
  return false;
}

// Auto resolved against the input; `charted`: it is not a disk and will be
// remeshed through charts, which the bake does not handle (the baked atlas
// would need a seam along every chart boundary, and a .scm file holds one
// texture coordinate per vertex).
TextureTransfer texture_transfer(const RawMesh& raw, const RemeshToScmOptions& options, bool charted) {
  const bool has_uv = !raw.texcoords.empty() || !raw.corner_texcoords.empty();
  switch (options.attributes ? options.texture : TextureTransfer::None) {
    case TextureTransfer::Auto:
      if (textured(raw) && !charted) return TextureTransfer::Bake;
      return has_uv && texcoord_seam_vertices(raw) == 0 ? TextureTransfer::Interpolate : TextureTransfer::None;
    case TextureTransfer::Bake:
      if (!textured(raw))
        refuse_texture(
            "nothing to bake: the input has no material with a texture and per-corner texture coordinates "
            "(glTF input has them; OBJ, PLY, OFF and STL do not)");
      if (charted)
        refuse_texture(
            "textures are baked over one parameter domain, and this surface is not a disk: it is remeshed "
            "through charts, whose baked atlas would need seams that a .scm file's per-vertex texture "
            "coordinates cannot hold (interpolate coordinates without a seam, or leave the texture out)");
      return TextureTransfer::Bake;
    case TextureTransfer::Interpolate:
      if (!has_uv) refuse_texture("the input has no texture coordinates to interpolate");
      if (const std::size_t seams = texcoord_seam_vertices(raw))
        refuse_texture("the input's texture coordinates have a seam (" + std::to_string(seams) +
                       " vertices with several UVs), where interpolation mixes two islands: bake the texture "
                       "instead");
      return TextureTransfer::Interpolate;
    case TextureTransfer::None: break;
  }
  return TextureTransfer::None;
}

// The input's attributes on the remesh vertices at `locations`: per-vertex
// ones (OBJ, PLY) or per-corner ones (glTF); texture coordinates only when
// they are interpolated.
VertexAttributes lifted_attributes(const RawMesh& raw, const TriangleMesh& input,
                                   const VertexAttributes& input_attributes, const std::vector<Location>& locations,
                                   TextureTransfer texture) {
  if (has_corner_attributes(raw))
    return lift_corner_attributes(raw, input, locations, texture == TextureTransfer::Interpolate);
  VertexAttributes a = lift_attributes(input_attributes, input, locations);
  if (texture != TextureTransfer::Interpolate) a.texcoords.clear();
  return a;
}

// The input as the remesh took it, which remesh_to_scm needs again after
// remesh_disk (normal lifting interpolates the attributes anew where it
// moved vertices): `raw` is the caller's mesh, or `reoriented` with
// fix_orientation.
struct PreparedInput {
  RawMesh reoriented;
  const RawMesh* raw = nullptr;
  VertexAttributes attributes;  ///< per vertex of the disk (OBJ, PLY), else empty
};

RemeshToScmResult remesh_disk(const RawMesh& input, const RemeshToScmOptions& options, PreparedInput& prepared) {
  check_remesh_to_scm_options(options);
  RemeshToScmResult out;
  prepared.raw = &input;
  if (options.fix_orientation) {
    prepared.reoriented = input;
    out.reoriented_faces = at_stage(RemeshToScmStage::Input, [&] { return fix_orientation(prepared.reoriented); });
    prepared.raw = &prepared.reoriented;
  }
  const RawMesh& raw = *prepared.raw;
  VertexAttributes& input_attributes = prepared.attributes;
  at_stage(RemeshToScmStage::Input, [&] {
    try {
      out.input = require_manifold(raw, {}, &out.report);
    } catch (const Error& e) {
      // The first fault, then the whole picture: what kind of surface this is.
      throw Error(e.code(), std::string(e.what()) + " [the input: " + summary(out.report) + "]");
    }
    if (options.attributes) input_attributes = disk_attributes(raw);
  });
  if (options.validated) options.validated(out.report);

  out.remesh_options = options.remesh;
  if (options.max_error_relative > 0.0) {
    out.remesh_options.refine.adaptive = true;
    out.remesh_options.refine.max_error = options.max_error_relative * out.report.bbox_diagonal;
  }
  // Decided before the long work, so that a texture request the input
  // cannot meet fails at once.
  const bool charted = !out.report.is_disk();
  out.texture = texture_transfer(raw, options, charted);
  if (options.attributes && out.texture == TextureTransfer::None &&
      (!raw.texcoords.empty() || !raw.corner_texcoords.empty()))
    out.notes.push_back(options.texture == TextureTransfer::None ? "texture coordinates left out, as asked"
                        : charted && textured(raw)
                            ? "texture left out: the surface is remeshed through charts, and baking needs one "
                              "parameter domain (its coordinates have a seam, so they cannot be interpolated)"
                            : "texture coordinates left out: they have a seam and there is no texture to bake");
  out.remesh = at_stage(RemeshToScmStage::Remesh, [&] { return remesh_surface(out.input, out.remesh_options); });
  // The input's attributes, interpolated where each remesh vertex lies on
  // it (empty when the input has none).
  out.attributes = at_stage(RemeshToScmStage::Attributes, [&] {
    return lifted_attributes(raw, out.input, input_attributes, out.remesh.remesh.locations, out.texture);
  });
  if (out.texture == TextureTransfer::Bake) {
    at_stage(RemeshToScmStage::Texture, [&] {
      BakeOptions bo = options.bake;
      if (!bo.progress) bo.progress = options.remesh.progress;
      BakedTextures baked = bake_textures(raw, {bake_chart(*out.remesh.domain, out.remesh.remesh)}, bo);
      out.attributes.texcoords = std::move(baked.texcoords[0]);
      out.material = std::move(baked.material);
      out.images = std::move(baked.images);
    });
  } else if (out.texture == TextureTransfer::Interpolate && !raw.materials.empty()) {
    // The input's own material and images go with its coordinates.
    std::size_t used = 0;
    out.material = raw.materials[main_material(raw, &used)];
    out.images = raw.images;
    if (used > 1)
      out.notes.push_back("the faces use " + std::to_string(used) +
                          " materials: the file keeps the one most of them use (bake to keep them all)");
  }
  out.notes.insert(out.notes.end(), out.remesh.notes.begin(), out.remesh.notes.end());
  if (std::string note = fold_note(out.remesh.folds); !note.empty()) out.notes.push_back(std::move(note));
  out.tangent_shift = effective_tangent_shift(options);
  return out;
}

}  // namespace

RemeshToScmResult remesh_disk(const RawMesh& input, const RemeshToScmOptions& options) {
  PreparedInput prepared;
  return remesh_disk(input, options, prepared);
}

RemeshToScmResult remesh_to_scm(const RawMesh& input, const RemeshToScmOptions& options) {
  PreparedInput prepared;
  RemeshToScmResult out = remesh_disk(input, options, prepared);
  const RawMesh& raw = *prepared.raw;
  const VertexAttributes& input_attributes = prepared.attributes;
  const ScmHierarchy& h = out.remesh.remesh.hierarchy;
  const ProgressCallback& progress = options.remesh.progress;
  at_stage(RemeshToScmStage::Encode, [&] {
    ScmEncodeOptions so = options.encode;
    so.tangent_shift = out.tangent_shift;
    // The whole hierarchy's box: the grid of every step, and so that a file
    // of fewer levels holds the levels it keeps on the same grid.
    const std::array<Vec3, 2> box = bounding_box(h.positions);
    std::unique_ptr<NormalLift> lift;
    if (options.normal_lift) {
      lift = std::make_unique<NormalLift>(out.input, options.normal_lift_options);
      so.place_new_vertices = lift->placement();
    }
    // A step per level from each level's own error (before quantization):
    // the symmetric RMS distance on area samples, as the evaluation
    // measures it.
    if (options.level_step_fraction > 0.0) {
      DistanceOptions area;
      area.include_vertices = false;
      const DistanceReference reference(out.input, area);
      std::vector<double> rms;
      for (int l = 0; l <= h.finest_level(); ++l) {
        report(progress, "level steps", static_cast<double>(l) / (h.finest_level() + 1));
        rms.push_back(reference.compare(h.level_mesh(l)).rms);
      }
      const double grid = quantization_step(box, so.quantization_bits);
      so.level_steps = level_steps_from_errors(rms, grid, options.level_step_fraction);
    }
    // Quantized, the errors are those of the decoded levels. Their
    // positions do not depend on deflate, so this pass stores the chunks
    // as they are instead of trying every deflate strategy twice.
    if (so.quantization_bits > 0) {
      ScmEncodeOptions stored = so;
      stored.zlib_level = 0;
      ScmDecoder d;
      d.feed(encode_scm(h, stored));
      out.decoded = d.take_hierarchy();
    }
    VertexAttributes file_attributes = out.attributes;
    if (lift) {
      // The placement decides the same on every pass: what this one moved
      // is what the file will hold. Moved vertices take the attributes of
      // where they now lie on the input.
      out.normal_lift = lift->levels();
      if (!out.attributes.empty()) {
        std::vector<Location> locations = out.remesh.remesh.locations;
        for (std::size_t v = 0; v < locations.size() && v < lift->moved().size(); ++v)
          if (lift->moved()[v].triangle >= 0) locations[v] = {lift->moved()[v].triangle, lift->moved()[v].weight};
        file_attributes = lifted_attributes(raw, out.input, input_attributes, locations, out.texture);
        // Baked coordinates stay those of the paper's vertex: a lifted
        // vertex slides along the surface by a fraction of an edge.
        if (out.texture == TextureTransfer::Bake) file_attributes.texcoords = out.attributes.texcoords;
      }
    }
    // Every level's error, as the metrics module measures it (input to
    // level, on the refinement's samples), so that a reader can stop at the
    // level that is accurate enough.
    // The levels are independent: on the encoder's threads, the finest
    // (most of the work: human_neutral's level 4, 0.8 of 1.2 s) first.
    const ScmHierarchy& measured = so.quantization_bits > 0 ? out.decoded : h;
    report(progress, "level errors", 0.0);
    const int finest = h.finest_level();
    out.level_error.assign(finest + 1, 0.0);
    parallel_for(static_cast<std::size_t>(finest + 1), so.threads, [&](std::size_t i) {
      const int l = finest - static_cast<int>(i);
      out.level_error[l] = one_sided_distance(out.input, measured.level_mesh(l)).max;
    });
    so.level_error = out.level_error;
    std::optional<ScmMaterial> material;
    if (out.material) material = make_scm_material(*out.material, out.images);
    // Where the file ends: at the first level within the target error, and
    // at the most levels that fit the byte budget (each level's chunk
    // follows the coarser ones', so dropping the finest drops its bytes).
    int last = h.finest_level();
    std::string why;
    if (options.target_error_relative > 0.0) {
      const double target = options.target_error_relative * out.report.bbox_diagonal;
      for (int l = 0; l <= h.finest_level(); ++l)
        if (out.level_error[l] <= target) {
          last = l;
          why = "the first within the target error";
          break;
        }
      if (!(out.level_error[last] <= target))
        out.notes.push_back("no level reaches the target error: the finest, level " + std::to_string(last) + ", is " +
                            percent_of(out.level_error[last], out.report.bbox_diagonal) +
                            " from the input (refine further)");
    }
    auto encode_up_to = [&](int k) {
      ScmEncodeOptions sk = so;
      sk.box = box;
      sk.level_error.resize(k + 1);
      if (!sk.level_steps.empty()) sk.level_steps.resize(k + 1);
      const ScmHierarchy hk = k == h.finest_level() ? ScmHierarchy{} : coarsest_levels(h, k);
      return encode_scm(k == h.finest_level() ? h : hk, sk, first_vertices(file_attributes, h.levels[k].n_vertices),
                        material ? &*material : nullptr);
    };
    out.bytes = encode_up_to(last);
    if (options.max_bytes > 0 && out.bytes.size() > options.max_bytes) {
      // A file grows with every level it keeps (one box, one step per
      // level): the most levels that fit, by bisection.
      int lo = 0, hi = last - 1, fits = -1;
      std::size_t base_bytes = out.bytes.size();  // last == 0: the base alone
      while (lo <= hi) {
        const int k = lo + (hi - lo) / 2;
        std::vector<std::uint8_t> bytes = encode_up_to(k);
        if (k == 0) base_bytes = bytes.size();
        if (bytes.size() <= options.max_bytes) {
          fits = k;
          out.bytes = std::move(bytes);
          lo = k + 1;
        } else {
          hi = k - 1;
        }
      }
      if (fits < 0)
        throw Error(ErrorCode::InvalidArgument,
                    "not even the base mesh fits in " + std::to_string(options.max_bytes) + " bytes: it takes " +
                        std::to_string(base_bytes) +
                        " (allow more bytes, or make the base smaller: fewer --base-triangles or --quantization-bits)");
      last = fits;
      why = "the most that fit in " + std::to_string(options.max_bytes) + " bytes";
    }
    if (last < h.finest_level()) {
      out.notes.push_back("the file ends at level " + std::to_string(last) + " of " + std::to_string(h.finest_level()) +
                          ", " + why + " (" + percent_of(out.level_error[last], out.report.bbox_diagonal) +
                          " from the input)");
      truncate_to_level(out, last);
    }
  });
  return out;
}

}  // namespace scm
