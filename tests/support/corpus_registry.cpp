#include "support/corpus_registry.h"

#include <cstdlib>
#include <filesystem>

namespace scm::corpus {

namespace {

constexpr unsigned kDuck = kGltf | kHoles | kComponents | kTexcoords | kNormals | kDuplicatePositions;

}  // namespace

const std::vector<Entry>& entries() {
  // The tags are those of ../shared/corpus/README.md and stats.json; the
  // "[corpus][registry]" tests check them against stats.json.
  static const std::vector<Entry> all = {
      // disk/: the remesher's input class, fewest triangles first.
      {"disk/hand_lowres.obj", "hand_lowres", kDisk},
      {"disk/camel_b.obj", "camel_b", kDisk | kTexcoords | kDuplicatePositions},
      {"disk/inspired_mesh.obj", "inspired_mesh", kDisk},
      {"disk/alligator.obj", "alligator", kDisk | kPlanar},
      {"disk/demosthenes-low-res.obj", "demosthenes-low-res", kDisk | kHead},
      {"disk/camelhead.off", "camelhead", kDisk | kSlivers | kHead},
      {"disk/mountain.obj", "mountain", kDisk},
      {"disk/face.obj", "face", kDisk | kHead},
      {"disk/igea_front.ply", "igea_front", kDisk | kDerived | kHead},
      // other/: what the remesher refuses.
      {"other/spot.obj", "spot", kClosed | kTexcoords},
      {"other/fertility.off", "fertility", kClosed | kHigherGenus},
      {"other/rocker-arm.obj", "rocker-arm", kClosed | kHigherGenus},
      {"other/3holes.off", "3holes", kClosed | kHigherGenus},
      {"other/bun_zipper.ply", "bun_zipper", kHoles | kUnreferenced | kSlivers},
      {"other/beetle.off", "beetle", kHoles | kDuplicatePositions | kSlivers},
      {"other/human_neutral.obj", "human_neutral", kComponents | kTexcoords | kNormals},
      {"other/teapot.obj", "teapot", kHoles | kComponents | kNonManifold | kDuplicatePositions},
      {"other/lionstatue.obj", "lionstatue", kHigherGenus | kMisoriented},
      // gltf/: as stored, split at the UV / normal seams and per primitive.
      {"gltf/Duck/Duck.gltf", "Duck_gltf", kDuck},
      {"gltf/Duck.glb", "Duck", kDuck},
      {"gltf/Duck_front.glb", "Duck_front", kDuck | kDerived},
      {"gltf/Duck_front_draco.glb", "Duck_front_draco", kDuck | kDerived | kDraco},
      {"gltf/2CylinderEngine-Draco/2CylinderEngine.gltf", "2CylinderEngine",
       kGltf | kDraco | kHoles | kComponents | kNormals | kDuplicatePositions | kSlivers | kZeroArea},
      {"gltf/Box_Draco.glb", "Box_Draco", kGltf | kDraco | kHoles | kComponents | kNormals | kDuplicatePositions},
      {"gltf/bunny_gltf.drc", "bunny_gltf", kDraco | kHoles | kSlivers},
  };
  return all;
}

std::vector<Entry> with_tags(unsigned all_of) {
  std::vector<Entry> out;
  for (const Entry& e : entries())
    if (e.has(all_of)) out.push_back(e);
  const char* first = std::getenv("SCM_TEST_CORPUS_FIRST");
  if (first && *first) {
    const long n = std::strtol(first, nullptr, 10);
    if (n > 0 && static_cast<std::size_t>(n) < out.size()) out.resize(static_cast<std::size_t>(n));
  }
  return out;
}

const Entry* find(const std::string& file_or_name) {
  for (const Entry& e : entries())
    if (file_or_name == e.file || file_or_name == e.name) return &e;
  return nullptr;
}

std::string root() {
  const char* env = std::getenv("SCM_SHARED_CORPUS");
  if (env && *env) return env;
  return SCM_SHARED_CORPUS;
}

bool present() {
  std::error_code ec;
  return std::filesystem::is_directory(root(), ec);
}

std::string path(const std::string& file) { return root() + "/" + file; }

const char* tag_name(Tag t) {
  switch (t) {
    case kDisk: return "disk";
    case kClosed: return "closed";
    case kHoles: return "holes";
    case kComponents: return "components";
    case kNonManifold: return "non-manifold";
    case kHigherGenus: return "higher-genus";
    case kMisoriented: return "misoriented";
    case kPlanar: return "planar";
    case kTexcoords: return "texcoords";
    case kNormals: return "normals";
    case kDuplicatePositions: return "duplicate-positions";
    case kUnreferenced: return "unreferenced";
    case kSlivers: return "slivers";
    case kZeroArea: return "zero-area";
    case kGltf: return "gltf";
    case kDraco: return "draco";
    case kDerived: return "derived";
    case kHead: return "head";
  }
  return "?";
}

}  // namespace scm::corpus
