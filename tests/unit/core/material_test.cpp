// main_material: the material most faces use, and how many they use.
#include "scm/core/mesh.h"

#include <catch2/catch.hpp>

using namespace scm;

TEST_CASE("main_material is the material most faces use", "[core]") {
  RawMesh raw;
  std::size_t used = 7;
  CHECK(main_material(raw, &used) == -1);
  CHECK(used == 0);
  raw.materials.resize(3);
  CHECK(main_material(raw, &used) == 0);  // no per-face list: every face uses the first
  CHECK(used == 1);
  raw.face_materials = {2, 1, 2, 2, 9, -1};  // out of range counts for none
  CHECK(main_material(raw, &used) == 2);
  CHECK(used == 2);
  raw.face_materials = {1, 1};
  CHECK(main_material(raw) == 1);
}
