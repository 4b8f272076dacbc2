// read_gltf: tinygltf parses the file (JSON, GLB chunks, buffers, data
// URIs); everything it leaves unchecked - accessor ranges, indices, node
// hierarchy, extensions - is checked here before use.
#include "scm/io/gltf_read.h"

#include "corner_mesh.h"
#include "draco_decode.h"
#include "gltf_accessor.h"
#include "gltf_draco_json.h"
#include "gltf_material.h"
#include "gltf_scene.h"
#include "readers.h"
#include "scm/core/error.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <utility>

namespace scm {

namespace {

namespace gltf = io_detail::gltf;
using io_detail::StoredPrimitive;
using io_detail::TakenPrimitive;
using io_detail::throw_io;

const char* const kDraco = "KHR_draco_mesh_compression";
const char* const kQuantization = "KHR_mesh_quantization";

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  std::replace(text.begin(), text.end(), '\n', ';');
  return text;
}

std::uint32_t le32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

/// Parses the file with tinygltf (GLB when it starts with the GLB magic,
/// else JSON); its warnings go to `warnings`.
tinygltf::Model load_model(const std::string& path, const ReadLimits& limits, std::vector<std::string>& warnings) {
  const std::string bytes = io_detail::load_mesh_file(path, limits.max_bytes);
  const bool binary = bytes.compare(0, 4, "glTF") == 0;
  if (binary) {
    if (bytes.size() < 20)
      throw_io(path, "truncated GLB: " + std::to_string(bytes.size()) + " bytes, no room for a header");
    const std::uint32_t declared = le32(bytes, 8);
    if (declared > bytes.size())
      throw_io(path, "truncated GLB: its header declares " + std::to_string(declared) + " bytes, the file has " +
                         std::to_string(bytes.size()));
  } else {
    const std::size_t first = bytes.find_first_not_of(" \t\r\n");
    if (first == std::string::npos || bytes[first] != '{')
      throw_io(path, "not a glTF file: neither binary glTF (no 'glTF' magic) nor JSON");
  }
  const std::string prepared = gltf::without_draco_only_indices(bytes, binary);
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  loader.SetImageLoader(&gltf::keep_encoded_image, &model);
  std::string err, warn;
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  // The buffer and image files it names, each within the byte limit, before tinygltf reads them.
  // tinygltf looks beside the file (its folder and the name joined as
  // strings, also for an absolute name) and then in the current folder.
  for (const std::string& file : gltf::external_files(bytes, binary))
    for (const std::string& candidate : {base_dir + "/" + file, file}) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(candidate, ec)) io_detail::check_file_size(candidate, limits.max_bytes);
    }
  bool ok = false;
  try {
    const auto* data = reinterpret_cast<const unsigned char*>(prepared.data());
    const auto size = static_cast<unsigned int>(prepared.size());
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, data, size, base_dir)
                : loader.LoadASCIIFromString(&model, &err, &warn, prepared.data(), size, base_dir);
  } catch (const std::exception& e) {
    err += e.what();
  }
  if (!ok)
    throw_io(path, std::string(binary ? "not a valid binary glTF (GLB)" : "not a valid glTF file") +
                       ": tinygltf says: " + (err.empty() ? "(no message)" : trimmed(err)) +
                       (warn.empty() ? "" : "; warnings: " + trimmed(warn)));
  for (std::size_t start = 0; start < warn.size();) {
    std::size_t end = warn.find('\n', start);
    if (end == std::string::npos) end = warn.size();
    if (end > start) warnings.push_back("tinygltf: " + warn.substr(start, end - start));
    start = end + 1;
  }
  return model;
}

/// Refuses required extensions this reader does not implement; names the
/// optional ones it ignores.
void check_extensions(const tinygltf::Model& model, const std::string& path, std::vector<std::string>& warnings) {
  std::vector<std::string> unsupported;
  for (const std::string& e : model.extensionsRequired) {
    if (e == kQuantization) continue;
    if (e == kDraco && io_detail::draco_available()) continue;
    unsupported.push_back(e);
  }
  if (!unsupported.empty()) {
    std::string list;
    for (const std::string& e : unsupported) list += (list.empty() ? "" : ", ") + e;
    const bool only_draco = unsupported.size() == 1 && unsupported[0] == kDraco;
    throw_io(path, only_draco ? std::string("requires ") + kDraco + ", but " + io_detail::no_draco_reason()
                              : "requires extensions this reader does not support: " + list);
  }
  for (const std::string& e : model.extensionsUsed)
    if (e != kQuantization && e != kDraco) warnings.push_back("extension " + e + " is not supported: ignored");
}

