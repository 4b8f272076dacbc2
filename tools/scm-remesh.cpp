// scm-remesh: a triangle-mesh disk in, a subdivision-connectivity remesh out.
// Parses the command line into the library's options (remesh_to_scm.h) and
// writes and reports what the library made.
#include "cli_common.h"
#include "level_output.h"
#include "mesh_input.h"
#include "remesh_options.h"
#include "stdout_output.h"

#include "refine/uniform_equivalent.h"
#include "scm/core/files.h"
#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "scm/lift/attributes.h"
#include "scm/metrics/distance.h"
#include "scm/metrics/quality.h"
#include "scm/remesh_to_scm.h"
#include "scm/topology/validate.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace scm;

const char* kDescription = R"(Remeshes a manifold, oriented triangle mesh into a subdivision-connectivity
mesh: a small base mesh refined by 1-to-4 splits, every vertex on the input
surface (Labsik, Hormann, Greiner: MIPS remeshing). A disk is remeshed as one
piece; a closed surface, one with holes, of higher genus or in several parts
is cut into disk charts that are remeshed on shared boundary vertices and
merged into one watertight hierarchy (--charts and the other chart options).
Refinement is uniform (--levels) or adaptive to an error bound (--max-error)
or to a triangle budget (--triangles): then only triangles farther than the
bound from the input are split (the worst first, for a budget), and the mesh
stays crack-free (red-green closure) and balanced. A level of detail for an
engine: --triangles N --fit (its vertices placed by least squares).

Input:  OBJ, PLY, OFF or STL (read as stored: vertices are never welded);
        glTF, GLB or Draco (.drc), welded by position (glTF stores vertices
        split at UV and normal seams), with their material and textures.
Output: by the extension of OUTPUT: .scm (the whole hierarchy, every level
        with its error bound, losslessly, and the material: see scm-info and
        scm-extract-lod), or the finest level as OBJ (with MTL and textures),
        PLY, OFF, STL, glTF, GLB or Draco.
Textures: a remesh triangle may straddle a UV seam of the input, so by
        default the textures are baked anew over the remesh's own seamless
        parametrization (--texture); not through charts, where they are
        interpolated without a seam or left out.)";

const char* kFooter = R"(Exit codes: 0 ok, 2 usage, 3 input unreadable, 4 input not a usable surface
            (non-manifold, misoriented, degenerate, NaN), 5 remeshing failed, 6 output not writable.)";

struct Settings {
  std::string input, output, param_obj, param_svg, base_obj, stats;
  bool all_levels = false, quiet = false, metrics = true, uniform_comparison = true;
  std::size_t metric_samples = 50000;  // --stats only: a quicker figure than the metrics' default
  RemeshToScmOptions options;          // every default of the remesh and the file: the library's
  cli::MeshInputOptions input_options;
  cli::MeshOutputOptions output_options;  // glTF and Draco outputs of the finest level
};

// The format of -o: by its extension; standard output (-) gets the .scm.
std::string output_extension(const std::string& output) {
  return cli::is_stdout(output) ? "scm" : file_extension(output);
}

