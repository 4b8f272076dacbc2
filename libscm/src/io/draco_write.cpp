// Draco output: KHR_draco_mesh_compression primitives (through
// gltf_write.cpp) and standalone .drc files.
#include "scm/core/error.h"
#include "scm/core/files.h"
#include "scm/io/gltf_write.h"

#include "io/vertex_streams.h"

#if SCM_WITH_DRACO
#include "io/draco_write.h"

#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/mesh/mesh.h>
#endif

#include <memory>

namespace scm {

#if SCM_WITH_DRACO

namespace {

[[noreturn]] void draco_failed(const std::string& message) {
  throw Error(ErrorCode::NumericalFailure, "Draco encoding: " + message);
}

/// Adds a float attribute with one value per point; returns its id.
int add_float_attribute(draco::Mesh& mesh, draco::GeometryAttribute::Type type, const std::vector<float>& values,
                        int components) {
  draco::GeometryAttribute ga;
  ga.Init(type, nullptr, static_cast<std::int8_t>(components), draco::DT_FLOAT32, false,
          static_cast<std::int64_t>(sizeof(float)) * components, 0);
  const std::uint32_t points = mesh.num_points();
  const int id = mesh.AddAttribute(ga, true, points);
  if (id < 0) draco_failed("libdraco refused an attribute");
  draco::PointAttribute* att = mesh.attribute(id);
  for (std::uint32_t i = 0; i < points; ++i)
    att->SetAttributeValue(draco::AttributeValueIndex(i), &values[static_cast<std::size_t>(i) * components]);
  return id;
}

std::unique_ptr<draco::Mesh> decode(const draco::EncoderBuffer& encoded) {
  draco::DecoderBuffer buffer;
  buffer.Init(encoded.data(), encoded.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) draco_failed(std::string("its own output does not decode: ") + decoded.status().error_msg());
  return std::move(decoded).value();
}

}  // namespace

DracoPrimitive encode_draco_primitive(const VertexStreams& s, const GltfWriteOptions& options, bool flip_v) {
  draco::Mesh mesh;
  mesh.set_num_points(static_cast<std::uint32_t>(s.vertex_count()));
  mesh.SetNumFaces(s.triangle_count());
  for (std::size_t f = 0; f < s.triangle_count(); ++f) {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(s.indices[3 * f + k]);
    mesh.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(f)), face);
  }
  DracoPrimitive out;
  std::vector<std::pair<int, int>> bits;  // attribute id, quantization bits
  out.position_id = add_float_attribute(mesh, draco::GeometryAttribute::POSITION, s.positions, 3);
  bits.emplace_back(out.position_id, options.position_bits);
  if (!s.normals.empty()) {
    out.normal_id = add_float_attribute(mesh, draco::GeometryAttribute::NORMAL, s.normals, 3);
    bits.emplace_back(out.normal_id, options.normal_bits);
  }
  if (!s.texcoords.empty()) {
    std::vector<float> uv = s.texcoords;
    if (flip_v)
      for (std::size_t i = 1; i < uv.size(); i += 2) uv[i] = 1.0f - uv[i];
    out.texcoord_id = add_float_attribute(mesh, draco::GeometryAttribute::TEX_COORD, uv, 2);
    bits.emplace_back(out.texcoord_id, options.texcoord_bits);
  }
  if (!s.colors.empty()) {
    out.color_id = add_float_attribute(mesh, draco::GeometryAttribute::COLOR, s.colors, 4);
    bits.emplace_back(out.color_id, options.color_bits);
  }
  if (!s.tangents.empty()) {
    out.tangent_id = add_float_attribute(mesh, draco::GeometryAttribute::GENERIC, s.tangents, 4);
    bits.emplace_back(out.tangent_id, options.normal_bits);
  }

  draco::ExpertEncoder encoder(mesh);
  for (const auto& [id, b] : bits) encoder.SetAttributeQuantization(id, b);
  encoder.SetSpeedOptions(options.draco_speed, options.draco_speed);
  draco::EncoderBuffer encoded;
  draco::Status status = encoder.EncodeToBuffer(&encoded);
  if (!status.ok()) {
    // Edgebreaker refuses some connectivity; the sequential coding takes any.
    encoder.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
    encoded.Clear();
    status = encoder.EncodeToBuffer(&encoded);
    if (!status.ok()) draco_failed(status.error_msg());
  }
  const std::unique_ptr<draco::Mesh> decoded = decode(encoded);
  if (decoded->num_faces() != s.triangle_count())
    draco_failed("its output decodes to " + std::to_string(decoded->num_faces()) + " triangles instead of " +
                 std::to_string(s.triangle_count()));
  // Ids: the encoder keeps the attribute ids as unique ids; look each up
  // in the decoded mesh to be sure the extension names what a decoder finds.
  for (int* id : {&out.position_id, &out.normal_id, &out.texcoord_id, &out.color_id, &out.tangent_id}) {
    if (*id < 0) continue;
    *id = static_cast<int>(mesh.attribute(*id)->unique_id());
    if (!decoded->GetAttributeByUniqueId(static_cast<std::uint32_t>(*id)))
      draco_failed("attribute " + std::to_string(*id) + " is missing after decoding");
  }
  out.point_count = decoded->num_points();
  out.triangle_count = decoded->num_faces();
  const draco::PointAttribute* positions = decoded->GetAttributeByUniqueId(out.position_id);
  std::vector<float> values(3 * out.point_count);
  for (draco::PointIndex i(0); i < decoded->num_points(); ++i)
    positions->ConvertValue<float>(positions->mapped_index(i), 3, &values[3 * static_cast<std::size_t>(i.value())]);
  out.positions = component_range(values, 3);
  out.bytes.assign(encoded.data(), encoded.data() + encoded.size());
  return out;
}

void write_drc(const std::string& path, const LodMesh& level, const GltfWriteOptions& options) {
  GltfWriteOptions bits = options;
  bits.draco = bits.quantize = false;
  check_gltf_write_options(bits);
  const VertexStreams streams = make_vertex_streams(level, false, path);
  write_file_atomically(path, encode_draco_primitive(streams, bits, true).bytes);
}

#else

void write_drc(const std::string& path, const LodMesh&, const GltfWriteOptions&) {
  throw Error(ErrorCode::InvalidArgument,
              path + ": this build of libscm has no Draco: rebuild with libdraco-dev to write .drc files");
}

#endif

}  // namespace scm
