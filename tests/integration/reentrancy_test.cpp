// The library is reentrant: remeshes in threads of their own give the
// results of one after the other. scripts/test_threads.sh also runs this
// file alone under ThreadSanitizer (a build of its own, -DSCM_SANITIZE_THREAD=ON).
#include "scm/io/mesh_io.h"
#include "scm/remesh_to_scm.h"
#include "support/robustness_record.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <thread>
#include <vector>

using namespace scm;

TEST_CASE("two remeshes in two threads give the results of one after the other", "[remesh]") {
  // The library keeps no state between calls: a disk and a closed surface
  // (through charts, which has threads of its own) remeshed at once give
  // the very bits they give alone.
  const RawMesh disk = read_raw_mesh(test::project_corpus_file("hemisphere_cap.obj"));
  const RawMesh closed = read_raw_mesh(test::project_corpus_file("bad/closed_octahedron.obj"));
  RemeshToScmOptions options;
  options.remesh.refine.levels = 3;
  const std::vector<std::uint8_t> alone_disk = remesh_to_scm(disk, options).bytes;
  const std::vector<std::uint8_t> alone_closed = remesh_to_scm(closed, options).bytes;
  for (int round = 0; round < 3; ++round) {
    std::vector<std::uint8_t> a, b;
    std::thread first([&] { a = remesh_to_scm(disk, options).bytes; });
    std::thread second([&] { b = remesh_to_scm(closed, options).bytes; });
    first.join();
    second.join();
    CHECK(a == alone_disk);
    CHECK(b == alone_closed);
    test::record_robustness("concurrency", "two remeshes at once in two threads",
                            "a disk and a closed surface (through charts), round " + std::to_string(round + 1),
                            "each .scm the same bytes as remeshed alone (" + std::to_string(a.size()) + " and " +
                                std::to_string(b.size()) + " bytes)");
  }
}
