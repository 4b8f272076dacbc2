// Draco coding of the base mesh: a fixed Draco sequential stream, its layout
// checked here before libdraco parses it, and Draco's result checked again.
#include "format/draco_base.h"

#if SCM_WITH_DRACO  // else a library without Draco: nothing here (scm_encoder.cpp, scm_decoder.cpp)

#include "format/decode_failure.h"
#include "scm/core/error.h"

#include <draco/compression/config/compression_shared.h>
#include <draco/compression/decode.h>
#include <draco/compression/entropy/symbol_decoding.h>
#include <draco/compression/expert_encode.h>
#include <draco/core/decoder_buffer.h>
#include <draco/core/encoder_buffer.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

namespace scm {
namespace {

// The stream, in decoder order (Draco's bitstream spec, docs/spec/ of
// google/draco: draco.decoder.md, connectivity.decoder.md "Sequential",
// attributes.decoder.md):
//
//   "DRACO"  u8 major 2  u8 minor 2  u8 geometry 1 (mesh)  u8 method 0
//   (sequential)  u16 flags 0 (no metadata)
//   varint F  varint V  u8 connectivity: 1 = plain indices (u8 if V < 2^8,
//   u16 if V < 2^16, varint if V < 2^21, else u32), 0 = deltas of
//   consecutive indices, entropy coded (Draco's symbol coding)
//   u8 attribute decoders 1  varint attributes 1
//   u8 type 0 (POSITION)  u8 data type 5 (INT32)  u8 components 3
//   u8 normalized 0  varint unique id 0  u8 sequential decoder 1 (integer)
//   the attribute data: Draco's integer coder (prediction, wrap bounds,
//   symbols) or V x 24 raw bytes.
//
// Everything up to the attribute data is checked by check_layout() first:
// so Draco never sees counts other than the expected ones (which bound its
// allocations by the stream size: F <= size / 3, V <= 3 F) nor a second
// attribute or a wider one (each would allocate up to V x 255 x 8 bytes).
constexpr std::uint8_t kDracoMajor = 2, kDracoMinor = 2;
constexpr std::uint8_t kGeometryMesh = 1;  // draco::TRIANGULAR_MESH
constexpr std::size_t kHeaderBytes = 11;   // magic, version, geometry, method, flags
constexpr std::uint32_t kMaxVertices = 1u << 24, kMaxTriangles = 1u << 25;
// Draco's entropy coder sizes a histogram by the largest symbol, 4 bytes
// each (ComputeShannonEntropy), before it chooses a scheme: symbols are
// kept below this (16 MB), or the values are stored without entropy coding.
constexpr std::int64_t kMaxEntropySymbol = std::int64_t{1} << 22;

// The one attribute: grid positions, 3 x INT32, Draco's sequential integer coder.
constexpr draco::DataType kPositionType = draco::DT_INT32;
constexpr std::uint8_t kPositionCoder = draco::SEQUENTIAL_ATTRIBUTE_ENCODER_INTEGER;
constexpr const char* kPositionName = "3 x INT32 (grid positions)";

[[noreturn]] void bad(const std::string& what) {
  decode_failure(ScmDecodeError::CorruptChunk, "BASE: Draco base mesh: " + what);
}

std::string num(std::uint64_t v) { return std::to_string(v); }

// Reads the stream prefix; every read is bounded by the bytes left.
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::size_t left() const { return size_ - at_; }
  const std::uint8_t* here() const { return data_ + at_; }
  void skip(std::size_t n) { at_ += n; }  // n <= left()

