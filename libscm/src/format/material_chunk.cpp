#include "format/material_chunk.h"

#include "format/byte_layout.h"
#include "format/decode_failure.h"
#include "scm/core/error.h"
#include "scm/io/image.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <string>

namespace scm {

namespace {

using json = nlohmann::json;
constexpr const char* kSlots[] = {"baseColorTexture", "metallicRoughnessTexture", "normalTexture", "occlusionTexture",
                                  "emissiveTexture"};

TextureRef* slot(Material& m, int i) {
  TextureRef* slots[] = {&m.base_color, &m.metallic_roughness, &m.normal, &m.occlusion, &m.emissive};
  return slots[i];
}
const TextureRef* slot(const Material& m, int i) { return slot(const_cast<Material&>(m), i); }

// glTF's sampler enums, so a glTF writer can copy them.
int wrap_code(TextureWrap w) {
  return w == TextureWrap::ClampToEdge ? 33071 : w == TextureWrap::MirroredRepeat ? 33648 : 10497;
}

const char* alpha_name(AlphaMode a) {
  return a == AlphaMode::Mask ? "MASK" : a == AlphaMode::Blend ? "BLEND" : "OPAQUE";
}

bool in_unit(double x) { return std::isfinite(x) && x >= 0.0 && x <= 1.0; }

[[noreturn]] void corrupt(const std::string& why) {
  decode_failure(ScmDecodeError::CorruptChunk, "chunk 'mtrl': " + why);
}
[[noreturn]] void invalid(const std::string& why) {
  decode_failure(ScmDecodeError::InvalidValue, "chunk 'mtrl': " + why);
}

double number(const json& j, const char* key, double fallback) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number()) corrupt(std::string(key) + " is not a number");
  return j[key].get<double>();
}

template <std::size_t N>
std::array<double, N> numbers(const json& j, const char* key, std::array<double, N> fallback) {
  if (!j.contains(key)) return fallback;
  const json& a = j[key];
  if (!a.is_array() || a.size() != N)
    corrupt(std::string(key) + " is not an array of " + std::to_string(N) + " numbers");
  for (std::size_t i = 0; i < N; ++i) {
    if (!a[i].is_number()) corrupt(std::string(key) + " is not an array of numbers");
    fallback[i] = a[i].get<double>();
  }
  return fallback;
}

TextureWrap wrap_of(const json& t, const char* key) {
  const int code = static_cast<int>(number(t, key, 10497));
  if (code == 10497) return TextureWrap::Repeat;
  if (code == 33071) return TextureWrap::ClampToEdge;
  if (code == 33648) return TextureWrap::MirroredRepeat;
  invalid(std::string(key) + " " + std::to_string(code) + " is not a glTF wrap mode");
}

}  // namespace