int parse(int argc, char** argv, Settings& s) {
  CLI::App app{kDescription, "scm-remesh"};
  cli::configure(app);
  app.footer(kFooter);
  std::vector<std::string> inputs;
  app.add_option("INPUT", inputs, "the mesh to remesh (OBJ, PLY, OFF, STL, glTF, GLB or Draco)")
      ->type_name("")
      ->default_str("");
  cli::add_mesh_input_options(app, s.input_options);
  app.add_option("-o,--output", s.output,
                 "the hierarchy (.scm) or the finest level (required); - sends the .scm to standard output")
      ->type_name("FILE");

  const cli::RemeshOptionHandles handles = cli::add_remesh_options(app, s.options, &s.output_options.gltf);
  app.add_flag("--all-levels", s.all_levels, "also write every level k as OUTPUT_STEM_level<k>.EXT")
      ->group("Refinement");
  cli::add_mesh_output_options(app, s.output_options, false);
  const char* extra = "Other outputs";
  app.add_option("--param-obj", s.param_obj, "write the input with its parametrization as OBJ (vt)")
      ->type_name("FILE")
      ->group(extra);
  app.add_option("--param-svg", s.param_svg,
                 "draw the parameter domain with the base mesh and level 2 on it (an adaptive remesh: its finest "
                 "level)")
      ->type_name("FILE")
      ->group(extra);
  app.add_option("--base-obj", s.base_obj, "write the base mesh lifted to 3D")->type_name("FILE")->group(extra);
  app.add_option("--stats", s.stats, "counts, timings, MIPS energy, distances, quality")
      ->type_name("FILE.json")
      ->group(extra);
  app.add_flag_callback(
         "--no-metrics", [&] { s.metrics = false; }, "leave distances and quality out of --stats (faster)")
      ->group(extra);
  app.add_option("--metric-samples", s.metric_samples, "surface samples per mesh for distances")
      ->type_name("N")
      ->check(cli::integer_in(1, 100000000))
      ->group(extra);
  app.add_flag_callback(
         "--no-uniform-comparison", [&] { s.uniform_comparison = false; },
         "adaptive --stats: skip finding the uniform level that reaches the same error (it costs a "
         "uniform remesh)")
      ->group(extra);
  app.add_flag("-q,--quiet", s.quiet, "no progress on stderr");

  return cli::parse(app, argc, argv, [&] {
    if (inputs.empty()) throw cli::UsageError("no input mesh given");
    if (inputs.size() > 1)
      throw cli::UsageError("more than one input given: '" + inputs[0] + "' and '" + inputs[1] + "'");
    s.input = inputs[0];
    if (s.output.empty()) throw cli::UsageError("no output given (-o FILE)");
    if (cli::is_stdout(s.output)) cli::require_stdout_not_a_terminal("a binary .scm");
    const std::string ext = output_extension(s.output);
    if (ext != "scm" && !cli::is_mesh_output_extension(ext))
      throw cli::UsageError("unknown output format '." + ext +
                            "': use .scm, .obj, .ply, .off, .stl, .gltf, .glb or .drc");
    if (ext == "scm" && s.all_levels)
      throw cli::UsageError("--all-levels writes meshes; a .scm file holds every level already");
    if (ext == "scm" && s.output_options.fit)
      throw cli::UsageError(
          "--fit places mesh output; the levels of a .scm stay on the surface (scm-extract-lod "
          "--fit places the levels it writes)");
    cli::check_remesh_options(handles, s.options, ext == "scm");
    cli::check_mesh_output(s.output_options, ext);
    std::vector<cli::NamedPath> outputs = {{"-o", cli::is_stdout(s.output) ? "" : s.output},
                                           {"--param-obj", s.param_obj},
                                           {"--param-svg", s.param_svg},
                                           {"--base-obj", s.base_obj},
                                           {"--stats", s.stats}};
    if (s.all_levels)
      for (int k = 0; k <= 20; ++k) outputs.push_back({"--all-levels", cli::level_path(s.output, k)});
    cli::check_distinct_paths({{"INPUT", s.input}}, outputs);
  });
}

nlohmann::json quality_json(const TriangleQuality& q) {
  nlohmann::json j;
  j["min_angle_deg"] = q.min_angle_deg;
  j["min_angle_p05_deg"] = q.min_angle_p05_deg;
  j["min_angle_mean_deg"] = q.min_angle_mean_deg;
  j["max_angle_deg"] = q.max_angle_deg;
  j["aspect_ratio_mean"] = q.aspect_ratio_mean;
  j["aspect_ratio_max"] = q.aspect_ratio_max;
  j["area_mean"] = q.area_mean;
  j["area_std"] = q.area_std;
  j["area_cv"] = q.area_cv;
  nlohmann::json hist;
  for (const auto& [valence, count] : q.interior_valence) hist[std::to_string(valence)] = count;
  j["interior_valence"] = hist;
  return j;
}

