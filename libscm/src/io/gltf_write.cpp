// glTF 2.0 output: the JSON is built here with nlohmann-json and the binary
// buffer byte by byte, so that alignment, accessor bounds and the
// extensions (KHR_mesh_quantization, KHR_draco_mesh_compression, MSFT_lod)
// are exactly what the specification and the Khronos validator ask for.
//
// Layout: one buffer (the GLB BIN chunk, or NAME.bin beside a .gltf) with
// one bufferView per attribute, index list, Draco stream and PNG image,
// each starting on a 4-byte boundary. Images live in that buffer in .gltf
// too (bufferView + mimeType, no data URI): one code path, no base64 growth.
#include "scm/io/gltf_write.h"

#include "scm/core/error.h"
#include "scm/core/files.h"
#include "scm/io/image.h"

#include "io/vertex_streams.h"
#if SCM_WITH_DRACO
#include "io/draco_write.h"
#endif

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <utility>

namespace scm {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
              kFloat = 5126;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kLinear = 9729, kLinearMipmapLinear = 9987;

const char* const kQuantization = "KHR_mesh_quantization";
const char* const kDraco = "KHR_draco_mesh_compression";
const char* const kLod = "MSFT_lod";

[[noreturn]] void invalid(const std::string& message) { throw Error(ErrorCode::InvalidArgument, message); }

const char* accessor_type(int components) {
  switch (components) {
    case 1: return "SCALAR";
    case 2: return "VEC2";
    case 3: return "VEC3";
    default: return "VEC4";
  }
}

/// Little-endian bytes of an arithmetic value, whatever the host order.
template <typename T>
void append_le(std::vector<std::uint8_t>& out, T value) {
  using Bits = std::conditional_t<sizeof(T) == 1, std::uint8_t,
                                  std::conditional_t<sizeof(T) == 2, std::uint16_t, std::uint32_t>>;
  static_assert(sizeof(Bits) == sizeof(T));
  Bits bits;
  std::memcpy(&bits, &value, sizeof bits);
  for (std::size_t i = 0; i < sizeof bits; ++i) out.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
}

/// Vertex attribute elements must start on 4-byte boundaries: elements of
/// 3 or 6 bytes (int8 / int16 VEC3) are padded, and the view gets a stride.
template <typename T>
std::vector<std::uint8_t> pack_elements(const std::vector<T>& values, int components, int* stride) {
  const int element = components * static_cast<int>(sizeof(T));
  const int padded = (element + 3) / 4 * 4;
  *stride = padded == element ? 0 : padded;
  std::vector<std::uint8_t> bytes;
  bytes.reserve(values.size() / components * padded);
  for (std::size_t i = 0; i < values.size(); ++i) {
    append_le(bytes, values[i]);
    if ((i + 1) % components == 0) bytes.insert(bytes.end(), padded - element, 0);
  }
  return bytes;
}

/// The JSON document and its one binary buffer, growing together.
struct AssetBuilder {
  json doc = json::object();
  std::vector<std::uint8_t> bin;

