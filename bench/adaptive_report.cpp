// The figures of adaptive refinement, per disk of the shared
// corpus and per error bound E (relative to the bounding-box diagonal):
//
//   1. the adaptive remesh: its triangle count against the input's, its
//      finest level, the one-sided Hausdorff distance input -> remesh on the
//      refinement's own samples and on samples it never saw, whether the
//      bound was met, and the coarsest uniform remesh of the same base mesh
//      that is as close to the input (what adaptivity saves);
//   2. the paper's reference point, E = 0.001 on four head-like scans, for
//      each place the bound can be checked (ErrorCheck), beside the paper's
//      head scan; checking at the input vertices only (eq. 3) is what the
//      paper does, and its measured distance shows that it can exceed E;
//   3. monotonicity: the triangle count at each bound, which must not rise
//      as the bound grows.
//
//   build/bench/adaptive_report [--bounds 0.01,0.005,0.001] [--no-uniform] [MESH ...]
//
// Without meshes, every disk of the shared corpus. --no-uniform skips the
// uniform comparison, which costs one uniform remesh per level tried. The
// tables go to stdout as Markdown, one progress line per remesh to stderr.
// Figures are deterministic (fixed seeds) except the seconds.
#include "bench_common.h"
#include "refine/uniform_equivalent.h"
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/refine/refine.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

/// The reference point of table 2: the bound, and the meshes the paper's
/// head scan is best compared with: the disks of the registry tagged head.
constexpr double kPaperBound = 0.001;
/// The uniform comparison stops here (level 10 of a 4-triangle base is 4M
/// triangles; uniform_equivalent's own triangle cap may stop it earlier).
constexpr int kUniformMaxLevel = 10;

struct Args {
  std::vector<double> bounds{0.01, 0.005, 0.001};
  bool uniform = true;
  bool meshes_given = false;
  std::vector<std::string> meshes;
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "adaptive_report: %s\nusage: adaptive_report [--bounds E1,E2,...] [--no-uniform] [MESH ...]\n",
               why);
  std::exit(2);
}

/// "0.01,0.005,0.001" -> {0.01, 0.005, 0.001}; each must be a finite
/// number > 0 (a bound of 0 refines to max_level everywhere: no figure).
std::vector<double> parse_bounds(const std::string& list) {
  std::vector<double> bounds;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double e = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(e) || e <= 0.0) usage(("bad bound '" + item + "'").c_str());
    bounds.push_back(e);
  }
  if (bounds.empty()) usage("--bounds needs at least one value");
  return bounds;
}

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--bounds") {
      if (i + 1 >= argc) usage("--bounds needs a value");
      a.bounds = parse_bounds(argv[++i]);
    } else if (s == "--no-uniform") {
      a.uniform = false;
    } else if (s == "--help" || s == "-h") {
      usage("remeshes adaptively to each bound and prints Markdown tables");
    } else if (!s.empty() && s[0] == '-') {
      usage(("unknown option " + s).c_str());
    } else {
      a.meshes.push_back(s);
    }
  }
  a.meshes_given = !a.meshes.empty();
  if (!a.meshes_given) a.meshes = scm::bench::shared_disks();
  return a;
}

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

bool is_paper_mesh(const std::string& path) {
  const std::string name = file_name(path);
  const std::vector<scm::corpus::Entry> heads = scm::corpus::with_tags(scm::corpus::kDisk | scm::corpus::kHead);
  return std::any_of(heads.begin(), heads.end(),
                     [&](const scm::corpus::Entry& e) { return name == file_name(e.file); });
}

/// What tables 2 and 3 need of one adaptive remesh, kept so that no remesh
/// is run twice (the figures are deterministic, a rerun would repeat them).
struct Outcome {
  bool ok = false;
  std::string error;
  std::size_t f_in = 0, f_base = 0, f_out = 0;
  int finest_level = 0;
  double measured_rel = 0.0;  ///< one-sided Hausdorff input -> remesh, the refinement's own samples
  std::size_t over_bound = 0;
  double seconds = 0.0, refine_seconds = 0.0;
};

