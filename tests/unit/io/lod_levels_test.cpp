// default_lod_levels: the levels of a default chain of levels of detail.
#include "scm/io/gltf_write.h"

#include <catch2/catch.hpp>

TEST_CASE("default_lod_levels takes uniform levels in turn and skips adaptive levels that hardly shrink", "[io]") {
  // Uniform: each level a quarter of the next; at most 4 LODs.
  CHECK(scm::default_lod_levels({8, 32, 128, 512, 2048, 8192}) == std::vector<int>{5, 4, 3, 2});
  CHECK(scm::default_lod_levels({8, 32, 128}) == std::vector<int>{2, 1, 0});
  // An adaptive file (Duck_front at 0.2%): levels 9 .. 5 hold nearly all triangles.
  const std::vector<std::size_t> duck = {8, 32, 128, 512, 1989, 5301, 8024, 9390, 9762, 9786, 9792};
  CHECK(scm::default_lod_levels(duck) == std::vector<int>{10, 4, 3, 2});
  CHECK(scm::default_lod_levels(duck, 2) == std::vector<int>{10, 4});
  CHECK(scm::default_lod_levels({8}) == std::vector<int>{0});
  CHECK(scm::default_lod_levels({}).empty());
}
