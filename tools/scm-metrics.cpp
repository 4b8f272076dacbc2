// scm-metrics: how far a remesh is from its input, and how good its
// triangles are. A thin front end over scm/metrics/{distance,quality}.h.
//
//   scm-metrics REFERENCE OTHER [--samples N] [--seed S] [--no-vertices] [--json FILE]
//   scm-metrics --quality-only MESH [--json FILE]
//
// Exit codes (cli_common.h): 0 ok, 2 usage, 3 input unreadable, 4 input not
// a triangle mesh the metrics can take, 5 unexpected failure, 6 the JSON file
// could not be written.
#include "cli_common.h"

#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/metrics/quality.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

// Beyond this a run needs gigabytes for the sample points alone; a typo more
// likely than a wish.
constexpr std::uint64_t kMaxSamples = 100000000;

const char* const kDescription =
    "Distances between two triangle meshes (OBJ, PLY, OFF, STL) measured on\n"
    "area-uniform random samples plus the vertices of each, in both directions:\n"
    "symmetric Hausdorff, mean and RMS distance, absolute and relative to the\n"
    "bounding-box diagonal of REFERENCE; then the triangle quality of OTHER.\n"
    "\n"
    "  scm-metrics REFERENCE OTHER [--samples N] [--seed S] [--no-vertices] [--json FILE]\n"
    "  scm-metrics --quality-only MESH [--json FILE]";

const char* const kFooter =
    "exit codes: 0 ok, 2 usage, 3 input unreadable, 4 input not a usable triangle\n"
    "mesh, 5 unexpected failure, 6 JSON not writable";

struct Settings {
  std::string reference;
  std::string other;
  std::string quality_only;       // non-empty: quality of this mesh only
  std::string json;               // non-empty: write JSON here
  scm::DistanceOptions distance;  // the metrics' defaults
};

int parse(int argc, char** argv, Settings& s) {
  std::vector<std::string> positional;
  CLI::App app{kDescription, "scm-metrics"};
  scm::cli::configure(app);
  app.footer(kFooter);
  app.add_option("MESHES", positional, "REFERENCE and OTHER, the two meshes to compare")
      ->type_name("")
      ->default_str("");
  CLI::Option* distance_flags[] = {
      app.add_option("--samples", s.distance.samples, "random samples per surface")
          ->type_name("N")
          ->check(scm::cli::count_up_to(kMaxSamples)),
      app.add_option("--seed", s.distance.seed, "seed of the sampler; same seed, same figures")
          ->type_name("S")
          ->check(scm::cli::count_up_to()),
      app.add_flag_callback(
          "--no-vertices", [&] { s.distance.include_vertices = false; }, "measure at the random samples only")};
  app.add_option("--json", s.json, "also write every figure to FILE as JSON")->type_name("FILE");
  CLI::Option* quality =
      app.add_option("--quality-only", s.quality_only, "only the triangle quality of mesh M")->type_name("M");
  return scm::cli::parse(app, argc, argv, [&] {
    if (quality->count() > 1) throw scm::cli::UsageError("--quality-only given twice");
    if (app.count("--json") > 0 && s.json.empty()) throw scm::cli::UsageError("--json needs a file name");
    if (quality->count() > 0) {
      if (s.quality_only.empty()) throw scm::cli::UsageError("--quality-only needs a file name");
      if (!positional.empty()) throw scm::cli::UsageError("--quality-only takes one mesh; no REFERENCE/OTHER with it");
      for (const CLI::Option* o : distance_flags)
        if (o->count() > 0)
          throw scm::cli::UsageError("--samples, --seed and --no-vertices have no effect with --quality-only");
      scm::cli::check_distinct_paths({{"--quality-only", s.quality_only}}, {{"--json", s.json}});
      return;
    }
    if (positional.size() != 2)
      throw scm::cli::UsageError("expected REFERENCE and OTHER, got " + std::to_string(positional.size()) + " file(s)");
    s.reference = positional[0];
    s.other = positional[1];
    scm::cli::check_distinct_paths({{"REFERENCE", s.reference}, {"OTHER", s.other}}, {{"--json", s.json}});
  });
}

// A loaded mesh and what the report says about it.
struct Input {
  std::string path;
  scm::TriangleMesh mesh;
};

