// scm-convert: one command between every form the toolkit reads and writes.
// A mesh to .scm remeshes it (scm-remesh's options); a .scm to a mesh writes
// levels (scm-extract-lod's choices, chains included); a mesh to a mesh
// converts it as it is, or with --remesh through the hierarchy.
#include "cli_common.h"
#include "level_output.h"
#include "mesh_input.h"
#include "remesh_options.h"
#include "scm_decode_exit.h"

#include "scm/core/files.h"
#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "scm/remesh_to_scm.h"

#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace scm;

const char* kDescription = R"(Converts between the forms the toolkit reads and writes, by the extensions of
IN and OUT:
  mesh -> .scm    remeshes IN into a subdivision-connectivity hierarchy, with
                  the options of scm-remesh (refinement, coding, textures);
  .scm -> mesh    writes levels of the hierarchy, as scm-extract-lod: one
                  level (--level N, --max-error E, --max-error-abs D,
                  --triangles N; default the finest), --all, or a chain for
                  engines (--lod-chain, --lod-files; default up to 4 levels,
                  each at most half the triangles of the one before, or a
                  --triangles list);
  mesh -> mesh    converts the mesh as it is (attributes split at their seams
                  again, the material and textures kept), or with --remesh
                  remeshes it and writes levels as from a .scm.
Meshes: OBJ, PLY, OFF, STL, glTF (.gltf), GLB, Draco (.drc); glTF and Draco
input is welded by position (see --no-weld).)";

const char* kFooter = R"(Exit codes: 0 ok, 2 usage, 3 input unreadable, 4 input invalid (not a usable
surface for a remesh, not a valid .scm file), 5 remeshing failed or no level
meets the bound, 6 output not writable, 7 a .scm truncated before its base
mesh, 8 a .scm version or feature this build does not read.)";

struct Settings {
  std::string input, output;
  bool remesh = false, quiet = false;
  RemeshToScmOptions options;
  cli::RemeshOptionHandles handles;
  cli::MeshInputOptions input_options;
  cli::LevelChoice choice;
  cli::MeshOutputOptions output_options;
  CLI::Option* triangles = nullptr;
};

bool is_scm(const std::string& path) { return file_extension(path) == "scm"; }

int parse(int argc, char** argv, Settings& s) {
  CLI::App app{kDescription, "scm-convert"};
  cli::configure(app);
  app.footer(kFooter);
  std::vector<std::string> files;
  app.add_option("IN OUT", files, "the input and the output")->type_name("")->default_str("");
  app.add_flag("--remesh", s.remesh, "mesh -> mesh: remesh on the way (else the mesh is converted as it is)");
  cli::add_mesh_input_options(app, s.input_options);
  // --levels, --max-error and --max-error-abs are the remesh's; from a .scm
  // they choose the level (below).
  // --triangles here chooses a level (add_level_choice_options), not a budget.
  s.handles = cli::add_remesh_options(app, s.options, &s.output_options.gltf, false);
  const char* which = "Which levels (from a .scm, or with --remesh)";
  app.add_option("--level", s.choice.level, "level N (0 = the base mesh)")
      ->type_name("N")
      ->check(cli::integer_in(0, 64))
      ->group(which)
      ->default_str("");
  s.triangles = app.add_option("--triangles", s.choice.triangles,
                               "the level whose triangle count is closest to N; a list picks a chain")
                    ->type_name("N[,N...]")
                    ->delimiter(',')
                    ->check(cli::integer_in(1, 1ll << 40))
                    ->group(which);
  app.add_flag("--all", s.choice.all, "every level, as OUT_STEM_level<k>.EXT")->group(which);
  app.add_flag("--lod-chain", s.choice.lod_chain, "one .glb/.gltf with MSFT_lod (see scm-extract-lod)")->group(which);
  app.add_flag("--lod-files", s.choice.lod_files, "NAME_LOD0.EXT (finest) .. NAME_LODn.EXT")->group(which);
  cli::add_mesh_output_options(app, s.output_options, false);
  app.add_flag("-q,--quiet", s.quiet, "no progress or report on stderr");
  return cli::parse(app, argc, argv, [&] {
    if (files.size() != 2) throw cli::UsageError("give an input and an output: scm-convert IN OUT");
    s.input = files[0], s.output = files[1];
    const std::string in = file_extension(s.input), out = file_extension(s.output);
    if (in != "scm" && !cli::is_mesh_extension(in))
      throw cli::UsageError("unknown input format '." + in +
                            "': use .scm or a mesh (.obj .ply .off .stl .gltf .glb .drc)");
    if (out != "scm" && !cli::is_mesh_output_extension(out))
      throw cli::UsageError("unknown output format '." + out +
                            "': use .scm or a mesh (.obj .ply .off .stl .gltf .glb .drc)");
    if (in == "scm" && out == "scm") throw cli::UsageError("a .scm to a .scm: nothing to convert (copy the file)");
    cli::check_distinct_paths({{"IN", s.input}}, cli::written_paths(s.choice, "OUT", s.output));
    const bool remeshing = out == "scm" || s.remesh;
    if (in == "scm" && s.remesh) throw cli::UsageError("--remesh is for mesh input; a .scm is remeshed already");
    if (in == "scm") {
      // The remesh's level options choose the level instead.
      if (s.handles.levels->count() > 0) s.choice.level = s.options.remesh.refine.levels;
      if (s.handles.max_error->count() > 0) s.choice.max_error = {s.options.max_error_relative};
      if (s.handles.max_error_abs->count() > 0) s.choice.max_error_abs = s.options.remesh.refine.max_error;
    }
    const bool writes_levels = in == "scm" || (s.remesh && out != "scm");
    if (s.output_options.fit && !writes_levels)
      throw cli::UsageError(out == "scm" ? "--fit places mesh output; the levels of a .scm stay on the surface"
                                         : "--fit places the levels of a hierarchy: add --remesh (or convert from a "
                                           ".scm)");
    if (!writes_levels && (s.choice.level >= 0 || !s.choice.triangles.empty() || s.choice.all || s.choice.chain()))
      throw cli::UsageError(out == "scm" ? "a .scm holds every level: level choices are for mesh output"
                                         : "choosing levels needs a hierarchy: add --remesh (or convert from a .scm)");
    // What only a remesh uses does nothing here: refused rather than ignored.
    // From a .scm, --levels, --max-error and --max-error-abs choose levels.
    for (const CLI::Option* o : app.get_options()) {
      if (remeshing || o->count() == 0 || !cli::is_remesh_only(*o)) continue;
      if (in == "scm" && (o == s.handles.levels || o == s.handles.max_error || o == s.handles.max_error_abs)) continue;
      throw cli::UsageError(o->get_name() + (in == "scm" ? " is for remeshing; a .scm is remeshed already"
                                                         : " remeshes: add --remesh (or write a .scm)"));
    }
    if (remeshing) cli::check_remesh_options(s.handles, s.options, out == "scm");
    if (out != "scm") cli::check_level_choice(s.choice, s.output_options, out);
  });
}

