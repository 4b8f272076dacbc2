// PLY through OpenMesh's reader, into a RawMesh.
//
// OpenMesh's own importer (ImporterT) builds a halfedge mesh while reading:
// faces that would be non-manifold are re-added on duplicated vertices and
// faces with a repeated vertex are dropped, so the file as stored is lost.
// RawImporter below only records what the reader hands over.
//
// OpenMesh 9.0's PLY reader, probed (none of it is documented):
//  * header: a missing end_header hangs it, a property before any element
//    crashes it, and its binary offset assumes one whitespace byte before
//    "end_header" (a trailing space on the line before shifts all data);
//  * body: integer coordinates come back as zeros, list properties other
//    than the face's vertex list are not skipped correctly, every coordinate
//    is rounded to float (so are vertex normals and texture coordinates,
//    which it hands over only when requested, recognising nx/ny/nz and u/v
//    or s/t; integer-typed ones in a binary file come back as zeros and
//    their bytes are not consumed, which shifts everything after them);
//  * truncation: a binary file cut anywhere and an ASCII file cut in the
//    vertex list make read() fail, but an ASCII file cut in the face list
//    "succeeds" with fewer faces, or with the last face completed from stale
//    values.
// So the header is parsed here (strictly), the layouts it misreads are
// refused, OpenMesh reads a canonical copy of the header followed by the
// original body, and afterwards the stream state and the counts are checked.
#include "readers.h"

#include "scm/core/error.h"

#include <OpenMesh/Core/IO/Options.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/IO/reader/PLYReader.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <charconv>
#include <cstdint>
#include <initializer_list>
#include <istream>
#include <mutex>
#include <streambuf>
#include <string>
#include <vector>

namespace scm::io_detail {
namespace {

using namespace OpenMesh;  // the importer interface is written in its types

/// Records points (as double), faces (as indices) and per-vertex normals and
/// texture coordinates (the reader hands these over only when they are
/// requested and the header declares them), nothing else: no connectivity,
/// no colours, no face attributes.
class RawImporter final : public IO::BaseImporter {
 public:
  RawImporter(RawMesh& mesh, std::size_t file_size) : mesh_(mesh), file_size_(file_size) {}

  VertexHandle add_vertex(const Vec3f& p) override { return push(Vec3(p[0], p[1], p[2])); }
  VertexHandle add_vertex(const Vec3d& p) override { return push(Vec3(p[0], p[1], p[2])); }
  VertexHandle add_vertex() override { return push(Vec3(0.0, 0.0, 0.0)); }
  void set_point(VertexHandle v, const Vec3f& p) override {
    if (v.is_valid() && static_cast<std::size_t>(v.idx()) < mesh_.points.size())
      mesh_.points[v.idx()] = Vec3(p[0], p[1], p[2]);
  }
  FaceHandle add_face(const VHandles& corners) override {
    std::vector<int> face;
    face.reserve(corners.size());
    for (VertexHandle v : corners) face.push_back(v.idx());  // range checked by validation
    mesh_.faces.push_back(std::move(face));
    return FaceHandle(static_cast<int>(mesh_.faces.size()) - 1);
  }
  void reserve(unsigned int n_vertices, unsigned int, unsigned int n_faces) override {
    // The counts come from the file's header: never reserve more than the
    // file could hold (a vertex takes at least 6 bytes, a face at least 4).
    mesh_.points.reserve(std::min<std::size_t>(n_vertices, file_size_ / 6));
    mesh_.faces.reserve(std::min<std::size_t>(n_faces, file_size_ / 4));
  }
  size_t n_vertices() const override { return mesh_.points.size(); }
  size_t n_faces() const override { return mesh_.faces.size(); }
  size_t n_edges() const override { return 0; }

