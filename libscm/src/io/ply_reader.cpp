// PLY (ascii, binary little- and big-endian) into a RawMesh.
//
// Our own parser rather than OpenMesh's: OpenMesh 9.0's reader rounds every
// coordinate to float, hangs on a header without end_header, crashes on a
// property before any element, misreads integer coordinates and list
// properties other than the face's, "succeeds" on an ASCII file cut in its
// face list, and allocates from the header's counts before reading a byte
// (a face list claiming 2^31 entries peaked at 15 GB). Here every count read
// from the file is checked against the bytes left before anything is sized
// by it (a face counts at least its three corners): memory stays within
// about 15 times the file (a face of three one-byte indices in 4 bytes
// becomes a vector of 3 ints, some 56 bytes).
#include "readers.h"

#include "scm/core/error.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_set>
#include <vector>

namespace scm::io_detail {
namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

/// The PLY type names (both spellings) and their sizes.
bool scalar_from_name(std::string_view name, Scalar& type) {
  static const std::pair<std::string_view, Scalar> kTypes[] = {
      {"char", Scalar::Int8},      {"int8", Scalar::Int8},       {"uchar", Scalar::UInt8},
      {"uint8", Scalar::UInt8},    {"short", Scalar::Int16},     {"int16", Scalar::Int16},
      {"ushort", Scalar::UInt16},  {"uint16", Scalar::UInt16},   {"int", Scalar::Int32},
      {"int32", Scalar::Int32},    {"uint", Scalar::UInt32},     {"uint32", Scalar::UInt32},
      {"float", Scalar::Float32},  {"float32", Scalar::Float32}, {"double", Scalar::Float64},
      {"float64", Scalar::Float64}};
  for (const auto& [n, t] : kTypes)
    if (n == name) {
      type = t;
      return true;
    }
  return false;
}

int scalar_size(Scalar t) {
  switch (t) {
    case Scalar::Int8:
    case Scalar::UInt8: return 1;
    case Scalar::Int16:
    case Scalar::UInt16: return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
  }
  return 8;
}

bool is_float(Scalar t) { return t == Scalar::Float32 || t == Scalar::Float64; }

struct PlyProperty {
  std::string name;
  Scalar type = Scalar::Float32;  // the entries' type, for a list
  bool is_list = false;
  Scalar count_type = Scalar::UInt8;  // lists only
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  // first byte after the end_header line
};

/// Parses the header strictly, line by line, as the PLY format defines it.
PlyHeader parse_header(std::string_view bytes, const std::string& path) {
  PlyHeader header;
  // Names seen, for the duplicate checks (hashed: a header may be long).
  std::unordered_set<std::string> element_names, property_names;
  std::size_t pos = 0, line_no = 0;
  auto fail = [&](const std::string& what) {
    throw_io(path, "PLY header line " + std::to_string(line_no) + ": " + what);
  };
  while (pos < bytes.size()) {
    const std::size_t nl = bytes.find('\n', pos);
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
      if (w[1] == "ascii") header.format = PlyFormat::Ascii;
      else if (w[1] == "binary_little_endian") header.format = PlyFormat::BinaryLittleEndian;
      else if (w[1] == "binary_big_endian") header.format = PlyFormat::BinaryBigEndian;
      else fail("unknown PLY format '" + std::string(w[1]) + "'");
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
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
      const auto r = std::from_chars(count.data(), count.data() + count.size(), e.count);
      if (r.ec != std::errc() || r.ptr != count.data() + count.size() || e.count > 0xFFFFFFFFull)
        fail("bad element count '" + std::string(count) + "' (a count from 0 to 4294967295)");
      if (!element_names.insert(e.name).second) fail("the element '" + e.name + "' is declared twice");
      property_names.clear();
      header.elements.push_back(std::move(e));
      continue;
    }
    if (w[0] == "property") {
      if (header.elements.empty()) fail("a property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        p.is_list = true;
        p.name = std::string(w[4]);
        if (!scalar_from_name(w[2], p.count_type) || !scalar_from_name(w[3], p.type))
          fail("unknown type in the list property '" + p.name + "'");
        if (is_float(p.count_type)) fail("the list property '" + p.name + "' has a floating-point count type");
      } else if (w.size() == 3) {
        p.name = std::string(w[2]);
        if (!scalar_from_name(w[1], p.type)) fail("unknown property type '" + std::string(w[1]) + "'");
      } else {
        fail("expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      if (!property_names.insert(p.name).second)
        fail("the element '" + header.elements.back().name + "' declares '" + p.name + "' twice");
      header.elements.back().properties.push_back(std::move(p));
      continue;
    }
    fail("unknown keyword '" + std::string(w[0]) + "'");
  }
  throw_io(path, "the PLY header has no 'end_header' line (truncated or not a PLY file)");
}

/// Reads the body's values one at a time, in order. Every read either
/// returns a value or throws naming the place; counts are checked against
/// the bytes left before the caller sizes anything by them.
class BodyReader {
 public:
  BodyReader(std::string_view bytes, std::size_t offset, PlyFormat format, const std::string& path)
      : bytes_(bytes), pos_(offset), format_(format), path_(path) {}

  std::size_t bytes_left() const { return bytes_.size() - pos_; }

  /// The fewest bytes one value of `type` can take in this body: its size
  /// in binary; a digit and a separator in ASCII.
  std::size_t min_bytes(Scalar type) const { return format_ == PlyFormat::Ascii ? 2 : scalar_size(type); }

  /// Whether `n` values of at least `each` bytes can still follow (the last
  /// value of an ASCII file may lack its separator).
  bool can_hold(std::uint64_t n, std::size_t each) const {
    if (n == 0) return true;
    const std::uint64_t slack = format_ == PlyFormat::Ascii ? 1 : 0;
    return n <= (bytes_left() + slack) / each;
  }

  double read_double(Scalar type, const char* what) {
    if (format_ == PlyFormat::Ascii) {
      const std::string_view t = token(what);
      double v = 0.0;
      const char* end = t.data() + t.size();
      const auto r = is_float(type) ? std::from_chars(t.data(), end, v) : from_chars_integer(t, v);
      if (r.ec != std::errc() || r.ptr != end)
        fail(std::string("bad ") + what + " '" + std::string(t) + "'" +
             (is_float(type) ? "" : " (the header declares an integer type)"));
      return v;
    }
    return binary(type, what);
  }

  /// An integer value (list counts, vertex indices); throws if it is not one
  /// or does not fit an int.
  long long read_integer(Scalar type, const char* what) {
    const double v = read_double(type, what);
    if (!(v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()) || v != std::floor(v)) {
      // Every integer of the PLY types is exact in a double.
      const bool integral = std::abs(v) < 1e18 && v == std::floor(v);
      fail(std::string(what) + " " + (integral ? std::to_string(static_cast<long long>(v)) : std::to_string(v)) +
           " is out of range (at most 2147483647)");
    }
    return static_cast<long long>(v);
  }

  /// The rest of the file after the last element must be empty (ASCII:
  /// whitespace only): data beyond what the header declares means the
  /// header's counts are wrong, and reading them would drop that data.
  void expect_end() {
    if (format_ == PlyFormat::Ascii) {
      while (pos_ < bytes_.size() && is_space(bytes_[pos_])) ++pos_;
      if (pos_ < bytes_.size()) fail("data after the last element the header declares (the header's counts are wrong)");
    } else if (pos_ < bytes_.size()) {
      throw_io(path_, "inconsistent: " + std::to_string(bytes_left()) +
                          " bytes after the last element the header declares (the header's counts are wrong)");
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    if (format_ == PlyFormat::Ascii) {
      const std::size_t line = 1 + static_cast<std::size_t>(std::count(bytes_.begin(), bytes_.begin() + pos_, '\n'));
      throw_io(path_, "PLY line " + std::to_string(line) + ": " + what);
    }
    throw_io(path_, "PLY byte " + std::to_string(pos_) + ": " + what);
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

  static std::from_chars_result from_chars_integer(std::string_view t, double& v) {
    long long i = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), i);
    v = static_cast<double>(i);
    return r;
  }

  std::string_view token(const char* what) {
    while (pos_ < bytes_.size() && is_space(bytes_[pos_])) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && !is_space(bytes_[pos_])) ++pos_;
    if (pos_ == start) fail(std::string("truncated: the file ends where a ") + what + " should be");
    return bytes_.substr(start, pos_ - start);
  }

  double binary(Scalar type, const char* what) {
    const int size = scalar_size(type);
    if (bytes_left() < static_cast<std::size_t>(size))
      fail(std::string("truncated: the file ends where a ") + what + " should be");
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, size);
    pos_ += size;
    if ((format_ == PlyFormat::BinaryBigEndian) == host_is_little_endian()) std::reverse(b, b + size);
    switch (type) {
      case Scalar::Int8: return static_cast<double>(static_cast<std::int8_t>(b[0]));
      case Scalar::UInt8: return static_cast<double>(b[0]);
      case Scalar::Int16: return load<std::int16_t>(b);
      case Scalar::UInt16: return load<std::uint16_t>(b);
      case Scalar::Int32: return load<std::int32_t>(b);
      case Scalar::UInt32: return load<std::uint32_t>(b);
      case Scalar::Float32: return load<float>(b);
      case Scalar::Float64: return load<double>(b);
    }
    return 0.0;
  }

