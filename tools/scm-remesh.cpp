// scm-remesh: a triangle-mesh disk in, a subdivision-connectivity remesh out.
#include "cli_common.h"

#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "scm/io/svg.h"
#include "scm/lift/attributes.h"
#include "scm/format/normal_lift.h"
#include "scm/metrics/distance.h"
#include "scm/metrics/quality.h"
#include "refine/uniform_equivalent.h"
#include "scm/remesh.h"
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

const char* kUsage = R"(usage: scm-remesh INPUT -o OUTPUT [options]

Remeshes a triangle mesh that is a topological disk (one boundary loop) into a
subdivision-connectivity mesh: a small base mesh refined by 1-to-4 splits,
every vertex on the input surface (Labsik, Hormann, Greiner: MIPS remeshing).
Refinement is uniform (--levels) or adaptive to an error bound (--max-error):
then only triangles farther than the bound from the input are split, and the
mesh stays crack-free (red-green closure) and balanced.

Input:  OBJ, PLY, OFF or STL (read as stored: vertices are never welded).
Output: by the extension of OUTPUT: .scm (the whole hierarchy, every level
        with its error bound, losslessly: see scm-info and scm-extract-lod),
        or the finest level as OBJ, PLY, OFF or STL.

Options:
  -o, --output FILE        the hierarchy (.scm) or the finest level (required)
  --levels N               uniform: 1-to-4 levels above the base (default 4)
  --max-error E            adaptive: every input vertex and surface sample within
                           E times the bounding-box diagonal of the remesh
                           (0.001 = 0.1%)
  --max-error-abs D        adaptive, the bound as a distance in input units
  --max-level L            adaptive: refine no triangle beyond level L (default 16);
                           where that is not enough, a warning says so
  --error-check WHERE      adaptive: where the bound is checked: vertices (the
                           input's, eq. 3 of the paper), samples (also area
                           samples) or crossings (also where input and remesh
                           edges cross, which bounds the distance between the
                           points too; the default)
  --error-samples N        adaptive: surface samples the bound is checked at, on
                           top of the input vertices (default 100000; the same
                           generator and seed as the metrics, so --stats
                           distances with as many or fewer samples are bounded)
  --all-levels             also write every level k as OUTPUT_STEM_level<k>.EXT
  --quantization-bits N    .scm: positions on a grid of 2^N - 1 steps over the
                           largest extent (as Draco's -qp), 1-30; default lossless
  --coefficient-frame F    .scm, quantized: local (residuals along the parent
                           edge, across it and along the normal; the default,
                           up to 13% smaller on the corpus) or xyz
  --tangent-shift T        .scm, local frames: residuals along and across the
                           parent edge on a step 2^T times coarser (0-8; default
                           0). Vertices slide along the surface by up to ~2^T
                           steps; on the corpus T = 1 makes files 10-24% smaller
                           for -2% to +11% surface RMS error (format-spec)
  --normal-lift            .scm, quantized, local frames, uniform (--levels):
                           move each new vertex (from level 2 on) to where
                           the normal line of its prediction meets the input,
                           near the remesh's vertex, as normal meshes do: it
                           then costs one residual instead of three (boundary
                           vertices slide along the boundary instead).
                           Implies --tangent-shift 2 unless given.
                           On the corpus the files are 26-58% of the
                           default's, for 0.94-1.89x its RMS distance to the
                           input (format-spec, "Normal lifting")
  --texcoord-bits N        .scm, quantized: texture coordinates on 2^N - 1 steps
                           over their largest extent (default 12)
  --normal-bits N          .scm, quantized: normal components on 2^N - 1 steps
                           over [-1, 1] (default 10)
  --no-attributes          drop the input's texture coordinates and normals
                           (by default they are interpolated onto the remesh
                           and written to .scm, OBJ and PLY outputs)
  --base-coding C          .scm, quantized: smallest (default: Draco's coding of
                           the base mesh where it is smaller), plain or draco
  --predictor P            .scm: butterfly (new vertices predicted by the
                           butterfly stencil where it is complete; the
                           default) or midpoint (by their parent edge's midpoint)
  --param METHOD           mips | harmonic | uniform (default mips)
  --base-triangles N       target base mesh size (default 8; corners may add more)
  --corner-angle DEG       boundary corner threshold in degrees (default 120)
  --corner-scale F         corner angles are measured F * boundary length apart (default 0.01)
  --max-corners N          keep at most N corners (default 8)
  --max-chord-deviation F  split a base boundary chord whose boundary arc strays
                           more than F times its length from it (default 0.5)
  --max-chord-outside-deviation F  the same where the chord leaves the
                           domain, a concave stretch of boundary (default 0.15)
  --mips-tolerance T       stop MIPS on the finest level when a sweep gains less
                           than T relative (default 1e-6)
  --mips-max-sweeps N      cap on MIPS sweeps on the finest level (default 20000)
  --mips-time-limit S      stop MIPS after S seconds, all levels together
                           (default: none); the result stays a valid embedding
  --smoothing-iterations N cap per level of the density-weighted umbrella (default 40)
  --smoothing-omega W      relaxation factor w of eq. (2), in (0, 1] (default 1)
  --no-smoothing           skip the density-weighted smoothing (for comparison)
  --param-obj FILE         write the input with its parametrization as OBJ (vt)
  --param-svg FILE         draw the parameter domain with the base mesh and
                           level 2 on it (an adaptive remesh: its finest level)
  --base-obj FILE          write the base mesh lifted to 3D
  --stats FILE.json        counts, timings, MIPS energy, distances, quality
  --no-metrics             leave distances and quality out of --stats (faster)
  --metric-samples N       surface samples per mesh for distances (default 50000)
  --no-uniform-comparison  adaptive --stats: skip finding the uniform level that
                           reaches the same error (it costs a uniform remesh)
  -q, --quiet              no progress on stderr
  -h, --help               this text

Exit codes: 0 ok, 2 usage, 3 input unreadable, 4 input not a usable disk,
            5 remeshing failed, 6 output not writable.
)";

struct Settings {
  std::string input, output, param_obj, param_svg, base_obj, stats;
  bool all_levels = false, quiet = false, metrics = true, uniform_comparison = true;
  bool levels_given = false;
  int quantization_bits = 0;
  bool local_frame = true;
  int tangent_shift = 0;
  bool tangent_shift_given = false, normal_lift = false;
  ScmPredictor predictor = ScmPredictor::Butterfly;
  int texcoord_bits = 12, normal_bits = 10;
  bool no_attributes = false;
  ScmBaseCoding base_coding = ScmBaseCoding::Smallest;
  double max_error_relative = -1.0, max_error_absolute = -1.0;
  int max_level = -1;
  std::size_t metric_samples = 50000;
  RemeshOptions remesh;
};

Settings parse(int argc, char** argv) {
  Settings s;
  auto value = [&](int& i) { return cli::option_value(argc, argv, i); };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      std::exit(cli::kOk);
    } else if (a == "-o" || a == "--output") s.output = value(i);
    else if (a == "--levels") {
      s.remesh.refine.levels = static_cast<int>(cli::parse_int(a, value(i), 0, 10));
      s.levels_given = true;
    } else if (a == "--max-error" || a == "--max-error-abs") {
      // 0 would ask for the input itself: refinement until no triangle
      // holds an input point, millions of triangles later.
      const double e = cli::parse_double(a, value(i), 0, a == "--max-error" ? 1.0 : 1e300);
      if (!(e > 0.0)) throw cli::UsageError(a + " must be > 0");
      (a == "--max-error" ? s.max_error_relative : s.max_error_absolute) = e;
    }
    else if (a == "--max-level") s.max_level = static_cast<int>(cli::parse_int(a, value(i), 0, 20));
    else if (a == "--error-samples")
      s.remesh.refine.error_samples = static_cast<std::size_t>(cli::parse_int(a, value(i), 0, 100000000));
    else if (a == "--no-uniform-comparison") s.uniform_comparison = false;
    else if (a == "--error-check") {
      try {
        s.remesh.refine.error_check = parse_error_check(value(i));
      } catch (const Error& e) {
        throw cli::UsageError(e.what());
      }
    }
    else if (a == "--all-levels") s.all_levels = true;
    else if (a == "--quantization-bits") s.quantization_bits = static_cast<int>(cli::parse_int(a, value(i), 1, 30));
    else if (a == "--coefficient-frame")
      s.local_frame = cli::parse_choice<bool>(a, value(i), {{"local", true}, {"xyz", false}});
    else if (a == "--tangent-shift") {
      s.tangent_shift = static_cast<int>(cli::parse_int(a, value(i), 0, ScmHeader::kMaxTangentShift));
      s.tangent_shift_given = true;
    }
    else if (a == "--normal-lift") s.normal_lift = true;
    else if (a == "--texcoord-bits") s.texcoord_bits = static_cast<int>(cli::parse_int(a, value(i), 1, 30));
    else if (a == "--normal-bits") s.normal_bits = static_cast<int>(cli::parse_int(a, value(i), 1, 30));
    else if (a == "--no-attributes") s.no_attributes = true;
    else if (a == "--base-coding")
      s.base_coding = cli::parse_choice<ScmBaseCoding>(
          a, value(i),
          {{"smallest", ScmBaseCoding::Smallest}, {"plain", ScmBaseCoding::Plain}, {"draco", ScmBaseCoding::Draco}});
    else if (a == "--predictor")
      s.predictor = cli::parse_choice<ScmPredictor>(
          a, value(i), {{"butterfly", ScmPredictor::Butterfly}, {"midpoint", ScmPredictor::Midpoint}});
    else if (a == "--param") {
      try {
        s.remesh.param.method = parse_param_method(value(i));
      } catch (const Error& e) {
        throw cli::UsageError(e.what());
      }
    } else if (a == "--base-triangles")
      s.remesh.base.target_triangles = static_cast<int>(cli::parse_int(a, value(i), 1, 1000));
    else if (a == "--corner-angle") s.remesh.base.corner_angle_deg = cli::parse_double(a, value(i), 0, 180);
    else if (a == "--corner-scale") s.remesh.base.corner_scale = cli::parse_double(a, value(i), 0, 0.25);
    else if (a == "--max-chord-deviation")
      s.remesh.base.max_chord_deviation = cli::parse_double(a, value(i), 1e-3, 1e3);
    else if (a == "--max-chord-outside-deviation")
      s.remesh.base.max_chord_outside_deviation = cli::parse_double(a, value(i), 1e-3, 1e3);
    else if (a == "--max-corners") s.remesh.base.max_corners = static_cast<int>(cli::parse_int(a, value(i), 0, 1000));
    else if (a == "--mips-tolerance") s.remesh.param.mips.relative_tolerance = cli::parse_double(a, value(i), 0, 1);
    else if (a == "--mips-max-sweeps")
      s.remesh.param.mips.max_sweeps = static_cast<int>(cli::parse_int(a, value(i), 0, 10000000));
    else if (a == "--mips-time-limit") s.remesh.param.mips.time_limit_seconds = cli::parse_double(a, value(i), 0, 1e6);
    else if (a == "--smoothing-iterations")
      s.remesh.refine.smoothing.max_iterations = static_cast<int>(cli::parse_int(a, value(i), 0, 100000));
    else if (a == "--no-smoothing") s.remesh.refine.smooth = false;
    else if (a == "--smoothing-omega") s.remesh.refine.smoothing.omega = cli::parse_double(a, value(i), 1e-3, 1);
    else if (a == "--param-obj") s.param_obj = value(i);
    else if (a == "--param-svg") s.param_svg = value(i);
    else if (a == "--base-obj") s.base_obj = value(i);
    else if (a == "--stats") s.stats = value(i);
    else if (a == "--no-metrics") s.metrics = false;
    else if (a == "--metric-samples") s.metric_samples = static_cast<std::size_t>(cli::parse_int(a, value(i), 1, 100000000));
    else if (a == "-q" || a == "--quiet") s.quiet = true;
    else if (!a.empty() && a[0] == '-') throw cli::UsageError("unknown option " + a + " (see --help)");
    else if (s.input.empty()) s.input = a;
    else throw cli::UsageError("more than one input given: '" + s.input + "' and '" + a + "'");
  }
  if (s.input.empty()) throw cli::UsageError("no input mesh given");
  if (s.max_error_relative >= 0.0 && s.max_error_absolute >= 0.0)
    throw cli::UsageError("give the bound once: --max-error (relative) or --max-error-abs (absolute)");
  s.remesh.refine.adaptive = s.max_error_relative >= 0.0 || s.max_error_absolute >= 0.0;
  if (s.remesh.refine.adaptive && s.levels_given)
    throw cli::UsageError("--levels is for uniform refinement; with --max-error cap the depth with --max-level");
  if (!s.remesh.refine.adaptive && s.max_level >= 0)
    throw cli::UsageError("--max-level caps adaptive refinement: give --max-error too (or use --levels)");
  if (s.max_level >= 0) s.remesh.refine.max_level = s.max_level;
  if (s.output.empty()) throw cli::UsageError("no output given (-o FILE)");
  const std::string ext = file_extension(s.output);
  if (ext != "scm" && ext != "obj" && ext != "ply" && ext != "off" && ext != "stl")
    throw cli::UsageError("unknown output format '." + ext + "': use .scm, .obj, .ply, .off or .stl");
  if (ext == "scm" && s.all_levels)
    throw cli::UsageError("--all-levels writes meshes; a .scm file holds every level already");
  if (ext != "scm" && s.quantization_bits > 0)
    throw cli::UsageError("--quantization-bits is for .scm output");
  if (s.normal_lift && (ext != "scm" || s.quantization_bits == 0 || !s.local_frame))
    throw cli::UsageError("--normal-lift is for .scm output with --quantization-bits and local frames");
  // Adaptive refinement checked the paper's vertices against the bound;
  // moved ones can miss it (face.obj at 0.2%: 1.45% after lifting).
  if (s.normal_lift && s.remesh.refine.adaptive)
    throw cli::UsageError("--normal-lift moves the vertices that --max-error was checked on, so the bound would not "
                          "hold: use it with --levels");
  // A vertex moved along the surface by normal lifting has slid far more
  // than a tangential step: the tangential residuals of the vertices it
  // could not move need no finer grid than that.
  if (s.normal_lift && !s.tangent_shift_given) s.tangent_shift = 2;
  if (s.tangent_shift > 0 && (s.quantization_bits == 0 || !s.local_frame))
    throw cli::UsageError("--tangent-shift needs --quantization-bits and local frames (--coefficient-frame local)");
  if (s.base_coding == ScmBaseCoding::Draco && s.quantization_bits == 0)
    throw cli::UsageError("--base-coding draco needs --quantization-bits: Draco codes grid coordinates, not doubles");
  return s;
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

