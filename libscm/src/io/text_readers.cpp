// Strict readers for OBJ, OFF and STL (see readers.h for why these are ours
// and not OpenMesh's). Every coordinate is parsed as a double with
// std::from_chars (exact, locale-independent), every face is kept as written,
// and anything that looks like a cut-off file is an Error(Io) with the line.
// OBJ texture coordinates and normals are kept when they are per-vertex
// (see per_vertex_values); a seam drops them with a warning, never the file.
#include "readers.h"

#include "scm/core/error.h"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

namespace scm::io_detail {
namespace {

// ---------------------------------------------------------------------------
// Tokens and numbers

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

/// Splits the next whitespace-separated token off the front of `text`.
bool next_token(std::string_view& text, std::string_view& token) {
  std::size_t i = 0;
  while (i < text.size() && is_space(text[i])) ++i;
  if (i == text.size()) {
    text = {};
    return false;
  }
  std::size_t j = i;
  while (j < text.size() && !is_space(text[j])) ++j;
  token = text.substr(i, j - i);
  text.remove_prefix(j);
  return true;
}

bool parse_double(std::string_view t, double& value) {
  // from_chars rejects a leading '+', which some exporters write.
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  auto r = std::from_chars(t.data(), t.data() + t.size(), value);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parse_int(std::string_view t, long long& value) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  auto r = std::from_chars(t.data(), t.data() + t.size(), value);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

std::string quoted(std::string_view t) {
  // Keep messages short when a binary file was given a text extension.
  constexpr std::size_t kMax = 40;
  std::string s(t.substr(0, kMax));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + s + (t.size() > kMax ? "...'" : "'");
}

/// The text without a UTF-8 byte-order mark: editors on Windows write one,
/// and read as part of the first keyword it would turn the first vertex
/// into an unknown line and shift every index after it.
std::string_view without_bom(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

/// Physical lines, without the terminator (LF or CRLF), numbered from 1.
class Lines {
 public:
  explicit Lines(std::string_view text) : rest_(text) {}
  bool next(std::string_view& line) {
    if (rest_.empty()) return false;
    ++number_;
    std::size_t nl = rest_.find('\n');
    if (nl == std::string_view::npos) {
      line = rest_;
      rest_ = {};
    } else {
      line = rest_.substr(0, nl);
      rest_.remove_prefix(nl + 1);
    }
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return true;
  }
  std::size_t number() const { return number_; }

 private:
  std::string_view rest_;
  std::size_t number_ = 0;
};

std::string_view strip_comment(std::string_view line) {
  std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

bool is_blank(std::string_view line) {
  for (char c : line)
    if (!is_space(c)) return false;
  return true;
}

/// Reads exactly three coordinates from `rest`; extra values (OBJ's w or
/// vertex colours, OFF's normals/colours/texture coordinates) are ignored.
/// Returns how many coordinates were found when fewer than three.
int parse_xyz(std::string_view rest, Vec3& p, std::string_view& bad_token) {
  std::string_view tok;
  for (int k = 0; k < 3; ++k) {
    if (!next_token(rest, tok)) return k;
    double v = 0.0;
    if (!parse_double(tok, v)) {
      bad_token = tok;
      return -1;
    }
    p[k] = v;
  }
  return 3;
}

/// The next vertex position of `mesh` from `rest`, or an Error(Io) that says
/// where and why (`where` is the "line N: " prefix).
Vec3 read_vertex(std::string_view rest, const RawMesh& mesh, const std::string& path, const std::string& where) {
  Vec3 p(0.0, 0.0, 0.0);
  std::string_view bad;
  const int found = parse_xyz(rest, p, bad);
  if (found < 0) throw_io(path, where + "cannot parse " + quoted(bad) + " as a coordinate");
  if (found < 3)
    throw_io(path, where + "vertex " + std::to_string(mesh.points.size()) + " has only " + std::to_string(found) +
                       " coordinates (the file is truncated or malformed)");
  return p;
}

// ---------------------------------------------------------------------------
// OBJ

/// One face corner "v", "v/vt", "v//vn" or "v/vt/vn", 0-based; -1 for an
/// attribute the corner does not give.
struct ObjCorner {
  int vertex = 0;
  int texcoord = -1;
  int normal = -1;
};

/// The 0-based index of an OBJ reference `text` ("7", or "-2", which counts
/// back from the last of the `n_read` elements read so far); false if `text`
/// is not a non-zero integer. The range is the caller's to check.
bool obj_index(std::string_view text, long long n_read, long long& zero_based) {
  long long v = 0;
  if (!parse_int(text, v) || v == 0) return false;
  zero_based = v > 0 ? v - 1 : n_read + v;
  return true;
}

/// Parses a face corner. Vertex indices out of range are kept (validation
/// reports them with the face); texture coordinate and normal indices must
/// name a `vt` / `vn` line read before this one, since nothing downstream
/// could report them.
bool obj_corner(std::string_view token, std::size_t n_points, std::size_t n_texcoords, std::size_t n_normals,
                ObjCorner& corner, std::string& problem) {
  const std::size_t slash1 = token.find('/');
  std::string_view head = token.substr(0, slash1);
  long long v = 0;
  if (!parse_int(head, v)) {
    problem = "cannot parse face corner " + quoted(token);
    return false;
  }
  if (v == 0) {
    problem = "face corner " + quoted(token) + " has vertex index 0 (OBJ indices start at 1)";
    return false;
  }
  long long zero_based = v > 0 ? v - 1 : static_cast<long long>(n_points) + v;
  if (zero_based < std::numeric_limits<int>::min() || zero_based > std::numeric_limits<int>::max()) {
    problem = "face corner " + quoted(token) + " is out of the supported index range";
    return false;
  }
  corner = ObjCorner{};
  corner.vertex = static_cast<int>(zero_based);
  if (slash1 == std::string_view::npos) return true;

  std::string_view tail = token.substr(slash1 + 1);
  const std::size_t slash2 = tail.find('/');
  const std::string_view vt_text = tail.substr(0, slash2);
  const std::string_view vn_text = slash2 == std::string_view::npos ? std::string_view() : tail.substr(slash2 + 1);
  if (slash2 != std::string_view::npos && vn_text.empty()) {
    problem = "cannot parse face corner " + quoted(token) + " (a '/' with no normal index after it)";
    return false;
  }
  // One attribute reference: parsed, then checked against the lines read so far.
  auto reference = [&](std::string_view text, std::size_t n_read, const char* what, const char* keyword, int& out) {
    long long i = 0;
    if (!obj_index(text, static_cast<long long>(n_read), i)) {
      problem = "cannot parse the " + std::string(what) + " index of face corner " + quoted(token) +
                " (OBJ indices start at 1)";
      return false;
    }
    if (i < 0 || i >= static_cast<long long>(n_read)) {
      problem = "face corner " + quoted(token) + " references " + what + " " + std::string(text) + ", but " +
                std::to_string(n_read) + " '" + keyword + "' lines come before this line";
      return false;
    }
    out = static_cast<int>(i);
    return true;
  };
  if (!vt_text.empty() && !reference(vt_text, n_texcoords, "texture coordinate", "vt", corner.texcoord)) return false;
  if (!vn_text.empty() && !reference(vn_text, n_normals, "normal", "vn", corner.normal)) return false;
  return true;
}

bool same_value(double a, double b) {
  return a == b || std::memcmp(&a, &b, sizeof a) == 0;  // the second: the same NaN
}
template <typename V>
bool same_value(const V& a, const V& b) {
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!same_value(a[k], b[k])) return false;
  return true;
}

/// Turns OBJ's per-corner attribute references into one value per vertex,
/// or nothing with a warning when the file's values are not per-vertex.
/// `refs` holds, per corner of `mesh.faces` (flattened), the attribute index
/// or -1. Values are compared, not indices: exporters often write one `vt`
/// per corner with equal values. Vertices no face uses get zeros
/// (require_disk drops them).
template <typename V>
std::vector<V> per_vertex_values(const RawMesh& mesh, const std::vector<int>& refs, const std::vector<V>& values,
                                 const std::string& noun, const char* keyword, const char* split_reason,
                                 std::vector<std::string>& warnings) {
  const std::size_t n_points = mesh.points.size();
  auto in_range = [&](int v) { return v >= 0 && static_cast<std::size_t>(v) < n_points; };
  std::size_t given = 0, missing_face = 0, missing_corner = 0;
  bool missing = false;
  {
    std::size_t c = 0;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
      for (std::size_t k = 0; k < mesh.faces[f].size(); ++k, ++c) {
        if (!in_range(mesh.faces[f][k])) continue;
        if (refs[c] >= 0) {
          ++given;
        } else if (!missing) {
          missing = true;
          missing_face = f;
          missing_corner = k;
        }
      }
  }
  if (given == 0) {
    if (!values.empty())
      warnings.push_back(std::to_string(values.size()) + " '" + keyword + "' lines are not used by any face: " + noun +
                         " ignored; the remesh has none");
    return {};
  }
  if (missing) {
    warnings.push_back(noun + " dropped: face " + std::to_string(missing_face) + " gives none at its corner " +
                       std::to_string(missing_corner) + " while other corners do; the remesh has none");
    return {};
  }
  std::vector<V> out(n_points, V(0.0));
  std::vector<char> assigned(n_points, 0);
  std::size_t c = 0;
  for (const std::vector<int>& face : mesh.faces)
    for (int v : face) {
      const int r = refs[c++];
      if (!in_range(v)) continue;
      if (!assigned[v]) {
        out[v] = values[r];
        assigned[v] = 1;
      } else if (!same_value(out[v], values[r])) {
        // Count the distinct values of this vertex, for the message.
        std::vector<V> distinct;
        std::size_t d = 0;
        for (const std::vector<int>& g : mesh.faces)
          for (int u : g) {
            const int s = refs[d++];
            if (u != v) continue;
            bool seen = false;
            for (const V& x : distinct) seen = seen || same_value(x, values[s]);
            if (!seen) distinct.push_back(values[s]);
          }
        warnings.push_back(noun + " dropped: vertex " + std::to_string(v) + " has " + std::to_string(distinct.size()) +
                           " different ones (" + split_reason + "); the remesh has none");
        return {};
      }
    }
  return out;
}

/// The OBJ statements that do not change the surface (geometry, grouping,
/// display and free-form keywords of the format), skipped without a word.
bool is_known_obj_keyword(std::string_view k) {
  static const std::string_view kKnown[] = {
      "vp",     "l",      "p",     "g",        "o",        "s",    "mg",         "usemtl",    "mtllib",
      "usemap", "maplib", "bevel", "c_interp", "d_interp", "lod",  "shadow_obj", "trace_obj", "ctech",
      "stech",  "cstype", "deg",   "bmat",     "step",     "curv", "curv2",      "surf",      "parm",
      "trim",   "hole",   "scrv",  "sp",       "end",      "con",  "call",       "csh"};
  for (std::string_view known : kKnown)
    if (k == known) return true;
  return false;
}

}  // namespace

RawMesh parse_obj(std::string_view bytes, const std::string& path) {
  RawMesh mesh;
  std::vector<Vec2> vt;
  std::vector<Vec3> vn;
  std::vector<int> corner_vt, corner_vn;  // per face corner, flattened: the vt / vn index or -1
  Lines lines(without_bom(bytes));
  std::string_view physical;
  std::string joined;  // only used for lines continued with a backslash
  std::string unknown_keyword;  // the first one, for the warning
  std::size_t unknown_lines = 0, unknown_first_line = 0;
  while (lines.next(physical)) {
    std::string_view line = strip_comment(physical);
    std::size_t first_line = lines.number();
    // A trailing backslash continues the statement on the next line; the
    // pieces are appended in place (linear in the statement's length).
    auto continued = [](std::string_view text, std::size_t& end) {
      end = text.size();
      while (end > 0 && is_space(text[end - 1])) --end;
      return end > 0 && text[end - 1] == '\\';
    };
    std::size_t end = 0;
    if (continued(line, end)) {
      joined.assign(line.substr(0, end - 1));
      std::string_view more;
      while (lines.next(more)) {
        more = strip_comment(more);
        joined.push_back(' ');
        if (!continued(more, end)) {
          joined.append(more);
          break;
        }
        joined.append(more.substr(0, end - 1));
      }
      line = joined;
    }
    auto where = [&]() { return "line " + std::to_string(first_line) + ": "; };

    std::string_view rest = line, keyword;
    if (!next_token(rest, keyword)) continue;
    if (keyword == "v") {
      mesh.points.push_back(read_vertex(rest, mesh, path, where()));
    } else if (keyword == "vt") {
      // "vt u [v [w]]": v defaults to 0 as the format says; w is ignored.
      Vec2 t(0.0, 0.0);
      std::string_view tok;
      int found = 0;
      for (; found < 2 && next_token(rest, tok); ++found)
        if (!parse_double(tok, t[found]))
          throw_io(path, where() + "cannot parse " + quoted(tok) + " as a texture coordinate");
      if (found == 0)
        throw_io(path, where() + "texture coordinate " + std::to_string(vt.size()) +
                           " has no values (the file is truncated or malformed)");
      vt.push_back(t);
    } else if (keyword == "vn") {
      Vec3 n(0.0, 0.0, 0.0);
      std::string_view bad;
      const int found = parse_xyz(rest, n, bad);
      if (found < 0) throw_io(path, where() + "cannot parse " + quoted(bad) + " as a normal coordinate");
      if (found < 3)
        throw_io(path, where() + "normal " + std::to_string(vn.size()) + " has only " + std::to_string(found) +
                           " coordinates (the file is truncated or malformed)");
      vn.push_back(n);
    } else if (keyword == "f" || keyword == "fo") {
      std::vector<int> face;
      std::string_view tok;
      std::string problem;
      while (next_token(rest, tok)) {
        ObjCorner corner;
        if (!obj_corner(tok, mesh.points.size(), vt.size(), vn.size(), corner, problem))
          throw_io(path, where() + problem);
        face.push_back(corner.vertex);
        corner_vt.push_back(corner.texcoord);
        corner_vn.push_back(corner.normal);
      }
      if (face.size() < 3)
        throw_io(path, where() + "face " + std::to_string(mesh.faces.size()) + " has only " +
                           std::to_string(face.size()) + " corners (the file is truncated or malformed)");
      mesh.faces.push_back(std::move(face));
    }
    // Everything else (vp, g, o, s, usemtl, mtllib, l, p, ...) does not
    // change the surface and is skipped; a keyword the format does not
    // define is said, since it may be a line the file meant as geometry.
    else if (!is_known_obj_keyword(keyword)) {
      if (unknown_lines++ == 0) unknown_keyword = quoted(keyword), unknown_first_line = first_line;
    }
  }
  if (unknown_lines > 0)
    mesh.warnings.push_back(std::to_string(unknown_lines) + " line(s) with a keyword OBJ does not define skipped (" +
                            unknown_keyword + " on line " + std::to_string(unknown_first_line) + ")");
  mesh.texcoords = per_vertex_values(mesh, corner_vt, vt, "texture coordinates", "vt", "a UV seam", mesh.warnings);
  mesh.normals =
      per_vertex_values(mesh, corner_vn, vn, "normals", "vn", "split normals, e.g. at a hard edge", mesh.warnings);
  return mesh;
}

// ---------------------------------------------------------------------------
// OFF

RawMesh parse_off(std::string_view bytes, const std::string& path) {
  Lines lines(without_bom(bytes));
  std::string_view physical;
  auto where = [&]() { return "line " + std::to_string(lines.number()) + ": "; };
  // The next line with content, comments removed.
  auto next_content = [&](std::string_view& line) {
    while (lines.next(physical)) {
      line = strip_comment(physical);
      if (!is_blank(line)) return true;
    }
    return false;
  };

  std::string_view line;
  if (!next_content(line)) throw_io(path, "no OFF header (the file has no content)");
  std::string_view rest = line, tok;
  next_token(rest, tok);
  long long dummy = 0;
  std::string_view counts_text;
  if (parse_int(tok, dummy)) {
    counts_text = line;  // header keyword omitted, as some writers do
  } else {
    // [ST][C][N][4][n]OFF: the prefixes only add per-vertex values after
    // x y z, which the line-based vertex parsing below ignores.
    std::string_view k = tok;
    if (k.substr(0, 2) == "ST") k.remove_prefix(2);
    if (!k.empty() && k.front() == 'C') k.remove_prefix(1);
    if (!k.empty() && k.front() == 'N') k.remove_prefix(1);
    if (!k.empty() && (k.front() == '4' || k.front() == 'n'))
      throw_io(path, "only 3D OFF files are supported, this one is " + quoted(tok));
    if (k != "OFF") throw_io(path, "not an OFF file: it starts with " + quoted(tok) + " instead of 'OFF'");
    std::string_view after = rest, word;
    if (next_token(after, word) && word == "BINARY")
      throw_io(path, "binary OFF is not supported: convert the file to ASCII OFF or PLY");
    counts_text = rest;
    if (is_blank(counts_text) && !next_content(counts_text))
      throw_io(path, "truncated: the OFF header has no vertex and face counts");
  }

  long long counts[2] = {0, 0};
  for (long long& c : counts) {
    if (!next_token(counts_text, tok) || !parse_int(tok, c) || c < 0)
      throw_io(path, where() + "expected the vertex and face counts 'V F E' after 'OFF'");
  }
  // The counts come from the file: reserve no more than its size can hold
  // (each vertex line has at least 6 bytes, each face line at least 8).
  RawMesh mesh;
  mesh.points.reserve(static_cast<std::size_t>(std::min<long long>(counts[0], bytes.size() / 6)));
  mesh.faces.reserve(static_cast<std::size_t>(std::min<long long>(counts[1], bytes.size() / 8)));
  auto truncated = [&]() {
    throw_io(path, "truncated: the header declares " + std::to_string(counts[0]) + " vertices and " +
                       std::to_string(counts[1]) + " faces, but the file ends after " +
                       std::to_string(mesh.points.size()) + " vertices and " + std::to_string(mesh.faces.size()) +
                       " faces");
  };

  while (static_cast<long long>(mesh.points.size()) < counts[0]) {
    if (!next_content(line)) truncated();
    mesh.points.push_back(read_vertex(line, mesh, path, where()));
  }
  while (static_cast<long long>(mesh.faces.size()) < counts[1]) {
    if (!next_content(line)) truncated();
    std::string_view r = line;
    long long n = 0;
    if (!next_token(r, tok) || !parse_int(tok, n))
      throw_io(path, where() + "expected the corner count of face " + std::to_string(mesh.faces.size()));
    if (n < 3)
      throw_io(path, where() + "face " + std::to_string(mesh.faces.size()) + " has " + std::to_string(n) +
                         " corners (the file is truncated or malformed)");
    std::vector<int> face;
    for (long long k = 0; k < n; ++k) {
      long long index = 0;
      if (!next_token(r, tok))
        throw_io(path, where() + "face " + std::to_string(mesh.faces.size()) + " declares " + std::to_string(n) +
                           " corners but lists " + std::to_string(k) + " (the file is truncated or malformed)");
      if (!parse_int(tok, index) || index < std::numeric_limits<int>::min() || index > std::numeric_limits<int>::max())
        throw_io(path, where() + "cannot parse " + quoted(tok) + " as a vertex index");
      face.push_back(static_cast<int>(index));  // range checked by validation
    }
    // Whatever follows the indices is a face colour: ignored.
    mesh.faces.push_back(std::move(face));
  }
  // More content means the header's counts are wrong: reading only what
  // they declare would drop the rest of the surface without a word.
  if (next_content(line))
    throw_io(path, where() + "more data after the " + std::to_string(counts[0]) + " vertices and " +
                       std::to_string(counts[1]) + " faces the header declares (its counts are wrong)");
  return mesh;
}

// ---------------------------------------------------------------------------
// STL

namespace {

std::uint32_t le_u32(const char* p) {
  const auto* u = reinterpret_cast<const unsigned char*>(p);
  return std::uint32_t(u[0]) | (std::uint32_t(u[1]) << 8) | (std::uint32_t(u[2]) << 16) | (std::uint32_t(u[3]) << 24);
}

float le_f32(const char* p) {
  std::uint32_t bits = le_u32(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

/// STL stores every triangle with its own three corners: the only way to get
/// a surface back is to merge corners at exactly equal positions (no
/// tolerance, so nothing that was apart in the exporter's mesh is joined).
class ExactWelder {
 public:
  explicit ExactWelder(RawMesh& mesh) : mesh_(mesh) {}
  int index_of(const Vec3& p) {
    Key key{bits(p[0]), bits(p[1]), bits(p[2])};
    auto [it, inserted] = map_.try_emplace(key, static_cast<int>(mesh_.points.size()));
    if (inserted) mesh_.points.push_back(p);
    return it->second;
  }

 private:
  struct Key {
    std::uint64_t x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
      h ^= k.y + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h ^= k.z + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      return static_cast<std::size_t>(h);
    }
  };
  static std::uint64_t bits(double v) {
    if (v == 0.0) v = 0.0;  // -0 and +0 are the same position
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  }
  RawMesh& mesh_;
  std::unordered_map<Key, int, Hash> map_;
};

RawMesh parse_stl_binary(std::string_view bytes, std::uint32_t n_triangles) {
  RawMesh mesh;
  mesh.faces.reserve(n_triangles);
  mesh.points.reserve(n_triangles / 2 + 3);
  ExactWelder weld(mesh);
  const char* record = bytes.data() + 84;
  for (std::uint32_t t = 0; t < n_triangles; ++t, record += 50) {
    std::vector<int> face(3);
    for (int c = 0; c < 3; ++c) {
      const char* v = record + 12 + 12 * c;  // after the facet normal
      face[c] = weld.index_of(Vec3(le_f32(v), le_f32(v + 4), le_f32(v + 8)));
    }
    mesh.faces.push_back(std::move(face));
  }
  return mesh;
}

RawMesh parse_stl_ascii(std::string_view text, const std::string& path) {
  RawMesh mesh;
  ExactWelder weld(mesh);
  std::string_view tok;
  auto skip_line = [&]() {
    std::size_t nl = text.find('\n');
    text = nl == std::string_view::npos ? std::string_view() : text.substr(nl + 1);
  };
  auto facet_where = [&]() { return "facet " + std::to_string(mesh.faces.size()) + ": "; };
  auto expect = [&](std::string_view word) {
    if (!next_token(text, tok)) throw_io(path, facet_where() + "the file ends inside the facet (truncated)");
    if (tok != word) throw_io(path, facet_where() + "expected '" + std::string(word) + "', found " + quoted(tok));
  };
  auto number = [&]() {
    double v = 0.0;
    if (!next_token(text, tok)) throw_io(path, facet_where() + "the file ends inside the facet (truncated)");
    if (!parse_double(tok, v)) throw_io(path, facet_where() + "cannot parse " + quoted(tok) + " as a number");
    return v;
  };

  if (!next_token(text, tok) || tok != "solid")
    throw_io(path, "not an STL file: neither a binary STL of consistent size nor ASCII STL starting with 'solid'");
  skip_line();  // the solid's name may contain anything
  while (true) {
    if (!next_token(text, tok))
      throw_io(path,
               "truncated: the file ends after " + std::to_string(mesh.faces.size()) + " facets without 'endsolid'");
    if (tok == "endsolid") {
      skip_line();
      // Some exporters write several solids into one file.
      if (!next_token(text, tok)) break;
      if (tok != "solid") throw_io(path, "unexpected " + quoted(tok) + " after 'endsolid'");
      skip_line();
      continue;
    }
    if (tok != "facet") throw_io(path, facet_where() + "expected 'facet' or 'endsolid', found " + quoted(tok));
    expect("normal");
    for (int k = 0; k < 3; ++k) number();  // the stored normal is not needed
    expect("outer");
    expect("loop");
    std::vector<int> face;
    while (true) {
      if (!next_token(text, tok)) throw_io(path, facet_where() + "the file ends inside the facet (truncated)");
      if (tok == "endloop") break;
      if (tok != "vertex") throw_io(path, facet_where() + "expected 'vertex' or 'endloop', found " + quoted(tok));
      double x = number(), y = number(), z = number();
      face.push_back(weld.index_of(Vec3(x, y, z)));
    }
    expect("endfacet");
    if (face.size() < 3)
      throw_io(path, facet_where() + "has only " + std::to_string(face.size()) + " vertices (malformed)");
    mesh.faces.push_back(std::move(face));  // more than 3 is kept for validation to report
  }
  return mesh;
}

bool starts_with_solid(std::string_view bytes) {
  std::string_view tok;
  return next_token(bytes, tok) && tok == "solid";
}

}  // namespace

RawMesh parse_stl(std::string_view bytes, const std::string& path) {
  // Binary STL: 80-byte header, uint32 count, 50 bytes per triangle. The size
  // must match exactly; a binary header may itself begin with "solid", so the
  // size test comes first, and a file with a NUL byte is no ASCII STL.
  const std::string_view text = without_bom(bytes);
  if (bytes.size() >= 84) {
    std::uint64_t n = le_u32(bytes.data() + 80);
    if (84 + 50 * n == bytes.size()) return parse_stl_binary(bytes, static_cast<std::uint32_t>(n));
    if (!starts_with_solid(text) || bytes.find('\0') != std::string_view::npos)
      throw_io(path, "binary STL of the wrong size (truncated?): the header declares " + std::to_string(n) +
                         " triangles, which need " + std::to_string(84 + 50 * n) + " bytes, but the file has " +
                         std::to_string(bytes.size()));
  } else if (!starts_with_solid(text)) {
    throw_io(path, "too short for a binary STL (" + std::to_string(bytes.size()) +
                       " bytes, the header alone has 84) and not ASCII STL either");
  }
  return parse_stl_ascii(text, path);
}

}  // namespace scm::io_detail
