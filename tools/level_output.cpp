#include "level_output.h"

#include "cli_common.h"
#include "scm/core/error.h"
#include "scm/core/files.h"
#include "scm/fit/fit.h"
#include "scm/format/scm_encode.h"
#include "scm/io/mesh_io.h"
#include "scm/lift/attributes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <set>

namespace scm::cli {

namespace {

bool gltf_extension(const std::string& ext) { return ext == "gltf" || ext == "glb"; }

// The coarsest level whose stated error is within `bound` (NaN never is).
int coarsest_within(const LevelTable& t, double bound) {
  for (std::size_t l = 0; l < t.error.size(); ++l)
    if (t.error[l] <= bound) return static_cast<int>(l);
  throw NoLevel("no level is within " + format_number(bound) + " (the finest, " + std::to_string(t.error.size() - 1) +
                ", is at " + format_number(t.error.back()) + ")");
}

// The level whose triangle count is closest to n (the coarser on a tie).
int closest_in_triangles(const LevelTable& t, long long n) {
  int level = 0;
  long long best = -1;
  for (std::size_t l = 0; l < t.triangles.size(); ++l) {
    const long long d = std::llabs(static_cast<long long>(t.triangles[l]) - n);
    if (best < 0 || d < best) best = d, level = static_cast<int>(l);
  }
  return level;
}

// `levels` unchanged, after checking that a chain for MSFT_screencoverage
// has every level's error bound (a file may leave them unknown).
std::vector<int> with_stated_errors(std::vector<int> levels, const LevelChoice& c, const LevelTable& t) {
  if (c.lod_chain)
    for (int l : levels)
      if (!std::isfinite(t.error[l]))
        throw UsageError("the file states no error bound for level " + std::to_string(l) +
                         ", and --lod-chain derives each level's MSFT_screencoverage from it: use --lod-files");
  return levels;
}

// Finest first, each once.
std::vector<int> finest_first(std::vector<int> levels) {
  std::sort(levels.begin(), levels.end(), std::greater<int>());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  return levels;
}

// Named LOD<i> in a chain, level<k> otherwise; fitted where --fit asks
// (the finest level against itself stays as it is).
std::vector<scm::LodMesh> lod_meshes(const scm::ScmHierarchy& h, const scm::VertexAttributes& attributes,
                                     const std::vector<int>& levels, bool chain, const MeshOutputOptions& o) {
  // fit_to is the input wherever the tool has one; only --fit uses it.
  std::optional<scm::TriangleMesh> finest;
  if (o.fit && !o.fit_to) finest = h.level_mesh(h.finest_level());
  const scm::TriangleMesh* surface = !o.fit ? nullptr : o.fit_to ? o.fit_to : &*finest;
  std::vector<scm::LodMesh> out;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    scm::LodMesh m;
    m.mesh = h.level_mesh(levels[i]);
    if (surface && (o.fit_to || levels[i] < h.finest_level())) m.mesh = scm::fit_to_surface(m.mesh, *surface);
    m.attributes = scm::first_vertices(attributes, h.levels[levels[i]].n_vertices);
    m.name = chain ? "LOD" + std::to_string(i) : "level" + std::to_string(levels[i]);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace

void add_level_choice_options(CLI::App& app, LevelChoice& c) {
  const char* which = "Which levels (one of; default: the finest)";
  app.add_option("--level", c.level, "level N (0 = the base mesh)")
      ->type_name("N")
      ->check(integer_in(0, 64))
      ->group(which)
      ->default_str("");
  app.add_option("--levels", c.levels, "a chain of these levels (with --lod-chain or --lod-files)")
      ->type_name("A,B,...")
      ->delimiter(',')
      ->check(integer_in(0, 64))
      ->group(which);
  app.add_option("--max-error", c.max_error,
                 "the coarsest level whose error bound, as the file states it, is at most E times the bounding-box "
                 "diagonal; a list picks a chain")
      ->type_name("E[,E...]")
      ->delimiter(',')
      ->check(number_in(0, 1))
      ->group(which);
  app.add_option("--max-error-abs", c.max_error_abs, "the same with D in the mesh's units")
      ->type_name("D")
      ->check(number_in(0, 1e300))
      ->group(which)
      ->default_str("");
  app.add_option("--triangles", c.triangles,
                 "the level whose triangle count is closest to N (the coarser one on a tie); a list picks a chain")
      ->type_name("N[,N...]")
      ->delimiter(',')
      ->check(integer_in(1, 1ll << 40))
      ->group(which);
  app.add_flag("--all", c.all, "every level, as OUT_STEM_level<k>.EXT")->group(which);
  const char* chain = "Levels of detail for engines";
  app.add_flag("--lod-chain", c.lod_chain,
               "one .glb/.gltf whose node carries MSFT_lod: LOD0 the finest, the coarser levels as its alternates "
               "with MSFT_screencoverage from their error bounds (viewers without the extension show LOD0); "
               "default chain: up to 4 levels, LOD0 the finest, each LOD the finest level with at most half the "
               "triangles of the one before")
      ->group(chain);
  app.add_flag("--lod-files", c.lod_files,
               "the same chain as NAME_LOD0.EXT (finest) .. NAME_LODn.EXT, the names engines group on import")
      ->group(chain);
}

void add_mesh_output_options(CLI::App& app, MeshOutputOptions& o, bool attribute_bits) {
  const char* group = "glTF and Draco output";
  app.add_flag("--quantize", o.gltf.quantize,
               "glTF: KHR_mesh_quantization (16-bit positions and texture coordinates, 8-bit normals)")
      ->group(group);
  app.add_flag("--draco", o.gltf.draco, "glTF: KHR_draco_mesh_compression, at the bits below")->group(group);
  app.add_option("--position-bits", o.gltf.position_bits, "Draco: position quantization bits")
      ->type_name("N")
      ->check(integer_in(1, 30))
      ->group(group);
  if (attribute_bits) {
    app.add_option("--texcoord-bits", o.gltf.texcoord_bits, "Draco: texture coordinate quantization bits")
        ->type_name("N")
        ->check(integer_in(1, 30))
        ->group(group);
    app.add_option("--normal-bits", o.gltf.normal_bits, "Draco: normal quantization bits")
        ->type_name("N")
        ->check(integer_in(1, 30))
        ->group(group);
    app.add_option("--color-bits", o.gltf.color_bits, "Draco: colour quantization bits")
        ->type_name("N")
        ->check(integer_in(1, 30))
        ->group(group);
  }
  app.add_flag("--fit", o.fit,
               "place each level written by least squares against the input (from a .scm file: against its "
               "finest level, which itself stays as it is): its vertices leave the surface to about halve its RMS "
               "distance, as a level of detail of its own may; connectivity is kept and no triangle turns over")
      ->group("Output");
  app.add_option("--draco-speed", o.gltf.draco_speed, "Draco: encoding speed, 0 (smallest) to 10 (fastest)")
      ->type_name("S")
      ->check(integer_in(0, 10))
      ->group(group);
}

bool is_mesh_output_extension(const std::string& ext) {
  for (const char* e : {"obj", "ply", "off", "stl", "gltf", "glb", "drc"})
    if (ext == e) return true;
  return false;
}

void check_level_choice(const LevelChoice& c, const MeshOutputOptions& o, const std::string& ext) {
  const int given = (c.level >= 0) + !c.levels.empty() + !c.max_error.empty() + (c.max_error_abs >= 0.0) +
                    !c.triangles.empty() + c.all;
  if (given > 1) throw UsageError("choose one of --level, --levels, --max-error, --max-error-abs, --triangles, --all");
  if (c.lod_chain && c.lod_files) throw UsageError("choose one of --lod-chain and --lod-files");
  if (c.lod_chain && !gltf_extension(ext))
    throw UsageError("--lod-chain writes one glTF file: give an output ending in .glb or .gltf (or use --lod-files)");
  if (c.chain() && (c.level >= 0 || c.max_error_abs >= 0.0 || c.all))
    throw UsageError(
        "a chain is chosen with --levels, --max-error or --triangles lists, not --level, "
        "--max-error-abs or --all");
  if (!c.chain() && (!c.levels.empty() || c.max_error.size() > 1 || c.triangles.size() > 1))
    throw UsageError("several levels make a chain: add --lod-chain or --lod-files (or --all for every level)");
  check_mesh_output(o, ext);
}

void check_mesh_output(const MeshOutputOptions& o, const std::string& ext) {
  if (o.gltf.quantize && o.gltf.draco) throw UsageError("choose one of --quantize and --draco");
  if ((o.gltf.draco || ext == "drc") && !scm::scm_draco_available())
    throw UsageError("Draco output needs a libscm built with Draco (SCM_WITH_DRACO=ON, Debian libdraco-dev)");
  if ((o.gltf.quantize || o.gltf.draco) && !gltf_extension(ext))
    throw UsageError("--quantize and --draco are forms of glTF output (.glb, .gltf); .drc is always Draco");
  try {
    scm::check_gltf_write_options(o.gltf);
  } catch (const scm::Error& e) {
    throw UsageError(e.what());
  }
}

std::vector<int> choose_levels(const LevelChoice& c, const LevelTable& t) {
  const int finest = static_cast<int>(t.error.size()) - 1;
  if (c.all) {
    std::vector<int> all;
    for (int l = finest; l >= 0; --l) all.push_back(l);
    return all;
  }
  std::vector<int> out;
  if (c.level >= 0) out.push_back(c.level);
  for (int l : c.levels) out.push_back(l);
  for (int l : out)
    if (l > finest) throw UsageError("the file has levels 0-" + std::to_string(finest) + ", not " + std::to_string(l));
  for (double e : c.max_error) out.push_back(coarsest_within(t, e * t.diagonal));
  if (c.max_error_abs >= 0.0) out.push_back(coarsest_within(t, c.max_error_abs));
  for (long long n : c.triangles) out.push_back(closest_in_triangles(t, n));
  if (!out.empty()) return with_stated_errors(finest_first(out), c, t);
  if (!c.chain()) return {finest};
  return with_stated_errors(scm::default_lod_levels(t.triangles), c, t);
}

void report_levels(const char* tool, const std::vector<int>& levels, const LevelTable& table,
                   const std::vector<std::string>& written, const LevelChoice& choice, const std::string& output) {
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const int l = levels[i];
    const std::string what =
        choice.chain() ? "LOD" + std::to_string(i) + " = level " + std::to_string(l) : "level " + std::to_string(l);
    const std::string file = i < written.size() ? " -> " + written[i] : std::string();
    std::fprintf(stderr, "%s: %s: %zu triangles, error bound %g%s\n", tool, what.c_str(), table.triangles[l],
                 table.error[l], file.c_str());
  }
  if (choice.lod_chain) std::fprintf(stderr, "%s: wrote %s (MSFT_lod)\n", tool, output.c_str());
}

std::vector<NamedPath> written_paths(const LevelChoice& choice, const std::string& option, const std::string& output) {
  if (!choice.all && !choice.lod_files) return {{option, output}};
  std::vector<NamedPath> out;
  for (int k = 0; k <= 20; ++k)
    out.push_back({option + (choice.all ? " (--all)" : " (--lod-files)"),
                   choice.all ? level_path(output, k) : lod_path(output, k)});
  return out;
}

std::string lod_path(const std::string& path, int lod) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  const std::string stem = has_ext ? path.substr(0, dot) : path;
  return stem + "_LOD" + std::to_string(lod) + (has_ext ? path.substr(dot) : std::string());
}

namespace {

void write_one_mesh(const std::string& path, const scm::LodMesh& m, const scm::Material* material,
                    const std::vector<scm::Image>& images, const MeshOutputOptions& o) {
  const std::string ext = scm::file_extension(path);
  if (gltf_extension(ext)) return scm::write_gltf(path, {m}, material, images, o.gltf);
  if (ext == "drc") return scm::write_drc(path, m, o.gltf);
  if (ext == "obj" && material && material->has_texture() && !m.attributes.texcoords.empty())
    return scm::write_obj_textured(path, m, *material, images);
  scm::write_mesh(path, m.mesh, m.attributes);
}

}  // namespace

void write_mesh_output(const std::string& path, const scm::LodMesh& m, const scm::Material* material,
                       const std::vector<scm::Image>& images, const MeshOutputOptions& o) {
  if (!o.fit || !o.fit_to) return write_one_mesh(path, m, material, images, o);
  scm::LodMesh fitted = m;
  fitted.mesh = scm::fit_to_surface(m.mesh, *o.fit_to);
  write_one_mesh(path, fitted, material, images, o);
}

std::vector<std::string> write_levels(const std::string& path, const scm::ScmHierarchy& h,
                                      const scm::VertexAttributes& attributes, const std::vector<int>& levels,
                                      const LevelChoice& c, const LevelTable& t, const scm::Material* material,
                                      const std::vector<scm::Image>& images, const MeshOutputOptions& o) {
  std::vector<scm::LodMesh> meshes = lod_meshes(h, attributes, levels, c.chain(), o);
  std::vector<std::string> written;
  if (c.lod_chain) {
    std::vector<double> errors;
    for (int l : levels) errors.push_back(t.error[l]);
    const std::vector<double> coverage = scm::screen_coverage_from_errors(errors, t.diagonal);
    for (std::size_t i = 0; i < meshes.size(); ++i) meshes[i].screen_coverage = coverage[i];
    scm::write_gltf(path, meshes, material, images, o.gltf);
    return {path};
  }
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const std::string p = c.lod_files ? lod_path(path, static_cast<int>(i))
                          : c.all     ? level_path(path, levels[i])
                                      : path;
    write_one_mesh(p, meshes[i], material, images, o);
    written.push_back(p);
  }
  return written;
}

}  // namespace scm::cli
