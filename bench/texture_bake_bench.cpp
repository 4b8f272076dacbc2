// Texture baking (texture/bake.h) per texture size: how faithfully the
// baked base colour reproduces the input's, what it costs and what it
// weighs, on the synthetic seam disk (tests/support/textured_disk.h) and on
// the shared corpus' Duck_front.glb (skipped when absent):
//
//   texture_bake_bench [--sizes 256,512,1024,2048] [--levels 4] [--adaptive F] [--threads 2] [--save DIR]
//
// Each input is remeshed once (uniform, --levels; with --adaptive F,
// adaptively to F times its bounding-box diagonal), then baked at every
// size. Fidelity (texture/fidelity.h): at every remesh vertex and 100,000
// area-uniform points of the finest level, the largest RGB difference
// between the baked colour and the input's own at the same surface point,
// in 8-bit units: mean, 99th percentile, max. Bake: seconds of
// bake_textures (all slots the input has). PNG: bytes of the baked base
// colour as encode_png writes it. --save DIR writes, per input and size,
// the baked base colour (<input>_<size>.png) and the triangles of level 2 in
// atlas coordinates (<input>_level2_uv.txt, one "u0 v0 u1 v1 u2 v2" line
// each), which scripts/draw_baked_atlas.py draws over the texture.
#include "scm/core/error.h"
#include "scm/io/gltf_read.h"
#include "scm/io/image.h"
#include "scm/remesh.h"
#include "scm/texture/bake.h"
#include "scm/texture/fidelity.h"
#include "scm/topology/validate.h"
#include "support/corpus_registry.h"  // tests/support
#include "support/textured_disk.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace scm;

namespace {

struct Args {
  std::vector<int> sizes{256, 512, 1024, 2048};
  int levels = 4;
  double adaptive = 0.0;  // 0: uniform
  int threads = 2;
  std::string save;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--sizes" && i + 1 < argc) {
      a.sizes.clear();
      std::stringstream list(argv[++i]);
      for (std::string item; std::getline(list, item, ',');) a.sizes.push_back(std::atoi(item.c_str()));
    } else if (s == "--levels" && i + 1 < argc) {
      a.levels = std::atoi(argv[++i]);
    } else if (s == "--adaptive" && i + 1 < argc) {
      a.adaptive = std::atof(argv[++i]);
    } else if (s == "--threads" && i + 1 < argc) {
      a.threads = std::atoi(argv[++i]);
    } else if (s == "--save" && i + 1 < argc) {
      a.save = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: texture_bake_bench [--sizes 256,512,1024,2048] [--levels 4] [--adaptive F] [--threads 2] "
                   "[--save DIR]\n");
      std::exit(2);
    }
  }
  return a;
}

void save_level_uv(const std::string& path, const ScmHierarchy& h, int level, const std::vector<Vec2>& uv) {
  std::ofstream out(path);
  for (const Triangle& t : h.level_mesh(std::min(level, h.finest_level())).triangles) {
    for (int v : t) out << uv[v][0] << ' ' << uv[v][1] << (v == t[2] ? '\n' : ' ');
  }
  if (!out) throw Error(ErrorCode::Io, "cannot write " + path);
}

/// `name` is also the stem of the files --save writes.
void run(const std::string& name, const std::string& title, const RawMesh& input, const Args& args) {
  TopologyReport report;
  const TriangleMesh disk = require_disk(input, {}, &report);
  RemeshOptions o;
  o.refine.levels = args.levels;
  o.refine.adaptive = args.adaptive > 0;
  o.refine.max_error = args.adaptive * report.bbox_diagonal;
  const RemeshResult r = remesh(disk, o);
  const BakeChart chart = bake_chart(*r.domain, r.remesh);
  const ScmHierarchy& h = r.remesh.hierarchy;
  const TriangleMesh finest = h.level_mesh(h.finest_level());
  std::printf(
      "%s (%s): %zu input faces, remesh %s level %d: %zu vertices, %zu triangles (%zu in the union of levels)\n",
      name.c_str(), title.c_str(), input.faces.size(), o.refine.adaptive ? "adaptive to" : "uniform", h.finest_level(),
      h.positions.size(), finest.triangles.size(), chart.triangles.size());
  std::printf("  %6s  %8s  %8s  %8s  %8s  %10s  %8s\n", "size", "mean", "p99", "max", "bake s", "PNG bytes", "covered");
  for (int size : args.sizes) {
    BakeOptions b;
    b.size = size;
    b.threads = args.threads;
    const auto t0 = std::chrono::steady_clock::now();
    const BakedTextures baked = bake_textures(input, {chart}, b);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const BakeFidelity f =
        measure_bake_fidelity(input, chart, finest.triangles, h.positions, baked.texcoords[0], baked);
    const std::size_t png = encode_png(baked.images.at(baked.material.base_color.image)).size();
    std::size_t covered = 0;
    for (TexelState s : baked.coverage) covered += s == TexelState::Baked;
    if (!args.save.empty()) {
      const std::string stem = args.save + "/" + name;
      write_png(stem + "_" + std::to_string(size) + ".png", baked.images.at(baked.material.base_color.image));
      save_level_uv(stem + "_level2_uv.txt", h, 2, baked.texcoords[0]);
    }
    std::printf("  %6d  %8.3f  %8.3f  %8.3f  %8.3f  %10zu  %7.1f%%\n", size, f.mean, f.p99, f.max, seconds, png,
                100.0 * covered / baked.coverage.size());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  try {
    run("seam_disk", "synthetic, 512 x 512 input texture", test::seam_disk(512), args);
    const std::string duck = corpus::path("gltf/Duck_front.glb");
    if (std::filesystem::exists(duck)) {
      const RawMesh input = read_gltf(duck);
      const Image& texture = input.images.at(input.materials.at(0).base_color.image);
      run("duck_front",
          "Duck_front.glb, " + std::to_string(texture.width) + " x " + std::to_string(texture.height) +
              " input texture",
          input, args);
    } else {
      std::printf("duck_front: SKIPPED, %s not found (the shared corpus is absent)\n", duck.c_str());
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "texture_bake_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
