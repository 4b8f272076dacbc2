// scm-extract-lod: one level, or the whole chain, of a .scm file as meshes.
#include "cli_common.h"
#include "level_output.h"
#include "scm_decode_exit.h"
#include "stdout_output.h"

#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "scm/lift/attributes.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace scm;

const char* kDescription = R"(Writes levels of a subdivision-connectivity hierarchy (made by scm-remesh -o
FILE.scm) as meshes: OBJ (with MTL and textures when the file has a
material), PLY, OFF, STL, glTF, GLB or Draco (.drc) by the extension of OUT.
Every level is crack-free. Which level: one of --level, --max-error,
--max-error-abs, --triangles, --all; default: the finest in the file. Levels
of detail for engines: --lod-chain (one GLB, MSFT_lod) or --lod-files
(NAME_LOD0 .. NAME_LODn), chosen by --levels, --max-error or --triangles
lists, or by default up to 4 levels: LOD0 the finest, each LOD the finest
level with at most half the triangles of the one before.)";

const char* kFooter = R"(A truncated file gives its complete levels: the finest of them by default,
with a warning. Exit codes: 0 ok, 2 usage, 3 unreadable, 4 not a valid .scm
file (or it lacks the level asked for), 5 no level meets the bound asked for,
6 output not writable, 7 truncated before its base mesh was complete, 8 a
version or feature this build does not read.)";

struct Settings {
  std::string input, output;
  std::string stdout_format = "obj";  ///< -o -: the format sent
  cli::LevelChoice choice;
  cli::MeshOutputOptions output_options;
  bool quiet = false;
};

int parse(int argc, char** argv, Settings& s) {
  std::vector<std::string> inputs;
  CLI::App app{kDescription, "scm-extract-lod"};
  cli::configure(app);
  app.footer(kFooter);
  app.add_option("IN.scm", inputs, "the .scm file")->type_name("")->default_str("");
  app.add_option("-o,--output", s.output,
                 "the mesh (OBJ, PLY, OFF, STL, glTF, GLB, DRC), or the stem of the levels with --all or "
                 "--lod-files")
      ->type_name("OUT");
  app.add_option("--stdout-format", s.stdout_format,
                 "with -o -: the format sent to standard output (obj: geometry and attributes, no material)")
      ->check(CLI::IsMember({"obj", "ply", "off", "stl", "glb", "drc"}))
      ->type_name("FORMAT");
  cli::add_level_choice_options(app, s.choice);
  cli::add_mesh_output_options(app, s.output_options);
  app.add_flag("-q,--quiet", s.quiet, "no report on stderr");
  return cli::parse(app, argc, argv, [&] {
    if (inputs.empty()) throw cli::UsageError("no input .scm given");
    if (inputs.size() > 1) throw cli::UsageError("more than one input given");
    s.input = inputs[0];
    if (s.output.empty()) throw cli::UsageError("no output given (-o FILE)");
    const bool to_stdout = cli::is_stdout(s.output);
    if (to_stdout && (s.choice.all || s.choice.lod_files))
      throw cli::UsageError("-o - sends one file: --all and --lod-files write several");
    if (to_stdout && s.stdout_format != "obj" && s.stdout_format != "off")  // the PLY written is binary
      cli::require_stdout_not_a_terminal("a binary " + s.stdout_format);
    const std::string ext = to_stdout ? s.stdout_format : file_extension(s.output);
    if (!cli::is_mesh_output_extension(ext))
      throw cli::UsageError("unknown output format '." + ext + "': use .obj, .ply, .off, .stl, .gltf, .glb or .drc");
    cli::check_level_choice(s.choice, s.output_options, ext);
    if (!to_stdout) cli::check_distinct_paths({{"IN.scm", s.input}}, cli::written_paths(s.choice, "-o", s.output));
  });
}

// What read_scm found, as this tool takes it: kOk to go on (a complete
// file, or a truncated one with a complete level: a warning), else the exit
// code (scm_decode_exit.h) after the message.
int decode_outcome(const std::string& input, const ScmFile& f) {
  const int finest = f.hierarchy.finest_level();
  if (f.status == ScmDecoder::Status::Complete) return cli::kOk;
  if (f.status == ScmDecoder::Status::NeedMore && finest >= 0) {
    std::fprintf(stderr, "scm-extract-lod: warning: %s: %s; using the levels 0-%d it has\n", input.c_str(),
                 f.error.c_str(), finest);
    return cli::kOk;
  }
  if (f.status == ScmDecoder::Status::NeedMore)
    std::fprintf(stderr, "scm-extract-lod: %s: %s: no complete level\n", input.c_str(), f.error.c_str());
  else std::fprintf(stderr, "scm-extract-lod: %s: %s\n", input.c_str(), cli::decode_fault(f).c_str());
  return cli::exit_code_for(f);
}

int run(const Settings& s) {
  const std::string why = cli::is_stdout(s.output) ? "" : cli::why_not_writable(s.output);
  if (!why.empty()) {
    std::fprintf(stderr, "scm-extract-lod: %s\n", why.c_str());
    return cli::kOutputWrite;
  }
  ScmFile f;
  try {
    f = read_scm(s.input);
  } catch (const Error& e) {
    std::fprintf(stderr, "scm-extract-lod: %s\n", e.what());
    return cli::kInputRead;
  }
  const ScmHierarchy& h = f.hierarchy;
  if (const int code = decode_outcome(s.input, f); code != cli::kOk) return code;

  cli::LevelTable table;
  table.error = f.level_error;
  for (int l = 0; l <= h.finest_level(); ++l) table.triangles.push_back(h.leaf_triangles(l).size());
  table.diagonal = f.header.diagonal();
  std::vector<int> levels;
  try {
    levels = cli::choose_levels(s.choice, table);
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "scm-extract-lod: %s: %s\n", s.input.c_str(), e.what());
    return cli::kInputInvalid;
  } catch (const cli::NoLevel& e) {
    std::fprintf(stderr, "scm-extract-lod: %s: %s\n", s.input.c_str(), e.what());
    return cli::kProcessing;
  }

  // The file's attributes and material go with every level to the formats
  // that hold them.
  std::vector<Image> images;
  if (f.material) {
    try {
      images = decode_scm_images(*f.material);
    } catch (const Error& e) {
      std::fprintf(stderr, "scm-extract-lod: %s: %s\n", s.input.c_str(), e.what());
      return cli::kInputInvalid;
    }
  }
  const Material* material = f.material ? &f.material->material : nullptr;
  std::vector<std::string> written;
  try {
    if (cli::is_stdout(s.output)) {
      // OBJ keeps its material in files beside it: standard output gets the geometry.
      if (material && s.stdout_format == "obj") {
        std::fprintf(stderr, "scm-extract-lod: warning: -o - with OBJ sends no material (use --stdout-format glb)\n");
        material = nullptr;
        images.clear();
      }
      cli::StdoutStaging staging(s.stdout_format);
      cli::write_levels(staging.path(), h, f.attributes, levels, s.choice, table, material, images, s.output_options);
      staging.send();
      written.assign(levels.size(), "standard output");
    } else {
      written =
          cli::write_levels(s.output, h, f.attributes, levels, s.choice, table, material, images, s.output_options);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "scm-extract-lod: %s\n", e.what());
    return cli::exit_code_for_output(e);
  }
  if (!s.quiet) cli::report_levels("scm-extract-lod", levels, table, written, s.choice, s.output);
  return cli::kOk;
}

}  // namespace

int main(int argc, char** argv) { return scm::cli::tool_main<Settings>("scm-extract-lod", argc, argv, parse, run); }
