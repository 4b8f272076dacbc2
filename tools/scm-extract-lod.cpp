// scm-extract-lod: one level, or the whole chain, of a .scm file as meshes.
#include "cli_common.h"
#include "scm_decode_exit.h"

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
FILE.scm) as meshes: OBJ, PLY, OFF or STL by the extension of OUT. Every
level is crack-free. Which level: one of --level, --max-error,
--max-error-abs, --triangles, --all; default: the finest in the file.)";

const char* kFooter = R"(A truncated file gives its complete levels: the finest of them by default,
with a warning. Exit codes: 0 ok, 2 usage, 3 unreadable, 4 not a valid .scm
file (or it lacks the level asked for), 5 no level meets the bound asked for,
6 output not writable, 7 truncated before its base mesh was complete, 8 a
version or feature this build does not read.)";

struct Settings {
  std::string input, output;
  int level = -1;
  double max_error_rel = -1.0, max_error_abs = -1.0;
  long long triangles = -1;
  bool all = false, quiet = false;
};

int parse(int argc, char** argv, Settings& s) {
  std::vector<std::string> inputs;
  CLI::App app{kDescription, "scm-extract-lod"};
  cli::configure(app);
  app.footer(kFooter);
  app.add_option("IN.scm", inputs, "the .scm file")->type_name("")->default_str("");
  app.add_option("-o,--output", s.output, "the mesh (OBJ, PLY, OFF or STL), or the stem of the levels with --all")
      ->type_name("OUT");
  const char* which = "Which level (one of; default: the finest in the file)";
  CLI::Option* choices[] = {
      app.add_option("--level", s.level, "level N (0 = the base mesh)")
          ->type_name("N")
          ->check(cli::integer_in(0, 64))
          ->group(which)
          ->default_str(""),
      app.add_option("--max-error", s.max_error_rel,
                     "the coarsest level whose error bound, as the file states it, is at most E times the "
                     "bounding-box diagonal")
          ->type_name("E")
          ->check(cli::number_in(0, 1))
          ->group(which)
          ->default_str(""),
      app.add_option("--max-error-abs", s.max_error_abs, "the same with D in the mesh's units")
          ->type_name("D")
          ->check(cli::number_in(0, 1e300))
          ->group(which)
          ->default_str(""),
      app.add_option("--triangles", s.triangles,
                     "the level whose triangle count is closest to N (the coarser one on a tie)")
          ->type_name("N")
          ->check(cli::integer_in(1, 1ll << 40))
          ->group(which)
          ->default_str(""),
      app.add_flag("--all", s.all, "every level, as OUT_STEM_level<k>.EXT")->group(which)};
  app.add_flag("-q,--quiet", s.quiet, "no report on stderr");
  return cli::parse(app, argc, argv, [&] {
    if (inputs.empty()) throw cli::UsageError("no input .scm given");
    if (inputs.size() > 1) throw cli::UsageError("more than one input given");
    s.input = inputs[0];
    if (s.output.empty()) throw cli::UsageError("no output given (-o FILE)");
    int given = 0;
    for (const CLI::Option* o : choices) given += o->count() > 0 ? 1 : 0;
    if (given > 1) throw cli::UsageError("choose one of --level, --max-error, --max-error-abs, --triangles, --all");
    const std::string ext = file_extension(s.output);
    if (ext != "obj" && ext != "ply" && ext != "off" && ext != "stl")
      throw cli::UsageError("unknown output format '." + ext + "': use .obj, .ply, .off or .stl");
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
  const std::string why = cli::why_not_writable(s.output);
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

  int level = h.finest_level();
  if (s.level >= 0) {
    if (s.level > h.finest_level()) {
      std::fprintf(stderr, "scm-extract-lod: %s has levels 0-%d, not %d\n", s.input.c_str(), h.finest_level(), s.level);
      return cli::kInputInvalid;
    }
    level = s.level;
  } else if (s.max_error_rel >= 0.0 || s.max_error_abs >= 0.0) {
    const double bound = s.max_error_abs >= 0.0 ? s.max_error_abs : s.max_error_rel * f.header.diagonal();
    level = -1;
    for (int l = 0; l <= h.finest_level() && level < 0; ++l)
      if (f.level_error[l] <= bound) level = l;  // NaN (unknown) never qualifies
    if (level < 0) {
      std::fprintf(stderr, "scm-extract-lod: no level of %s is within %g (the finest, %d, is at %g)\n", s.input.c_str(),
                   bound, h.finest_level(), f.level_error[h.finest_level()]);
      return cli::kProcessing;
    }
  } else if (s.triangles > 0) {
    long long best = -1;
    for (int l = 0; l <= h.finest_level(); ++l) {
      const long long n = static_cast<long long>(h.leaf_triangles(l).size());
      const long long d = std::llabs(n - s.triangles);
      if (best < 0 || d < best) best = d, level = l;
    }
  }

  // The file's texture coordinates and normals, if any, go with every
  // level to formats that hold them (OBJ, PLY).
  auto attributes_of = [&](int l) { return first_vertices(f.attributes, h.levels[l].n_vertices); };
  try {
    if (s.all) {
      for (int l = 0; l <= h.finest_level(); ++l)
        write_mesh(cli::level_path(s.output, l), h.level_mesh(l), attributes_of(l));
    } else {
      write_mesh(s.output, h.level_mesh(level), attributes_of(level));
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "scm-extract-lod: %s\n", e.what());
    return cli::kOutputWrite;
  }
  if (!s.quiet) {
    if (s.all) std::fprintf(stderr, "scm-extract-lod: wrote levels 0-%d\n", h.finest_level());
    else
      std::fprintf(stderr, "scm-extract-lod: level %d: %zu triangles, error bound %g\n", level,
                   h.leaf_triangles(level).size(), f.level_error[level]);
  }
  return cli::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  if (const int code = parse(argc, argv, s); code >= 0) return code;
  try {
    return run(s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scm-extract-lod: unexpected error: %s\n", e.what());
    return cli::kProcessing;
  }
}