// Reads a mesh and checks what the metrics need: triangles only, indices in
// range, finite coordinates, at least one triangle. No welding, no topology
// requirement: the metrics work on any soup.
Input load(const std::string& path) {
  const scm::RawMesh raw = scm::read_raw_mesh(path);
  Input in{path, {}};
  in.mesh.points = raw.points;
  in.mesh.triangles.reserve(raw.faces.size());
  for (std::size_t f = 0; f < raw.faces.size(); ++f) {
    const std::vector<int>& face = raw.faces[f];
    if (face.size() != 3)
      throw scm::Error(scm::ErrorCode::InvalidTopology, path + ": face " + std::to_string(f) + " has " +
                                                            std::to_string(face.size()) +
                                                            " corners; scm-metrics measures triangle meshes only");
    for (int v : face)
      if (v < 0 || static_cast<std::size_t>(v) >= raw.points.size())
        throw scm::Error(scm::ErrorCode::InvalidTopology, path + ": face " + std::to_string(f) + " names vertex " +
                                                              std::to_string(v) + ", but the file has " +
                                                              std::to_string(raw.points.size()) + " vertices");
    in.mesh.triangles.push_back({face[0], face[1], face[2]});
  }
  for (std::size_t v = 0; v < raw.points.size(); ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(raw.points[v][k]))
        throw scm::Error(scm::ErrorCode::InvalidGeometry,
                         path + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
  if (in.mesh.triangles.empty()) throw scm::Error(scm::ErrorCode::InvalidTopology, path + ": no triangles");
  return in;
}

// ---------------------------------------------------------------------------
// Text report

std::string fmt(const char* format, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

// Relative to the diagonal, or "n/a" for a mesh of a single point.
std::string relative(double x, double diagonal) {
  return diagonal > 0.0 ? fmt("%.6e", x / diagonal) : std::string("n/a");
}

std::string histogram(const std::map<int, std::size_t>& h) {
  if (h.empty()) return "(none)";
  std::string out;
  for (const auto& [valence, count] : h) {
    if (!out.empty()) out += "  ";
    out += std::to_string(valence) + ":" + std::to_string(count);
  }
  return out;
}

void print_mesh_line(const char* label, const Input& in) {
  std::cout << label << in.path << ": " << in.mesh.points.size() << " vertices, " << in.mesh.triangles.size()
            << " triangles, bbox diagonal " << fmt("%.6g", scm::bbox_diagonal(in.mesh)) << "\n";
}

void print_quality(const std::string& title, const scm::TriangleQuality& q) {
  std::cout << title << " (" << q.n_triangles << " triangles)\n"
            << "  min angle        " << fmt("%.3f", q.min_angle_deg) << " deg   5th percentile "
            << fmt("%.3f", q.min_angle_p05_deg) << "   mean " << fmt("%.3f", q.min_angle_mean_deg) << "\n"
            << "  max angle        " << fmt("%.3f", q.max_angle_deg) << " deg\n"
            << "  aspect ratio     mean " << fmt("%.4f", q.aspect_ratio_mean) << "   max "
            << fmt("%.4g", q.aspect_ratio_max) << "   (1 = equilateral)\n"
            << "  area             mean " << fmt("%.6g", q.area_mean) << "   std " << fmt("%.6g", q.area_std)
            << "   cv " << fmt("%.4f", q.area_cv) << "\n"
            << "  valence interior " << histogram(q.interior_valence) << "\n"
            << "  valence boundary " << histogram(q.boundary_valence) << "\n";
}

void print_one_sided(const char* label, const scm::OneSidedDistance& d, double diagonal) {
  std::cout << label << "max " << fmt("%.6e", d.max) << " (" << relative(d.max, diagonal) << ")   mean "
            << fmt("%.6e", d.mean) << " (" << relative(d.mean, diagonal) << ")   rms " << fmt("%.6e", d.rms) << " ("
            << relative(d.rms, diagonal) << ")   " << d.n_samples << " points\n";
}

void print_distance(const scm::SurfaceDistance& d, const Settings& s) {
  std::cout << "samples: " << s.distance.samples << " per surface" << (s.distance.include_vertices ? " + vertices" : "")
            << ", seed " << s.distance.seed << "\n\n"
            << "distance           absolute        relative to reference diagonal\n"
            << "  hausdorff        " << fmt("%.6e", d.hausdorff) << "    " << relative(d.hausdorff, d.diagonal) << "\n"
            << "  mean             " << fmt("%.6e", d.mean) << "    " << relative(d.mean, d.diagonal) << "\n"
            << "  rms              " << fmt("%.6e", d.rms) << "    " << relative(d.rms, d.diagonal) << "\n";
  print_one_sided("  reference->other ", d.a_to_b, d.diagonal);
  print_one_sided("  other->reference ", d.b_to_a, d.diagonal);
  std::cout << "\n";
}

// ---------------------------------------------------------------------------
// JSON report (nlohmann::json writes NaN/Inf as null)

nlohmann::json relative_json(double x, double diagonal) {
  return diagonal > 0.0 ? nlohmann::json(x / diagonal) : nlohmann::json(nullptr);
}

nlohmann::json mesh_json(const Input& in) {
  return {{"path", in.path},
          {"vertices", in.mesh.points.size()},
          {"triangles", in.mesh.triangles.size()},
          {"bbox_diagonal", scm::bbox_diagonal(in.mesh)}};
}

nlohmann::json histogram_json(const std::map<int, std::size_t>& h) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [valence, count] : h) j[std::to_string(valence)] = count;
  return j;
}