std::vector<std::uint8_t> encode_material_chunk(const ScmMaterial& sm) {
  const Material& m = sm.material;
  for (double f : m.base_color_factor)
    if (!in_unit(f)) throw Error(ErrorCode::InvalidArgument, "material: a base colour factor is outside [0, 1]");
  if (!in_unit(m.metallic_factor) || !in_unit(m.roughness_factor))
    throw Error(ErrorCode::InvalidArgument, "material: the metallic or roughness factor is outside [0, 1]");
  for (double f : m.emissive_factor)
    if (!(std::isfinite(f) && f >= 0.0))
      throw Error(ErrorCode::InvalidArgument, "material: an emissive factor is negative");
  if (!(std::isfinite(m.alpha_cutoff) && m.alpha_cutoff >= 0.0))
    throw Error(ErrorCode::InvalidArgument, "material: the alpha cutoff is negative");
  if (sm.images.size() > kMaxMaterialImages)
    throw Error(ErrorCode::InvalidArgument, "material: more than " + std::to_string(kMaxMaterialImages) + " images");
  json j;
  if (!m.name.empty()) j["name"] = m.name;
  j["baseColorFactor"] = m.base_color_factor;
  j["metallicFactor"] = m.metallic_factor;
  j["roughnessFactor"] = m.roughness_factor;
  j["emissiveFactor"] = m.emissive_factor;
  j["alphaMode"] = alpha_name(m.alpha_mode);
  j["alphaCutoff"] = m.alpha_cutoff;
  j["doubleSided"] = m.double_sided;
  for (int i = 0; i < 5; ++i) {
    const TextureRef& t = *slot(m, i);
    if (!t.present()) continue;
    if (t.image >= static_cast<int>(sm.images.size()))
      throw Error(ErrorCode::InvalidArgument, std::string("material: ") + kSlots[i] + " names image " +
                                                  std::to_string(t.image) + " of " + std::to_string(sm.images.size()));
    json tj{{"image", t.image}, {"wrapS", wrap_code(t.wrap_s)}, {"wrapT", wrap_code(t.wrap_t)}};
    if (i == 2) tj["scale"] = t.scale;
    if (i == 3) tj["strength"] = t.scale;
    j[kSlots[i]] = tj;
  }
  json images = json::array();
  for (const ScmImageFile& image : sm.images) {
    if (image.mime_type != "image/png" && image.mime_type != "image/jpeg")
      throw Error(ErrorCode::InvalidArgument, "material: image type '" + image.mime_type + "' (PNG or JPEG only)");
    images.push_back({{"mimeType", image.mime_type}, {"byteLength", image.bytes.size()}});
  }
  j["images"] = images;
  const std::string text = j.dump();
  if (text.size() > kMaxMaterialJsonBytes) throw Error(ErrorCode::InvalidArgument, "material: description too long");
  Writer w;
  w.u32(static_cast<std::uint32_t>(text.size()));
  w.bytes.insert(w.bytes.end(), text.begin(), text.end());
  for (const ScmImageFile& image : sm.images) w.bytes.insert(w.bytes.end(), image.bytes.begin(), image.bytes.end());
  return w.bytes;
}

