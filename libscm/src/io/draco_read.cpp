// Draco decoding (KHR_draco_mesh_compression and .drc) and read_drc.
#include "draco_decode.h"

#include "gltf_accessor.h"
#include "readers.h"
#include "scm/core/error.h"
#include "scm/io/gltf_read.h"

#if SCM_WITH_DRACO
#include <draco/compression/decode.h>
#endif

#include <memory>

namespace scm::io_detail {

bool draco_available() { return SCM_WITH_DRACO != 0; }

#if SCM_WITH_DRACO

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& problem) {
  throw Error(ErrorCode::Io, what + ": " + problem);
}

/// The glTF component type of a Draco data type, 0 for one glTF has not.
int gltf_component_type(draco::DataType type) {
  switch (type) {
    case draco::DT_INT8: return gltf::kByte;
    case draco::DT_UINT8: return gltf::kUnsignedByte;
    case draco::DT_INT16: return gltf::kShort;
    case draco::DT_UINT16: return gltf::kUnsignedShort;
    case draco::DT_UINT32: return gltf::kUnsignedInt;
    case draco::DT_FLOAT32: return gltf::kFloat;
    default: return 0;
  }
}

std::unique_ptr<draco::Mesh> decode_mesh(const std::uint8_t* bytes, std::size_t size, const std::string& what) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes), size);
  auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok()) fail(what, "not a Draco bit-stream (" + type.status().error_msg_string() + ")");
  if (type.value() == draco::POINT_CLOUD)
    fail(what, "a Draco point cloud, not a triangle mesh: only triangle meshes can be remeshed");
  if (type.value() != draco::TRIANGULAR_MESH) fail(what, "not a Draco triangle mesh");
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) fail(what, "the Draco mesh does not decode (" + decoded.status().error_msg_string() + ")");
  std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  if (!mesh) fail(what, "the Draco decoder returned no mesh");
  return mesh;
}

/// One value per point of `mesh` (components per value, row by row) as
/// doubles, integers normalized when `normalized`.
std::vector<double> point_values(const draco::Mesh& mesh, const draco::PointAttribute& attribute, bool normalized,
                                 const std::string& name, const std::string& what) {
  const int component_type = gltf_component_type(attribute.data_type());
  if (component_type == 0)
    fail(what, "Draco attribute " + name + " has a data type glTF does not allow (" +
                   std::to_string(static_cast<int>(attribute.data_type())) + ")");
  const int components = attribute.num_components();
  const std::size_t component_bytes = gltf::component_size(component_type);
  const std::size_t element_bytes = component_bytes * components;
  const std::size_t buffer_bytes = attribute.buffer() ? attribute.buffer()->data_size() : 0;
  const std::size_t n = mesh.num_points();
  std::vector<double> values(n * components);
  for (std::size_t p = 0; p < n; ++p) {
    const draco::AttributeValueIndex index = attribute.mapped_index(draco::PointIndex(static_cast<std::uint32_t>(p)));
    const std::size_t start = attribute.byte_offset() + attribute.byte_stride() * std::size_t(index.value());
    if (index.value() >= attribute.size() || start + element_bytes > buffer_bytes)
      fail(what, "Draco attribute " + name + " has no value for point " + std::to_string(p));
    const std::uint8_t* element = attribute.buffer()->data() + start;
    for (int c = 0; c < components; ++c)
      values[p * components + c] = gltf::component_value(element + c * component_bytes, component_type, normalized);
  }
  return values;
}

void take_attribute(StoredPrimitive& out, const draco::Mesh& mesh, const draco::PointAttribute& attribute,
                    const std::string& semantic, bool normalized, const std::string& what) {
  const std::vector<double> values = point_values(mesh, attribute, normalized, semantic, what);
  std::string problem;
  if (!store_attribute(out, semantic, mesh.num_points(), attribute.num_components(), values, &problem))
    fail(what, "Draco attribute " + semantic + ": " + problem);
}

/// The faces, each index checked: a corrupt stream can decode to faces
/// naming points it does not have.
void take_faces(StoredPrimitive& out, const draco::Mesh& mesh, const std::string& what) {
  const std::uint32_t points = mesh.num_points();
  out.triangles.resize(mesh.num_faces());
  for (draco::FaceIndex f(0); f < mesh.num_faces(); ++f) {
    const auto& face = mesh.face(f);
    for (int k = 0; k < 3; ++k) {
      if (face[k].value() >= points)
        fail(what, "Draco face " + std::to_string(f.value()) + " names point " + std::to_string(face[k].value()) +
                       " of " + std::to_string(points) + ": the stream is corrupt");
      out.triangles[f.value()][k] = static_cast<int>(face[k].value());
    }
  }
}

}  // namespace