/// One remesh to relative bound E with the given check, measured with the
/// metrics module's defaults: 100000 samples, seed 1, the very samples
/// the refinement checked (RefineOptions::error_samples / error_seed), so
/// that the figure is within the bound by construction when the check
/// covers samples. Fills `result` for the caller's further measurements.
Outcome remesh_adaptive(const scm::TriangleMesh& input, double e, scm::ErrorCheck check, scm::RemeshOptions& o,
                        scm::RemeshResult& result) {
  Outcome out;
  out.f_in = input.triangles.size();
  const double diag = scm::bbox_diagonal(input);
  o.refine.adaptive = true;
  o.refine.max_error = e * diag;
  o.refine.error_check = check;
  try {
    result = scm::remesh(input, o);
  } catch (const scm::Error& err) {
    out.error = err.what();
    return out;
  }
  const scm::ScmHierarchy& h = result.remesh.hierarchy;
  out.ok = true;
  out.f_base = result.base.triangles.size();
  out.f_out = result.remesh.levels.back().n_triangles;
  out.finest_level = h.finest_level();
  out.measured_rel = scm::one_sided_distance(input, h.level_mesh(out.finest_level), scm::DistanceOptions{}).max / diag;
  out.over_bound = result.remesh.over_bound_at_max_level;
  out.seconds = result.timings.total;
  out.refine_seconds = result.timings.refine;
  return out;
}

/// The red triangles per level, "4/12/40", for the progress line: where the
/// refinement spent its triangles.
std::string red_per_level(const scm::RefinedRemesh& r) {
  std::string s;
  for (const scm::RefineLevelStats& l : r.levels) s += (s.empty() ? "" : "/") + std::to_string(l.n_red);
  return s;
}

void progress(const std::string& name, double e, scm::ErrorCheck check, const Outcome& o, const scm::RemeshResult& r) {
  if (!o.ok)
    std::fprintf(stderr, "adaptive_report: %s E=%g %s: failed: %s\n", name.c_str(), e, scm::to_string(check),
                 o.error.c_str());
  else
    std::fprintf(stderr, "adaptive_report: %s E=%g %s: %zu -> %zu triangles, levels 0-%d (red %s), %.2f s\n",
                 name.c_str(), e, scm::to_string(check), o.f_in, o.f_out, o.finest_level,
                 red_per_level(r.remesh).c_str(), o.seconds);
}

/// Samples the refinement never saw: twice as many, another seed. Where
/// the check is exact between samples (Crossings) this stays within E too.
double unseen_distance_rel(const scm::TriangleMesh& input, const scm::TriangleMesh& finest) {
  scm::DistanceOptions d;
  d.samples = 200000;
  d.seed = 20261212;
  return scm::one_sided_distance(input, finest, d).max / scm::bbox_diagonal(input);
}

/// The "uniform level | uniform F | adaptive/uniform" cells. The target is
/// the adaptive remesh's measured distance, not E: the uniform remesh has to
/// be as close as the adaptive one actually is.
std::string uniform_cells(const scm::RemeshResult& r, const scm::RemeshOptions& o, const Outcome& a,
                          const std::string& name, double diag) {
  const auto t0 = std::chrono::steady_clock::now();
  const scm::UniformEquivalent u = scm::uniform_equivalent(*r.domain, r.base, o.refine, a.measured_rel * diag,
                                                           scm::DistanceOptions{}, kUniformMaxLevel);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "adaptive_report: %s uniform comparison: level %d (tried 0-%d), %zu triangles, %.2f s\n",
               name.c_str(), u.level, u.last_level_tried, u.triangles, s);
  char buf[160];
  if (u.level >= 0)
    std::snprintf(buf, sizeof buf, " %d | %zu | %.3f |", u.level, u.triangles,
                  static_cast<double>(a.f_out) / static_cast<double>(u.triangles));
  else  // not reached: the uniform count is only a lower bound, the ratio an upper one
    std::snprintf(buf, sizeof buf, " > %d | > %zu | < %.3f |", u.last_level_tried, u.triangles,
                  static_cast<double>(a.f_out) / static_cast<double>(u.triangles));
  return buf;
}