std::string mesh_label(const tinygltf::Model& model, int mesh) {
  const std::string& name = model.meshes[mesh].name;
  return "mesh " + std::to_string(mesh) + (name.empty() ? "" : " '" + name + "'");
}

std::string primitive_label(const tinygltf::Model& model, int mesh, int primitive) {
  return "primitive " + std::to_string(primitive) + " of " + mesh_label(model, mesh);
}

const char* mode_name(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS: return "POINTS";
    case TINYGLTF_MODE_LINE: return "LINES";
    case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP: return "LINE_STRIP";
    case TINYGLTF_MODE_TRIANGLES: return "TRIANGLES";
    case TINYGLTF_MODE_TRIANGLE_STRIP: return "TRIANGLE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_FAN: return "TRIANGLE_FAN";
    default: return "an unknown mode";
  }
}

bool is_triangle_mode(int mode) {
  return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP || mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

/// Triangles from a primitive's index sequence. Strips alternate winding
/// (glTF: triangle i is v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]) and fans
/// turn about v[0]; their triangles with a repeated index are the joints
/// that stitch strips together, not faces, and are dropped.
std::vector<Triangle> triangles_of(const std::vector<std::uint32_t>& v, int mode, std::string* remainder) {
  std::vector<Triangle> out;
  auto t = [&](std::size_t a, std::size_t b, std::size_t c) {
    return Triangle{static_cast<int>(v[a]), static_cast<int>(v[b]), static_cast<int>(v[c])};
  };
  auto degenerate = [](const Triangle& x) { return x[0] == x[1] || x[1] == x[2] || x[0] == x[2]; };
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    out.reserve(v.size() / 3);
    for (std::size_t i = 0; i + 2 < v.size(); i += 3) out.push_back(t(i, i + 1, i + 2));
    if (v.size() % 3 != 0 && remainder)
      *remainder = std::to_string(v.size() % 3) + " indices after the last whole triangle are ignored";
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (std::size_t i = 0; i + 2 < v.size(); ++i) {
      const Triangle x = i % 2 == 0 ? t(i, i + 1, i + 2) : t(i, i + 2, i + 1);
      if (!degenerate(x)) out.push_back(x);
    }
  } else {
    for (std::size_t i = 0; i + 2 < v.size(); ++i) {
      const Triangle x = t(i + 1, i + 2, 0);
      if (!degenerate(x)) out.push_back(x);
    }
  }
  return out;
}

/// The attributes of a primitive that are stored in accessors (all of them,
/// or those its Draco stream does not hold), checked to have one value per
/// vertex.
void read_accessor_attributes(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                              const std::set<std::string>& skip, const std::string& label, const std::string& path,
                              StoredPrimitive& out) {
  std::size_t vertices = out.positions.size();
  // POSITION first: the others are checked against its count.
  std::vector<std::pair<std::string, int>> attributes(primitive.attributes.begin(), primitive.attributes.end());
  std::stable_partition(attributes.begin(), attributes.end(), [](const auto& a) { return a.first == "POSITION"; });
  for (const auto& [semantic, accessor] : attributes) {
    if (skip.count(semantic)) continue;
    const bool known =
        semantic == "POSITION" || semantic == "NORMAL" || semantic == "COLOR_0" || semantic.rfind("TEXCOORD_", 0) == 0;
    if (!known) continue;  // TANGENT, JOINTS_n, WEIGHTS_n, custom: not part of RawMesh
    const std::string role = semantic + " of " + label;
    // The count is checked before the values are read (and allocated).
    const bool sets_count = semantic == "POSITION" && out.positions.empty();
    const bool exists = accessor >= 0 && static_cast<std::size_t>(accessor) < model.accessors.size();
    if (!sets_count && exists && model.accessors[accessor].count != vertices)
      throw_io(path, "accessor " + std::to_string(accessor) + " (" + role + ") has " +
                         std::to_string(model.accessors[accessor].count) + " elements, but the primitive has " +
                         std::to_string(vertices) + " vertices");
    const gltf::AccessorValues values = gltf::read_accessor(model, accessor, role, path);
    if (sets_count) vertices = values.count;
    std::string problem;
    if (!io_detail::store_attribute(out, semantic, values.count, values.components, values.values, &problem))
      throw_io(path, "accessor " + std::to_string(accessor) + " (" + role + "): " + problem);
  }
}