void write_param_svg(const std::string& path, const RemeshResult& r, const TriangleMesh& input) {
  const ParamDomain& d = *r.domain;
  std::vector<SvgLayer> layers;
  // The domain as a filled outline, with the input's edges when there are
  // few enough to see (and to keep the file small).
  SvgLayer outline;
  outline.points = d.uv();
  outline.loop = d.boundary_loop();
  outline.fill = "#f4f4f0";
  outline.stroke = "#808080";
  outline.stroke_width = 0.8;
  layers.push_back(outline);
  if (input.triangles.size() <= 20000) {
    SvgLayer edges;
    edges.points = d.uv();
    edges.triangles = input.triangles;
    edges.stroke = "#b8b8b8";
    edges.stroke_width = 0.3;
    layers.push_back(edges);
  }
  // The remesh of level 2 (or the finest, if lower), to show how it fills
  // the domain; an adaptive remesh in full, to show where it refined.
  const bool adaptive = !r.remesh.hierarchy.is_uniform();
  const int shown = adaptive ? r.remesh.hierarchy.finest_level() : std::min(2, r.remesh.hierarchy.finest_level());
  if (shown > 0) {
    SvgLayer level;
    const ScmLevel& L = r.remesh.hierarchy.levels[shown];
    for (std::size_t v = 0; v < L.n_vertices; ++v) level.points.push_back(d.uv(r.remesh.locations[v]));
    level.triangles = r.remesh.hierarchy.level_mesh(shown).triangles;
    level.stroke = "#3070c0";
    level.stroke_width = adaptive ? 0.3 : 0.8;
    layers.push_back(level);
  }
  // Level 0 where it ended up: smoothing moves the base mesh's interior
  // vertices too, so r.base (as built) is not what --base-obj writes.
  SvgLayer base;
  const ScmLevel& L0 = r.remesh.hierarchy.levels[0];
  for (std::size_t v = 0; v < L0.n_vertices; ++v) base.points.push_back(d.uv(r.remesh.locations[v]));
  base.triangles = L0.triangles;
  base.stroke = "#d03020";
  base.stroke_width = 2.5;
  layers.push_back(base);
  write_svg(path, layers, 1000.0,
            "parameter domain (grey), base mesh (red), level " + std::to_string(shown) + " (blue)");
}

