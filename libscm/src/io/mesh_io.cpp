// Mesh files in and out. Readers: see readers.h (why they are all ours).
// Writers are all ours: OpenMesh's
// writers go through a halfedge mesh (to_openmesh() drops faces that are not
// manifold) and print floats with 6 significant digits by default, while the
// pipeline checks positions to 1e-6 of the bounding-box diagonal.
#include "scm/io/mesh_io.h"

#include "readers.h"
#include "scm/core/error.h"
#include "scm/core/files.h"
#include "scm/io/gltf_read.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <type_traits>


namespace scm {

namespace io_detail {

void throw_io(const std::string& path, const std::string& what) { throw Error(ErrorCode::Io, path + ": " + what); }

namespace {
// Files are read whole into a string: std::string cannot hold more.
constexpr std::uint64_t kMaxStringBytes = std::uint64_t{1} << 40;
}  // namespace

std::uint64_t check_file_size(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw_io(path, "cannot determine the file size: " + ec.message());
  if (size > max_bytes)
    throw_io(path, "the file has " + std::to_string(size) + " bytes, more than the input limit of " +
                       std::to_string(max_bytes) + " (ReadLimits::max_bytes; --max-input-bytes)");
  return size;
}

void check_mesh_size(const RawMesh& mesh, const std::string& path, const ReadLimits& limits) {
  if (mesh.points.size() > limits.max_vertices)
    throw_io(path, std::to_string(mesh.points.size()) + " vertices, more than the input limit of " +
                       std::to_string(limits.max_vertices) + " (ReadLimits::max_vertices; --max-input-vertices)");
  if (mesh.faces.size() > limits.max_faces)
    throw_io(path, std::to_string(mesh.faces.size()) + " faces, more than the input limit of " +
                       std::to_string(limits.max_faces) + " (ReadLimits::max_faces; --max-input-triangles)");
}

std::string load_mesh_file(const std::string& path, std::uint64_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_io(path, std::string("cannot open the file: ") + std::strerror(errno));
  const std::uint64_t size = check_file_size(path, std::min<std::uint64_t>(max_bytes, kMaxStringBytes));
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw_io(path, "read only " + std::to_string(in.gcount()) + " of " + std::to_string(size) + " bytes");
  if (bytes.empty()) throw_io(path, "the file is empty (0 bytes)");
  return bytes;
}

}  // namespace io_detail

namespace {

namespace fs = std::filesystem;
using io_detail::throw_io;

[[noreturn]] void throw_unknown_format(const std::string& path) {
  std::string ext = file_extension(path);
  throw_io(path, (ext.empty() ? std::string("no file extension") : "unknown mesh format '." + ext + "'") +
                     ": use .obj, .ply, .off, .stl, .gltf, .glb or .drc");
}

// ---------------------------------------------------------------------------
// Writing

/// Buffered writes to a FILE*, every failure (open, write, close) an
/// Error(Io) naming `shown_path` (the target the user asked for, not the
/// temporary file actually written).
class FileSink {
 public:
  FileSink(const std::string& path, const std::string& shown_path) : shown_path_(shown_path) {
    file_ = std::fopen(path.c_str(), "wb");
    if (!file_) throw_io(shown_path_, std::string("cannot write the file: ") + std::strerror(errno));
    buffer_.reserve(kFlushBytes + 256);
  }
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  ~FileSink() {
    if (file_) std::fclose(file_);  // only after an exception; close() reports errors
  }

  std::string& buffer() { return buffer_; }
  void maybe_flush() {
    if (buffer_.size() >= kFlushBytes) flush();
  }
  void close() {
    flush();
    std::FILE* f = file_;
    file_ = nullptr;
    if (std::fclose(f) != 0)
      throw_io(shown_path_, std::string("cannot finish writing the file: ") + std::strerror(errno));
  }