/// The Draco stream of a KHR_draco_mesh_compression primitive, decoded; its
/// other attributes come from their accessors.
StoredPrimitive read_draco_primitive(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                                     const tinygltf::Value& extension, const std::string& label,
                                     const std::string& path) {
  const std::string what = path + ": " + label + " (" + kDraco + ")";
  if (!extension.IsObject() || !extension.Get("bufferView").IsInt() || !extension.Get("attributes").IsObject())
    throw Error(ErrorCode::Io, what + ": the extension needs a bufferView and an attributes object");
  const int view = extension.Get("bufferView").GetNumberAsInt();
  if (view < 0 || static_cast<std::size_t>(view) >= model.bufferViews.size())
    throw Error(ErrorCode::Io, what + ": bufferView " + std::to_string(view) + " does not exist");
  const std::size_t length = model.bufferViews[view].byteLength;
  const std::uint8_t* bytes = gltf::buffer_view_bytes(model, view, 0, length, label + " (Draco stream)", path);
  std::vector<io_detail::DracoAttributeRequest> requests;
  std::set<std::string> compressed;
  const tinygltf::Value& ids = extension.Get("attributes");
  for (const std::string& semantic : ids.Keys()) {
    if (!ids.Get(semantic).IsInt()) throw Error(ErrorCode::Io, what + ": attribute " + semantic + " has no integer id");
    io_detail::DracoAttributeRequest request{semantic, ids.Get(semantic).GetNumberAsInt(), false};
    auto accessor = primitive.attributes.find(semantic);
    if (accessor != primitive.attributes.end() && accessor->second >= 0 &&
        static_cast<std::size_t>(accessor->second) < model.accessors.size())
      request.normalized = model.accessors[accessor->second].normalized;
    requests.push_back(request);
    compressed.insert(semantic);
  }
  StoredPrimitive out = io_detail::decode_draco_primitive(bytes, length, requests, what);
  read_accessor_attributes(model, primitive, compressed, label, path, out);
  return out;
}

/// A primitive's vertices and triangles, in mesh space; `from_draco` says
/// whether they came from its Draco stream (not from an uncompressed fallback).
StoredPrimitive read_primitive(const tinygltf::Model& model, int mesh, int index, const std::string& path,
                               std::vector<std::string>& warnings, bool& from_draco) {
  const tinygltf::Primitive& primitive = model.meshes[mesh].primitives[index];
  const std::string label = primitive_label(model, mesh, index);
  if (!primitive.targets.empty()) warnings.push_back(label + " has morph targets: they are not applied");
  const auto draco = primitive.extensions.find(kDraco);
  from_draco = draco != primitive.extensions.end();
  if (from_draco) {
    const bool has_fallback = primitive.attributes.count("POSITION") && primitive.attributes.at("POSITION") >= 0 &&
                              static_cast<std::size_t>(primitive.attributes.at("POSITION")) < model.accessors.size() &&
                              model.accessors[primitive.attributes.at("POSITION")].bufferView >= 0;
    if (!has_fallback) return read_draco_primitive(model, primitive, draco->second, label, path);
    if (!io_detail::draco_available()) {
      warnings.push_back(label + " is Draco-compressed and " + io_detail::no_draco_reason() +
                         ": its uncompressed fallback is read");
    } else {
      try {
        return read_draco_primitive(model, primitive, draco->second, label, path);
      } catch (const Error& e) {
        warnings.push_back(std::string(e.what()) + ": its uncompressed fallback is read instead");
      }
    }
    from_draco = false;
  }
  if (!primitive.attributes.count("POSITION")) throw_io(path, label + " has no POSITION attribute");
  StoredPrimitive out;
  read_accessor_attributes(model, primitive, {}, label, path, out);
  const std::size_t n = out.positions.size();
  std::vector<std::uint32_t> indices;
  if (primitive.indices >= 0) {
    indices = gltf::read_indices(model, primitive.indices, "indices of " + label, path);
    for (std::uint32_t i : indices)
      if (i >= n)
        throw_io(path, "accessor " + std::to_string(primitive.indices) + " (indices of " + label + ") holds index " +
                           std::to_string(i) + ", but the primitive has " + std::to_string(n) + " vertices");
  } else {
    indices.resize(n);
    for (std::size_t i = 0; i < n; ++i) indices[i] = static_cast<std::uint32_t>(i);
  }
  std::string remainder;
  out.triangles = triangles_of(indices, primitive.mode, &remainder);
  if (!remainder.empty()) warnings.push_back(label + ": " + remainder);
  return out;
}