// Levels of a hierarchy to the output: the chain or level the options choose.
int write_hierarchy(const Settings& s, const ScmHierarchy& h, const VertexAttributes& attributes,
                    const std::vector<double>& level_error, double diagonal, const Material* material,
                    const std::vector<Image>& images) {
  cli::LevelTable table;
  table.error = level_error;
  for (int l = 0; l <= h.finest_level(); ++l) table.triangles.push_back(h.leaf_triangles(l).size());
  table.diagonal = diagonal;
  std::vector<int> levels;
  try {
    levels = cli::choose_levels(s.choice, table);
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "scm-convert: %s: %s\n", s.input.c_str(), e.what());
    return cli::kInputInvalid;
  } catch (const cli::NoLevel& e) {
    std::fprintf(stderr, "scm-convert: %s: %s\n", s.input.c_str(), e.what());
    return cli::kProcessing;
  }
  std::vector<std::string> written;
  try {
    written = cli::write_levels(s.output, h, attributes, levels, s.choice, table, material, images, s.output_options);
  } catch (const Error& e) {
    std::fprintf(stderr, "scm-convert: %s\n", e.what());
    return cli::exit_code_for_output(e);
  }
  if (!s.quiet) cli::report_levels("scm-convert", levels, table, written, s.choice, s.output);
  return cli::kOk;
}

int from_scm(const Settings& s) {
  ScmFile f;
  try {
    f = read_scm(s.input);
  } catch (const Error& e) {
    std::fprintf(stderr, "scm-convert: %s\n", e.what());
    return cli::kInputRead;
  }
  if (f.status == ScmDecoder::Status::Failed || f.hierarchy.finest_level() < 0) {
    std::fprintf(stderr, "scm-convert: %s: %s\n", s.input.c_str(),
                 f.status == ScmDecoder::Status::Failed ? cli::decode_fault(f).c_str() : f.error.c_str());
    return cli::exit_code_for(f);
  }
  if (f.status == ScmDecoder::Status::NeedMore)
    std::fprintf(stderr, "scm-convert: warning: %s: %s; using the levels 0-%d it has\n", s.input.c_str(),
                 f.error.c_str(), f.hierarchy.finest_level());
  std::vector<Image> images;
  try {
    if (f.material) images = decode_scm_images(*f.material);
  } catch (const Error& e) {
    std::fprintf(stderr, "scm-convert: %s: %s\n", s.input.c_str(), e.what());
    return cli::kInputInvalid;
  }
  return write_hierarchy(s, f.hierarchy, f.attributes, f.level_error, f.header.diagonal(),
                         f.material ? &f.material->material : nullptr, images);
}

