// scm-info: what a .scm file holds, level by level, and whether it is valid.
#include "cli_common.h"
#include "scm_decode_exit.h"

#include "scm/format/scm_file.h"
#include "scm/io/image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace scm;

// "'name', base colour texture (image 0, 1024 x 1024 PNG, 812345 bytes), ..."
std::string material_text(const ScmMaterial& sm) {
  const Material& m = sm.material;
  std::string s = m.name.empty() ? std::string("unnamed") : "'" + m.name + "'";
  char factors[160];
  std::snprintf(factors, sizeof factors, ", base colour factor (%g, %g, %g, %g), metallic %g, roughness %g",
                m.base_color_factor[0], m.base_color_factor[1], m.base_color_factor[2], m.base_color_factor[3],
                m.metallic_factor, m.roughness_factor);
  s += factors;
  const std::pair<const TextureRef*, const char*> slots[] = {{&m.base_color, "base colour"},
                                                             {&m.metallic_roughness, "metallic-roughness"},
                                                             {&m.normal, "normal"},
                                                             {&m.occlusion, "occlusion"},
                                                             {&m.emissive, "emissive"}};
  for (const auto& [slot, name] : slots) {
    if (!slot->present()) continue;
    const ScmImageFile& image = sm.images[slot->image];
    int width = 0, height = 0;
    const bool known = image_dimensions(image.bytes, width, height);
    s += std::string(", ") + name + " texture (image " + std::to_string(slot->image) + ", " +
         (known ? std::to_string(width) + " x " + std::to_string(height) + " " : std::string("unreadable ")) +
         (image.mime_type == "image/png" ? "PNG" : "JPEG") + ", " + std::to_string(image.bytes.size()) + " bytes)";
  }
  return s;
}


const char* kDescription = R"(Validates a .scm file (magic, version, every chunk's CRC-32 and sizes, the
adaptivity masks) and prints its header and, per level: triangles of the
level mesh, vertices, red triangles refined into the next level, the bytes of
the level's chunk and of the file up to it (a reader that stops there has a
complete mesh of that level), and the level's error bound as the file states
it (the largest distance of the input from the level, absolute and relative
to the bounding-box diagonal).)";

const char* kFooter = R"(Exit codes: 0 a valid, complete file; 2 usage; 3 unreadable; 4 not a valid
.scm file (bad magic, header, chunk CRC or sizes, limits, masks, values, or
bytes after END); 7 truncated: a valid prefix that ends before END (the
complete levels are still listed); 8 a version or feature this build does
not read (another major version, a Draco base without Draco).)";

std::string error_text(double e, double diagonal) {
  if (std::isnan(e)) return "unknown";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g (%.4g%%)", e, diagonal > 0.0 ? 100.0 * e / diagonal : 0.0);
  return buf;
}