// The --stats report: counts, timings, MIPS energy, refinement figures and,
// unless --no-metrics, distances and quality of every level.
nlohmann::json stats_json(const Settings& s, const RemeshToScmResult& result, cli::ProgressPrinter& progress) {
  const TriangleMesh& input = result.input;
  const TopologyReport& report = result.report;
  const RemeshResult& r = result.remesh;
  const ScmHierarchy& h = r.remesh.hierarchy;
  const ScmHierarchy& decoded = result.decoded;
  const std::vector<NormalLiftLevel>& lift_levels = result.normal_lift;
  const RefineOptions& ro = result.remesh_options.refine;
  const double diagonal = report.bbox_diagonal > 0.0 ? report.bbox_diagonal : 1.0;

  nlohmann::json j;
  j["input"] = {{"path", s.input},
                {"vertices", input.points.size()},
                {"triangles", input.triangles.size()},
                {"boundary_edges", report.n_boundary_edges},
                {"bbox_diagonal", report.bbox_diagonal},
                {"warnings", report.warnings}};
  j["parametrization"] = {{"method", to_string(r.param.method)},
                          {"mean_energy", r.param.mean_energy},
                          {"initial_mean_energy", r.param.initial_mean_energy},
                          {"sweeps", r.param.sweeps},
                          {"hierarchy_levels", r.param.levels},
                          {"full_sweep_equivalents", r.param.full_sweep_equivalents},
                          {"converged", r.param.converged},
                          {"seconds", r.param.seconds},
                          {"flipped_triangles", r.param.flipped_triangles},
                          {"boundary_crossings", r.param.boundary_crossings}};
  std::size_t corners = 0, boundary_vertices = 0;
  for (std::size_t v = 0; v < r.base.uv.size(); ++v) {
    corners += r.base.is_corner[v] ? 1 : 0;
    boundary_vertices += r.base.boundary_s[v] >= 0.0 ? 1 : 0;
  }
  if (r.atlas) {
    // Through charts: the base vertices on the surface's boundary, and the
    // curves' corners.
    for (std::size_t v = 0; v < h.levels[0].n_vertices; ++v) boundary_vertices += h.on_boundary[v] ? 1 : 0;
    corners = r.atlas->charts.corners.size();
  }
  j["base_mesh"] = {{"vertices", h.levels[0].n_vertices},
                    {"triangles", h.levels[0].triangles.size()},
                    {"boundary_vertices", boundary_vertices},
                    {"corners", corners},
                    {"corners_found", r.base.n_corners_found}};
  if (r.atlas) {
    const AtlasRemesh& a = *r.atlas;
    nlohmann::json charts = nlohmann::json::array();
    for (const AtlasChart& c : a.chart)
      charts.push_back({{"triangles", c.mesh.mesh.triangles.size()},
                        {"mips_energy", c.param.mean_energy},
                        {"base_triangles", c.base.triangles.size()}});
    j["charts"] = {{"count", a.charts.count},
                   {"corners", a.charts.corners.size()},
                   {"curves", a.charts.curves.size()},
                   {"curve_samples", a.curve_samples},
                   {"chord_splits", a.chord_splits},
                   {"consistency_rounds", a.consistency_rounds},
                   {"seconds_segment", a.seconds_segment},
                   {"charts", charts}};
  }
  nlohmann::json levels = nlohmann::json::array();
  const auto metrics_start = std::chrono::steady_clock::now();
  DistanceOptions dopt;
  dopt.samples = s.metric_samples;
  // The input's tree and samples once, not once per level.
  double finest_input_to_remesh = 0.0;
  std::unique_ptr<DistanceReference> reference;
  if (s.metrics) reference = std::make_unique<DistanceReference>(input, dopt);
  for (int l = 0; l <= h.finest_level(); ++l) {
    if (!s.quiet) progress("metrics", static_cast<double>(l) / (h.finest_level() + 1));
    const RefineLevelStats& ls = r.remesh.levels[l];
    nlohmann::json lj = {{"level", l},
                         {"vertices", ls.n_vertices},
                         {"triangles", ls.n_triangles},
                         {"red_triangles", ls.n_red},
                         {"refined", ls.n_refined},
                         {"green_split", ls.n_green},
                         {"smoothing_iterations", ls.smoothing.iterations},
                         {"smoothing_last_max_move", ls.smoothing.last_max_move},
                         {"smoothing_rejected_moves", ls.smoothing.rejected_moves},
                         {"smoothing_clamped_moves", ls.smoothing.clamped_moves},
                         {"smoothing_untangled_moves", ls.smoothing.untangled_moves},
                         {"folds", {{"turned_over", r.folds[l].turned_over}, {"zero_area", r.folds[l].zero_area}}},
                         {"seconds", ls.seconds}};
    if (s.metrics) {
      const TriangleMesh level = h.level_mesh(l);
      const SurfaceDistance d = reference->compare(level);
      lj["distance"] = {{"hausdorff", d.hausdorff},
                        {"mean", d.mean},
                        {"rms", d.rms},
                        {"input_to_remesh_max", d.a_to_b.max},
                        {"remesh_to_input_max", d.b_to_a.max},
                        {"hausdorff_relative", d.hausdorff / d.diagonal},
                        {"rms_relative", d.rms / d.diagonal}};
      lj["vertex_on_surface_max_relative"] = reference->max_vertex_distance(level) / d.diagonal;
      lj["quality"] = quality_json(triangle_quality(level));
      finest_input_to_remesh = d.a_to_b.max;  // ends as the finest level's
    }
    levels.push_back(lj);
  }
  j["levels"] = levels;
  const std::size_t final_triangles = r.remesh.levels.back().n_triangles;
  nlohmann::json refinement = {{"mode", ro.adaptive ? "adaptive" : "uniform"},
                               {"finest_level", h.finest_level()},
                               {"triangles", final_triangles},
                               {"triangles_per_input_triangle",
                                static_cast<double>(final_triangles) / static_cast<double>(input.triangles.size())}};
  if (ro.target_triangles > 0) {
    // A budget: the bound the search found, measured both ways at the
    // points checked (RefineOptions::symmetric), and no bound of the user's.
    refinement["mode"] = "budget";
    refinement["target_triangles"] = ro.target_triangles;
    refinement["budget_bound"] = r.remesh.budget_bound;
    refinement["budget_bound_relative"] = r.remesh.budget_bound / diagonal;
    refinement["budget_refinements"] = r.remesh.budget_searches;
    refinement["symmetric_error_bound"] = r.remesh.error_bound;
    refinement["symmetric_error_bound_relative"] = r.remesh.error_bound / diagonal;
    refinement["error_check"] = to_string(budget_run_options(ro).error_check);
    refinement["checked_points"] = r.remesh.error_samples;
  } else if (ro.adaptive) {
    refinement["max_error"] = ro.max_error;
    refinement["max_error_relative"] = ro.max_error / diagonal;
    refinement["max_level"] = ro.max_level;
    refinement["error_bound"] = r.remesh.error_bound;
    refinement["error_bound_relative"] = r.remesh.error_bound / diagonal;
    refinement["error_check"] = to_string(ro.error_check);
    refinement["checked_points"] = r.remesh.error_samples;
    refinement["checked_crossings"] = r.remesh.error_crossings;
    refinement["over_bound_at_max_level"] = r.remesh.over_bound_at_max_level;
    refinement["bound_met"] = r.remesh.over_bound_at_max_level == 0;
    refinement["certify_rounds"] = r.remesh.certify_rounds;
    refinement["uncertified_parts"] = r.remesh.uncertified_parts;
    if (s.metrics) {
      // The metrics module's own figure, independent of the refinement's
      // bookkeeping: nearest point of the whole remesh, not of one triangle
      // (the finest level's input-to-remesh distance, measured above).
      const double measured = finest_input_to_remesh;
      refinement["input_to_remesh_hausdorff"] = measured;
      refinement["input_to_remesh_hausdorff_relative"] = measured / diagonal;
      // Through charts there is no one domain to refine uniformly over.
      if (s.uniform_comparison && r.atlas) refinement["uniform_equivalent"] = "not available through charts";
      if (s.uniform_comparison && !r.atlas) {
        if (!s.quiet) progress("uniform comparison", 0.0);
        const UniformEquivalent u =
            uniform_equivalent(*r.domain, r.base, ro, measured, dopt, std::max(ro.max_level, h.finest_level()));
        nlohmann::json uj = {{"reached", u.level >= 0},
                             {"level", u.level},
                             {"last_level_tried", u.last_level_tried},
                             {"triangles", u.triangles},
                             {"input_to_remesh_hausdorff_relative", u.input_to_remesh / diagonal}};
        if (u.level >= 0)
          uj["adaptive_to_uniform_triangle_ratio"] =
              static_cast<double>(final_triangles) / static_cast<double>(u.triangles);
        refinement["uniform_equivalent"] = uj;
      }
    }
  }
  j["refinement"] = refinement;
  if (!lift_levels.empty()) {
    // "levels" above describe the paper's remesh; the file holds these.
    nlohmann::json lj = nlohmann::json::array();
    for (std::size_t k = 0; k < lift_levels.size(); ++k) {
      const NormalLiftLevel& n = lift_levels[k];
      nlohmann::json e = {{"level", k + 1},
                          {"new_vertices", n.new_vertices},
                          {"on_normal_line", n.on_normal_line},
                          {"no_hit", n.no_hit},
                          {"too_far", n.too_far},
                          {"boundary", n.boundary},
                          {"boundary_slid", n.boundary_slid},
                          {"kept", n.kept},
                          {"folded", n.folded}};
      if (s.metrics) {
        const TriangleMesh level = decoded.level_mesh(static_cast<int>(k + 1));
        const SurfaceDistance d = reference->compare(level);
        e["distance"] = {{"hausdorff", d.hausdorff},
                         {"rms", d.rms},
                         {"hausdorff_relative", d.hausdorff / d.diagonal},
                         {"rms_relative", d.rms / d.diagonal}};
        e["quality"] = quality_json(triangle_quality(level));
      }
      lj.push_back(e);
    }
    j["normal_lift"] = {{"tangent_shift", result.tangent_shift}, {"levels", lj}};
  }
  j["timings_seconds"] = {
      {"parametrize", r.timings.parametrize},
      {"base_mesh", r.timings.base_mesh},
      {"refine_and_lift", r.timings.refine},
      {"remesh_total", r.timings.total},
      {"metrics", std::chrono::duration<double>(std::chrono::steady_clock::now() - metrics_start).count()}};
  if (s.metrics) j["input_quality"] = quality_json(triangle_quality(input));
  return j;
}