  std::uint8_t u8(const char* field) {
    if (left() < 1) bad(std::string("truncated in ") + field + " at byte " + num(at_));
    return data_[at_++];
  }
  std::uint32_t uint(int bytes, const char* field) {  // little endian, as Draco writes
    if (left() < static_cast<std::size_t>(bytes)) bad(std::string("truncated in ") + field + " at byte " + num(at_));
    std::uint32_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint32_t>(data_[at_++]) << (8 * i);
    return v;
  }
  // Draco's varint: 7 bits a byte, least significant first, at most 5 bytes.
  std::uint32_t varint(const char* field) {
    std::uint64_t v = 0;
    for (int i = 0; i < 5; ++i) {
      const std::uint8_t b = u8(field);
      v |= static_cast<std::uint64_t>(b & 0x7f) << (7 * i);
      if (!(b & 0x80)) {
        if (v > std::numeric_limits<std::uint32_t>::max()) break;
        return static_cast<std::uint32_t>(v);
      }
    }
    bad(std::string("the varint ") + field + " at byte " + num(at_) + " exceeds 32 bits");
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

void check_index(std::int64_t index, std::uint32_t vertices, std::size_t corner) {
  if (index < 0 || index >= static_cast<std::int64_t>(vertices))
    bad("triangle " + num(corner / 3) + " corner " + num(corner % 3) + " has vertex index " + std::to_string(index) +
        ", the base has " + num(vertices) + " vertices");
}

// Checks the stream up to the attribute data against the layout above and
// the expected counts, before libdraco parses anything.
void check_layout(const std::uint8_t* data, std::size_t size, std::uint32_t vertices, std::uint32_t triangles) {
  if (vertices == 0 || triangles == 0)
    bad("expected " + num(vertices) + " vertices and " + num(triangles) + " triangles: both must be at least 1");
  if (static_cast<std::uint64_t>(vertices) > 3ull * triangles)
    bad("expected " + num(vertices) + " vertices for " + num(triangles) +
        " triangles: a Draco mesh has at most 3 vertices per triangle");
  if (data == nullptr || size < kHeaderBytes)
    bad("truncated: " + num(size) + " bytes, the Draco header alone takes " + num(kHeaderBytes));
  if (std::memcmp(data, "DRACO", 5) != 0) bad("no DRACO magic: not a Draco stream");
  Cursor c(data, size);
  c.skip(5);
  const std::uint8_t major = c.u8("version"), minor = c.u8("version");
  const std::uint8_t geometry = c.u8("geometry type");  // point clouds have versions of their own
  if (geometry != kGeometryMesh) bad("Draco geometry type " + num(geometry) + " is not a triangle mesh (1)");
  if (major != kDracoMajor || minor != kDracoMinor)
    bad("Draco bitstream version " + num(major) + "." + num(minor) + ", this reader takes " + num(kDracoMajor) + "." +
        num(kDracoMinor) + " only");
  const std::uint8_t method = c.u8("encoding method");
  if (method != draco::MESH_SEQUENTIAL_ENCODING)
    bad("Draco encoding method " + num(method) +
        ": only sequential coding (0) keeps the order of vertices, triangles and corners");
  const std::uint32_t flags = c.uint(2, "flags");
  if (flags != 0) bad("Draco header flags " + num(flags) + ": a base mesh has no metadata (flags 0)");

  const std::uint32_t f = c.varint("triangle count");
  if (f != triangles) bad("the stream holds " + num(f) + " triangles, the .scm header says " + num(triangles));
  const std::uint32_t v = c.varint("vertex count");
  if (v != vertices) bad("the stream holds " + num(v) + " vertices, the .scm header says " + num(vertices));
  // Draco's own guard, here before any allocation: at least 3 bytes a triangle.
  if (3ull * triangles > c.left())
    bad("truncated: " + num(triangles) + " triangles need at least " + num(3ull * triangles) +
        " bytes of connectivity, " + num(c.left()) + " are left");
  const std::size_t corners = 3ull * triangles;
  const std::uint8_t connectivity = c.u8("connectivity method");
  if (connectivity == 1) {
    const int width = vertices < (1u << 8) ? 1 : vertices < (1u << 16) ? 2 : vertices < (1u << 21) ? 0 : 4;
    if (width > 0 && c.left() / static_cast<std::size_t>(width) < corners)
      bad("truncated: " + num(corners) + " indices of " + num(width) + " bytes, " + num(c.left()) + " bytes left");
    for (std::size_t i = 0; i < corners; ++i)
      check_index(width == 0 ? c.varint("an index") : c.uint(width, "an index"), vertices, i);
  } else if (connectivity == 0) {
    // Decoded with Draco's entropy decoder, bounded by the bytes left; the
    // deltas are undone as Draco's MeshSequentialDecoder does, in 64 bits.
    std::vector<std::uint32_t> symbols(corners);
    draco::DecoderBuffer b;
    b.Init(reinterpret_cast<const char*>(c.here()), c.left(), DRACO_BITSTREAM_VERSION(kDracoMajor, kDracoMinor));
    if (!draco::DecodeSymbols(static_cast<std::uint32_t>(corners), 1, &b, symbols.data()))
      bad("the compressed triangle indices do not decode");
    c.skip(static_cast<std::size_t>(b.decoded_size()));
    std::int64_t last = 0;
    for (std::size_t i = 0; i < corners; ++i) {
      const std::int64_t delta = symbols[i] >> 1;
      last += (symbols[i] & 1) ? -delta : delta;
      check_index(last, vertices, i);
    }
  } else {
    bad("unknown Draco connectivity method " + num(connectivity));
  }

  const std::uint8_t decoders = c.u8("attribute decoder count");
  if (decoders != 1) bad(num(decoders) + " attribute decoders, a base mesh has 1");
  const std::uint32_t attributes = c.varint("attribute count");
  if (attributes != 1) bad(num(attributes) + " attributes, a base mesh has 1 (its positions)");
  const std::uint8_t type = c.u8("attribute type");
  if (type != draco::GeometryAttribute::POSITION) bad("attribute type " + num(type) + ", expected POSITION (0)");
  const std::uint8_t data_type = c.u8("attribute data type");
  const std::uint8_t components = c.u8("attribute components");
  const std::uint8_t normalized = c.u8("attribute normalized flag");
  if (data_type != kPositionType || components != 3 || normalized != 0)
    bad("positions of Draco data type " + num(data_type) + " x " + num(components) +
        (normalized ? " (normalized)" : "") + ", expected " + kPositionName);
  const std::uint32_t unique_id = c.varint("attribute id");
  if (unique_id != 0) bad("attribute id " + num(unique_id) + ", expected 0");
  const std::uint8_t decoder = c.u8("attribute coder");
  if (decoder != kPositionCoder)
    bad("positions coded with Draco sequential coder " + num(decoder) + ", expected " + num(kPositionCoder));
}

// Checks the layout, has Draco decode, checks its mesh; returns the mesh
// with its triangles copied to `triangles_out`.
std::unique_ptr<draco::Mesh> decode_checked(const std::uint8_t* data, std::size_t size, std::uint32_t vertices,
                                            std::uint32_t triangles, std::vector<Triangle>& triangles_out) {
  check_layout(data, size, vertices, triangles);
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) bad("libdraco cannot decode it: " + decoded.status().error_msg_string());
  std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  if (buffer.remaining_size() != 0) bad(num(buffer.remaining_size()) + " bytes follow the Draco mesh");
  if (mesh->num_faces() != triangles || mesh->num_points() != vertices)
    bad("Draco decoded " + num(mesh->num_points()) + " vertices and " + num(mesh->num_faces()) +
        " triangles, expected " + num(vertices) + " and " + num(triangles));
  const draco::PointAttribute* att = mesh->num_attributes() == 1 ? mesh->attribute(0) : nullptr;
  const std::size_t stride = 3 * draco::DataTypeLength(kPositionType);
  if (att == nullptr || att->attribute_type() != draco::GeometryAttribute::POSITION ||
      att->data_type() != kPositionType || att->num_components() != 3 ||
      att->byte_stride() != static_cast<std::int64_t>(stride))
    bad(std::string("Draco decoded other attributes than ") + kPositionName);
  for (draco::PointIndex i(0); i < vertices; ++i)
    if (att->mapped_index(i).value() >= att->size()) bad("vertex " + num(i.value()) + " has no position");

  triangles_out.resize(triangles);
  for (draco::FaceIndex f(0); f < triangles; ++f) {
    const draco::Mesh::Face& face = mesh->face(f);
    for (int k = 0; k < 3; ++k) {
      check_index(face[k].value(), vertices, 3ull * f.value() + k);
      triangles_out[f.value()][k] = static_cast<int>(face[k].value());
    }
  }
  return mesh;
}

// The encoder's input checks.
void check_input(std::size_t vertices, const std::vector<Triangle>& triangles) {
  if (vertices < 1 || vertices > kMaxVertices || triangles.empty() || triangles.size() > kMaxTriangles)
    throw Error(ErrorCode::InvalidArgument, "a Draco base mesh holds 1 to 2^24 vertices and 1 to 2^25 triangles, not " +
                                                num(vertices) + " and " + num(triangles.size()));
  if (vertices > 3 * triangles.size())
    throw Error(ErrorCode::InvalidArgument, num(vertices) + " vertices for " + num(triangles.size()) +
                                                " triangles: Draco's decoder refuses more than 3 per triangle");
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (triangles[f][k] < 0 || static_cast<std::size_t>(triangles[f][k]) >= vertices)
        throw Error(ErrorCode::InvalidArgument, "triangle " + num(f) + " has vertex index " +
                                                    std::to_string(triangles[f][k]) + ", the base has " +
                                                    num(vertices) + " vertices");
}

// A Draco mesh of the base: points 0..V-1 with identity mapping (one
// position value per point, nothing deduplicated), faces in order.
std::unique_ptr<draco::Mesh> make_mesh(const std::vector<GridPoint>& points, const std::vector<Triangle>& triangles) {
  auto mesh = std::make_unique<draco::Mesh>();
  mesh->set_num_points(static_cast<std::uint32_t>(points.size()));
  draco::GeometryAttribute ga;
  const int stride = 3 * static_cast<int>(draco::DataTypeLength(kPositionType));
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, kPositionType, false, stride, 0);
  const int id = mesh->AddAttribute(ga, true, static_cast<std::uint32_t>(points.size()));
  draco::PointAttribute* att = mesh->attribute(id);
  for (std::size_t i = 0; i < points.size(); ++i)
    att->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(i)), points[i].data());
  mesh->SetNumFaces(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(static_cast<std::uint32_t>(triangles[f][k]));
    mesh->SetFace(draco::FaceIndex(static_cast<std::uint32_t>(f)), face);
  }
  return mesh;
}