  int add_view(const std::vector<std::uint8_t>& bytes, int target = 0, int stride = 0) {
    bin.resize((bin.size() + 3) / 4 * 4, 0);
    json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
    if (stride) view["byteStride"] = stride;
    if (target) view["target"] = target;
    bin.insert(bin.end(), bytes.begin(), bytes.end());
    return append("bufferViews", std::move(view));
  }
  int append(const char* array, json value) {
    json& a = doc[array];
    if (a.is_null()) a = json::array();
    a.push_back(std::move(value));
    return static_cast<int>(a.size()) - 1;
  }
  /// A vertex attribute accessor over a new view of `values`.
  template <typename T>
  int add_attribute(const std::vector<T>& values, int components, int component_type, bool normalized,
                    bool with_bounds) {
    int stride = 0;
    const std::vector<std::uint8_t> bytes = pack_elements(values, components, &stride);
    const int view = add_view(bytes, kArrayBuffer, stride);
    json accessor = {{"bufferView", view},
                     {"componentType", component_type},
                     {"count", values.size() / components},
                     {"type", accessor_type(components)}};
    if (normalized) accessor["normalized"] = true;
    if (with_bounds) {
      std::vector<double> lo(components, std::numeric_limits<double>::infinity()), hi(components, -lo[0]);
      for (std::size_t i = 0; i < values.size(); ++i) {
        lo[i % components] = std::min(lo[i % components], static_cast<double>(values[i]));
        hi[i % components] = std::max(hi[i % components], static_cast<double>(values[i]));
      }
      accessor["min"] = lo;
      accessor["max"] = hi;
    }
    return append("accessors", std::move(accessor));
  }
};

// ---------------------------------------------------------------------------
// KHR_mesh_quantization

/// The dequantization shared by every level (so every node has the same
/// transform): p = translation + scale * q, q the integer (not normalized)
/// on a grid of position_bits around the chain's bounding-box centre. The
/// scale is uniform so that normals need no correction.
struct PositionQuantization {
  std::array<double, 3> translation{};
  double half_extent = 1.0;  ///< the largest half side of the box
  int grid_max = 0;          ///< 2^(bits-1) - 1
  bool int8 = false;
  double node_scale() const { return half_extent / grid_max; }
};

PositionQuantization position_quantization(const std::vector<VertexStreams>& levels, int bits) {
  std::array<double, 3> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (const VertexStreams& s : levels) {
    const ComponentRange r = component_range(s.positions, 3);
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], r.min[k]), hi[k] = std::max(hi[k], r.max[k]);
  }
  PositionQuantization q;
  double half = 0;
  for (int k = 0; k < 3; ++k) {
    q.translation[k] = 0.5 * (lo[k] + hi[k]);
    half = std::max(half, 0.5 * (hi[k] - lo[k]));
  }
  q.half_extent = half > 0 ? half : 1.0;
  q.grid_max = (1 << (bits - 1)) - 1;
  q.int8 = bits <= 8;
  return q;
}

template <typename T>
std::vector<T> quantize_positions(const std::vector<float>& positions, const PositionQuantization& q) {
  std::vector<T> out(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double v = std::round((positions[i] - q.translation[i % 3]) / q.half_extent * q.grid_max);
    out[i] = static_cast<T>(std::clamp(v, -static_cast<double>(q.grid_max), static_cast<double>(q.grid_max)));
  }
  return out;
}

/// Unit vectors (and tangents' w) as normalized int8.
std::vector<std::int8_t> quantize_snorm8(const std::vector<float>& values) {
  std::vector<std::int8_t> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    out[i] = static_cast<std::int8_t>(std::clamp(std::round(values[i] * 127.0), -127.0, 127.0));
  return out;
}

template <typename T>
std::vector<T> quantize_unorm(const std::vector<float>& values) {
  const double top = std::numeric_limits<T>::max();
  std::vector<T> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    out[i] = static_cast<T>(std::clamp(std::round(values[i] * top), 0.0, top));
  return out;
}

bool all_in_unit_range(const std::vector<float>& values) {
  return std::all_of(values.begin(), values.end(), [](float v) { return v >= 0.0f && v <= 1.0f; });
}

// ---------------------------------------------------------------------------
// Primitives

void add_indices(AssetBuilder& asset, const VertexStreams& s, json& primitive) {
  // u16 while no index can be 65535, the primitive-restart value glTF forbids.
  std::vector<std::uint8_t> bytes;
  int component_type = kUnsignedInt;
  if (s.vertex_count() <= 65535) {
    component_type = kUnsignedShort;
    for (std::uint32_t i : s.indices) append_le(bytes, static_cast<std::uint16_t>(i));
  } else {
    for (std::uint32_t i : s.indices) append_le(bytes, i);
  }
  const int view = asset.add_view(bytes, kElementArrayBuffer);
  primitive["indices"] = asset.append(
      "accessors",
      {{"bufferView", view}, {"componentType", component_type}, {"count", s.indices.size()}, {"type", "SCALAR"}});
}