/// One primitive of one mesh instance to take.
struct Selected {
  int mesh = -1;
  int primitive = -1;
  gltf::MeshInstance instance;
};

/// The meshes `options.mesh` names: every mesh of that name, else the mesh
/// of that decimal index.
std::set<int> named_meshes(const tinygltf::Model& model, const std::string& wanted, const std::string& path) {
  std::set<int> meshes;
  for (std::size_t m = 0; m < model.meshes.size(); ++m)
    if (model.meshes[m].name == wanted) meshes.insert(static_cast<int>(m));
  if (!meshes.empty()) return meshes;
  const bool decimal = wanted.size() < 10 && io_detail::is_decimal(wanted);
  if (decimal && static_cast<std::size_t>(std::stoi(wanted)) < model.meshes.size()) return {std::stoi(wanted)};
  std::string names;
  for (std::size_t m = 0; m < model.meshes.size() && m < 20; ++m)
    names += (m ? ", " : "") + mesh_label(model, static_cast<int>(m));
  throw_io(path, "no mesh named '" + wanted + "' and no mesh of that index (the file has " +
                     std::to_string(model.meshes.size()) + (names.empty() ? "" : ": " + names) + ")");
}

/// What to take: the instances of the default scene (or each mesh once in
/// its own space), narrowed to the chosen mesh(es) and primitive.
std::vector<Selected> select_primitives(const tinygltf::Model& model, const GltfReadOptions& options,
                                        const std::string& path, std::vector<std::string>& warnings) {
  std::vector<gltf::MeshInstance> instances = gltf::scene_mesh_instances(model, path, warnings);
  if (!options.apply_transforms) {
    std::vector<gltf::MeshInstance> once;
    std::set<int> seen;
    for (const gltf::MeshInstance& i : instances)
      if (seen.insert(i.mesh).second) once.push_back({i.mesh, -1, gltf::identity()});
    instances = std::move(once);
  }
  if (!options.mesh.empty()) {
    const std::set<int> wanted = named_meshes(model, options.mesh, path);
    std::vector<gltf::MeshInstance> kept;
    for (const gltf::MeshInstance& i : instances)
      if (wanted.count(i.mesh)) kept.push_back(i);
    if (kept.empty()) {
      for (int m : wanted) kept.push_back({m, -1, gltf::identity()});
      warnings.push_back("the default scene does not use " + mesh_label(model, *wanted.begin()) +
                         ": taken in its own space");
    }
    instances = std::move(kept);
  }
  std::vector<Selected> selected;
  for (const gltf::MeshInstance& i : instances) {
    const int primitives = static_cast<int>(model.meshes[i.mesh].primitives.size());
    if (options.primitive >= 0) {
      if (options.primitive < primitives) selected.push_back({i.mesh, options.primitive, i});
      continue;
    }
    for (int p = 0; p < primitives; ++p) selected.push_back({i.mesh, p, i});
  }
  if (selected.empty()) {
    if (options.primitive >= 0) throw_io(path, "no selected mesh has a primitive " + std::to_string(options.primitive));
    throw_io(path, instances.empty() ? "the default scene places no mesh" : "the meshes taken have no primitives");
  }
  return selected;
}

std::string node_label(const tinygltf::Model& model, int node) {
  if (node < 0) return "in mesh space";
  const std::string& name = model.nodes[node].name;
  return name.empty() ? "node " + std::to_string(node) : "node '" + name + "'";
}

}  // namespace