  static bool host_is_little_endian() {
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    return first == 1;
  }

  template <typename T>
  static double load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }

  std::string_view bytes_;
  std::size_t pos_;
  PlyFormat format_;
  const std::string& path_;
};

/// Where the vertex element's values go: per property, a slot (x, y, z,
/// normal x/y/z, texture u/v) or none.
enum Slot { kNone = -1, kX, kY, kZ, kNx, kNy, kNz, kU, kV, kSlots };

std::vector<int> vertex_slots(const PlyElement& vertex, std::vector<std::string>& warnings, const std::string& path) {
  std::vector<int> slots(vertex.properties.size(), kNone);
  auto find = [&](const char* name) {
    for (std::size_t k = 0; k < vertex.properties.size(); ++k)
      if (!vertex.properties[k].is_list && vertex.properties[k].name == name) return static_cast<int>(k);
    return -1;
  };
  const int xyz[3] = {find("x"), find("y"), find("z")};
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
    throw_io(path, "the PLY vertex element lacks one of the properties x, y, z");
  for (int k = 0; k < 3; ++k) slots[xyz[k]] = kX + k;

  const int n[3] = {find("nx"), find("ny"), find("nz")};
  const int n_found = (n[0] >= 0) + (n[1] >= 0) + (n[2] >= 0);
  if (n_found == 3)
    for (int k = 0; k < 3; ++k) slots[n[k]] = kNx + k;
  else if (n_found > 0)
    warnings.push_back("normals dropped: the PLY vertex element lacks one of nx, ny, nz; the remesh has none");

  // The first complete pair, in this order; a lone half is reported.
  static const char* const kPairs[][2] = {
      {"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
  std::string half;
  for (const auto& pair : kPairs) {
    const int a = find(pair[0]), b = find(pair[1]);
    if (a >= 0 && b >= 0) {
      slots[a] = kU, slots[b] = kV;
      return slots;
    }
    if ((a >= 0 || b >= 0) && half.empty()) half = std::string("'") + pair[0] + "', '" + pair[1] + "'";
  }
  if (!half.empty())
    warnings.push_back("texture coordinates dropped: the PLY vertex element has only one of " + half +
                       "; the remesh has none");
  return slots;
}

}  // namespace

RawMesh parse_ply(std::string_view bytes, const std::string& path) {
  const PlyHeader header = parse_header(bytes, path);
  int vertex_at = -1, face_at = -1;
  for (std::size_t i = 0; i < header.elements.size(); ++i) {
    const PlyElement& e = header.elements[i];
    if (e.name == "vertex") vertex_at = static_cast<int>(i);
    if (e.name == "face") face_at = static_cast<int>(i);
    if (e.name == "tristrips" && e.count > 0)
      throw_io(path, "triangle strips (PLY element 'tristrips') are not supported: re-export the mesh with faces");
    if (e.count > 0 && e.properties.empty())
      throw_io(path,
               "the PLY element '" + e.name + "' declares " + std::to_string(e.count) + " items but no properties");
  }
  if (vertex_at < 0) throw_io(path, "the PLY header declares no 'vertex' element");
  const PlyElement& vertex = header.elements[vertex_at];
  if (vertex.count > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
    throw_io(path, "the PLY header declares " + std::to_string(vertex.count) +
                       " vertices: more than a mesh index can hold (2^31 - 1)");

  RawMesh mesh;
  const std::vector<int> slots = vertex_slots(vertex, mesh.warnings, path);
  const bool has_normals = std::find(slots.begin(), slots.end(), kNx) != slots.end();
  const bool has_texcoords = std::find(slots.begin(), slots.end(), kU) != slots.end();
  int face_list = -1;
  if (face_at >= 0) {
    const PlyElement& face = header.elements[face_at];
    for (std::size_t k = 0; k < face.properties.size(); ++k)
      if (face.properties[k].is_list &&
          (face.properties[k].name == "vertex_indices" || face.properties[k].name == "vertex_index"))
        face_list = static_cast<int>(k);
    if (face_list < 0) throw_io(path, "the PLY face element has no list property 'vertex_indices'");
    if (is_float(face.properties[face_list].type))
      throw_io(path, "the PLY face indices are floating point: re-export them as integers");
  }

  BodyReader body(bytes, header.body_offset, header.format, path);
  for (std::size_t i = 0; i < header.elements.size(); ++i) {
    const PlyElement& e = header.elements[i];
    // Every item takes at least this much: a header count the bytes left
    // cannot hold is refused before anything is sized by it.
    // (A face's vertex list holds three entries at least.)
    std::size_t item_bytes = 0;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      item_bytes += body.min_bytes(p.is_list ? p.count_type : p.type);
      if (static_cast<int>(i) == face_at && static_cast<int>(k) == face_list) item_bytes += 3 * body.min_bytes(p.type);
    }
    if (!body.can_hold(e.count, item_bytes))
      throw_io(path, "truncated: the header declares " + std::to_string(e.count) + " '" + e.name +
                         "' items, which need at least " + std::to_string(e.count * item_bytes) +
                         " bytes, but the data has " + std::to_string(body.bytes_left()));
    const bool is_vertex = static_cast<int>(i) == vertex_at, is_face = static_cast<int>(i) == face_at;
    if (is_vertex) {
      mesh.points.reserve(e.count);
      if (has_normals) mesh.normals.reserve(e.count);
      if (has_texcoords) mesh.texcoords.reserve(e.count);
    }
    if (is_face) mesh.faces.reserve(e.count);
    double value[kSlots] = {};
    for (std::uint64_t item = 0; item < e.count; ++item) {
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (p.is_list) {
          const long long n = body.read_integer(p.count_type, "list count");
          if (n < 0) body.fail("negative list count " + std::to_string(n));
          if (!body.can_hold(static_cast<std::uint64_t>(n), body.min_bytes(p.type)))
            body.fail("truncated: a list of " + std::to_string(n) + " entries, but only " +
                      std::to_string(body.bytes_left()) + " bytes are left");
          if (is_face && static_cast<int>(k) == face_list) {
            // As the other readers: a face needs three corners (and so
            // every face kept takes at least four bytes of the file).
            if (n < 3)
              body.fail("face " + std::to_string(mesh.faces.size()) + " has " + std::to_string(n) +
                        " corners (the file is truncated or malformed)");
            std::vector<int> corners(static_cast<std::size_t>(n));
            for (int& c : corners) c = static_cast<int>(body.read_integer(p.type, "vertex index"));
            mesh.faces.push_back(std::move(corners));
          } else {
            for (long long j = 0; j < n; ++j) body.read_double(p.type, "list entry");
          }
          continue;
        }
        const double v = body.read_double(p.type, "value");
        if (is_vertex && slots[k] != kNone) value[slots[k]] = v;
      }
      if (is_vertex) {
        mesh.points.emplace_back(value[kX], value[kY], value[kZ]);
        if (has_normals) mesh.normals.emplace_back(value[kNx], value[kNy], value[kNz]);
        if (has_texcoords) mesh.texcoords.emplace_back(value[kU], value[kV]);
      }
    }
  }
  body.expect_end();
  return mesh;
}

}  // namespace scm::io_detail
