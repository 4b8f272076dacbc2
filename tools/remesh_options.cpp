#include "remesh_options.h"

#include "cli_common.h"

#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace scm::cli {

namespace {

// The --help groups of the remesh's options (is_remesh_only reads them).
constexpr const char* kGroups[] = {"Refinement", ".scm coding", "Input", "Textures", "Parametrization and base mesh",
                                   "Smoothing"};


template <class E>
std::vector<std::pair<std::string, E>> named(std::initializer_list<E> values) {
  std::vector<std::pair<std::string, E>> out;
  for (E v : values) out.emplace_back(to_string(v), v);
  return out;
}

}  // namespace

RemeshOptionHandles add_remesh_options(CLI::App& app, RemeshToScmOptions& options, GltfWriteOptions* also,
                                       bool budget) {
  RemeshOptions& ro = options.remesh;
  ScmEncodeOptions& eo = options.encode;
  RemeshOptionHandles h;
  const char* refinement = kGroups[0];
  h.levels = app.add_option("--levels", ro.refine.levels, "uniform: 1-to-4 levels above the base")
                 ->type_name("N")
                 ->check(integer_in(0, 10))
                 ->group(refinement);
  h.max_error =
      app.add_option_function<double>(
             "--max-error", [&](double e) { options.max_error_relative = e; },
             "adaptive: every input vertex and surface sample within E times the bounding-box diagonal of the "
             "remesh (0.001 = 0.1%)")
          ->type_name("E")
          ->check(number_in(0, 1, true))
          ->group(refinement);
  // 0 would ask for the input itself: refinement until no triangle holds
  // an input point, millions of triangles later.
  h.max_error_abs = app.add_option_function<double>(
                           "--max-error-abs",
                           [&](double d) {
                             ro.refine.adaptive = true;
                             ro.refine.max_error = d;
                           },
                           "adaptive, the bound as a distance in input units")
                        ->type_name("D")
                        ->check(number_in(0, 1e300, true))
                        ->group(refinement);
  if (budget)
    h.triangles = app.add_option_function<std::size_t>(
                         "--triangles",
                         [&](std::size_t n) {
                           ro.refine.adaptive = true;
                           ro.refine.target_triangles = n;
                         },
                         "adaptive, a budget instead of a bound: about N triangles (within 2% on a disk), refined "
                         "worst first by the symmetric distance to the input; the bound reached is reported")
                      ->type_name("N")
                      ->check(integer_in(1, 1 << 26))
                      ->group(refinement);
  app.add_option("--max-triangles", ro.refine.max_triangles,
                 "the largest remesh: uniform, refused before refining when the finest level would have more "
                 "triangles (with an estimate of memory and time: about 300 bytes and 20 us each); adaptive, "
                 "refused when refinement builds more")
      ->type_name("N")
      ->check(integer_in(1, 1 << 30))
      ->group(refinement);
  app.add_option_function<double>(
         "--max-memory", [&](double mb) { ro.max_memory_bytes = static_cast<std::uint64_t>(mb * 1e6); },
         "the memory a run may take, in MB (default: this machine's memory): a run's peak is estimated before it "
         "starts (about 400 bytes per input and 300 per remesh triangle), and a request beyond it is refused")
      ->type_name("MB")
      ->check(number_in(1, 1e9))
      ->group(refinement);
  app.add_option("--time-limit", ro.time_limit_seconds,
                 "stop a run that takes longer than S seconds (exit 5, naming the stage); the MIPS solver gets at "
                 "most half of it and, stopped there, goes on with its map as it is (a note says so)")
      ->type_name("S")
      ->check(number_in(0, 1e9, true))
      ->group(refinement);
  h.max_level =
      app.add_option("--max-level", ro.refine.max_level,
                     "adaptive: refine no triangle beyond level L; where that is not enough, a warning says so")
          ->type_name("L")
          ->check(integer_in(0, 20))
          ->group(refinement);
  add_choice(app, "--error-check", ro.refine.error_check,
             named({ErrorCheck::Vertices, ErrorCheck::Samples, ErrorCheck::Crossings}),
             "adaptive: where the bound is checked: vertices (the input's, eq. 3 of the paper), samples (also "
             "area samples) or crossings (also where input and remesh edges cross, which bounds the distance "
             "between the points too)")
      ->type_name("WHERE")
      ->group(refinement);
  app.add_option("--error-samples", ro.refine.error_samples,
                 "adaptive: surface samples the bound is checked at, on top of the input vertices (the same "
                 "generator and seed as the metrics, so --stats distances with as many or fewer samples are bounded)")
      ->type_name("N")
      ->check(integer_in(0, 100000000))
      ->group(refinement);

  const char* coding = kGroups[1];
  app.add_option("--quantization-bits", eo.quantization_bits,
                 "positions on a grid of 2^N - 1 steps over the largest extent (as Draco's -qp), 1-30; 0, the "
                 "default, is lossless")
      ->type_name("N")
      ->check(integer_in(1, 30))
      ->group(coding);
  app.add_option("--target-error", options.target_error_relative,
                 "end the file at the first level whose error (the largest distance of the input from it, as the "
                 "file states it) is within E times the bounding-box diagonal")
      ->type_name("E")
      ->check(number_in(0, 1, true))
      ->group(coding);
  app.add_option("--max-bytes", options.max_bytes,
                 "end the file at the most levels that fit in B bytes (the finest dropped first)")
      ->type_name("B")
      ->check(integer_in(1, 1ll << 40))
      ->group(coding);
  app.add_option("--level-steps", options.level_step_fraction,
                 "quantized: a grid step per level, F times that level's RMS distance from the input (at most "
                 "twice the next finer level's, never finer than --quantization-bits): smaller first prefixes "
                 "for a progressive reader, larger files from about 60 dB PSNR on "
                 "(docs/design/quantization_steps.md)")
      ->type_name("F")
      ->check(number_in(0, 16))
      ->group(coding);
  add_choice(app, "--coefficient-frame", eo.local_frame, {{"local", true}, {"xyz", false}},
             "quantized: local (residuals along the parent edge, across it and along the normal; up to 13% "
             "smaller on the corpus) or xyz")
      ->type_name("F")
      ->group(coding);
  // Into the optional: given or not decides what --normal-lift implies.
  app.add_option_function<int>(
         "--tangent-shift", [&](int t) { options.tangent_shift = t; },
         "local frames: residuals along and across the parent edge on a step 2^T times coarser. Vertices "
         "slide along the surface by up to ~2^T steps; on the corpus T = 1 makes files 10-24% smaller "
         "for -2% to +11% surface RMS error (docs/design/tangent_shift.md)")
      ->type_name("T")
      ->check(integer_in(0, ScmHeader::kMaxTangentShift))
      ->group(coding);
  app.add_flag("--normal-lift", options.normal_lift,
               "quantized, local frames, uniform (--levels): move each new vertex (from level 2 on) to where the "
               "normal line of its prediction meets the input, near the remesh's vertex, as normal meshes do: it "
               "then costs one residual instead of three (boundary vertices slide along the boundary instead). "
               "Implies --tangent-shift 2 unless given. On the corpus the files are 26-58% of the default's, for "
               "0.94-1.89x its RMS distance to the input (docs/design/normal_lifting.md)")
      ->group(coding);
  app.add_option_function<int>(
         "--texcoord-bits",
         [&eo, also](int n) {
           eo.texcoord_bits = n;
           if (also) also->texcoord_bits = n;
         },
         "quantized: texture coordinates on 2^N - 1 steps over their largest extent")
      ->type_name("N")
      ->check(integer_in(1, 30))
      ->group(coding);
  app.add_option_function<int>(
         "--normal-bits",
         [&eo, also](int n) {
           eo.normal_bits = n;
           if (also) also->normal_bits = n;
         },
         "quantized: normal components on 2^N - 1 steps over [-1, 1]")
      ->type_name("N")
      ->check(integer_in(1, 30))
      ->group(coding);
  app.add_flag_callback(
         "--no-attributes", [&] { options.attributes = false; },
         "drop the input's texture coordinates, normals, colours and material (by default they are carried "
         "onto the remesh and written to every output that holds them)")
      ->group(coding);
  app.add_option_function<int>(
         "--color-bits",
         [&eo, also](int n) {
           eo.color_bits = n;
           if (also) also->color_bits = n;
         },
         "quantized: colour components on 2^N - 1 steps over [0, 1]")
      ->type_name("N")
      ->check(integer_in(1, 30))
      ->group(coding);

  app.add_flag("--fix-orientation", options.fix_orientation,
               "turn the faces stored against their neighbours' orientation (and say how many) instead of refusing "
               "the input; a surface that cannot be oriented is still refused")
      ->group(kGroups[2]);
  const char* texture = kGroups[3];
  add_choice(app, "--texture", options.texture,
             {{"auto", TextureTransfer::Auto},
              {"bake", TextureTransfer::Bake},
              {"interpolate", TextureTransfer::Interpolate},
              {"none", TextureTransfer::None}},
             "bake (new texture coordinates from the remesh's own MIPS domain and new textures sampled from the "
             "input's: works across UV seams), interpolate (the input's coordinates and images; refused across a "
             "seam), none, or auto (bake where the input has a textured material, else interpolate where its "
             "coordinates have no seam)")
      ->type_name("HOW")
      ->group(texture);
  app.add_option("--texture-size", options.bake.size, "bake: width and height of every baked texture, in texels")
      ->type_name("N")
      ->check(integer_in(16, 8192))
      ->group(texture);
  app.add_option("--texture-gutter", options.bake.gutter,
                 "bake: texels around the chart filled from its border, so that filtering and mip-maps do not "
                 "bleed the background in")
      ->type_name("N")
      ->check(integer_in(0, 64))
      ->group(texture);
  add_choice(app, "--base-coding", eo.base_coding,
             {{"smallest", ScmBaseCoding::Smallest}, {"plain", ScmBaseCoding::Plain}, {"draco", ScmBaseCoding::Draco}},
             "quantized: smallest (Draco's coding of the base mesh where it is smaller), plain or draco")
      ->type_name("C")
      ->group(coding);
  add_choice(app, "--predictor", eo.predictor,
             {{"butterfly", ScmPredictor::Butterfly}, {"midpoint", ScmPredictor::Midpoint}},
             "butterfly (new vertices predicted by the butterfly stencil where it is complete) or midpoint (by "
             "their parent edge's midpoint)")
      ->type_name("P")
      ->group(coding);

  const char* base = kGroups[4];
  add_choice(app, "--param", ro.param.method, named({ParamMethod::Mips, ParamMethod::Harmonic, ParamMethod::Uniform}),
             "the parametrization")
      ->type_name("METHOD")
      ->group(base);
  // Given explicitly, the size holds with a budget too (which otherwise sizes
  // the base from the budget: RemeshOptions::budget_base_divisor).
  app.add_option_function<int>(
         "--base-triangles",
         [&ro](int n) {
           ro.base.target_triangles = n;
           ro.budget_base_divisor = 0.0;
         },
         budget ? "target base mesh size (a boundary that needs many vertices may add more); with --triangles "
                  "the default follows the budget"
                : "target base mesh size (a boundary that needs many vertices may add more)")
      ->default_str(std::to_string(ro.base.target_triangles))
      ->type_name("N")
      ->check(integer_in(1, 1000))
      ->group(base);
  app.add_option("--corner-angle", ro.base.corner_angle_deg, "boundary corner threshold in degrees")
      ->type_name("DEG")
      ->check(number_in(0, 180))
      ->group(base);
  app.add_option("--corner-scale", ro.base.corner_scale, "corner angles are measured F * boundary length apart")
      ->type_name("F")
      ->check(number_in(0, 0.25))
      ->group(base);
  app.add_option("--max-corners", ro.base.max_corners, "keep at most N corners")
      ->type_name("N")
      ->check(integer_in(0, 1000))
      ->group(base);
  app.add_option("--max-chord-deviation", ro.base.max_chord_deviation,
                 "split a base boundary chord whose boundary arc strays more than F times its length from it")
      ->type_name("F")
      ->check(number_in(1e-3, 1e3))
      ->group(base);
  app.add_option("--max-chord-outside-deviation", ro.base.max_chord_outside_deviation,
                 "the same where the chord leaves the domain, a concave stretch of boundary")
      ->type_name("F")
      ->check(number_in(1e-3, 1e3))
      ->group(base);
  // Surfaces that are not disks are remeshed through charts.
  app.add_option("--charts", ro.atlas.charts.target_charts,
                 "not a disk: charts the segmentation starts from (the checks and merges then change the count)")
      ->type_name("N")
      ->check(integer_in(1, 1000))
      ->group(base);
  app.add_option("--chart-base-triangles", ro.atlas.base_triangles_per_chart,
                 "not a disk: base triangles planned per chart on average (charts with long boundaries get more)")
      ->type_name("T")
      ->check(number_in(1, 1000))
      ->group(base);
  app.add_option("--chart-max-mips", ro.atlas.charts.max_mips_energy,
                 "not a disk: split a chart whose mean MIPS energy exceeds E (2 = isometric)")
      ->type_name("E")
      ->check(number_in(2, 1e6))
      ->group(base);
  app.add_option("--chart-max-area-distortion", ro.atlas.charts.max_area_distortion,
                 "not a disk: split a chart whose map stretches area more than this on average")
      ->type_name("A")
      ->check(number_in(1, 1e12))
      ->group(base);
  app.add_option("--mips-tolerance", ro.param.mips.relative_tolerance,
                 "stop MIPS on the finest level when a sweep gains less than T relative")
      ->type_name("T")
      ->check(number_in(0, 1))
      ->group(base);
  app.add_option("--mips-max-sweeps", ro.param.mips.max_sweeps, "cap on MIPS sweeps on the finest level")
      ->type_name("N")
      ->check(integer_in(0, 10000000))
      ->group(base);
  app.add_option("--mips-time-limit", ro.param.mips.time_limit_seconds,
                 "stop MIPS after S seconds, all levels together (0: none); the result stays a valid embedding")
      ->type_name("S")
      ->check(number_in(0, 1e6))
      ->group(base);

  const char* smoothing = kGroups[5];
  app.add_option("--smoothing-iterations", ro.refine.smoothing.max_iterations,
                 "cap per level of the density-weighted umbrella")
      ->type_name("N")
      ->check(integer_in(0, 100000))
      ->group(smoothing);
  app.add_option("--smoothing-omega", ro.refine.smoothing.omega, "relaxation factor w of eq. (2), in (0, 1]")
      ->type_name("W")
      ->check(number_in(1e-3, 1))
      ->group(smoothing);
  app.add_flag_callback(
         "--no-smoothing", [&] { ro.refine.smooth = false; }, "skip the density-weighted smoothing (for comparison)")
      ->group(smoothing);

  return h;
}