 private:
  static constexpr std::size_t kFlushBytes = std::size_t(1) << 20;
  void flush() {
    if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
      throw_io(shown_path_, std::string("cannot write the file: ") + std::strerror(errno));
    buffer_.clear();
  }
  std::FILE* file_ = nullptr;
  std::string shown_path_;
  std::string buffer_;
};

/// The shortest decimal that reads back as exactly the same double (what
/// "%.17g" guarantees, without the noise digits).
void append_number(std::string& out, double v) {
  char text[32];
  auto r = std::to_chars(text, text + sizeof text, v);
  out.append(text, r.ptr);
}

void append_number(std::string& out, long long v) {
  char text[24];
  auto r = std::to_chars(text, text + sizeof text, v);
  out.append(text, r.ptr);
}

template <typename T>
void append_le(std::string& out, T value) {
  // Through the unsigned integer of the same size, so the bytes come out
  // little-endian whatever the host order is.
  using Bits = std::conditional_t<sizeof(T) == 1, std::uint8_t,
                                  std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                                     std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  static_assert(sizeof(Bits) == sizeof(T) && std::is_trivially_copyable_v<T>);
  Bits bits;
  std::memcpy(&bits, &value, sizeof bits);
  for (std::size_t i = 0; i < sizeof bits; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xffu));
}

void check_triangles(const TriangleMesh& mesh, const char* who) {
  const long long n = static_cast<long long>(mesh.points.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int v : mesh.triangles[t])
      if (v < 0 || v >= n)
        throw Error(ErrorCode::InvalidArgument, std::string(who) + ": triangle " + std::to_string(t) +
                                                    " references vertex " + std::to_string(v) + ", but the mesh has " +
                                                    std::to_string(n) + " vertices");
}

/// An attribute is either absent or one value per point.
void check_attribute_count(std::size_t n_values, std::size_t n_points, const char* what, const char* who) {
  if (n_values != 0 && n_values != n_points)
    throw Error(ErrorCode::InvalidArgument, std::string(who) + ": " + std::to_string(n_values) + " " + what + " for " +
                                                std::to_string(n_points) + " vertices (give one per vertex, or none)");
}

/// " x y z\n" (each coordinate preceded by a space), shortest round-trip decimals.
void append_coordinates(std::string& out, const double* c, int n) {
  for (int k = 0; k < n; ++k) {
    out += ' ';
    append_number(out, c[k]);
  }
  out += '\n';
}

/// `uv` and `normals` are null or hold one value per point; a face corner
/// then references the vt / vn of the same number as its vertex.
void write_obj(const std::string& file, const std::string& shown, const TriangleMesh& mesh, const std::vector<Vec2>* uv,
               const std::vector<Vec3>* normals) {
  FileSink sink(file, shown);
  std::string& out = sink.buffer();
  out += "# written by libscm: ";
  append_number(out, static_cast<long long>(mesh.points.size()));
  out += " vertices, ";
  append_number(out, static_cast<long long>(mesh.triangles.size()));
  out += " triangles\n";
  for (const Vec3& p : mesh.points) {
    out += "v";
    append_coordinates(out, p.data(), 3);
    sink.maybe_flush();
  }
  if (uv) {
    for (const Vec2& t : *uv) {
      out += "vt";
      append_coordinates(out, t.data(), 2);
      sink.maybe_flush();
    }
  }
  if (normals) {
    for (const Vec3& n : *normals) {
      out += "vn";
      append_coordinates(out, n.data(), 3);
      sink.maybe_flush();
    }
  }
  for (const Triangle& t : mesh.triangles) {
    out += 'f';
    for (int v : t) {
      // "a", "a/a", "a//a" or "a/a/a"
      out += ' ';
      append_number(out, static_cast<long long>(v) + 1);
      if (uv || normals) out += '/';
      if (uv) append_number(out, static_cast<long long>(v) + 1);
      if (normals) {
        out += '/';
        append_number(out, static_cast<long long>(v) + 1);
      }
    }
    out += '\n';
    sink.maybe_flush();
  }
  sink.close();
}

void write_off(const std::string& file, const std::string& shown, const TriangleMesh& mesh) {
  FileSink sink(file, shown);
  std::string& out = sink.buffer();
  out += "OFF\n";
  append_number(out, static_cast<long long>(mesh.points.size()));
  out += ' ';
  append_number(out, static_cast<long long>(mesh.triangles.size()));
  out += " 0\n";
  for (const Vec3& p : mesh.points) {
    append_coordinates(out, p.data(), 3);
    sink.maybe_flush();
  }
  for (const Triangle& t : mesh.triangles) {
    out += '3';
    for (int v : t) {
      out += ' ';
      append_number(out, static_cast<long long>(v));
    }
    out += '\n';
    sink.maybe_flush();
  }
  sink.close();
}

/// Binary little-endian PLY with double coordinates (OpenMesh's PLY writer
/// only writes float), and double normals (nx ny nz) and texture
/// coordinates (s t) when given; read_raw_mesh reads them back exactly.
void write_ply(const std::string& file, const std::string& shown, const TriangleMesh& mesh,
               const VertexAttributes& attributes) {
  const bool has_normals = !attributes.normals.empty(), has_texcoords = !attributes.texcoords.empty();
  FileSink sink(file, shown);
  std::string& out = sink.buffer();
  out += "ply\nformat binary_little_endian 1.0\ncomment written by libscm\nelement vertex ";
  append_number(out, static_cast<long long>(mesh.points.size()));
  out += "\nproperty double x\nproperty double y\nproperty double z\n";
  if (has_normals) out += "property double nx\nproperty double ny\nproperty double nz\n";
  if (has_texcoords) out += "property double s\nproperty double t\n";
  out += "element face ";
  append_number(out, static_cast<long long>(mesh.triangles.size()));
  out += "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    for (int k = 0; k < 3; ++k) append_le<double>(out, mesh.points[v][k]);
    if (has_normals)
      for (int k = 0; k < 3; ++k) append_le<double>(out, attributes.normals[v][k]);
    if (has_texcoords)
      for (int k = 0; k < 2; ++k) append_le<double>(out, attributes.texcoords[v][k]);
    sink.maybe_flush();
  }
  for (const Triangle& t : mesh.triangles) {
    append_le<std::uint8_t>(out, 3);
    for (int v : t) append_le<std::int32_t>(out, v);
    sink.maybe_flush();
  }
  sink.close();
}