json plain_primitive(AssetBuilder& asset, const VertexStreams& s, const GltfWriteOptions& options,
                     const PositionQuantization* quantization) {
  json primitive = json::object();
  json& attributes = primitive["attributes"];
  if (quantization) {
    attributes["POSITION"] =
        quantization->int8
            ? asset.add_attribute(quantize_positions<std::int8_t>(s.positions, *quantization), 3, kByte, false, true)
            : asset.add_attribute(quantize_positions<std::int16_t>(s.positions, *quantization), 3, kShort, false, true);
  } else {
    attributes["POSITION"] = asset.add_attribute(s.positions, 3, kFloat, false, true);
  }
  if (!s.normals.empty())
    attributes["NORMAL"] = quantization ? asset.add_attribute(quantize_snorm8(s.normals), 3, kByte, true, false)
                                        : asset.add_attribute(s.normals, 3, kFloat, false, false);
  if (!s.tangents.empty())
    attributes["TANGENT"] = quantization ? asset.add_attribute(quantize_snorm8(s.tangents), 4, kByte, true, false)
                                         : asset.add_attribute(s.tangents, 4, kFloat, false, false);
  if (!s.texcoords.empty()) {
    // Normalized uint16 covers [0, 1] only; coordinates outside it (tiling
    // textures) stay float, which KHR_mesh_quantization also allows.
    const bool unorm = quantization && all_in_unit_range(s.texcoords);
    attributes["TEXCOORD_0"] =
        unorm ? asset.add_attribute(quantize_unorm<std::uint16_t>(s.texcoords), 2, kUnsignedShort, true, false)
              : asset.add_attribute(s.texcoords, 2, kFloat, false, false);
  }
  if (!s.colors.empty()) {
    if (!quantization) attributes["COLOR_0"] = asset.add_attribute(s.colors, 4, kFloat, false, false);
    else if (options.color_bits <= 8)
      attributes["COLOR_0"] =
          asset.add_attribute(quantize_unorm<std::uint8_t>(s.colors), 4, kUnsignedByte, true, false);
    else
      attributes["COLOR_0"] =
          asset.add_attribute(quantize_unorm<std::uint16_t>(s.colors), 4, kUnsignedShort, true, false);
  }
  add_indices(asset, s, primitive);
  return primitive;
}

#if SCM_WITH_DRACO
/// A KHR_draco_mesh_compression primitive: the accessors carry count, type
/// and bounds of the decoded data but no bufferView (no uncompressed
/// fallback: the extension is required).
json draco_primitive(AssetBuilder& asset, const VertexStreams& s, const GltfWriteOptions& options) {
  const DracoPrimitive d = encode_draco_primitive(s, options, false);
  const int view = asset.add_view(d.bytes);
  json primitive = json::object();
  json& attributes = primitive["attributes"];
  json ids = json::object();
  auto accessor = [&](const char* semantic, int id, int components, const ComponentRange* range) {
    if (id < 0) return;
    json a = {{"componentType", kFloat}, {"count", d.point_count}, {"type", accessor_type(components)}};
    if (range) a["min"] = range->min, a["max"] = range->max;
    attributes[semantic] = asset.append("accessors", std::move(a));
    ids[semantic] = id;
  };
  accessor("POSITION", d.position_id, 3, &d.positions);
  accessor("NORMAL", d.normal_id, 3, nullptr);
  accessor("TANGENT", d.tangent_id, 4, nullptr);
  accessor("TEXCOORD_0", d.texcoord_id, 2, nullptr);
  accessor("COLOR_0", d.color_id, 4, nullptr);
  primitive["indices"] =
      asset.append("accessors", {{"componentType", d.point_count <= 65535 ? kUnsignedShort : kUnsignedInt},
                                 {"count", 3 * d.triangle_count},
                                 {"type", "SCALAR"}});
  primitive["extensions"][kDraco] = {{"bufferView", view}, {"attributes", ids}};
  return primitive;
}
#endif

// ---------------------------------------------------------------------------
// Material, textures, samplers, images

int wrap_code(TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::ClampToEdge: return 33071;
    case TextureWrap::MirroredRepeat: return 33648;
    default: return 10497;
  }
}

/// Creates glTF textures, samplers and images on first use, once each.
class TextureTable {
 public:
  TextureTable(AssetBuilder& asset, const std::vector<Image>& images) : asset_(asset), images_(images) {}