  // Halfedge-level calls are made only by the OM format reader; attributes
  // are not needed. All of them are deliberately ignored.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle v, const Vec3f& n) override { record(mesh_.normals, v, Vec3(n[0], n[1], n[2])); }
  void set_normal(VertexHandle v, const Vec3d& n) override { record(mesh_.normals, v, Vec3(n[0], n[1], n[2])); }
  void set_color(VertexHandle, const Vec3uc&) override {}
  void set_color(VertexHandle, const Vec4uc&) override {}
  void set_color(VertexHandle, const Vec3f&) override {}
  void set_color(VertexHandle, const Vec4f&) override {}
  void set_texcoord(VertexHandle v, const Vec2f& t) override { record(mesh_.texcoords, v, Vec2(t[0], t[1])); }
  void set_texcoord(VertexHandle, const Vec3f&) override {}  // 3D texture coordinates: not read
  void set_status(VertexHandle, const Attributes::StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
  void set_status(HalfedgeHandle, const Attributes::StatusInfo&) override {}
  void set_color(EdgeHandle, const Vec3uc&) override {}
  void set_color(EdgeHandle, const Vec4uc&) override {}
  void set_color(EdgeHandle, const Vec3f&) override {}
  void set_color(EdgeHandle, const Vec4f&) override {}
  void set_status(EdgeHandle, const Attributes::StatusInfo&) override {}
  void set_normal(FaceHandle, const Vec3f&) override {}
  void set_normal(FaceHandle, const Vec3d&) override {}
  void set_color(FaceHandle, const Vec3uc&) override {}
  void set_color(FaceHandle, const Vec4uc&) override {}
  void set_color(FaceHandle, const Vec3f&) override {}
  void set_color(FaceHandle, const Vec4f&) override {}
  void set_status(FaceHandle, const Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}
  // kernel() stays nullptr: custom PLY properties are only read into a
  // kernel when Options::Custom is requested, which we never do.

 private:
  VertexHandle push(const Vec3& p) {
    mesh_.points.push_back(p);
    return VertexHandle(static_cast<int>(mesh_.points.size()) - 1);
  }
  /// The reader sets a vertex's attributes right after adding it: grow the
  /// attribute with the points, so it stays aligned with them.
  template <typename V>
  void record(std::vector<V>& values, VertexHandle v, const V& value) {
    if (!v.is_valid() || static_cast<std::size_t>(v.idx()) >= mesh_.points.size()) return;
    if (values.size() < mesh_.points.size()) values.resize(mesh_.points.size(), V(0.0));
    values[v.idx()] = value;
  }
  RawMesh& mesh_;
  std::size_t file_size_;
};

/// An istream over bytes already in memory (seekable, as the reader may
/// re-parse the header).
class MemoryBuffer : public std::streambuf {
 public:
  explicit MemoryBuffer(std::string_view bytes) {
    char* begin = const_cast<char*>(bytes.data());  // read-only use
    setg(begin, begin, begin + bytes.size());
  }