/// Binary STL (float32 by definition of the format).
void write_stl(const std::string& file, const std::string& shown, const TriangleMesh& mesh) {
  if (mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::InvalidArgument, shown + ": too many triangles for binary STL");
  FileSink sink(file, shown);
  std::string& out = sink.buffer();
  // The header must not begin with "solid", or readers take it for ASCII.
  std::string header = "binary STL written by libscm";
  header.resize(80, ' ');
  out += header;
  append_le<std::uint32_t>(out, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (const Triangle& t : mesh.triangles) {
    const Vec3 &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]];
    Vec3 n = OpenMesh::cross(b - a, c - a);
    double len = n.norm();
    if (len > 0.0 && std::isfinite(len)) n /= len;
    else n = Vec3(0.0, 0.0, 0.0);
    for (int k = 0; k < 3; ++k) append_le<float>(out, static_cast<float>(n[k]));
    for (int v : t)
      for (int k = 0; k < 3; ++k) append_le<float>(out, static_cast<float>(mesh.points[v][k]));
    append_le<std::uint16_t>(out, 0);
    sink.maybe_flush();
  }
  sink.close();
}

}  // namespace

// ---------------------------------------------------------------------------

RawMesh read_raw_mesh(const std::string& path, const ReadLimits& limits) {
  const std::string ext = file_extension(path);
  const bool gltf = ext == "gltf" || ext == "glb";
  const bool known = ext == "obj" || ext == "off" || ext == "ply" || ext == "stl" || gltf || ext == "drc";
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw_io(path, "no such file");
  if (fs::is_directory(status)) throw_io(path, "is a directory, not a mesh file");
  if (!known) throw_unknown_format(path);
  if (gltf) {
    GltfReadOptions options;
    options.limits = limits;
    return read_gltf(path, options);
  }
  if (ext == "drc") return read_drc(path, true, nullptr, limits);
  const std::string bytes = io_detail::load_mesh_file(path, limits.max_bytes);
  RawMesh mesh = ext == "obj"   ? io_detail::parse_obj(bytes, path)
                 : ext == "off" ? io_detail::parse_off(bytes, path)
                 : ext == "stl" ? io_detail::parse_stl(bytes, path)
                                : io_detail::parse_ply(bytes, path);
  io_detail::check_mesh_size(mesh, path, limits);
  return mesh;
}

void write_mesh(const std::string& path, const TriangleMesh& mesh) { write_mesh(path, mesh, VertexAttributes{}); }

void write_mesh(const std::string& path, const TriangleMesh& mesh, const VertexAttributes& attributes) {
  const std::string ext = file_extension(path);
  if (ext != "obj" && ext != "off" && ext != "ply" && ext != "stl") throw_unknown_format(path);
  check_triangles(mesh, "write_mesh");
  check_attribute_count(attributes.texcoords.size(), mesh.points.size(), "texture coordinates", "write_mesh");
  check_attribute_count(attributes.normals.size(), mesh.points.size(), "normals", "write_mesh");
  const std::vector<Vec2>* uv = attributes.texcoords.empty() ? nullptr : &attributes.texcoords;
  const std::vector<Vec3>* normals = attributes.normals.empty() ? nullptr : &attributes.normals;
  write_file_atomically(path, [&](const std::string& temporary) {
    if (ext == "obj") write_obj(temporary, path, mesh, uv, normals);
    else if (ext == "off") write_off(temporary, path, mesh);  // OFF and STL: geometry only
    else if (ext == "ply") write_ply(temporary, path, mesh, attributes);
    else write_stl(temporary, path, mesh);
  });
}

void write_obj_with_uv(const std::string& path, const TriangleMesh& mesh, const std::vector<Vec2>& uv) {
  if (file_extension(path) != "obj") throw_io(path, "write_obj_with_uv writes OBJ: give the file the extension .obj");
  if (uv.size() != mesh.points.size())
    throw Error(ErrorCode::InvalidArgument, "write_obj_with_uv: " + std::to_string(uv.size()) +
                                                " texture coordinates for " + std::to_string(mesh.points.size()) +
                                                " vertices (one per vertex is needed)");
  check_triangles(mesh, "write_obj_with_uv");
  write_file_atomically(path, [&](const std::string& temporary) { write_obj(temporary, path, mesh, &uv, nullptr); });
}

}  // namespace scm