// Prints why remesh_to_scm failed; the exit code of the stage it failed at.
int exit_code_for(const RemeshToScmError& e, const Settings& s) {
  switch (e.stage()) {
    case RemeshToScmStage::Options:
      std::fprintf(stderr, "scm-remesh: %s\ntry 'scm-remesh --help'\n", e.what());
      return cli::kUsage;
    case RemeshToScmStage::Input:
      // Validation errors do not name the file.
      std::fprintf(stderr, "scm-remesh: %s: %s\n", s.input.c_str(), e.what());
      if (!s.options.fix_orientation && std::string(e.what()).find("not consistently oriented") != std::string::npos)
        std::fprintf(stderr, "scm-remesh: --fix-orientation turns such faces\n");
      return cli::exit_code_for_input(e);
    case RemeshToScmStage::Remesh:
      std::fprintf(stderr, "scm-remesh: remeshing failed: %s\n", e.what());
      return e.code() == ErrorCode::InvalidArgument ? cli::kUsage : cli::kProcessing;
    case RemeshToScmStage::Attributes:
      // A texture request the input cannot meet is a usage error.
      std::fprintf(stderr, "scm-remesh: attributes: %s\n", e.what());
      return e.code() == ErrorCode::InvalidArgument ? cli::kUsage : cli::kProcessing;
    case RemeshToScmStage::Texture:
      std::fprintf(stderr, "scm-remesh: texture baking failed: %s\n", e.what());
      return cli::kProcessing;
    case RemeshToScmStage::Encode:
    default: std::fprintf(stderr, "scm-remesh: %s\n", e.what()); return cli::exit_code_for_encode(e);
  }
}

