// The shared real-mesh corpus (../shared/corpus): one registry of its files,
// shared by the tests and the benchmarks. Standard library only (no Catch2,
// no libscm), so that a benchmark can use it without the test framework.
// Project test infrastructure: built as the static library
// scm_corpus_registry (tests/support/corpus_registry.cmake), never installed.
#pragma once

#include <string>
#include <vector>

namespace scm::corpus {

/// What is true of a file of the corpus as it is stored (not welded, not
/// repaired): the figures of ../shared/corpus/stats.json, which the
/// "[corpus][registry]" tests compare the tags against.
enum Tag : unsigned {
  kDisk = 1u << 0,                 ///< one component, manifold, orientable, one boundary loop, chi 1
  kClosed = 1u << 1,               ///< no boundary edge
  kHoles = 1u << 2,                ///< more than one boundary loop
  kComponents = 1u << 3,           ///< more than one connected component
  kNonManifold = 1u << 4,          ///< a non-manifold edge or vertex
  kHigherGenus = 1u << 5,          ///< manifold with genus > 0
  kMisoriented = 1u << 6,          ///< an edge used twice in the same direction
  kPlanar = 1u << 7,               ///< every vertex in one coordinate plane
  kTexcoords = 1u << 8,            ///< has texture coordinates
  kNormals = 1u << 9,              ///< has vertex normals
  kDuplicatePositions = 1u << 10,  ///< vertices with the position of another one
  kUnreferenced = 1u << 11,        ///< vertices no face uses
  kSlivers = 1u << 12,             ///< triangles with an angle below 1 degree
  kZeroArea = 1u << 13,            ///< faces of zero area
  kGltf = 1u << 14,                ///< a glTF 2.0 asset (.gltf or .glb)
  kDraco = 1u << 15,               ///< Draco-compressed (a .drc stream or KHR_draco_mesh_compression)
  kDerived = 1u << 16,             ///< made from a source file by a documented cut (README.md)
  kHead = 1u << 17,                ///< a head or bust (what the paper's head scan is compared with)
};

/// One file of the corpus.
struct Entry {
  const char* file;  ///< relative to the corpus root, e.g. "disk/camel_b.obj"
  const char* name;  ///< short and unique, e.g. "camel_b"
  unsigned tags;     ///< Tag bits
  /// True when the file has every tag of `all_of`.
  bool has(unsigned all_of) const { return (tags & all_of) == all_of; }
};

/// Every file of the corpus: disk/ in the order of Fig. 10 of the paper's
/// discussion (fewest triangles first), then other/, then gltf/. Tables of
/// the tests and benchmarks follow this order.
const std::vector<Entry>& entries();

/// The entries having every tag of `all_of`, in registry order. With the
/// environment variable SCM_TEST_CORPUS_FIRST=N, only the first N of them
/// (the smallest disks first): scripts/test_sanitized.sh runs every test
/// case under the sanitizers, eight to ten times slower, on one mesh each.
std::vector<Entry> with_tags(unsigned all_of);

/// The entry whose file (relative path) or short name is `file_or_name`, or
/// nullptr.
const Entry* find(const std::string& file_or_name);

/// The corpus root: the environment variable SCM_SHARED_CORPUS if it is set
/// and not empty, else the CMake cache variable SCM_SHARED_CORPUS the build
/// was configured with (default ../shared/corpus beside the source tree).
std::string root();

/// True when root() is a directory.
bool present();

/// root() + "/" + file: the path of a file, whether it exists or not.
std::string path(const std::string& file);
inline std::string path(const Entry& e) { return path(e.file); }

/// The name of one tag ("disk", "texcoords", ...), for messages.
const char* tag_name(Tag t);

}  // namespace scm::corpus
