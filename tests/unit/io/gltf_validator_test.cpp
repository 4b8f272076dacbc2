// Every form write_gltf writes, checked by the Khronos glTF Validator (npm
// gltf-validator in tests/gltf_validator, installed by scripts/setup.sh):
// 0 errors and 0 warnings. Without node or the validator the test case is
// reported as skipped, never as passed. The validator does not decode
// Draco streams, so each Draco file's uncompressed twin is validated too.
#include "scm/io/gltf_write.h"

#include "support/gltf_samples.h"
#include "support/skip.h"
#include "support/temp_files.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

using scm::GltfWriteOptions;
using scm::LodMesh;
using scm::test::TempDir;

namespace {

const std::string kValidatorDir = SCM_GLTF_VALIDATOR_DIR;

/// Whether node and the validator are installed; records the skip if not.
bool validator_available() {
  if (!scm::test::have_program("node")) {
    scm::test::record_skip("node (Debian: nodejs) is not installed");
    WARN("SKIPPED: node is not installed");
    return false;
  }
  if (!std::filesystem::exists(kValidatorDir + "/node_modules/gltf-validator/package.json")) {
    scm::test::record_skip("gltf-validator is not installed in " + kValidatorDir + " (scripts/setup.sh runs npm ci)");
    WARN("SKIPPED: gltf-validator is not installed");
    return false;
  }
  return true;
}

/// Runs validate.mjs on `files`; its exit code, its output in `output`.
int run_validator(const std::vector<std::string>& files, const std::string& scratch, std::string& output) {
  std::string command = "node '" + kValidatorDir + "/validate.mjs'";
  for (const std::string& f : files) command += " '" + f + "'";
  return scm::test::run_capturing(command, output, scratch);
}

}  // namespace

TEST_CASE("glTF Validator: every variant write_gltf writes has no error and no warning", "[gltf_write][validator]") {
  if (!validator_available()) return;

  TempDir dir("scm_gltf_validator_");
  std::vector<std::string> files;
  auto write = [&](const std::string& name, const std::vector<LodMesh>& levels, const scm::Material* material,
                   const GltfWriteOptions& options = {}) {
    const std::string path = dir.file(name);
    scm::write_gltf(path, levels, material, material ? scm::test::sample_images() : std::vector<scm::Image>{}, options);
    files.push_back(path);
  };
  const LodMesh bump = scm::test::textured_bump(24, 18);
  const scm::Material material = scm::test::sample_material();
  GltfWriteOptions quantized;
  quantized.quantize = true;

  LodMesh geometry;
  geometry.mesh = bump.mesh;
  LodMesh coloured = geometry;
  coloured.attributes.colors = bump.attributes.colors;
  scm::Material base_colour_only;
  base_colour_only.base_color.image = 0;
  base_colour_only.alpha_mode = scm::AlphaMode::Mask;
  base_colour_only.alpha_cutoff = 0.3;
  base_colour_only.double_sided = true;
  scm::Material blend;
  blend.alpha_mode = scm::AlphaMode::Blend;
  blend.base_color_factor = {{1, 1, 1, 0.5}};

  write("textured.glb", {bump}, &material);
  write("textured.gltf", {bump}, &material);
  write("geometry.glb", {geometry}, nullptr);
  write("coloured.glb", {coloured}, nullptr);
  write("base_colour_mask.glb", {bump}, &base_colour_only);
  write("blend.gltf", {bump}, &blend);
  write("quantized.glb", {bump}, &material, quantized);
  write("quantized.gltf", {geometry}, nullptr, quantized);
  GltfWriteOptions quantized8 = quantized;
  quantized8.position_bits = 8;
  quantized8.color_bits = 16;
  write("quantized_int8_ushort_colours.glb", {bump}, &material, quantized8);
  write("quantized_tiled_uv.glb", {scm::test::textured_bump(8, 6, 4.0)}, &material, quantized);
  write("lod3.glb", scm::test::bump_chain(3), &material);
  write("lod3.gltf", scm::test::bump_chain(3), &material);
  write("lod3_quantized.glb", scm::test::bump_chain(3), &material, quantized);
  LodMesh big;
  big.mesh = scm::test::grid_mesh(300, 220);
  write("u32_indices.glb", {big}, nullptr);
#if SCM_WITH_DRACO
  // Draco outputs; their uncompressed twins are textured.glb and lod3.glb.
  GltfWriteOptions draco;
  draco.draco = true;
  write("draco.glb", {bump}, &material, draco);
  write("draco.gltf", {bump}, &material, draco);
  write("draco_lod3.glb", scm::test::bump_chain(3), &material, draco);
  write("draco_geometry.glb", {geometry}, nullptr, draco);
#endif

  std::string output;
  const int code = run_validator(files, dir.file("validator.txt"), output);
  INFO(output);
  if (code == scm::test::kSkipExitCode) {
    scm::test::record_skip("the glTF validator could not be loaded");
    WARN("SKIPPED: " << output);
    return;
  }
  CHECK(code == 0);
  // Every file was reported on.
  for (const std::string& f : files) CHECK(output.find(f + ": 0 errors, 0 warnings") != std::string::npos);
}

TEST_CASE("glTF Validator: validate.mjs fails on a warning, so the test above cannot pass on one",
          "[gltf_write][validator]") {
  if (!validator_available()) return;
  TempDir dir("scm_gltf_validator_");
  const std::string path = dir.file("warning.gltf");
  const scm::Material material;  // opaque
  scm::write_gltf(path, {scm::test::textured_bump(4, 3)}, &material, {});
  // alphaCutoff on an OPAQUE material: the validator's MATERIAL_ALPHA_CUTOFF_INVALID_MODE warning.
  nlohmann::json doc = nlohmann::json::parse(scm::test::read_bytes(path));
  doc["materials"][0]["alphaCutoff"] = 0.5;
  scm::test::write_bytes(path, doc.dump());
  std::string output;
  const int code = run_validator({path}, dir.file("validator.txt"), output);
  INFO(output);
  CHECK(code == 1);
  CHECK(output.find("0 errors, 1 warnings") != std::string::npos);
  CHECK(output.find("MATERIAL_ALPHA_CUTOFF_INVALID_MODE") != std::string::npos);
}
