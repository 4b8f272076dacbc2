// Normal lifting (format/normal_lift.h) against the paper's remesh, each
// against draco_encoder on itself, per disk of the shared corpus:
//
//   normal_lift_report [--levels N] [--bits 11,14] [--tangent-shift 2] [--max-slide S] [--max-offset K]
//                      [--max-turn DEG] [--first-level L] [MESH ...]
//
// For each mesh and bit count: the default .scm of the remesh (butterfly,
// local frames) and draco_encoder -qp N on its finest level; then the same
// remesh written with normal lifting and draco_encoder -qp N on the finest
// level that file decodes to (the mesh it ships). Sizes are the finest
// prefix (every level a reader needs for the finest mesh) over Draco's
// file; distances are to the input surface, so that both remeshes are
// judged by the same reference; quality is the 5th percentile of the
// triangles' smallest angle. The last columns put the lifted level beside
// the default's next coarser one, and time decoding both files. The options
// set NormalLiftOptions and the lifted file's tangent shift (defaults: what
// scm-remesh --normal-lift uses). Without meshes, every shared corpus disk.
#include "bench_common.h"
#include "scm/core/error.h"
#include "scm/format/normal_lift.h"
#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/metrics/quality.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Args {
  int levels = 5;
  std::vector<int> bits{11, 14};
  double max_slide = scm::NormalLiftOptions{}.max_slide;
  double max_turn = scm::NormalLiftOptions{}.max_normal_turn_degrees;
  int tangent_shift = 2;
  double max_offset = scm::NormalLiftOptions{}.max_offset;
  int first_level = scm::NormalLiftOptions{}.first_level;
  std::vector<std::string> meshes;
};

std::vector<int> parse_ints(const std::string& list) {
  std::vector<int> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    out.push_back(std::atoi(list.substr(start, comma - start).c_str()));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

struct Coded {
  std::size_t prefix = 0;  ///< bytes up to the end of the finest level's chunk
  scm::TriangleMesh finest;
  double step = 0.0;
  std::vector<std::uint8_t> bytes;
  std::size_t coarser_prefix = 0;  ///< bytes up to the end of the level below the finest
  scm::TriangleMesh coarser;       ///< that level's mesh
};

/// Median seconds of decoding the whole file (feed, then every level's view).
double decode_seconds(const std::vector<std::uint8_t>& bytes, int repeat) {
  std::vector<double> s;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    scm::ScmDecoder d;
    d.feed(bytes);
    std::size_t triangles = 0;
    for (int l = 0; l <= d.hierarchy().finest_level(); ++l) triangles += d.hierarchy().level_view(l)->n_triangles;
    s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (triangles == 0) return -1.0;
  }
  std::sort(s.begin(), s.end());
  return s[s.size() / 2];
}