using Key = std::tuple<std::string, double, scm::ErrorCheck>;

/// Table 1: one row per mesh and bound, with the default check.
void table_adaptive(const Args& args, std::map<Key, Outcome>& outcomes, std::vector<std::string>& read_ok) {
  std::printf("## Adaptive refinement per mesh and bound\n\n");
  std::printf("E and distances are relative to the bounding-box diagonal; error check %s (the default).%s\n\n",
              scm::to_string(scm::ErrorCheck::Crossings),
              args.uniform ? " The uniform remesh is the coarsest uniform level of the same base mesh whose "
                             "input->remesh distance is at most the adaptive remesh's measured one."
                           : "");
  std::printf(
      "| mesh | F in | E | error check | F out | F out / F in | finest level | measured input->remesh (rel) "
      "| unseen samples (rel) | bound met | uniform level | uniform F | adaptive/uniform | remesh s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  const scm::ErrorCheck check = scm::ErrorCheck::Crossings;
  for (const std::string& path : args.meshes) {
    if (!std::filesystem::exists(path)) {
      std::printf("SKIPPED: %s not found (the shared corpus is absent)\n", path.c_str());
      continue;
    }
    const std::string name = file_name(path);
    scm::TriangleMesh input;
    try {
      input = scm::require_disk(scm::read_raw_mesh(path));
    } catch (const scm::Error& err) {
      std::printf("SKIPPED: %s is not a disk the remesher takes: %s\n", path.c_str(), err.what());
      continue;
    }
    read_ok.push_back(path);
    const double diag = scm::bbox_diagonal(input);
    for (double e : args.bounds) {
      scm::RemeshOptions o;
      scm::RemeshResult r;
      const Outcome a = remesh_adaptive(input, e, check, o, r);
      progress(name, e, check, a, r);
      outcomes[{path, e, check}] = a;
      if (!a.ok) {
        std::printf("| %s | %zu | %g | %s | failed: %s | | | | | | | | | |\n", name.c_str(), a.f_in, e,
                    scm::to_string(check), a.error.c_str());
        std::fflush(stdout);
        continue;
      }
      const scm::ScmHierarchy& h = r.remesh.hierarchy;
      const double unseen = unseen_distance_rel(input, h.level_mesh(h.finest_level()));
      const std::string met = a.over_bound == 0 ? "yes" : "NO (" + std::to_string(a.over_bound) + " at max level)";
      std::printf("| %s | %zu | %g | %s | %zu | %.3f | %d | %.5g | %.5g | %s |", name.c_str(), a.f_in, e,
                  scm::to_string(check), a.f_out, static_cast<double>(a.f_out) / static_cast<double>(a.f_in),
                  a.finest_level, a.measured_rel, unseen, met.c_str());
      std::printf("%s", args.uniform ? uniform_cells(r, o, a, name, diag).c_str() : " - | - | - |");
      std::printf(" %.2f (refine %.2f) |\n", a.seconds, a.refine_seconds);
      std::fflush(stdout);
    }
  }
}

/// Table 2: F out / F in at E = 0.001 per check on the four head scans,
/// reusing table 1's Crossings remesh when that bound was in --bounds.
void table_paper_reference(const Args& args, const std::vector<std::string>& read_ok,
                           std::map<Key, Outcome>& outcomes) {
  std::vector<std::string> meshes;
  for (const std::string& p : read_ok)
    if (is_paper_mesh(p)) meshes.push_back(p);
  if (args.meshes_given && meshes.empty()) return;  // none of the four asked for
  const scm::ErrorCheck checks[] = {scm::ErrorCheck::Vertices, scm::ErrorCheck::Samples, scm::ErrorCheck::Crossings};
  std::printf("\n## The paper's reference point: E = %g\n\n", kPaperBound);
  std::printf(
      "F out / F in per error check (vertices = eq. 3 of the paper, samples, crossings), each with its "
      "measured one-sided Hausdorff distance input->remesh relative to the diagonal (100000 samples, "
      "seed 1); a distance above %g is a bound the check missed.\n\n",
      kPaperBound);
  std::printf(
      "| mesh | F in | base F | vertices F out / F in | vertices input->remesh | samples F out / F in | "
      "samples input->remesh | crossings F out / F in | crossings input->remesh |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  // The paper reports one head scan, checked at its vertices (eq. 3).
  std::printf("| head scan (paper) | 21680 | 4 | %.2f (30530) | - | - | - | - | - |\n", 30530.0 / 21680.0);
  std::fflush(stdout);
  for (const std::string& path : meshes) {
    const std::string name = file_name(path);
    const scm::TriangleMesh input = scm::require_disk(scm::read_raw_mesh(path));
    std::string cells;
    std::size_t f_base = 0;
    for (scm::ErrorCheck check : checks) {
      auto it = outcomes.find({path, kPaperBound, check});
      if (it == outcomes.end()) {
        scm::RemeshOptions o;
        scm::RemeshResult r;
        const Outcome a = remesh_adaptive(input, kPaperBound, check, o, r);
        progress(name, kPaperBound, check, a, r);
        it = outcomes.emplace(Key{path, kPaperBound, check}, a).first;
      }
      const Outcome& a = it->second;
      char buf[200];
      if (a.ok) {
        f_base = a.f_base;
        std::snprintf(buf, sizeof buf, " %.3f (%zu) | %.5g%s |",
                      static_cast<double>(a.f_out) / static_cast<double>(a.f_in), a.f_out, a.measured_rel,
                      a.measured_rel > kPaperBound ? " (over E)" : "");
      } else {
        std::snprintf(buf, sizeof buf, " failed: %s | |", a.error.c_str());
      }
      cells += buf;
    }
    std::printf("| %s | %zu | %zu |%s\n", name.c_str(), input.triangles.size(), f_base, cells.c_str());
    std::fflush(stdout);
  }
}

/// Table 3: a looser bound must never need more triangles (Crossings).
void table_monotonicity(const Args& args, const std::vector<std::string>& read_ok,
                        const std::map<Key, Outcome>& outcomes) {
  std::vector<double> bounds = args.bounds;
  std::sort(bounds.begin(), bounds.end());
  bounds.erase(std::unique(bounds.begin(), bounds.end()), bounds.end());
  std::printf("\n## Monotonicity: F out as the bound grows (error check %s)\n\n",
              scm::to_string(scm::ErrorCheck::Crossings));
  std::printf("| mesh |");
  for (double e : bounds) std::printf(" F out at E = %g |", e);
  std::printf(" never rises as E grows |\n|---|");
  for (std::size_t i = 0; i <= bounds.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (const std::string& path : read_ok) {
    std::printf("| %s |", file_name(path).c_str());
    bool monotone = true, complete = true;
    std::size_t previous = 0;
    for (std::size_t i = 0; i < bounds.size(); ++i) {
      const Outcome& a = outcomes.at({path, bounds[i], scm::ErrorCheck::Crossings});
      if (!a.ok) {
        std::printf(" failed |");
        complete = false;
        continue;
      }
      std::printf(" %zu |", a.f_out);
      if (i > 0 && complete && a.f_out > previous) monotone = false;
      previous = a.f_out;
    }
    std::printf(" %s |\n", !complete ? "n/a (a remesh failed)" : monotone ? "yes" : "NO");
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  std::map<Key, Outcome> outcomes;   // every adaptive remesh run, by mesh, bound and check
  std::vector<std::string> read_ok;  // the meshes that exist and are disks, in order
  table_adaptive(args, outcomes, read_ok);
  table_paper_reference(args, read_ok, outcomes);
  table_monotonicity(args, read_ok, outcomes);
  return 0;
}
