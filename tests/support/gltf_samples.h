// Test fixtures for the glTF / Draco / textured OBJ writers: a textured,
// coloured bump of a given resolution, a material using all five texture
// slots with small images made in code, GLB parsing, and running the
// Khronos glTF Validator (tests/gltf_validator).
#pragma once

#include "scm/io/gltf_write.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace scm::test {

/// grid_mesh(nx, ny, 2, 1.5) bent into a bump, with texture coordinates
/// (x / 2, y / 1.5) times `uv_scale`, unit normals of the bump's surface and
/// a colour ramp; LOD `name`.
inline LodMesh textured_bump(int nx, int ny, double uv_scale = 1.0, const std::string& name = "") {
  LodMesh level;
  level.mesh = grid_mesh(nx, ny, 2.0, 1.5);
  level.name = name;
  for (Vec3& p : level.mesh.points) {
    const double x = p[0], y = p[1];
    p[2] = 0.1 * std::sin(3.0 * x) * std::cos(2.0 * y);
    level.attributes.texcoords.push_back(Vec2(x / 2.0, y / 1.5) * uv_scale);
    // The surface z = f(x, y) has the normal (-f_x, -f_y, 1).
    Vec3 n(-0.3 * std::cos(3.0 * x) * std::cos(2.0 * y), 0.2 * std::sin(3.0 * x) * std::sin(2.0 * y), 1.0);
    level.attributes.normals.push_back(n / n.norm());
    level.attributes.colors.push_back(Vec4(x / 2.0, y / 1.5, 0.25, 1.0));
  }
  return level;
}

/// A w x h image of one colour with a checker of another (RGBA8).
inline Image checker_image(int w, int h, std::array<std::uint8_t, 4> a, std::array<std::uint8_t, 4> b,
                           const std::string& name) {
  Image img;
  img.width = w;
  img.height = h;
  img.name = name;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto& c = ((x / 4 + y / 4) % 2) ? a : b;
      img.rgba.insert(img.rgba.end(), c.begin(), c.end());
    }
  return img;
}

/// Images for sample_material: base colour, metallic-roughness, normal,
/// occlusion, emissive.
inline std::vector<Image> sample_images() {
  return {checker_image(16, 8, {{200, 40, 40, 255}}, {{240, 240, 240, 255}}, "basecolor"),
          checker_image(8, 8, {{255, 128, 0, 255}}, {{255, 200, 255, 255}}, "metallic_roughness"),
          checker_image(8, 8, {{128, 128, 255, 255}}, {{150, 128, 240, 255}}, "normal"),
          checker_image(8, 8, {{255, 255, 255, 255}}, {{180, 180, 180, 255}}, "occlusion"),
          checker_image(8, 8, {{0, 0, 0, 255}}, {{255, 220, 100, 255}}, "emissive")};
}

/// A material with all five texture slots over sample_images().
inline Material sample_material() {
  Material m;
  m.name = "sample";
  m.base_color_factor = {{0.9, 0.8, 0.7, 1.0}};
  m.metallic_factor = 0.2;
  m.roughness_factor = 0.6;
  m.emissive_factor = {{1.0, 0.5, 0.25}};
  m.base_color.image = 0;
  m.metallic_roughness.image = 1;
  m.metallic_roughness.wrap_s = TextureWrap::ClampToEdge;
  m.normal.image = 2;
  m.normal.scale = 0.8;
  m.occlusion.image = 3;
  m.occlusion.scale = 0.5;
  m.occlusion.wrap_t = TextureWrap::MirroredRepeat;
  m.emissive.image = 4;
  return m;
}

/// A chain of `count` bumps, each half as fine as the one before, with
/// decreasing coverages.
inline std::vector<LodMesh> bump_chain(int count, int finest = 32) {
  std::vector<LodMesh> levels;
  for (int l = 0; l < count; ++l) {
    const int n = std::max(2, finest >> l);
    levels.push_back(textured_bump(n, n * 3 / 4 + 1));
    levels.back().screen_coverage = 0.5 / (1 << (2 * l));
  }
  levels.back().screen_coverage = 0.0;
  return levels;
}