  json texture_info(const TextureRef& ref, const char* slot) {
    if (ref.image < 0 || static_cast<std::size_t>(ref.image) >= images_.size())
      invalid(std::string("the material's ") + slot + " texture refers to image " + std::to_string(ref.image) + " of " +
              std::to_string(images_.size()) + ": pass the images the material was made with");
    if (ref.texcoord != 0)
      invalid(std::string("the material's ") + slot + " texture uses TEXCOORD_" + std::to_string(ref.texcoord) +
              ", but only TEXCOORD_0 is written: bake it to set 0");
    const std::pair<int, int> key(image(ref.image), sampler(ref));
    auto found = textures_.find(key);
    if (found == textures_.end())
      found = textures_.emplace(key, asset_.append("textures", {{"sampler", key.second}, {"source", key.first}})).first;
    return {{"index", found->second}};
  }

 private:
  int image(int index) {
    auto found = images_done_.find(index);
    if (found != images_done_.end()) return found->second;
    const Image& img = images_[index];
    if (img.empty()) invalid("image " + std::to_string(index) + " '" + img.name + "' is empty");
    json entry = {{"bufferView", asset_.add_view(encode_png(img))}, {"mimeType", "image/png"}};
    if (!img.name.empty()) entry["name"] = img.name;
    return images_done_[index] = asset_.append("images", std::move(entry));
  }
  int sampler(const TextureRef& ref) {
    const std::pair<int, int> key(wrap_code(ref.wrap_s), wrap_code(ref.wrap_t));
    auto found = samplers_.find(key);
    if (found != samplers_.end()) return found->second;
    return samplers_[key] = asset_.append("samplers", {{"magFilter", kLinear},
                                                       {"minFilter", kLinearMipmapLinear},
                                                       {"wrapS", key.first},
                                                       {"wrapT", key.second}});
  }

  AssetBuilder& asset_;
  const std::vector<Image>& images_;
  std::map<int, int> images_done_;
  std::map<std::pair<int, int>, int> samplers_, textures_;
};

bool finite_in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

json material_json(const Material& m, TextureTable& textures) {
  for (double c : m.base_color_factor)
    if (!finite_in(c, 0, 1)) invalid("the material's base colour factor has a component outside [0, 1]");
  if (!finite_in(m.metallic_factor, 0, 1) || !finite_in(m.roughness_factor, 0, 1))
    invalid("the material's metallic and roughness factors must be in [0, 1]");
  for (double c : m.emissive_factor)
    if (!finite_in(c, 0, 1)) invalid("the material's emissive factor has a component outside [0, 1]");
  json pbr = {{"baseColorFactor", m.base_color_factor},
              {"metallicFactor", m.metallic_factor},
              {"roughnessFactor", m.roughness_factor}};
  if (m.base_color.present()) pbr["baseColorTexture"] = textures.texture_info(m.base_color, "base colour");
  if (m.metallic_roughness.present())
    pbr["metallicRoughnessTexture"] = textures.texture_info(m.metallic_roughness, "metallic-roughness");
  json out = {{"pbrMetallicRoughness", pbr}, {"doubleSided", m.double_sided}};
  if (!m.name.empty()) out["name"] = m.name;
  if (m.normal.present()) {
    out["normalTexture"] = textures.texture_info(m.normal, "normal");
    out["normalTexture"]["scale"] = m.normal.scale;
  }
  if (m.occlusion.present()) {
    if (!finite_in(m.occlusion.scale, 0, 1)) invalid("the occlusion texture's strength must be in [0, 1]");
    out["occlusionTexture"] = textures.texture_info(m.occlusion, "occlusion");
    out["occlusionTexture"]["strength"] = m.occlusion.scale;
  }
  if (m.emissive.present()) out["emissiveTexture"] = textures.texture_info(m.emissive, "emissive");
  if (m.emissive_factor != std::array<double, 3>{{0, 0, 0}}) out["emissiveFactor"] = m.emissive_factor;
  switch (m.alpha_mode) {
    case AlphaMode::Opaque: out["alphaMode"] = "OPAQUE"; break;
    case AlphaMode::Blend: out["alphaMode"] = "BLEND"; break;
    case AlphaMode::Mask:
      // alphaCutoff only here: the validator warns about it in other modes.
      if (!std::isfinite(m.alpha_cutoff) || m.alpha_cutoff < 0) invalid("the material's alpha cutoff must be >= 0");
      out["alphaMode"] = "MASK";
      out["alphaCutoff"] = m.alpha_cutoff;
      break;
  }
  return out;
}

