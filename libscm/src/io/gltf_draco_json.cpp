#include "gltf_draco_json.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>

namespace scm::io_detail::gltf {

namespace {

using nlohmann::json;

std::uint32_t le32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

void append_le32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

/// Removes the Draco-only `indices` from `document`; true when it removed any.
bool remove_draco_only_indices(json& document) {
  if (!document.is_object() || !document.contains("meshes") || !document["meshes"].is_array()) return false;
  const json* accessors = document.contains("accessors") ? &document["accessors"] : nullptr;
  auto has_buffer_view = [&](const json& index) {
    if (!accessors || !accessors->is_array() || !index.is_number_integer()) return true;  // tinygltf judges it
    const auto i = index.get<long long>();
    if (i < 0 || static_cast<std::size_t>(i) >= accessors->size()) return true;
    const json& accessor = (*accessors)[static_cast<std::size_t>(i)];
    return !accessor.is_object() || accessor.contains("bufferView");
  };
  bool changed = false;
  for (json& mesh : document["meshes"]) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (json& primitive : mesh["primitives"]) {
      if (!primitive.is_object() || !primitive.contains("indices") || !primitive.contains("extensions")) continue;
      const json& extensions = primitive["extensions"];
      if (!extensions.is_object() || !extensions.contains("KHR_draco_mesh_compression")) continue;
      if (has_buffer_view(primitive["indices"])) continue;
      primitive.erase("indices");
      changed = true;
    }
  }
  return changed;
}

}  // namespace

std::string without_draco_only_indices(const std::string& bytes, bool binary) {
  if (bytes.find("KHR_draco_mesh_compression") == std::string::npos) return bytes;
  std::size_t json_start = 0, json_length = bytes.size(), end = bytes.size();
  if (binary) {
    // 12-byte header, then the JSON chunk: length, type, data.
    if (bytes.size() < 20 || le32(bytes, 16) != 0x4E4F534Au) return bytes;
    json_start = 20;
    json_length = le32(bytes, 12);
    if (json_length > bytes.size() - json_start) return bytes;
    end = std::min<std::size_t>(le32(bytes, 8), bytes.size());  // the declared length
    if (end < json_start + json_length) return bytes;
  }
  json document = json::parse(bytes.begin() + json_start, bytes.begin() + json_start + json_length, nullptr, false);
  if (document.is_discarded() || !remove_draco_only_indices(document)) return bytes;
  std::string text = document.dump();
  if (!binary) return text;
  while (text.size() % 4 != 0) text.push_back(' ');  // GLB chunks are 4-byte aligned, JSON padded with spaces
  const std::string rest = bytes.substr(json_start + json_length, end - json_start - json_length);
  std::string out = bytes.substr(0, 8);  // magic, version
  append_le32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + rest.size()));
  append_le32(out, static_cast<std::uint32_t>(text.size()));
  append_le32(out, 0x4E4F534Au);  // "JSON"
  out += text;
  out += rest;
  return out;
}

}  // namespace scm::io_detail::gltf