ScmMaterial decode_material_chunk(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size, "chunk 'mtrl'");
  const std::uint32_t json_bytes = r.u32();
  if (json_bytes == 0 || json_bytes > kMaxMaterialJsonBytes || json_bytes > r.left())
    corrupt("a description of " + std::to_string(json_bytes) + " bytes in a payload of " + std::to_string(size));
  const std::uint8_t* text = r.take(json_bytes);
  const json j = json::parse(text, text + json_bytes, nullptr, false);
  if (j.is_discarded() || !j.is_object()) corrupt("the description is not a JSON object");
  ScmMaterial sm;
  Material& m = sm.material;
  if (j.contains("name")) {
    if (!j["name"].is_string()) corrupt("name is not a string");
    m.name = j["name"].get<std::string>();
  }
  m.base_color_factor = numbers<4>(j, "baseColorFactor", m.base_color_factor);
  m.metallic_factor = number(j, "metallicFactor", 1.0);
  m.roughness_factor = number(j, "roughnessFactor", 1.0);
  m.emissive_factor = numbers<3>(j, "emissiveFactor", m.emissive_factor);
  m.alpha_cutoff = number(j, "alphaCutoff", 0.5);
  for (double f : m.base_color_factor)
    if (!in_unit(f)) invalid("a base colour factor is outside [0, 1]");
  if (!in_unit(m.metallic_factor) || !in_unit(m.roughness_factor))
    invalid("metallic or roughness factor outside [0, 1]");
  for (double f : m.emissive_factor)
    if (!(std::isfinite(f) && f >= 0.0)) invalid("an emissive factor is negative or not finite");
  if (!(std::isfinite(m.alpha_cutoff) && m.alpha_cutoff >= 0.0)) invalid("the alpha cutoff is negative or not finite");
  if (j.contains("alphaMode")) {
    const json& a = j["alphaMode"];
    if (a == "OPAQUE") m.alpha_mode = AlphaMode::Opaque;
    else if (a == "MASK") m.alpha_mode = AlphaMode::Mask;
    else if (a == "BLEND") m.alpha_mode = AlphaMode::Blend;
    else invalid("alphaMode is none of OPAQUE, MASK, BLEND");
  }
  if (j.contains("doubleSided")) {
    if (!j["doubleSided"].is_boolean()) corrupt("doubleSided is not a boolean");
    m.double_sided = j["doubleSided"].get<bool>();
  }
  if (!j.contains("images") || !j["images"].is_array()) corrupt("no images array");
  const json& images = j["images"];
  if (images.size() > kMaxMaterialImages) invalid("more than " + std::to_string(kMaxMaterialImages) + " images");
  for (const json& image : images) {
    if (!image.is_object() || !image.contains("mimeType") || !image["mimeType"].is_string() ||
        !image.contains("byteLength") || !image["byteLength"].is_number_unsigned())
      corrupt("an image entry without mimeType and byteLength");
    ScmImageFile file;
    file.mime_type = image["mimeType"].get<std::string>();
    if (file.mime_type != "image/png" && file.mime_type != "image/jpeg")
      invalid("image type '" + file.mime_type + "' (PNG or JPEG only)");
    const std::uint64_t n = image["byteLength"].get<std::uint64_t>();
    if (n > r.left()) corrupt("the images' byte lengths exceed the payload");
    const std::uint8_t* bytes = r.take(static_cast<std::size_t>(n));
    file.bytes.assign(bytes, bytes + n);
    sm.images.push_back(std::move(file));
  }
  if (r.left() != 0) corrupt(std::to_string(r.left()) + " bytes after the images");
  for (int i = 0; i < 5; ++i) {
    if (!j.contains(kSlots[i])) continue;
    const json& tj = j[kSlots[i]];
    if (!tj.is_object() || !tj.contains("image") || !tj["image"].is_number_integer())
      corrupt(std::string(kSlots[i]) + " without an image index");
    TextureRef& t = *slot(m, i);
    const std::int64_t image = tj["image"].get<std::int64_t>();
    if (image < 0 || image >= static_cast<std::int64_t>(sm.images.size()))
      invalid(std::string(kSlots[i]) + " names image " + std::to_string(image) + " of " +
              std::to_string(sm.images.size()));
    t.image = static_cast<int>(image);
    t.wrap_s = wrap_of(tj, "wrapS");
    t.wrap_t = wrap_of(tj, "wrapT");
    t.scale = number(tj, i == 3 ? "strength" : "scale", 1.0);
    if (!std::isfinite(t.scale)) invalid(std::string(kSlots[i]) + " scale is not finite");
  }
  return sm;
}

ScmMaterial make_scm_material(const Material& material, const std::vector<Image>& images) {
  ScmMaterial sm;
  sm.material = material;
  std::vector<int> renumber(images.size(), -1);
  for (int i = 0; i < 5; ++i) {
    TextureRef& t = *slot(sm.material, i);
    if (!t.present()) continue;
    if (t.image >= static_cast<int>(images.size()))
      throw Error(ErrorCode::InvalidArgument, std::string("material: ") + kSlots[i] + " names image " +
                                                  std::to_string(t.image) + " of " + std::to_string(images.size()));
    if (renumber[t.image] < 0) {
      renumber[t.image] = static_cast<int>(sm.images.size());
      sm.images.push_back({"image/png", encode_png(images[t.image])});
    }
    t.image = renumber[t.image];
    t.texcoord = 0;
  }
  return sm;
}

std::vector<Image> decode_scm_images(const ScmMaterial& sm) {
  static const char* names[] = {"base_color", "metallic_roughness", "normal", "occlusion", "emissive"};
  std::vector<Image> out;
  for (std::size_t i = 0; i < sm.images.size(); ++i)
    out.push_back(decode_image(sm.images[i].bytes, "material image " + std::to_string(i)));
  for (int i = 4; i >= 0; --i)
    if (slot(sm.material, i)->present()) out[slot(sm.material, i)->image].name = names[i];
  return out;
}

}  // namespace scm