Coded encode_and_decode(const scm::ScmHierarchy& h, const scm::ScmEncodeOptions& o) {
  const std::vector<std::uint8_t> bytes = scm::encode_scm(h, o);
  scm::ScmDecoder d;
  if (d.feed(bytes) != scm::ScmDecoder::Status::Complete) throw scm::Error(scm::ErrorCode::Io, d.error());
  Coded c;
  const int finest = d.hierarchy().finest_level();
  for (const scm::ScmChunkInfo& chunk : d.chunks()) {
    if (chunk.level >= 0) c.prefix = chunk.offset + chunk.file_bytes;
    if (chunk.level == finest - 1) c.coarser_prefix = chunk.offset + chunk.file_bytes;
  }
  c.coarser = d.hierarchy().level_mesh(std::max(finest - 1, 0));
  c.finest = d.hierarchy().level_mesh(d.hierarchy().finest_level());
  c.step = d.level_step().back();
  c.bytes = bytes;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--levels" && i + 1 < argc) args.levels = std::atoi(argv[++i]);
    else if (a == "--bits" && i + 1 < argc) args.bits = parse_ints(argv[++i]);
    else if (a == "--max-slide" && i + 1 < argc) args.max_slide = std::atof(argv[++i]);
    else if (a == "--max-turn" && i + 1 < argc) args.max_turn = std::atof(argv[++i]);
    else if (a == "--tangent-shift" && i + 1 < argc) args.tangent_shift = std::atoi(argv[++i]);
    else if (a == "--first-level" && i + 1 < argc) args.first_level = std::atoi(argv[++i]);
    else if (a == "--max-offset" && i + 1 < argc) args.max_offset = std::atof(argv[++i]);
    else if (a == "--help" || a == "-h") {
      std::printf(
          "usage: normal_lift_report [--levels N] [--bits 11,14] [--tangent-shift T] [--max-slide S] "
          "[--max-offset K] [--max-turn DEG] [--first-level L] [MESH ...]\n");
      return 0;
    } else args.meshes.push_back(a);
  }
  if (args.meshes.empty()) args.meshes = scm::bench::shared_disks();
  const fs::path dir = fs::temp_directory_path() / ("normal_lift_report." + std::to_string(::getpid()));
  fs::create_directories(dir);

  std::printf("## Normal lifting against the paper's remesh (uniform level %d, max slide %.2f)\n\n", args.levels,
              args.max_slide);
  std::printf(
      "| mesh | N | moved % | prefix / draco (remesh) | prefix / draco (normal) | normal prefix / remesh "
      "prefix | RMS to input, steps (remesh, normal, draco of normal) | max to input, steps (same) | "
      "min angle p05 (remesh, normal) | decode time normal / remesh | remesh one level coarser: prefix / normal "
      "prefix, RMS |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : args.meshes) {
    if (!fs::exists(path)) {
      std::printf("SKIPPED: %s not found (the shared corpus is absent)\n", path.c_str());
      continue;
    }
    const scm::TriangleMesh input = scm::require_disk(scm::read_raw_mesh(path));
    scm::RemeshOptions ro;
    ro.refine.levels = args.levels;
    const scm::RemeshResult result = scm::remesh(input, ro);
    const scm::ScmHierarchy& h = result.remesh.hierarchy;
    const scm::TriangleMesh finest = h.level_mesh(h.finest_level());
    scm::DistanceOptions dopt;
    dopt.samples = 20000;
    const scm::DistanceReference reference(input, dopt);
    scm::NormalLiftOptions lo;
    lo.max_slide = args.max_slide;
    lo.max_normal_turn_degrees = args.max_turn;
    lo.first_level = args.first_level;
    lo.max_offset = args.max_offset;
    scm::NormalLift lift(input, lo);
    for (const int bits : args.bits) {
      scm::ScmEncodeOptions o;
      o.quantization_bits = bits;
      o.local_frame = true;
      const Coded plain = encode_and_decode(h, o);
      o.place_new_vertices = lift.placement();
      o.tangent_shift = args.tangent_shift;
      const Coded normal = encode_and_decode(h, o);
      std::size_t moved = 0, all = 0;
      for (const scm::NormalLiftLevel& l : lift.levels()) moved += l.on_normal_line, all += l.new_vertices;
      const double d_plain = static_cast<double>(scm::bench::draco_round_trip(finest, bits, dir, false).bytes);
      // Draco on the lifted mesh, and what its quantization adds, against the input.
      const scm::bench::DracoRoundTrip draco_normal = scm::bench::draco_round_trip(normal.finest, bits, dir, true);
      const double d_normal = static_cast<double>(draco_normal.bytes);
      const scm::SurfaceDistance e_plain = reference.compare(plain.finest);
      const scm::SurfaceDistance e_normal = reference.compare(normal.finest);
      double e_draco_rms = -1.0, e_draco_max = -1.0;
      if (draco_normal.decoded) {
        const scm::SurfaceDistance e = reference.compare(*draco_normal.decoded);
        e_draco_rms = e.rms / normal.step;
        e_draco_max = e.hausdorff / normal.step;
      }
      const double s = normal.step;
      // Interleaved, so that a busy machine slows both alike.
      std::vector<double> ratios;
      for (int k = 0; k < 5; ++k) ratios.push_back(decode_seconds(normal.bytes, 5) / decode_seconds(plain.bytes, 5));
      std::sort(ratios.begin(), ratios.end());
      const scm::SurfaceDistance e_coarser = reference.compare(plain.coarser);
      std::printf(
          "| %s | %d | %.1f | %.3f | %.3f | %.3f | %.3f, %.3f, %.3f | %.2f, %.2f, %.2f | %.1f, %.1f | %.2f | %.3f, "
          "%.3f |\n",
          fs::path(path).filename().c_str(), bits, 100.0 * static_cast<double>(moved) / static_cast<double>(all),
          static_cast<double>(plain.prefix) / d_plain, static_cast<double>(normal.prefix) / d_normal,
          static_cast<double>(normal.prefix) / static_cast<double>(plain.prefix), e_plain.rms / s, e_normal.rms / s,
          e_draco_rms, e_plain.hausdorff / s, e_normal.hausdorff / s, e_draco_max,
          scm::triangle_quality(plain.finest).min_angle_p05_deg, scm::triangle_quality(normal.finest).min_angle_p05_deg,
          ratios[2], static_cast<double>(plain.coarser_prefix) / static_cast<double>(normal.prefix), e_coarser.rms / s);
      std::fflush(stdout);
    }
  }
  fs::remove_all(dir);
  return 0;
}