// Encodes with each setting that keeps the order and returns the smallest
// stream. Speed only changes Draco's entropy coder here (its mesh
// predictors need edgebreaker's corner table); the plain indices are
// smaller for small or shuffled bases, the delta coded ones (symbols up to
// 2 V) for coherent orders.
std::vector<std::uint8_t> encode_smallest(const draco::Mesh& mesh, bool unpredicted) {
  std::vector<std::uint8_t> best;
  for (const int speed : {0, 10}) {
    for (const bool compress_connectivity : {false, true}) {
      if (compress_connectivity && 2 * static_cast<std::int64_t>(mesh.num_points()) >= kMaxEntropySymbol) continue;
      draco::ExpertEncoder encoder(mesh);
      encoder.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
      encoder.SetSpeedOptions(speed, speed);
      encoder.options().SetGlobalBool("compress_connectivity", compress_connectivity);
      if (unpredicted) {
        // No prediction and no entropy coding: the zigzag of each value in
        // the fewest whole bytes that hold them all.
        const draco::Status s = encoder.SetAttributePredictionScheme(0, draco::PREDICTION_NONE);
        if (!s.ok()) throw Error(ErrorCode::NumericalFailure, "libdraco: " + s.error_msg_string());
        encoder.SetUseBuiltInAttributeCompression(false);
      }
      draco::EncoderBuffer out;
      const draco::Status s = encoder.EncodeToBuffer(&out);
      if (!s.ok())
        throw Error(ErrorCode::NumericalFailure, "libdraco cannot encode the base mesh: " + s.error_msg_string());
      if (best.empty() || out.size() < best.size()) best.assign(out.data(), out.data() + out.size());
    }
  }
  return best;
}