// The stderr report of a remesh: attributes, parametrization, the
// adaptive bound (and a warning where it is not met), normal lifting.
void report_remesh(const Settings& s, const RemeshToScmResult& result) {
  const RemeshResult& r = result.remesh;
  const ScmHierarchy& h = r.remesh.hierarchy;
  const VertexAttributes& attributes = result.attributes;
  const double diagonal = result.report.bbox_diagonal > 0.0 ? result.report.bbox_diagonal : 1.0;

  if (!s.quiet && !attributes.empty()) {
    std::vector<std::string> kinds;
    if (!attributes.texcoords.empty())
      kinds.push_back(result.texture == TextureTransfer::Bake ? "baked texture coordinates" : "texture coordinates");
    if (!attributes.normals.empty()) kinds.push_back("normals");
    if (!attributes.colors.empty()) kinds.push_back("colours");
    std::string list;
    for (std::size_t i = 0; i < kinds.size(); ++i)
      list += (i == 0 ? "" : i + 1 == kinds.size() ? " and " : ", ") + kinds[i];
    std::fprintf(stderr, "scm-remesh: carrying %s onto the remesh\n", list.c_str());
  }
  if (!s.quiet && result.texture == TextureTransfer::Bake && !result.images.empty())
    std::fprintf(stderr, "scm-remesh: baked %zu texture%s of %d x %d texels over the remesh's parametrization\n",
                 result.images.size(), result.images.size() == 1 ? "" : "s", result.images[0].width,
                 result.images[0].height);
  for (const std::string& note : result.notes) std::fprintf(stderr, "scm-remesh: note: %s\n", note.c_str());
  if (s.options.fix_orientation && !s.quiet)
    std::fprintf(stderr, "scm-remesh: --fix-orientation turned %zu face%s to agree with their neighbours\n",
                 result.reoriented_faces, result.reoriented_faces == 1 ? "" : "s");
  if (!s.quiet && r.atlas)
    std::fprintf(stderr,
                 "scm-remesh: not a disk: %d charts (%zu curves between %zu corners, segmented in %.2f s), %s "
                 "parametrizations: worst mean energy %.6f (2 = isometric), %.2f s; base mesh %zu triangles (%zu "
                 "vertices, %zu on curves); level %d: %zu triangles\n",
                 r.atlas->charts.count, r.atlas->charts.curves.size(), r.atlas->charts.corners.size(),
                 r.atlas->seconds_segment, to_string(r.param.method), r.param.mean_energy, r.param.seconds,
                 h.levels[0].triangles.size(), h.levels[0].n_vertices, r.atlas->curve_samples, h.finest_level(),
                 r.remesh.levels.back().n_triangles);
  else if (!s.quiet)
    std::fprintf(stderr,
                 "scm-remesh: %s parametrization: mean energy %.6f (2 = isometric), %d levels, %d sweeps on the finest "
                 "(%.0f full-mesh sweeps of work), %.2f s; "
                 "base mesh %zu triangles (%zu vertices); level %d: %zu triangles\n",
                 to_string(r.param.method), r.param.mean_energy, r.param.levels, r.param.sweeps,
                 r.param.full_sweep_equivalents, r.param.seconds, r.base.triangles.size(), r.base.uv.size(),
                 h.finest_level(), r.remesh.levels.back().n_triangles);
  const RefineOptions& ro = result.remesh_options.refine;
  if (ro.target_triangles > 0) {
    if (!s.quiet)
      std::fprintf(
          stderr,
          "scm-remesh: budget of %zu triangles: %zu triangles (%+.1f%%), finest level %d, the input and "
          "the remesh within %.4g%% of the diagonal of each other at the points checked (a bound found "
          "in %d refinements)\n",
          ro.target_triangles, r.remesh.levels.back().n_triangles,
          100.0 * (static_cast<double>(r.remesh.levels.back().n_triangles) / static_cast<double>(ro.target_triangles) -
                   1.0),
          h.finest_level(), 100.0 * r.remesh.error_bound / diagonal, r.remesh.budget_searches);
  } else if (ro.adaptive) {
    if (!s.quiet)
      std::fprintf(stderr,
                   "scm-remesh: adaptive: bound %.6g (%.4g%% of the diagonal), reached %.6g (%.4g%%) over %zu input "
                   "points; %zu triangles, finest level %d\n",
                   ro.max_error, 100.0 * ro.max_error / diagonal, r.remesh.error_bound,
                   100.0 * r.remesh.error_bound / diagonal, r.remesh.error_samples, r.remesh.levels.back().n_triangles,
                   h.finest_level());
    if (r.remesh.over_bound_at_max_level > 0)
      std::fprintf(stderr,
                   "scm-remesh: warning: the bound is not met: %zu triangle(s) of level %d (--max-level) are still "
                   "%.4g%% of the diagonal from the input; raise --max-level or --max-error\n",
                   r.remesh.over_bound_at_max_level, ro.max_level, 100.0 * r.remesh.error_bound / diagonal);
    if (r.remesh.uncertified_parts > 0)
      std::fprintf(stderr,
                   "scm-remesh: note: %zu part(s) of input triangles are within the bound at the points checked "
                   "but could not be certified between them\n",
                   r.remesh.uncertified_parts);
  }
  if (!s.quiet && s.options.normal_lift) {
    std::size_t moved = 0, all = 0;
    for (const NormalLiftLevel& l : result.normal_lift) moved += l.on_normal_line, all += l.new_vertices;
    std::fprintf(stderr, "scm-remesh: normal lift: %zu of %zu new vertices on their normal lines (%.1f%%)\n", moved,
                 all, all ? 100.0 * static_cast<double>(moved) / static_cast<double>(all) : 0.0);
  }
}

