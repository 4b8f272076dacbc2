#include "gltf_draco_json.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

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


// Where the JSON is in a glTF file's bytes (all of them, or a GLB's JSON
// chunk), and where the GLB's declared length ends; false for a GLB whose
// header does not hold together (tinygltf says what is wrong).
bool find_json(const std::string& bytes, bool binary, std::size_t& json_start, std::size_t& json_length,
               std::size_t& end) {
  json_start = 0, json_length = bytes.size(), end = bytes.size();
  if (!binary) return true;
  // 12-byte header, then the JSON chunk: length, type, data.
  if (bytes.size() < 20 || le32(bytes, 16) != 0x4E4F534Au) return false;
  json_start = 20;
  json_length = le32(bytes, 12);
  if (json_length > bytes.size() - json_start) return false;
  end = std::min<std::size_t>(le32(bytes, 8), bytes.size());  // the declared length
  return end >= json_start + json_length;
}

// A URI as tinygltf 2.7 decodes it before looking for the file: '+' is a
// space, '%' and two characters a byte (hexadecimal digits or not).
std::string url_decoded(const std::string& uri) {
  auto value = [](char c) {
    return c >= '0' && c <= '9'   ? c - '0'
           : c >= 'a' && c <= 'f' ? c - 'a' + 10
           : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                  : 0;
  };
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') out.push_back(' ');
    else if (uri[i] == '%' && i + 2 < uri.size()) {
      out.push_back(static_cast<char>(16 * value(uri[i + 1]) + value(uri[i + 2])));
      i += 2;
    } else out.push_back(uri[i]);
  }
  return out;
}

}  // namespace

std::vector<std::string> external_files(const std::string& bytes, bool binary) {
  std::size_t json_start, json_length, end;
  if (!find_json(bytes, binary, json_start, json_length, end)) return {};
  const json document =
      json::parse(bytes.begin() + json_start, bytes.begin() + json_start + json_length, nullptr, false);
  std::vector<std::string> files;
  if (!document.is_object()) return files;
  for (const char* list : {"buffers", "images"}) {
    const auto it = document.find(list);
    if (it == document.end() || !it->is_array()) continue;
    for (const json& item : *it) {
      if (!item.is_object()) continue;
      const auto uri = item.find("uri");
      if (uri == item.end() || !uri->is_string()) continue;
      // Every one, also a data: URI (tinygltf reads one of a prefix it does
      // not know as a file name): a name that is no file is not read.
      const std::string text = uri->get<std::string>();
      files.push_back(text);
      files.push_back(url_decoded(text));
    }
  }
  return files;
}

std::string without_draco_only_indices(const std::string& bytes, bool binary) {
  if (bytes.find("KHR_draco_mesh_compression") == std::string::npos) return bytes;
  std::size_t json_start, json_length, end;
  if (!find_json(bytes, binary, json_start, json_length, end)) return bytes;
  json document = json::parse(bytes.begin() + json_start, bytes.begin() + json_start + json_length, nullptr, false);
  if (document.is_discarded() || !remove_draco_only_indices(document)) return bytes;
  std::string text;
  try {
    text = document.dump();
  } catch (const std::exception&) {
    return bytes;  // e.g. a string that is not UTF-8: tinygltf will say what is wrong
  }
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
