// A second, independent glTF parser reads what write_gltf writes: tinygltf
// (Debian's libtinygltf, the library the glTF reader builds on) loads each
// uncompressed form without error or warning, with the counts, the
// extensions and the decoded images the writer put there.
#include "scm/io/gltf_write.h"

#include "support/gltf_samples.h"
#include "support/temp_files.h"

#include <catch2/catch.hpp>

#include <tiny_gltf.h>

#include <algorithm>
#include <string>
#include <vector>

using scm::GltfWriteOptions;
using scm::LodMesh;
using scm::test::TempDir;

TEST_CASE("tinygltf loads the .glb, .gltf, quantized and chained forms write_gltf writes", "[gltf_write]") {
  TempDir dir;
  const std::vector<LodMesh> chain = scm::test::bump_chain(3, 16);
  const scm::Material material = scm::test::sample_material();
  const std::vector<scm::Image> images = scm::test::sample_images();
  GltfWriteOptions quantized;
  quantized.quantize = true;
  struct Case {
    std::string name;
    std::size_t levels;
    GltfWriteOptions options;
  };
  for (const Case& c : {Case{"one.glb", 1, {}}, Case{"one.gltf", 1, {}}, Case{"quantized.gltf", 1, quantized},
                        Case{"chain.glb", 3, {}}, Case{"chain_quantized.glb", 3, quantized}}) {
    INFO(c.name);
    const std::vector<LodMesh> levels(chain.begin(), chain.begin() + static_cast<std::ptrdiff_t>(c.levels));
    scm::write_gltf(dir.file(c.name), levels, &material, images, c.options);
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string error, warning;
    const bool ok = c.name.size() > 4 && c.name.substr(c.name.size() - 4) == ".glb"
                        ? loader.LoadBinaryFromFile(&model, &error, &warning, dir.file(c.name))
                        : loader.LoadASCIIFromFile(&model, &error, &warning, dir.file(c.name));
    INFO(error << warning);
    REQUIRE(ok);
    CHECK(warning.empty());
    REQUIRE(model.meshes.size() == c.levels);
    CHECK(model.nodes.size() == c.levels);
    CHECK(model.scenes.at(0).nodes == std::vector<int>{0});
    for (std::size_t l = 0; l < c.levels; ++l) {
      const tinygltf::Primitive& p = model.meshes[l].primitives.at(0);
      CHECK(model.accessors.at(p.attributes.at("POSITION")).count == levels[l].mesh.points.size());
      CHECK(model.accessors.at(p.indices).count == 3 * levels[l].mesh.triangles.size());
      CHECK(p.material == 0);
    }
    const bool quantize = c.options.quantize;
    CHECK(std::count(model.extensionsRequired.begin(), model.extensionsRequired.end(), "KHR_mesh_quantization") ==
          (quantize ? 1 : 0));
    if (c.levels > 1) CHECK(model.nodes[0].extensions.count("MSFT_lod") == 1);
    REQUIRE(model.images.size() == images.size());
    for (std::size_t i = 0; i < images.size(); ++i) {
      CHECK(model.images[i].width == images[i].width);
      CHECK(model.images[i].image == images[i].rgba);  // PNG is lossless
    }
  }
}