StoredPrimitive decode_draco_primitive(const std::uint8_t* bytes, std::size_t size,
                                       const std::vector<DracoAttributeRequest>& attributes, const std::string& what) {
  const std::unique_ptr<draco::Mesh> mesh = decode_mesh(bytes, size, what);
  StoredPrimitive out;
  for (const DracoAttributeRequest& request : attributes) {
    const draco::PointAttribute* attribute =
        request.unique_id < 0 ? nullptr : mesh->GetAttributeByUniqueId(static_cast<std::uint32_t>(request.unique_id));
    if (!attribute)
      fail(what, request.semantic + " is Draco attribute " + std::to_string(request.unique_id) +
                     ", which the Draco stream does not have");
    take_attribute(out, *mesh, *attribute, request.semantic, request.normalized || attribute->normalized(), what);
  }
  if (out.positions.size() != mesh->num_points()) fail(what, "the Draco stream gives no POSITION");
  take_faces(out, *mesh, what);
  return out;
}

StoredPrimitive decode_drc(const std::uint8_t* bytes, std::size_t size, const std::string& what) {
  const std::unique_ptr<draco::Mesh> mesh = decode_mesh(bytes, size, what);
  StoredPrimitive out;
  const draco::PointAttribute* position = mesh->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!position) fail(what, "the Draco mesh has no positions");
  take_attribute(out, *mesh, *position, "POSITION", position->normalized(), what);
  if (const auto* normal = mesh->GetNamedAttribute(draco::GeometryAttribute::NORMAL))
    take_attribute(out, *mesh, *normal, "NORMAL", normal->normalized(), what);
  const int sets = mesh->NumNamedAttributes(draco::GeometryAttribute::TEX_COORD);
  for (int s = 0; s < sets && s < kMaxTexcoordSets; ++s)
    take_attribute(out, *mesh, *mesh->GetNamedAttribute(draco::GeometryAttribute::TEX_COORD, s),
                   "TEXCOORD_" + std::to_string(s), false, what);
  // A standalone stream has OBJ's texture origin (bottom left): that is what
  // draco_encoder keeps from an OBJ and draco_decoder writes back, and what
  // write_drc writes. glTF's is top left.
  for (std::vector<Vec2>& set : out.texcoords)
    for (Vec2& t : set) t[1] = 1.0 - t[1];
  // Integer colours are always 0 .. max (PLY's uchar red green blue).
  if (const auto* color = mesh->GetNamedAttribute(draco::GeometryAttribute::COLOR))
    take_attribute(out, *mesh, *color, "COLOR_0", true, what);
  take_faces(out, *mesh, what);
  return out;
}

#else  // no Draco in this build

namespace {
[[noreturn]] void no_draco(const std::string& what) {
  throw Error(ErrorCode::Io, what + ": Draco-compressed, but " + no_draco_reason());
}
}  // namespace

StoredPrimitive decode_draco_primitive(const std::uint8_t*, std::size_t, const std::vector<DracoAttributeRequest>&,
                                       const std::string& what) {
  no_draco(what);
}

StoredPrimitive decode_drc(const std::uint8_t*, std::size_t, const std::string& what) { no_draco(what); }

#endif

}  // namespace scm::io_detail

namespace scm {

RawMesh read_drc(const std::string& path, bool weld, GltfReadReport* report, const ReadLimits& limits) {
  const std::string bytes = io_detail::load_mesh_file(path, limits.max_bytes);
  io_detail::TakenPrimitive part;
  part.geometry = io_detail::decode_drc(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), path);
  RawMesh out;
  const std::size_t stored = part.geometry.positions.size();
  const std::size_t triangles = part.geometry.triangles.size();
  std::vector<io_detail::TakenPrimitive> parts;
  parts.push_back(std::move(part));
  const std::size_t vertices = io_detail::assemble_corner_mesh(parts, weld, out);
  out.face_materials.clear();  // no materials in a .drc
  if (report) {
    report->taken = {"Draco mesh: " + std::to_string(triangles) + " triangles, " + std::to_string(stored) + " points"};
    report->stored_vertices = stored;
    report->welded_vertices = vertices;
  }
  io_detail::check_mesh_size(out, path, limits);
  return out;
}

}  // namespace scm
