// Textured OBJ output: NAME.obj + NAME.mtl + NAME_<slot>.png, for the tools
// and engines that take OBJ but not glTF. OBJ's texture origin is the
// bottom-left corner, glTF's (and the library's) the top-left: v is flipped.
#include "scm/core/error.h"
#include "scm/core/files.h"
#include "scm/io/gltf_write.h"
#include "scm/io/image.h"

#include "io/vertex_streams.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace scm {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void invalid(const std::string& message) { throw Error(ErrorCode::InvalidArgument, message); }

/// The shortest decimal that reads back as the same double.
void append_number(std::string& out, double v) {
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, v);
  out.append(text, r.ptr);
}

void append_numbers(std::string& out, const char* key, std::initializer_list<double> values) {
  out += key;
  for (double v : values) {
    out += ' ';
    append_number(out, v);
  }
  out += '\n';
}

/// One channel of an image as a grey image (metallic and roughness, which
/// glTF packs into the blue and green channels of one texture).
Image channel_image(const Image& image, int channel) {
  Image grey = image;
  for (std::size_t i = 0; i + 3 < grey.rgba.size(); i += 4) {
    const std::uint8_t v = image.rgba[i + channel];
    grey.rgba[i] = grey.rgba[i + 1] = grey.rgba[i + 2] = v;
    grey.rgba[i + 3] = 255;
  }
  return grey;
}

const Image& slot_image(const TextureRef& ref, const std::vector<Image>& images, const char* slot) {
  if (ref.image < 0 || static_cast<std::size_t>(ref.image) >= images.size())
    invalid(std::string("the material's ") + slot + " texture refers to image " + std::to_string(ref.image) + " of " +
            std::to_string(images.size()) + ": pass the images the material was made with");
  if (ref.texcoord != 0)
    invalid(std::string("the material's ") + slot + " texture uses TEXCOORD_" + std::to_string(ref.texcoord) +
            ", but OBJ has one set of texture coordinates: bake it to set 0");
  if (images[ref.image].empty()) invalid(std::string("the material's ") + slot + " image is empty");
  return images[ref.image];
}

/// MTL's -clamp applies to both axes: on only when both clamp.
std::string map_options(const TextureRef& ref) {
  return ref.wrap_s == TextureWrap::ClampToEdge && ref.wrap_t == TextureWrap::ClampToEdge ? "-clamp on " : "";
}

}  // namespace

void write_obj_textured(const std::string& path, const LodMesh& level, const Material& material,
                        const std::vector<Image>& images) {
  if (file_extension(path) != "obj")
    throw Error(ErrorCode::Io, path + ": write_obj_textured writes OBJ: give the file the extension .obj");
  const VertexStreams streams = make_vertex_streams(level, false, path);
  const VertexAttributes& a = level.attributes;
  if (material.has_texture() && a.texcoords.empty())
    invalid(path + ": the material has textures but the mesh has no texture coordinates");

  const fs::path obj_path(path);
  const std::string stem = obj_path.stem().string();
  auto beside = [&](const std::string& name) { return (obj_path.parent_path() / name).string(); };
  const std::string mtl_name = stem + ".mtl";
  const std::string material_name = material.name.empty() ? stem : material.name;

  // The images the MTL refers to, by file name.
  std::vector<std::pair<std::string, Image>> files;
  std::string mtl = "# libscm\nnewmtl " + material_name + "\n";
  const auto& c = material.base_color_factor;
  append_numbers(mtl, "Kd", {c[0], c[1], c[2]});
  append_numbers(mtl, "d", {c[3]});
  const auto& e = material.emissive_factor;
  append_numbers(mtl, "Ke", {e[0], e[1], e[2]});
  // The PBR extension of MTL (Pr, Pm, map_Pr, map_Pm, norm) that Blender's
  // importer and others read.
  append_numbers(mtl, "Pr", {material.roughness_factor});
  append_numbers(mtl, "Pm", {material.metallic_factor});
  mtl += "illum 2\n";
  auto add_map = [&](const char* keys, const TextureRef& ref, const std::string& slot, const Image& image,
                     const std::string& extra = "") {
    const std::string name = stem + "_" + slot + ".png";
    files.emplace_back(name, image);
    for (const char* key = keys; *key;) {
      const char* end = key;
      while (*end && *end != ' ') ++end;
      mtl += std::string(key, end) + " " + extra + map_options(ref) + name + "\n";
      key = *end ? end + 1 : end;
    }
  };
  if (material.base_color.present())
    add_map("map_Kd", material.base_color, "basecolor", slot_image(material.base_color, images, "base colour"));
  if (material.normal.present()) {
    std::string scale;
    append_number(scale, material.normal.scale);
    add_map("map_Bump norm", material.normal, "normal", slot_image(material.normal, images, "normal"),
            "-bm " + scale + " ");
  }
  if (material.emissive.present())
    add_map("map_Ke", material.emissive, "emissive", slot_image(material.emissive, images, "emissive"));
  if (material.metallic_roughness.present()) {
    const Image& packed = slot_image(material.metallic_roughness, images, "metallic-roughness");
    add_map("map_Pr", material.metallic_roughness, "roughness", channel_image(packed, 1));
    add_map("map_Pm", material.metallic_roughness, "metallic", channel_image(packed, 2));
  }

  std::string obj = "# libscm\nmtllib " + mtl_name + "\no " + (level.name.empty() ? stem : level.name) + "\n";
  for (const Vec3& p : level.mesh.points) append_numbers(obj, "v", {p[0], p[1], p[2]});
  for (const Vec2& t : a.texcoords) append_numbers(obj, "vt", {t[0], 1.0 - t[1]});
  for (std::size_t i = 0; i < a.normals.size(); ++i) {
    // The given normal normalized in double; the replacement make_vertex_streams chose for an unusable one.
    const Vec3& n = a.normals[i];
    const double length = n.norm();
    if (std::isfinite(length) && length > 1e-30)
      append_numbers(obj, "vn", {n[0] / length, n[1] / length, n[2] / length});
    else append_numbers(obj, "vn", {streams.normals[3 * i], streams.normals[3 * i + 1], streams.normals[3 * i + 2]});
  }
  obj += "usemtl " + material_name + "\n";
  const bool uv = !a.texcoords.empty(), normals = !streams.normals.empty();
  for (const Triangle& t : level.mesh.triangles) {
    obj += 'f';
    for (int k = 0; k < 3; ++k) {
      const std::string i = std::to_string(t[k] + 1);
      obj += ' ' + i;
      if (uv || normals) obj += '/' + (uv ? i : std::string());
      if (normals) obj += '/' + i;
    }
    obj += '\n';
  }

  // Images, then the MTL, then the OBJ that refers to them; a failure takes
  // away what this call had already put in place.
  std::vector<std::string> written;
  try {
    for (const auto& [name, image] : files) {
      write_png(beside(name), image);
      written.push_back(beside(name));
    }
    write_file_atomically(beside(mtl_name), std::vector<std::uint8_t>(mtl.begin(), mtl.end()));
    written.push_back(beside(mtl_name));
    write_file_atomically(path, std::vector<std::uint8_t>(obj.begin(), obj.end()));
  } catch (...) {
    std::error_code ignored;
    for (const std::string& f : written) fs::remove(f, ignored);
    throw;
  }
}

}  // namespace scm