int run(const Settings& s) {
  // Every output is checked before the work, so a typo in a path does not
  // cost a remesh (and leave the outputs written before it behind).
  for (const std::string* path : {&s.output, &s.param_obj, &s.param_svg, &s.base_obj, &s.stats}) {
    if (path->empty()) continue;
    const std::string why = cli::why_not_writable(*path);
    if (!why.empty()) {
      std::fprintf(stderr, "scm-remesh: %s\n", why.c_str());
      return cli::kOutputWrite;
    }
  }
  cli::ProgressPrinter progress("scm-remesh", !s.quiet);
  RemeshOptions options = s.remesh;
  options.progress = [&](const std::string& stage, double f) { progress(stage, f); };

  TriangleMesh input;
  TopologyReport report;
  VertexAttributes input_attributes;
  try {
    const RawMesh raw = read_raw_mesh(s.input);
    input = require_disk(raw, {}, &report);
    for (const std::string& w : raw.warnings) std::fprintf(stderr, "scm-remesh: warning: %s\n", w.c_str());
    if (!s.no_attributes) input_attributes = disk_attributes(raw);
  } catch (const Error& e) {
    // Reader errors name the file themselves; validation errors do not.
    if (e.code() == ErrorCode::Io) std::fprintf(stderr, "scm-remesh: %s\n", e.what());
    else std::fprintf(stderr, "scm-remesh: %s: %s\n", s.input.c_str(), e.what());
    return cli::exit_code_for_input(e);
  }
  for (const std::string& w : report.warnings) std::fprintf(stderr, "scm-remesh: warning: %s\n", w.c_str());
  if (!s.quiet) std::fprintf(stderr, "scm-remesh: %s: %s\n", s.input.c_str(), summary(report).c_str());

  if (options.refine.adaptive)
    options.refine.max_error =
        s.max_error_absolute >= 0.0 ? s.max_error_absolute : s.max_error_relative * report.bbox_diagonal;
  const double diagonal = report.bbox_diagonal > 0.0 ? report.bbox_diagonal : 1.0;

  RemeshResult r;
  try {
    r = remesh(input, options);
  } catch (const Error& e) {
    std::fprintf(stderr, "scm-remesh: remeshing failed: %s\n", e.what());
    return e.code() == ErrorCode::InvalidArgument ? cli::kUsage : cli::kProcessing;
  }
  const ScmHierarchy& h = r.remesh.hierarchy;
  // The input's texture coordinates and normals, interpolated where each
  // remesh vertex lies on it (empty when the input has none).
  VertexAttributes attributes;
  try {
    attributes = lift_attributes(input_attributes, input, r.remesh.locations);
  } catch (const Error& e) {
    std::fprintf(stderr, "scm-remesh: attributes: %s\n", e.what());
    return cli::kProcessing;
  }
  if (!s.quiet && !attributes.empty())
    std::fprintf(stderr, "scm-remesh: carrying %s%s%s onto the remesh\n",
                 attributes.texcoords.empty() ? "" : "texture coordinates",
                 !attributes.texcoords.empty() && !attributes.normals.empty() ? " and " : "",
                 attributes.normals.empty() ? "" : "normals");
  auto level_attributes = [&](int l) { return first_vertices(attributes, h.levels[l].n_vertices); };
  if (!s.quiet)
    std::fprintf(stderr,
                 "scm-remesh: %s parametrization: mean energy %.6f (2 = isometric), %d levels, %d sweeps on the finest "
                 "(%.0f full-mesh sweeps of work), %.2f s; "
                 "base mesh %zu triangles (%zu vertices); level %d: %zu triangles\n",
                 to_string(r.param.method), r.param.mean_energy, r.param.levels, r.param.sweeps,
                 r.param.full_sweep_equivalents, r.param.seconds,
                 r.base.triangles.size(), r.base.uv.size(), h.finest_level(), r.remesh.levels.back().n_triangles);
  const RefineOptions& ro = options.refine;
  if (ro.adaptive) {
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
  }

  // A quantized .scm's levels as a reader decodes them, and with
  // --normal-lift what the lifting did per level, for --stats: the lifted
  // levels are not the remesh's.
  ScmHierarchy decoded;
  std::vector<NormalLiftLevel> lift_levels;
  try {
    if (file_extension(s.output) == "scm") {
      // Every level's error, as the metrics module measures it (input to
      // level, on the refinement's samples), so that a reader can stop at
      // the level that is accurate enough.
      ScmEncodeOptions so;
      so.quantization_bits = s.quantization_bits;
      so.local_frame = s.local_frame;
      so.tangent_shift = s.tangent_shift;
      so.predictor = s.predictor;
      so.texcoord_bits = s.texcoord_bits;
      so.normal_bits = s.normal_bits;
      so.base_coding = s.base_coding;
      std::unique_ptr<NormalLift> lift;
      if (s.normal_lift) {
        lift = std::make_unique<NormalLift>(input);
        so.place_new_vertices = lift->placement();
      }
      // Quantized, the errors are those of the decoded levels. Their
      // positions do not depend on deflate, so this pass stores the chunks
      // as they are instead of trying every deflate strategy twice.
      if (so.quantization_bits > 0) {
        ScmEncodeOptions stored = so;
        stored.zlib_level = 0;
        ScmDecoder d;
        d.feed(encode_scm(h, stored));
        decoded = d.take_hierarchy();
      }
      VertexAttributes file_attributes = attributes;
      if (lift) {
        // The placement decides the same on every pass: what this one
        // moved is what the file will hold. Moved vertices take the
        // attributes of where they now lie on the input.
        lift_levels = lift->levels();
        std::size_t moved = 0, all = 0;
        for (const NormalLiftLevel& l : lift_levels) moved += l.on_normal_line, all += l.new_vertices;
        if (!s.quiet)
          std::fprintf(stderr, "scm-remesh: normal lift: %zu of %zu new vertices on their normal lines (%.1f%%)\n",
                       moved, all, all ? 100.0 * static_cast<double>(moved) / static_cast<double>(all) : 0.0);
        if (!attributes.empty()) {
          std::vector<Location> locations = r.remesh.locations;
          for (std::size_t v = 0; v < locations.size() && v < lift->moved().size(); ++v)
            if (lift->moved()[v].triangle >= 0) locations[v] = {lift->moved()[v].triangle, lift->moved()[v].weight};
          file_attributes = lift_attributes(input_attributes, input, locations);
        }
      }
      const ScmHierarchy& measured = so.quantization_bits > 0 ? decoded : h;
      for (int l = 0; l <= h.finest_level(); ++l) {
        if (!s.quiet) progress("level errors", static_cast<double>(l) / (h.finest_level() + 1));
        so.level_error.push_back(one_sided_distance(input, measured.level_mesh(l)).max);
      }
      write_scm(s.output, h, so, file_attributes);
    } else {
      write_mesh(s.output, h.level_mesh(h.finest_level()), attributes);
    }
    if (s.all_levels)
      for (int l = 0; l <= h.finest_level(); ++l)
        write_mesh(cli::level_path(s.output, l), h.level_mesh(l), level_attributes(l));
    if (!s.param_obj.empty()) write_obj_with_uv(s.param_obj, input, r.param.uv);
    if (!s.param_svg.empty()) write_param_svg(s.param_svg, r, input);
    if (!s.base_obj.empty()) write_mesh(s.base_obj, h.level_mesh(0));
  } catch (const Error& e) {
    std::fprintf(stderr, "scm-remesh: %s\n", e.what());
    return cli::kOutputWrite;
  }

  if (!s.stats.empty()) {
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
    j["base_mesh"] = {{"vertices", r.base.uv.size()},
                      {"triangles", r.base.triangles.size()},
                      {"boundary_vertices", boundary_vertices},
                      {"corners", corners},
                      {"corners_found", r.base.n_corners_found}};
    nlohmann::json levels = nlohmann::json::array();
    const auto metrics_start = std::chrono::steady_clock::now();
    DistanceOptions dopt;
    dopt.samples = s.metric_samples;
    const std::size_t final_triangles = r.remesh.levels.back().n_triangles;
    nlohmann::json refinement = {{"mode", ro.adaptive ? "adaptive" : "uniform"},
                                 {"finest_level", h.finest_level()},
                                 {"triangles", final_triangles},
                                 {"triangles_per_input_triangle",
                                  static_cast<double>(final_triangles) / static_cast<double>(input.triangles.size())}};
    if (ro.adaptive) {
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
      if (s.metrics) {
        // The metrics module's own figure, independent of the refinement's
        // bookkeeping: nearest point of the whole remesh, not of one triangle.
        const double measured = one_sided_distance(input, h.level_mesh(h.finest_level()), dopt).max;
        refinement["input_to_remesh_hausdorff"] = measured;
        refinement["input_to_remesh_hausdorff_relative"] = measured / diagonal;
        if (s.uniform_comparison) {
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
    // The input's tree and samples once, not once per level.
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
      }
      levels.push_back(lj);
    }
    j["levels"] = levels;
    if (!lift_levels.empty()) {
      // "levels" above describe the paper's remesh; the file holds these.
      nlohmann::json lj = nlohmann::json::array();
      for (std::size_t k = 0; k < lift_levels.size(); ++k) {
        const NormalLiftLevel& n = lift_levels[k];
        nlohmann::json e = {{"level", k + 1},          {"new_vertices", n.new_vertices},
                            {"on_normal_line", n.on_normal_line}, {"no_hit", n.no_hit},
                            {"too_far", n.too_far},    {"boundary", n.boundary},
                            {"boundary_slid", n.boundary_slid},
                            {"kept", n.kept},          {"folded", n.folded}};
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
      j["normal_lift"] = {{"tangent_shift", s.tangent_shift}, {"levels", lj}};
    }
    j["timings_seconds"] = {{"parametrize", r.timings.parametrize},
                            {"base_mesh", r.timings.base_mesh},
                            {"refine_and_lift", r.timings.refine},
                            {"remesh_total", r.timings.total},
                            {"metrics", std::chrono::duration<double>(std::chrono::steady_clock::now() - metrics_start).count()}};
    if (s.metrics) j["input_quality"] = quality_json(triangle_quality(input));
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
  return cli::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  try {
    s = parse(argc, argv);
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "scm-remesh: %s\n%s", e.what(), "try 'scm-remesh --help'\n");
    return cli::kUsage;
  }
  try {
    return run(s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scm-remesh: unexpected error: %s\n", e.what());
    return cli::kProcessing;
  }
}