int from_mesh(Settings& s) {
  RawMesh raw;
  try {
    raw = cli::read_mesh_input(s.input, s.input_options, "scm-convert", s.quiet);
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Io) std::fprintf(stderr, "scm-convert: %s\n", e.what());
    else std::fprintf(stderr, "scm-convert: %s: %s\n", s.input.c_str(), e.what());
    return cli::exit_code_for_input(e);
  }
  const bool to_scm = is_scm(s.output);
  if (!to_scm && !s.remesh) {
    // As it is: attributes split at their seams again, the first material.
    LodMesh m;
    try {
      m.mesh = triangles_with_attributes(raw, m.attributes);
    } catch (const Error& e) {
      std::fprintf(stderr, "scm-convert: %s: %s\n", s.input.c_str(), e.what());
      return cli::kInputInvalid;
    }
    std::size_t used = 0;
    const int main = main_material(raw, &used);
    const Material* material = main < 0 ? nullptr : &raw.materials[main];
    if (used > 1)
      std::fprintf(stderr,
                   "scm-convert: note: the faces use %zu materials: the output keeps the one most of them use\n", used);
    try {
      cli::write_mesh_output(s.output, m, material, raw.images, s.output_options);
    } catch (const Error& e) {
      std::fprintf(stderr, "scm-convert: %s\n", e.what());
      return cli::exit_code_for_output(e);
    }
    if (!s.quiet)
      std::fprintf(stderr, "scm-convert: %zu vertices, %zu triangles -> %s\n", m.mesh.points.size(),
                   m.mesh.triangles.size(), s.output.c_str());
    return cli::kOk;
  }
  cli::ProgressPrinter progress("scm-convert", !s.quiet);
  s.options.remesh.progress = [&](const std::string& stage, double f) { progress(stage, f); };
  s.options.validated = [&](const TopologyReport& report) {
    for (const std::string& w : report.warnings) std::fprintf(stderr, "scm-convert: warning: %s\n", w.c_str());
    if (!s.quiet) std::fprintf(stderr, "scm-convert: %s: %s\n", s.input.c_str(), summary(report).c_str());
  };
  RemeshToScmResult r;
  try {
    r = remesh_to_scm(raw, s.options);
  } catch (const RemeshToScmError& e) {
    const bool input = e.stage() == RemeshToScmStage::Input;
    std::fprintf(stderr, "scm-convert: %s%s%s\n", input ? s.input.c_str() : "", input ? ": " : "", e.what());
    switch (e.stage()) {
      case RemeshToScmStage::Options: return cli::kUsage;
      case RemeshToScmStage::Input: return cli::exit_code_for_input(e);
      case RemeshToScmStage::Attributes: return e.code() == ErrorCode::InvalidArgument ? cli::kUsage : cli::kProcessing;
      case RemeshToScmStage::Encode: return cli::exit_code_for_encode(e);
      // A request over a limit (--max-triangles, --max-memory) is a usage error, as in scm-remesh.
      case RemeshToScmStage::Remesh: return e.code() == ErrorCode::InvalidArgument ? cli::kUsage : cli::kProcessing;
      default: return cli::kProcessing;
    }
  }
  for (const std::string& note : r.notes) std::fprintf(stderr, "scm-convert: note: %s\n", note.c_str());
  if (s.options.fix_orientation && !s.quiet)
    std::fprintf(stderr, "scm-convert: --fix-orientation turned %zu face%s to agree with their neighbours\n",
                 r.reoriented_faces, r.reoriented_faces == 1 ? "" : "s");
  if (to_scm) {
    try {
      write_file_atomically(s.output, r.bytes);
    } catch (const Error& e) {
      std::fprintf(stderr, "scm-convert: %s\n", e.what());
      return cli::kOutputWrite;
    }
    if (!s.quiet)
      std::fprintf(stderr, "scm-convert: %d levels, %zu triangles on the finest, %zu bytes -> %s\n",
                   r.remesh.remesh.hierarchy.finest_level() + 1, r.remesh.remesh.levels.back().n_triangles,
                   r.bytes.size(), s.output.c_str());
    return cli::kOk;
  }
  s.output_options.fit_to = &r.input;  // --fit: against the input, not the finest level
  return write_hierarchy(s, r.remesh.remesh.hierarchy, r.attributes, r.level_error, r.report.bbox_diagonal,
                         r.material ? &*r.material : nullptr, r.images);
}

int run(Settings& s) {
  const std::string why = cli::why_not_writable(s.output);
  if (!why.empty()) {
    std::fprintf(stderr, "scm-convert: %s\n", why.c_str());
    return cli::kOutputWrite;
  }
  return is_scm(s.input) ? from_scm(s) : from_mesh(s);
}

}  // namespace

int main(int argc, char** argv) { return scm::cli::tool_main<Settings>("scm-convert", argc, argv, parse, run); }