// ---------------------------------------------------------------------------
// Files

/// RFC 3986 percent-encoding of a file name for a relative URI.
std::string uri_of_file_name(const std::string& name) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      out.push_back(static_cast<char>(c));
    } else {
      out.push_back('%');
      out.push_back(hex[c >> 4]);
      out.push_back(hex[c & 15]);
    }
  }
  return out;
}

std::vector<std::uint8_t> glb_bytes(const std::string& json_text, const std::vector<std::uint8_t>& bin) {
  std::vector<std::uint8_t> json_chunk(json_text.begin(), json_text.end());
  json_chunk.resize((json_chunk.size() + 3) / 4 * 4, ' ');  // JSON is padded with spaces, BIN with zeros
  std::vector<std::uint8_t> bin_chunk = bin;
  bin_chunk.resize((bin_chunk.size() + 3) / 4 * 4, 0);
  const std::size_t total = 12 + 8 + json_chunk.size() + (bin_chunk.empty() ? 0 : 8 + bin_chunk.size());
  if (total > std::numeric_limits<std::uint32_t>::max())
    invalid("the asset would have " + std::to_string(total) + " bytes, more than GLB's 4 GiB: write .gltf");
  std::vector<std::uint8_t> out;
  out.reserve(total);
  append_le(out, std::uint32_t{0x46546C67});  // "glTF"
  append_le(out, std::uint32_t{2});
  append_le(out, static_cast<std::uint32_t>(total));
  append_le(out, static_cast<std::uint32_t>(json_chunk.size()));
  append_le(out, std::uint32_t{0x4E4F534A});  // "JSON"
  out.insert(out.end(), json_chunk.begin(), json_chunk.end());
  if (!bin_chunk.empty()) {
    append_le(out, static_cast<std::uint32_t>(bin_chunk.size()));
    append_le(out, std::uint32_t{0x004E4942});  // "BIN\0"
    out.insert(out.end(), bin_chunk.begin(), bin_chunk.end());
  }
  return out;
}

void check_screen_coverage(const std::vector<LodMesh>& levels) {
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const double c = levels[l].screen_coverage;
    if (!finite_in(c, 0, 1))
      invalid("level " + std::to_string(l) + " has screen_coverage " + std::to_string(c) + ", outside [0, 1]");
    if (l > 0 && c > levels[l - 1].screen_coverage)
      invalid("level " + std::to_string(l) + "'s screen_coverage " + std::to_string(c) + " is above level " +
              std::to_string(l - 1) + "'s " + std::to_string(levels[l - 1].screen_coverage) +
              ": coverages must not increase along the chain (screen_coverage_from_errors gives such values)");
  }
}

}  // namespace

void check_gltf_write_options(const GltfWriteOptions& o) {
  if (o.quantize && o.draco) invalid("quantize and draco exclude each other: Draco quantizes by itself, choose one");
  auto bits = [](const char* name, int value, int lo, int hi, const char* why) {
    if (value < lo || value > hi)
      invalid(std::string(name) + " = " + std::to_string(value) + " is outside [" + std::to_string(lo) + ", " +
              std::to_string(hi) + "]" + why);
  };
  bits("position_bits", o.position_bits, 1, 30, "");
  bits("texcoord_bits", o.texcoord_bits, 1, 30, "");
  bits("normal_bits", o.normal_bits, 2, 30, " (Draco's octahedral normals need 2 or more)");
  bits("color_bits", o.color_bits, 1, 30, "");
  if (o.quantize) bits("position_bits", o.position_bits, 2, 16, " (KHR_mesh_quantization stores int8 or int16)");
  if (o.draco_speed < 0 || o.draco_speed > 10)
    invalid("draco_speed = " + std::to_string(o.draco_speed) + " is outside [0, 10]");
}