RawMesh read_gltf(const std::string& path, const GltfReadOptions& options, GltfReadReport* report) {
  RawMesh out;
  const tinygltf::Model model = load_model(path, options.limits, out.warnings);
  check_extensions(model, path, out.warnings);
  const std::vector<Selected> selected = select_primitives(model, options, path, out.warnings);
  gltf::read_materials(model, out);
  const int default_material = static_cast<int>(out.materials.size());
  bool default_used = false;

  // Each primitive is read once, however often it is placed (with whether
  // it came from Draco).
  std::map<std::pair<int, int>, std::pair<StoredPrimitive, bool>> decoded;
  std::vector<TakenPrimitive> parts;
  std::vector<std::string> taken, refused;
  std::size_t stored_vertices = 0, placed_vertices = 0, placed_faces = 0;
  for (const Selected& s : selected) {
    const tinygltf::Primitive& primitive = model.meshes[s.mesh].primitives[s.primitive];
    const std::string label = primitive_label(model, s.mesh, s.primitive);
    if (!is_triangle_mode(primitive.mode)) {
      const std::string why = label + " is " + mode_name(primitive.mode) + ": only triangles can be remeshed";
      if (options.primitive >= 0) throw_io(path, why);
      refused.push_back(why);
      continue;
    }
    auto cached = decoded.find({s.mesh, s.primitive});
    if (cached == decoded.end()) {
      bool from_draco = false;
      StoredPrimitive geometry = read_primitive(model, s.mesh, s.primitive, path, out.warnings, from_draco);
      cached =
          decoded.emplace(std::make_pair(s.mesh, s.primitive), std::make_pair(std::move(geometry), from_draco)).first;
    }
    // Nodes may place one primitive many times: the limits hold for what is
    // placed, checked before each copy is made (welding only lowers the
    // vertex count, so no check after it is needed).
    placed_vertices += cached->second.first.positions.size();
    placed_faces += cached->second.first.triangles.size();
    if (placed_vertices > options.limits.max_vertices)
      throw_io(path, "the primitives placed have more than " + std::to_string(options.limits.max_vertices) +
                         " vertices, the input limit (ReadLimits::max_vertices; --max-input-vertices)");
    if (placed_faces > options.limits.max_faces)
      throw_io(path, "the primitives placed have more than " + std::to_string(options.limits.max_faces) +
                         " triangles, the input limit (ReadLimits::max_faces; --max-input-triangles)");
    TakenPrimitive part;
    part.geometry = cached->second.first;
    if (options.apply_transforms) gltf::transform_primitive(part.geometry, s.instance.world);
    part.material = primitive.material;
    if (part.material < 0 || part.material >= default_material) {
      if (part.material >= default_material)
        out.warnings.push_back(label + " uses material " + std::to_string(part.material) +
                               ", which does not exist: it gets the default material");
      part.material = default_material;
      default_used = true;
    }
    stored_vertices += part.geometry.positions.size();
    std::string line = mesh_label(model, s.mesh) + " primitive " + std::to_string(s.primitive) + ": " +
                       std::to_string(part.geometry.triangles.size()) +
                       (part.geometry.triangles.size() == 1 ? " triangle" : " triangles") + ", material " +
                       std::to_string(part.material);
    if (part.material < default_material && !model.materials[part.material].name.empty())
      line += " '" + model.materials[part.material].name + "'";
    else if (part.material == default_material) line += " (default)";
    if (cached->second.second) line += ", Draco";
    line += ", " + node_label(model, s.instance.node);
    if (s.instance.node >= 0 && model.nodes[s.instance.node].skin >= 0)
      out.warnings.push_back(label + " is skinned: taken in its bind pose, joints not applied");
    taken.push_back(std::move(line));
    parts.push_back(std::move(part));
  }
  for (const std::string& why : refused) out.warnings.push_back(why + ": left out");
  if (parts.empty()) throw_io(path, refused.empty() ? "no triangle primitive was selected" : refused.front());
  if (default_used) {
    Material fallback;
    fallback.name = "default";
    out.materials.push_back(fallback);
  }
  // A texture reading a texture-coordinate set some primitive lacks (said
  // once per material and set, however many instances).
  std::set<std::pair<int, int>> lacking;
  for (const TakenPrimitive& part : parts) {
    const Material& m = out.materials[part.material];
    for (const TextureRef* t : {&m.base_color, &m.metallic_roughness, &m.normal, &m.occlusion, &m.emissive}) {
      const std::size_t set = static_cast<std::size_t>(t->texcoord);
      if (!t->present() || (set < part.geometry.texcoords.size() && !part.geometry.texcoords[set].empty())) continue;
      if (lacking.insert({part.material, t->texcoord}).second)
        out.warnings.push_back("material " + std::to_string(part.material) + " '" + m.name + "' reads TEXCOORD_" +
                               std::to_string(t->texcoord) + ", which a primitive using it does not have");
    }
  }
  const std::size_t vertices = io_detail::assemble_corner_mesh(parts, options.weld, out);
  if (report) {
    report->taken = std::move(taken);
    report->stored_vertices = stored_vertices;
    report->welded_vertices = vertices;
  }
  return out;
}

}  // namespace scm