// The closing report, in one line: what went in, what came out, how close
// and how long (e.g. "Duck_front.glb: 2720 triangles -> duck.scm: 11
// levels, 8 -> 9792 triangles, 292516 bytes, error 0.199% of the diagonal,
// texture 1024 x 1024 baked, 1.4 s").
void report_summary(const Settings& s, const RemeshToScmResult& result, double seconds) {
  const ScmHierarchy& h = result.remesh.remesh.hierarchy;
  const int finest = h.finest_level();
  const double diagonal = result.report.bbox_diagonal > 0.0 ? result.report.bbox_diagonal : 1.0;
  std::string out = s.input + ": " + std::to_string(result.input.triangles.size()) + " triangles -> " + s.output +
                    ": " + std::to_string(finest + 1) + " levels, " + std::to_string(h.levels[0].triangles.size()) +
                    " -> " + std::to_string(h.leaf_triangles(finest).size()) + " triangles";
  if (!result.bytes.empty()) out += ", " + std::to_string(result.bytes.size()) + " bytes";
  char error[64] = "";
  if (!result.level_error.empty())
    std::snprintf(error, sizeof error, ", error %.3g%% of the diagonal", 100.0 * result.level_error.back() / diagonal);
  else if (result.remesh_options.refine.adaptive)
    std::snprintf(error, sizeof error, ", error bound %.3g%% of the diagonal",
                  100.0 * result.remesh.remesh.error_bound / diagonal);
  out += error;
  if (result.texture == TextureTransfer::Bake && !result.images.empty())
    out += ", texture " + std::to_string(result.images[0].width) + " x " + std::to_string(result.images[0].height) +
           " baked";
  char time[32];
  std::snprintf(time, sizeof time, ", %.1f s", seconds);
  std::fprintf(stderr, "scm-remesh: %s%s\n", out.c_str(), time);
}