 protected:
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override {
    if (!(which & std::ios_base::in)) return pos_type(off_type(-1));
    off_type base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? gptr() - eback() : egptr() - eback();
    off_type target = base + off;
    if (target < 0 || target > egptr() - eback()) return pos_type(off_type(-1));
    setg(eback(), eback() + target, egptr());
    return pos_type(target);
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
    return seekoff(off_type(pos), std::ios_base::beg, which);
  }
};

/// Bytes per PLY scalar type, for every type name the format defines.
int scalar_size(std::string_view type) {
  static const std::pair<std::string_view, int> kSizes[] = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [name, size] : kSizes)
    if (name == type) return size;
  return 0;
}

bool is_float_type(std::string_view t) { return t == "float" || t == "float32" || t == "double" || t == "float64"; }

struct PlyProperty {
  std::string type;        // scalar type, or the entry type of a list
  std::string index_type;  // the count type of a list ("" for scalars)
  std::string name;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  std::string format;  // ascii, binary_little_endian or binary_big_endian
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  // first byte after the end_header line
  long long n_vertices = -1;    // -1: no vertex element
  long long n_faces = 0;
  bool has_normals = false;           // nx ny nz handed to OpenMesh
  bool has_texcoords = false;         // a texture coordinate pair handed to OpenMesh (as u v)
  std::vector<std::string> warnings;  // vertex attributes left out, and why
};

/// Parses the header strictly, line by line, as the PLY format defines it.
///
/// OpenMesh 9.0's own header parser reads tokens without checking the stream:
/// a header without end_header makes it loop forever, a property before any
/// element crashes it, and its binary data offset assumes exactly one
/// whitespace byte before "end_header" (a trailing space on the line before
/// shifts all data by a byte, silently). So we never hand it the file's
/// header: we check it here and give OpenMesh a canonical one (see below).
PlyHeader parse_ply_header(std::string_view bytes, const std::string& path) {
  PlyHeader header;
  std::size_t pos = 0, line_no = 0;
  auto fail = [&](const std::string& what) {
    throw_io(path, "PLY header line " + std::to_string(line_no) + ": " + what);
  };
  while (pos < bytes.size()) {
    std::size_t nl = bytes.find('\n', pos);
    std::string_view line = bytes.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? bytes.size() : nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::vector<std::string_view> w;
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      if (j > i) w.push_back(line.substr(i, j - i));
      i = j;
    }
    if (line_no == 1) {
      if (w.size() != 1 || (w[0] != "ply" && w[0] != "PLY"))
        throw_io(path, "not a PLY file: it does not start with the line 'ply'");
      continue;
    }
    if (line_no == 2) {
      if (w.size() != 3 || w[0] != "format") fail("expected 'format <type> 1.0'");
      if (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian")
        fail("unknown PLY format '" + std::string(w[1]) + "'");
      header.format = std::string(w[1]);
      continue;
    }
    if (w.empty()) continue;
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      if (w.size() != 1) fail("text after 'end_header'");
      header.body_offset = pos;
      return header;
    }
    if (w[0] == "element") {
      if (w.size() != 3) fail("expected 'element <name> <count>'");
      PlyElement e;
      e.name = std::string(w[1]);
      const std::string_view count = w[2];
      auto r = std::from_chars(count.data(), count.data() + count.size(), e.count);
      if (r.ec != std::errc() || r.ptr != count.data() + count.size() || e.count > 0xFFFFFFFFull)
        fail("bad element count '" + std::string(count) + "'");
      header.elements.push_back(std::move(e));
      continue;
    }
    if (w[0] == "property") {
      if (header.elements.empty()) fail("a property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        p.index_type = std::string(w[2]);
        p.type = std::string(w[3]);
        p.name = std::string(w[4]);
        if (!scalar_size(p.index_type) || !scalar_size(p.type)) fail("unknown type in a list property");
      } else if (w.size() == 3) {
        p.type = std::string(w[1]);
        p.name = std::string(w[2]);
        if (!scalar_size(p.type)) fail("unknown property type '" + p.type + "'");
      } else {
        fail("expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      header.elements.back().properties.push_back(std::move(p));
      continue;
    }
    fail("unknown keyword '" + std::string(w[0]) + "'");
  }
  throw_io(path, "the PLY header has no 'end_header' line (truncated or not a PLY file)");
}

/// The per-vertex attributes of the vertex element that OpenMesh should
/// read: per property, the name it gets in the canonical header ("nx", "ny",
/// "nz", "u", "v"), or "" to skip it. OpenMesh recognises nx/ny/nz and u/v
/// or s/t, and reads them as float (binary integer types would come back as
/// zeros and misalign the rest of the data, so they are left out, in ASCII
/// files too for one rule); texture_u/texture_v and texture_s/texture_t are
/// common too, and renamed. Only complete sets are read: the first complete
/// texture pair in the order below; what is left out is said in a warning.
std::vector<std::string> vertex_attribute_names(const PlyElement& vertex, PlyHeader& header) {
  std::vector<std::string> names(vertex.properties.size());
  auto find = [&](const char* name) {
    for (std::size_t k = 0; k < vertex.properties.size(); ++k)
      if (vertex.properties[k].index_type.empty() && vertex.properties[k].name == name) return static_cast<int>(k);
    return -1;
  };
  auto all_float = [&](std::initializer_list<int> at) {
    for (int k : at)
      if (!is_float_type(vertex.properties[k].type)) return false;
    return true;
  };

  const int n[3] = {find("nx"), find("ny"), find("nz")};
  const int n_found = (n[0] >= 0) + (n[1] >= 0) + (n[2] >= 0);
  if (n_found == 3 && all_float({n[0], n[1], n[2]})) {
    names[n[0]] = "nx", names[n[1]] = "ny", names[n[2]] = "nz";
    header.has_normals = true;
  } else if (n_found == 3) {
    const int bad = !is_float_type(vertex.properties[n[0]].type)   ? n[0]
                    : !is_float_type(vertex.properties[n[1]].type) ? n[1]
                                                                   : n[2];
    header.warnings.push_back("normals dropped: PLY normals of type '" + vertex.properties[bad].type +
                              "' are not read, only float or double; the remesh has none");
  } else if (n_found > 0) {
    header.warnings.push_back("normals dropped: the PLY vertex element lacks one of nx, ny, nz; the remesh has none");
  }

  static const char* const kPairs[][2] = {
      {"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
  std::string problem;
  for (const auto& pair : kPairs) {
    const int a = find(pair[0]), b = find(pair[1]);
    if (a < 0 && b < 0) continue;
    const std::string pair_name = std::string("'") + pair[0] + "', '" + pair[1] + "'";
    if (a < 0 || b < 0) {
      if (problem.empty()) problem = "the PLY vertex element has only one of " + pair_name;
      continue;
    }
    if (!all_float({a, b})) {
      const int bad = is_float_type(vertex.properties[a].type) ? b : a;
      if (problem.empty())
        problem = "PLY texture coordinates " + pair_name + " of type '" + vertex.properties[bad].type +
                  "' are not read, only float or double";
      continue;
    }
    names[a] = "u", names[b] = "v";
    header.has_texcoords = true;
    break;
  }
  if (!header.has_texcoords && !problem.empty())
    header.warnings.push_back("texture coordinates dropped: " + problem + "; the remesh has none");
  return names;
}

/// Checks that the file stays within what OpenMesh 9.0's PLY reader reads
/// correctly (probed; outside it, it returns zeros or misreads the rest of
/// the file without an error) and writes the header OpenMesh gets instead:
/// single spaces, "\n" line ends, no comments, the vertex and face elements
/// and whatever comes before them, every property other than x, y, z, the
/// vertex attributes read (see vertex_attribute_names) and the face's vertex
/// list renamed so that OpenMesh skips it by size.
std::string canonical_ply_header(PlyHeader& header, const std::string& path) {
  auto refuse = [&](const std::string& what) { throw_io(path, what); };
  int vertex_at = -1, face_at = -1;
  for (std::size_t i = 0; i < header.elements.size(); ++i) {
    const std::string& name = header.elements[i].name;
    if (name == "tristrips" && header.elements[i].count > 0)
      refuse("triangle strips (PLY element 'tristrips') are not supported: re-export the mesh with faces");
    if (name == "vertex") {
      if (vertex_at >= 0) refuse("the PLY header declares two 'vertex' elements");
      vertex_at = static_cast<int>(i);
    }
    if (name == "face") {
      if (face_at >= 0) refuse("the PLY header declares two 'face' elements");
      face_at = static_cast<int>(i);
    }
  }
  if (vertex_at < 0) refuse("the PLY header declares no 'vertex' element");
  if (face_at >= 0 && face_at < vertex_at)
    refuse("the PLY 'face' element comes before the 'vertex' element: not supported by the reader");
  const std::size_t last = face_at >= 0 ? static_cast<std::size_t>(face_at) : static_cast<std::size_t>(vertex_at);

  std::string out = "ply\nformat " + header.format + " 1.0\n";
  int skipped = 0;
  for (std::size_t i = 0; i <= last; ++i) {
    const PlyElement& e = header.elements[i];
    out += "element " + e.name + " " + std::to_string(e.count) + "\n";
    const bool is_vertex = static_cast<int>(i) == vertex_at, is_face = static_cast<int>(i) == face_at;
    int xyz[3] = {0, 0, 0};
    const std::vector<std::string> attribute_names =
        is_vertex ? vertex_attribute_names(e, header) : std::vector<std::string>(e.properties.size());
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      if (is_face && k == 0) {
        if (p.index_type.empty() || (p.name != "vertex_indices" && p.name != "vertex_index"))
          refuse("the PLY face element must start with the list property 'vertex_indices'");
        // OpenMesh reads the count as uchar or int, the indices as any integer.
        const int count_size = scalar_size(p.index_type);
        if (count_size != 1 && count_size != 4)
          refuse("the PLY face list count type '" + p.index_type + "' is not supported: use uchar or int");
        if (is_float_type(p.type)) refuse("the PLY face indices are floating point: not supported");
        out += "property list " + std::string(count_size == 1 ? "uchar" : "int") + " " + p.type + " vertex_indices\n";
        continue;
      }
      if (!p.index_type.empty())
        refuse("the PLY element '" + e.name + "' has the list property '" + p.name +
               "', which the reader cannot skip: remove it (e.g. re-export without texture lists)");
      if (is_vertex && (p.name == "x" || p.name == "y" || p.name == "z")) {
        int& seen = xyz[p.name[0] - 'x'];
        if (seen++) refuse("the PLY vertex element declares '" + p.name + "' twice");
        if (!is_float_type(p.type))
          refuse("PLY vertex coordinates of type '" + p.type + "' are not supported: use float or double");
        out += "property " + p.type + " " + p.name + "\n";
        continue;
      }
      if (!attribute_names[k].empty()) {
        out += "property " + p.type + " " + attribute_names[k] + "\n";
        continue;
      }
      out += "property " + p.type + " scm_skipped_" + std::to_string(skipped++) + "\n";
    }
    if (is_vertex && !(xyz[0] && xyz[1] && xyz[2]))
      refuse("the PLY vertex element lacks one of the properties x, y, z");
    if (is_face && e.properties.empty()) refuse("the PLY face element has no list property 'vertex_indices'");
  }
  out += "end_header\n";

  header.n_vertices = static_cast<long long>(header.elements[vertex_at].count);
  header.n_faces = face_at >= 0 ? static_cast<long long>(header.elements[face_at].count) : 0;
  return out;
}

/// Binary bodies have a known minimum size: refuse a short one before reading.
void check_binary_body_size(const PlyHeader& header, std::size_t body_bytes, const std::string& path) {
  if (header.format == "ascii") return;
  std::uint64_t needed = 0;
  for (const PlyElement& e : header.elements) {
    std::uint64_t per_item = 0;
    for (const PlyProperty& p : e.properties)
      per_item += static_cast<std::uint64_t>(scalar_size(p.index_type.empty() ? p.type : p.index_type));
    needed += per_item * e.count;  // lists: at least their count
    if (e.name == "face") break;
  }
  if (needed > body_bytes)
    throw_io(path, "truncated: the header declares " + std::to_string(header.n_vertices) + " vertices and " +
                       std::to_string(header.n_faces) + " faces, which need at least " + std::to_string(needed) +
                       " bytes, but the data has " + std::to_string(body_bytes));
}

}  // namespace

RawMesh read_ply_with_openmesh(std::string_view bytes, const std::string& path) {
  PlyHeader header = parse_ply_header(bytes, path);
  const std::string_view body = bytes.substr(header.body_offset);
  const std::string canonical = canonical_ply_header(header, path) + std::string(body);
  check_binary_body_size(header, body.size(), path);

  RawMesh mesh;
  RawImporter importer(mesh, bytes.size());
  MemoryBuffer buffer(canonical);
  std::istream in(&buffer);
  IO::Options options;  // positions and faces, and the vertex attributes the header has
  if (header.has_normals) options += IO::Options::VertexNormal;
  if (header.has_texcoords) options += IO::Options::VertexTexCoord;
  bool ok = false;
  {
    // The reader is a process-wide singleton with mutable parse state, and
    // omerr() is global: serialise reads, and keep OpenMesh from printing
    // (its findings come back to the caller as our Error instead).
    static std::mutex reader_mutex;
    std::lock_guard<std::mutex> lock(reader_mutex);
    const bool err_was_enabled = omerr().is_enabled();
    omerr().disable();
    try {
      ok = IO::PLYReader().read(in, importer, options);
    } catch (...) {
      if (err_was_enabled) omerr().enable();
      throw;
    }
    if (err_was_enabled) omerr().enable();
  }

  const auto counts = [&]() {
    return "the header declares " + std::to_string(header.n_vertices) + " vertices and " +
           std::to_string(header.n_faces) + " faces, the reader got " + std::to_string(mesh.points.size()) + " and " +
           std::to_string(mesh.faces.size());
  };
  if (static_cast<long long>(mesh.points.size()) < header.n_vertices ||
      static_cast<long long>(mesh.faces.size()) < header.n_faces)
    throw_io(path, "truncated: " + counts());
  if (!ok) throw_io(path, "OpenMesh's PLY reader rejected the file (malformed or unsupported property types)");
  if (in.fail()) throw_io(path, "truncated or malformed: a value could not be read (" + counts() + ")");
  if (static_cast<long long>(mesh.points.size()) != header.n_vertices ||
      static_cast<long long>(mesh.faces.size()) != header.n_faces)
    throw_io(path, "inconsistent: " + counts());
  // The reader sets each requested attribute for every vertex it reads.
  if ((header.has_normals && mesh.normals.size() != mesh.points.size()) ||
      (header.has_texcoords && mesh.texcoords.size() != mesh.points.size()))
    throw_io(path, "OpenMesh's PLY reader did not return the normals or texture coordinates the header declares");
  mesh.warnings = std::move(header.warnings);
  return mesh;
}

}  // namespace scm::io_detail