// The keys scm-remesh --stats uses for the same figures.
nlohmann::json quality_json(const scm::TriangleQuality& q) {
  return {{"triangles", q.n_triangles},
          {"min_angle_deg", q.min_angle_deg},
          {"min_angle_p05_deg", q.min_angle_p05_deg},
          {"min_angle_mean_deg", q.min_angle_mean_deg},
          {"max_angle_deg", q.max_angle_deg},
          {"aspect_ratio_mean", q.aspect_ratio_mean},
          {"aspect_ratio_max", q.aspect_ratio_max},
          {"area_mean", q.area_mean},
          {"area_std", q.area_std},
          {"area_cv", q.area_cv},
          {"interior_valence", histogram_json(q.interior_valence)},
          {"boundary_valence", histogram_json(q.boundary_valence)}};
}

nlohmann::json one_sided_json(const scm::OneSidedDistance& d, double diagonal) {
  return {{"max", d.max},
          {"mean", d.mean},
          {"rms", d.rms},
          {"max_relative", relative_json(d.max, diagonal)},
          {"mean_relative", relative_json(d.mean, diagonal)},
          {"rms_relative", relative_json(d.rms, diagonal)},
          {"points", d.n_samples}};
}

nlohmann::json distance_json(const scm::SurfaceDistance& d, const Settings& s) {
  return {{"samples", s.distance.samples},
          {"seed", s.distance.seed},
          {"include_vertices", s.distance.include_vertices},
          {"diagonal", d.diagonal},
          {"hausdorff", d.hausdorff},
          {"mean", d.mean},
          {"rms", d.rms},
          {"hausdorff_relative", relative_json(d.hausdorff, d.diagonal)},
          {"mean_relative", relative_json(d.mean, d.diagonal)},
          {"rms_relative", relative_json(d.rms, d.diagonal)},
          {"reference_to_other", one_sided_json(d.a_to_b, d.diagonal)},
          {"other_to_reference", one_sided_json(d.b_to_a, d.diagonal)}};
}

void write_json(const std::string& path, const nlohmann::json& j) {
  scm::write_file_atomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    out << j.dump(2) << "\n";
    out.close();
    if (!out) throw scm::Error(scm::ErrorCode::Io, "cannot write " + path);
  });
}

// ---------------------------------------------------------------------------

int run(const Settings& s) {
  nlohmann::json json;
  // Stage 1: input. Error(Io) is an unreadable file (3), anything else a
  // file that was read but is not a triangle mesh to measure (4).
  std::optional<Input> reference, other;
  try {
    if (!s.quality_only.empty()) {
      other = load(s.quality_only);
    } else {
      reference = load(s.reference);
      other = load(s.other);
    }
  } catch (const scm::Error& e) {
    std::cerr << "scm-metrics: " << e.what() << "\n";
    return scm::cli::exit_code_for_input(e);
  }

  // Stage 2: the figures. load() checked what they need, so an scm::Error
  // here would still be about the input data.
  try {
    if (reference) {
      print_mesh_line("reference  ", *reference);
      print_mesh_line("other      ", *other);
      const scm::SurfaceDistance d = scm::surface_distance(reference->mesh, other->mesh, s.distance);
      print_distance(d, s);
      const scm::TriangleQuality q = scm::triangle_quality(other->mesh);
      print_quality("triangle quality of other", q);
      json = {{"reference", mesh_json(*reference)},
              {"other", mesh_json(*other)},
              {"distance", distance_json(d, s)},
              {"quality", quality_json(q)}};
    } else {
      print_mesh_line("mesh  ", *other);
      const scm::TriangleQuality q = scm::triangle_quality(other->mesh);
      print_quality("triangle quality", q);
      json = {{"mesh", mesh_json(*other)}, {"quality", quality_json(q)}};
    }
  } catch (const scm::Error& e) {
    std::cerr << "scm-metrics: " << e.what() << "\n";
    return scm::cli::kInputInvalid;
  }

  // Stage 3: output.
  if (!s.json.empty()) {
    try {
      write_json(s.json, json);
    } catch (const std::exception& e) {
      std::cerr << "scm-metrics: --json: " << e.what() << "\n";
      return scm::cli::kOutputWrite;
    }
  }
  return scm::cli::kOk;
}

}  // namespace

int main(int argc, char** argv) { return scm::cli::tool_main<Settings>("scm-metrics", argc, argv, parse, run); }