int run(Settings& s) {
  const auto start = std::chrono::steady_clock::now();
  // Every output is checked before the work, so a typo in a path does not
  // cost a remesh (and leave the outputs written before it behind).
  for (const std::string* path : {&s.output, &s.param_obj, &s.param_svg, &s.base_obj, &s.stats}) {
    if (path->empty() || (path == &s.output && cli::is_stdout(s.output))) continue;
    const std::string why = cli::why_not_writable(*path);
    if (!why.empty()) {
      std::fprintf(stderr, "scm-remesh: %s\n", why.c_str());
      return cli::kOutputWrite;
    }
  }
  cli::ProgressPrinter progress("scm-remesh", !s.quiet);
  RemeshToScmOptions& options = s.options;
  options.remesh.progress = [&](const std::string& stage, double f) { progress(stage, f); };
  options.validated = [&](const TopologyReport& report) {
    for (const std::string& w : report.warnings) std::fprintf(stderr, "scm-remesh: warning: %s\n", w.c_str());
    if (!s.quiet) std::fprintf(stderr, "scm-remesh: %s: %s\n", s.input.c_str(), summary(report).c_str());
    // Refused before the long work, not after it.
    if (!report.is_disk() && (!s.param_obj.empty() || !s.param_svg.empty()))
      throw RemeshToScmError(RemeshToScmStage::Options,
                             Error(ErrorCode::InvalidArgument,
                                   "--param-obj and --param-svg show one parameter domain, and this surface is not a "
                                   "disk: it is remeshed through charts, each with its own; leave them out"));
  };

  RawMesh raw;
  try {
    raw = cli::read_mesh_input(s.input, s.input_options, "scm-remesh", s.quiet);
  } catch (const Error& e) {
    // Reader errors name the file themselves.
    if (e.code() == ErrorCode::Io) std::fprintf(stderr, "scm-remesh: %s\n", e.what());
    else std::fprintf(stderr, "scm-remesh: %s: %s\n", s.input.c_str(), e.what());
    return cli::exit_code_for_input(e);
  }

  const bool scm_output = output_extension(s.output) == "scm";
  RemeshToScmResult result;
  try {
    result = scm_output ? remesh_to_scm(raw, options) : remesh_disk(raw, options);
  } catch (const RemeshToScmError& e) {
    return exit_code_for(e, s);
  }
  report_remesh(s, result);
  const RemeshResult& r = result.remesh;
  const ScmHierarchy& h = r.remesh.hierarchy;
  auto level_attributes = [&](int l) { return first_vertices(result.attributes, h.levels[l].n_vertices); };

  s.output_options.fit_to = &result.input;  // --fit: against the input
  try {
    const Material* material = result.material ? &*result.material : nullptr;
    auto lod = [&](int l) { return LodMesh{h.level_mesh(l), level_attributes(l), 0.0, ""}; };
    if (cli::is_stdout(s.output)) cli::write_stdout(result.bytes);
    else if (scm_output) write_file_atomically(s.output, result.bytes);
    else cli::write_mesh_output(s.output, lod(h.finest_level()), material, result.images, s.output_options);
    if (s.all_levels)
      for (int l = 0; l <= h.finest_level(); ++l)
        cli::write_mesh_output(cli::level_path(s.output, l), lod(l), material, result.images, s.output_options);
    if (!s.param_obj.empty()) write_obj_with_uv(s.param_obj, result.input, r.param.uv);
    if (!s.param_svg.empty()) write_param_svg(s.param_svg, r, result.input);
    if (!s.base_obj.empty()) write_mesh(s.base_obj, h.level_mesh(0));
  } catch (const Error& e) {
    std::fprintf(stderr, "scm-remesh: %s\n", e.what());
    return cli::exit_code_for_output(e);
  }

  if (!s.stats.empty()) {
    const nlohmann::json j = stats_json(s, result, progress);
    try {
      write_file_atomically(s.stats, [&](const std::string& tmp) {
        std::ofstream out(tmp);
        out << j.dump(2) << "\n";
        out.close();  // the last flush happens here: check after it
        if (!out) throw Error(ErrorCode::Io, "cannot write " + tmp);
      });
    } catch (const Error& e) {
      std::fprintf(stderr, "scm-remesh: %s\n", e.what());
      return cli::kOutputWrite;
    }
  }
  if (!s.quiet)
    report_summary(s, result, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return cli::kOk;
}

}  // namespace

int main(int argc, char** argv) { return scm::cli::tool_main<Settings>("scm-remesh", argc, argv, parse, run); }