bool is_remesh_only(const CLI::Option& o) {
  const std::string name = o.get_name();
  if (name == "--texcoord-bits" || name == "--normal-bits" || name == "--color-bits") return false;
  for (const char* group : kGroups)
    if (o.get_group() == group) return true;
  return false;
}

void check_remesh_options(const RemeshOptionHandles& h, const RemeshToScmOptions& options, bool scm_output) {
  if (h.max_error->count() > 0 && h.max_error_abs->count() > 0)
    throw UsageError("give the bound once: --max-error (relative) or --max-error-abs (absolute)");
  const bool budget = h.triangles && h.triangles->count() > 0;
  if (budget && (h.max_error->count() > 0 || h.max_error_abs->count() > 0))
    throw UsageError("give a bound (--max-error) or a budget (--triangles), not both");
  const bool adaptive = h.max_error->count() > 0 || h.max_error_abs->count() > 0 || budget;
  if (adaptive && h.levels->count() > 0)
    throw UsageError("--levels is for uniform refinement; with --max-error cap the depth with --max-level");
  if (!adaptive && h.max_level->count() > 0)
    throw UsageError("--max-level caps adaptive refinement: give --max-error or --triangles too (or use --levels)");
  if (!scm_output && options.encode.quantization_bits > 0) throw UsageError("--quantization-bits is for .scm output");
  if (!scm_output && options.level_step_fraction > 0.0) throw UsageError("--level-steps is for .scm output");
  if (!scm_output && (options.target_error_relative > 0.0 || options.max_bytes > 0))
    throw UsageError(
        "--target-error and --max-bytes end a .scm file early: for mesh output choose a level "
        "(--max-error, --triangles)");
  if (!scm_output && options.normal_lift) throw UsageError("--normal-lift is for .scm output");
  // The rules between the file's options are the library's.
  try {
    check_remesh_to_scm_options(options);
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
}

}  // namespace scm::cli