[[noreturn]] void round_trip_failed(const std::string& why) {
  throw Error(ErrorCode::NumericalFailure, "libdraco's stream of the base mesh does not decode back to it: " + why);
}

}  // namespace

std::vector<std::uint8_t> encode_base_draco(const std::vector<GridPoint>& grid_points,
                                            const std::vector<Triangle>& triangles) {
  check_input(grid_points.size(), triangles);
  // Delta coded, the values wrap around the range max - min over all
  // coordinates together (Draco refuses 2^31 - 1 or more), and its symbols
  // go up to about that range: entropy coded below kMaxEntropySymbol (grids
  // of up to 22 bits), stored plain above.
  std::int64_t lo = grid_points[0][0], hi = lo;
  for (const GridPoint& p : grid_points)
    for (const std::int32_t q : p) lo = std::min<std::int64_t>(lo, q), hi = std::max<std::int64_t>(hi, q);
  const bool unpredicted = hi - lo >= kMaxEntropySymbol - 2;
  std::vector<std::uint8_t> bytes = encode_smallest(*make_mesh(grid_points, triangles), unpredicted);

  DracoGridBase back;
  try {
    back = decode_base_draco(bytes.data(), bytes.size(), static_cast<std::uint32_t>(grid_points.size()),
                             static_cast<std::uint32_t>(triangles.size()));
  } catch (const ScmDecodeFailure& e) {
    round_trip_failed(e.what());
  }
  if (back.triangles != triangles) round_trip_failed("the triangles differ");
  if (back.grid_points != grid_points) round_trip_failed("the grid points differ");
  return bytes;
}

DracoGridBase decode_base_draco(const std::uint8_t* data, std::size_t size, std::uint32_t expected_vertices,
                                std::uint32_t expected_triangles) {
  DracoGridBase out;
  const auto mesh = decode_checked(data, size, expected_vertices, expected_triangles, out.triangles);
  const draco::PointAttribute* att = mesh->attribute(0);
  out.grid_points.resize(expected_vertices);
  for (draco::PointIndex i(0); i < expected_vertices; ++i) att->GetMappedValue(i, out.grid_points[i.value()].data());
  return out;
}

}  // namespace scm

#endif  // SCM_WITH_DRACO