void write_gltf(const std::string& path, const std::vector<LodMesh>& levels, const Material* material,
                const std::vector<Image>& images, const GltfWriteOptions& options) {
  check_gltf_write_options(options);
  const std::string ext = file_extension(path);
  if (ext != "gltf" && ext != "glb")
    throw Error(ErrorCode::Io, path + ": write_gltf writes .gltf or .glb: give the file one of these extensions");
  if (levels.empty()) invalid(path + ": no level of detail to write");
#if !SCM_WITH_DRACO
  if (options.draco) invalid("this build of libscm has no Draco: rebuild with libdraco-dev, or write without draco");
#endif
  if (levels.size() > 1) check_screen_coverage(levels);

  const bool tangents = material && material->normal.present();
  std::vector<VertexStreams> streams;
  for (std::size_t l = 0; l < levels.size(); ++l)
    streams.push_back(make_vertex_streams(levels[l], tangents, path + ": level " + std::to_string(l)));

  AssetBuilder asset;
  asset.doc["asset"] = {{"version", "2.0"}, {"generator", options.generator}};
  std::vector<std::string> used, required;
  PositionQuantization quantization;
  if (options.quantize) {
    quantization = position_quantization(streams, options.position_bits);
    used.push_back(kQuantization);
    required.push_back(kQuantization);
  }
  if (options.draco) used.push_back(kDraco), required.push_back(kDraco);
  if (levels.size() > 1) used.push_back(kLod);

  if (material) {
    TextureTable textures(asset, images);
    asset.append("materials", material_json(*material, textures));
  }
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const std::string name = levels[l].name.empty() ? "LOD" + std::to_string(l) : levels[l].name;
    json primitive;
#if SCM_WITH_DRACO
    if (options.draco) primitive = draco_primitive(asset, streams[l], options);
#endif
    if (!options.draco)
      primitive = plain_primitive(asset, streams[l], options, options.quantize ? &quantization : nullptr);
    if (material) primitive["material"] = 0;
    const int mesh = asset.append("meshes", {{"name", name}, {"primitives", json::array({primitive})}});
    json node = {{"name", name}, {"mesh", mesh}};
    if (options.quantize) {
      node["translation"] = quantization.translation;
      const double s = quantization.node_scale();
      node["scale"] = {s, s, s};
    }
    asset.append("nodes", std::move(node));
  }
  if (levels.size() > 1) {
    json ids = json::array(), coverage = json::array();
    for (std::size_t l = 0; l < levels.size(); ++l) {
      if (l > 0) ids.push_back(l);
      coverage.push_back(levels[l].screen_coverage);
    }
    asset.doc["nodes"][0]["extensions"][kLod] = {{"ids", ids}};
    asset.doc["nodes"][0]["extras"]["MSFT_screencoverage"] = coverage;
  }
  asset.doc["scenes"] = json::array({json{{"nodes", json::array({0})}}});
  asset.doc["scene"] = 0;
  if (!used.empty()) asset.doc["extensionsUsed"] = used;
  if (!required.empty()) asset.doc["extensionsRequired"] = required;

  asset.bin.resize((asset.bin.size() + 3) / 4 * 4, 0);
  json buffer = {{"byteLength", asset.bin.size()}};
  if (ext == "glb") {
    asset.doc["buffers"] = json::array({buffer});
    // Names that are not UTF-8 get U+FFFD instead of failing the write.
    write_file_atomically(path, glb_bytes(asset.doc.dump(-1, ' ', false, json::error_handler_t::replace), asset.bin));
    return;
  }
  // .gltf: NAME.bin first, then the JSON that refers to it; a failure of the
  // second takes the first away again.
  const fs::path bin_path = fs::path(path).replace_extension(".bin");
  buffer["uri"] = uri_of_file_name(bin_path.filename().string());
  asset.doc["buffers"] = json::array({buffer});
  const std::string text = asset.doc.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
  write_file_atomically(bin_path.string(), asset.bin);
  try {
    write_file_atomically(path, std::vector<std::uint8_t>(text.begin(), text.end()));
  } catch (...) {
    std::error_code ignored;
    fs::remove(bin_path, ignored);
    throw;
  }
}

}  // namespace scm