// The exit code for what read_scm found (scm_decode_exit.h), and the line
// that says so.
int report(const std::string& path, const ScmFile& f, bool quiet) {
  const int code = cli::exit_code_for(f);
  const int finest = f.hierarchy.finest_level();
  if (code == cli::kOk) {
    if (!quiet) std::printf("valid, complete\n");
  } else if (f.status == ScmDecoder::Status::Failed && finest >= 0) {
    std::fprintf(stderr, "scm-info: %s: %s (levels 0-%d before it are intact)\n", path.c_str(),
                 cli::decode_fault(f).c_str(), finest);
  } else {
    std::fprintf(stderr, "scm-info: %s: %s\n", path.c_str(), cli::decode_fault(f).c_str());
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> paths;
  bool quiet = false;
  CLI::App app{kDescription, "scm-info"};
  cli::configure(app);
  app.footer(kFooter);
  app.add_option("FILE", paths, "the .scm file")->type_name("")->default_str("");
  app.add_flag("-q,--quiet", quiet, "print nothing; only the exit code tells");
  if (const int code = cli::parse(app, argc, argv,
                                  [&] {
                                    if (paths.empty()) throw cli::UsageError("no file given");
                                    if (paths.size() > 1) throw cli::UsageError("one file at a time");
                                  });
      code >= 0)
    return code;
  const std::string& path = paths[0];
  ScmFile f;
  try {
    f = read_scm(path);
  } catch (const Error& e) {
    std::fprintf(stderr, "scm-info: %s\n", e.what());
    return cli::kInputRead;
  }
  const ScmHierarchy& h = f.hierarchy;
  if (!quiet) {
    std::printf("%s: %zu bytes\n", path.c_str(), f.file_bytes);
    if (!f.chunks.empty()) {
      const ScmHeader& hd = f.header;
      std::printf("version %u.%u, %u levels (base + %u), base mesh %u vertices / %u triangles, units %u\n",
                  hd.version_major, hd.version_minor, hd.level_count, hd.level_count - 1, hd.base_vertices,
                  hd.base_triangles, hd.units);
      std::string attributes;
      for (const auto& [present, name] :
           {std::pair{hd.has_texcoords(), "texture coordinates"}, std::pair{hd.has_normals(), "normals"},
            std::pair{hd.has_colors(), "colours"}})
        if (present) attributes += (attributes.empty() ? "" : ", ") + std::string(name);
      if (!attributes.empty()) std::printf("per-vertex attributes: %s\n", attributes.c_str());
      if (f.material) std::printf("material: %s\n", material_text(*f.material).c_str());
      if (hd.draco_base()) std::printf("base mesh Draco-coded\n");
      std::printf("bounding box (%g, %g, %g) - (%g, %g, %g), diagonal %g\n", hd.bbox_min[0], hd.bbox_min[1],
                  hd.bbox_min[2], hd.bbox_max[0], hd.bbox_max[1], hd.bbox_max[2], hd.diagonal());
      const char* predictor = hd.predictor == 1 ? "butterfly" : "edge midpoint";
      if (hd.position_coding == 1 && !f.level_step.empty())
        std::printf("positions quantized in x, y, z, predicted by %s: step %g (each coordinate within %g)\n", predictor,
                    f.level_step[0], 0.5 * f.level_step[0]);
      else if (hd.position_coding == 2 && !f.level_step.empty() && hd.tangent_shift == 0)
        std::printf("positions quantized in local frames, predicted by %s: step %g (each position within %g)\n",
                    predictor, f.level_step[0], 0.5 * std::sqrt(3.0) * f.level_step[0]);
      else if (hd.position_coding == 2 && !f.level_step.empty()) {
        const double tangential = std::ldexp(f.level_step[0], hd.tangent_shift);
        std::printf(
            "positions quantized in local frames, predicted by %s: step %g along the normal, %g along the "
            "surface (tangent shift %d; each position within %g)\n",
            predictor, f.level_step[0], tangential, hd.tangent_shift,
            0.5 * std::sqrt(2.0 * tangential * tangential + f.level_step[0] * f.level_step[0]));
      } else std::printf("positions lossless, predicted by %s\n", predictor);
      std::printf("%5s %10s %10s %10s %10s %12s  %s\n", "level", "triangles", "vertices", "refined", "bytes",
                  "bytes so far", "error bound");
      std::size_t so_far = 8;  // the magic
      for (const ScmChunkInfo& c : f.chunks) {
        so_far += c.file_bytes;
        if (c.level < 0) continue;
        const int l = c.level;
        const std::size_t triangles = h.leaf_triangles(l).size();
        // The mask of the last decoded level comes with the next level's
        // chunk: unknown in a truncated file.
        std::string refined = "-";
        if (l < h.finest_level() || f.status == ScmDecoder::Status::Complete)
          refined = std::to_string(std::count(h.levels[l].refined.begin(), h.levels[l].refined.end(), 1));
        std::printf("%5d %10zu %10zu %10s %10zu %12zu  %s\n", l, triangles, h.levels[l].n_vertices, refined.c_str(),
                    c.file_bytes, so_far, error_text(f.level_error[l], hd.diagonal()).c_str());
      }
    }
  }
  return report(path, f, quiet);
}