/// A GLB file's JSON and BIN chunks (throws std::runtime_error if malformed).
struct Glb {
  nlohmann::json json;
  std::string bin;
};

inline std::uint32_t le32(const std::string& b, std::size_t at) {
  if (at + 4 > b.size()) throw std::runtime_error("GLB: cut short");
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3])) << 24;
}

inline Glb parse_glb(const std::string& path) {
  const std::string b = read_bytes(path);
  if (b.size() < 20 || b.compare(0, 4, "glTF") != 0) throw std::runtime_error(path + ": not GLB");
  if (le32(b, 8) != b.size()) throw std::runtime_error(path + ": GLB length does not match the file");
  Glb glb;
  const std::uint32_t json_length = le32(b, 12);
  if (le32(b, 16) != 0x4E4F534Au) throw std::runtime_error(path + ": first chunk is not JSON");
  glb.json = nlohmann::json::parse(b.substr(20, json_length));
  const std::size_t bin_at = 20 + json_length;
  if (bin_at < b.size()) {
    if (le32(b, bin_at + 4) != 0x004E4942u) throw std::runtime_error(path + ": second chunk is not BIN");
    glb.bin = b.substr(bin_at + 8, le32(b, bin_at));
  }
  return glb;
}

/// The elements of accessor `index` as doubles (normalized integers
/// mapped to [-1, 1] / [0, 1] as glTF defines), components per element
/// contiguous. Handles byteStride; not sparse accessors.
inline std::vector<double> accessor_values(const nlohmann::json& doc, const std::string& bin, int index) {
  const auto& a = doc["accessors"][index];
  const auto& view = doc["bufferViews"][a["bufferView"].get<int>()];
  const int type = a["componentType"];
  const std::string t = a["type"];
  const int components = t == "SCALAR" ? 1 : t == "VEC2" ? 2 : t == "VEC3" ? 3 : 4;
  const int size = type == 5120 || type == 5121 ? 1 : type == 5122 || type == 5123 ? 2 : 4;
  const std::size_t stride = view.value("byteStride", components * size);
  const std::size_t base = view.value("byteOffset", 0) + a.value("byteOffset", 0);
  const bool normalized = a.value("normalized", false);
  std::vector<double> out;
  for (std::size_t i = 0; i < a["count"].get<std::size_t>(); ++i)
    for (int k = 0; k < components; ++k) {
      const char* p = bin.data() + base + i * stride + k * size;
      double v = 0;
      switch (type) {
        case 5120: v = static_cast<std::int8_t>(*p), v = normalized ? std::max(v / 127.0, -1.0) : v; break;
        case 5121: v = static_cast<std::uint8_t>(*p), v = normalized ? v / 255.0 : v; break;
        case 5122: {
          std::int16_t s;
          std::memcpy(&s, p, 2);
          v = normalized ? std::max(s / 32767.0, -1.0) : s;
          break;
        }
        case 5123: {
          std::uint16_t s;
          std::memcpy(&s, p, 2);
          v = normalized ? s / 65535.0 : s;
          break;
        }
        case 5125: {
          std::uint32_t s;
          std::memcpy(&s, p, 4);
          v = s;
          break;
        }
        default: {
          float f;
          std::memcpy(&f, p, 4);
          v = f;
        }
      }
      out.push_back(v);
    }
  return out;
}

/// Whether a program is on the PATH.
inline bool have_program(const std::string& name) {
  return std::system(("command -v " + name + " > /dev/null 2>&1").c_str()) == 0;
}

/// Runs `command` with stdout and stderr into `output`; its exit code (-1: no normal exit).
inline int run_capturing(const std::string& command, std::string& output, const std::string& output_path) {
  const int status = std::system((command + " > '" + output_path + "' 2>&1").c_str());
  output = read_bytes(output_path);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace scm::test
