#include "corner_mesh.h"

#include "readers.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>

namespace scm::io_detail {

namespace {

/// A position as a hash key: its exact bits, with -0 taken as +0 so that
/// "exactly equal" means equal as numbers.
struct PositionKey {
  std::uint64_t bits[3];
  bool operator==(const PositionKey& o) const {
    return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2];
  }
};

PositionKey key_of(const Vec3& p) {
  PositionKey k{};
  for (int i = 0; i < 3; ++i) {
    const double v = p[i] == 0.0 ? 0.0 : p[i];
    std::memcpy(&k.bits[i], &v, sizeof v);
  }
  return k;
}

struct PositionKeyHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint64_t b : k.bits) h = (h ^ b) * 1099511628211ull ^ (b >> 29);
    return static_cast<std::size_t>(h);
  }
};

Vec3 flat_normal(const StoredPrimitive& p, const Triangle& t) {
  const Vec3 n = OpenMesh::cross(p.positions[t[1]] - p.positions[t[0]], p.positions[t[2]] - p.positions[t[0]]);
  const double length = n.norm();
  return length > 0.0 ? n / length : Vec3(0.0, 0.0, 0.0);
}

}  // namespace

bool store_attribute(StoredPrimitive& primitive, const std::string& semantic, std::size_t count, int components,
                     const std::vector<double>& values, std::string* problem) {
  auto need = [&](bool ok, const char* expected) {
    if (!ok && problem)
      *problem = semantic + " must be " + expected + ", not " + std::to_string(components) + " values";
    return ok;
  };
  const double* v = values.data();
  if (semantic == "POSITION" || semantic == "NORMAL") {
    if (!need(components == 3, "VEC3")) return false;
    auto& target = semantic == "POSITION" ? primitive.positions : primitive.normals;
    target.resize(count);
    for (std::size_t i = 0; i < count; ++i) target[i] = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    return true;
  }
  if (semantic == "COLOR_0") {
    if (!need(components == 3 || components == 4, "VEC3 or VEC4")) return false;
    primitive.colors.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const double* c = v + components * i;
      primitive.colors[i] = Vec4(c[0], c[1], c[2], components == 4 ? c[3] : 1.0);
    }
    return true;
  }
  if (semantic.rfind("TEXCOORD_", 0) == 0) {
    const std::string digits = semantic.substr(9);
    if (digits.size() > 2 || !is_decimal(digits)) return true;
    const int set = std::stoi(digits);
    if (set >= kMaxTexcoordSets) return true;
    if (!need(components == 2, "VEC2")) return false;
    if (static_cast<int>(primitive.texcoords.size()) <= set) primitive.texcoords.resize(set + 1);
    auto& target = primitive.texcoords[set];
    target.resize(count);
    for (std::size_t i = 0; i < count; ++i) target[i] = Vec2(v[2 * i], v[2 * i + 1]);
    return true;
  }
  return true;
}

std::size_t assemble_corner_mesh(const std::vector<TakenPrimitive>& parts, bool weld, RawMesh& out) {
  // Which attributes any part has: the others are filled with defaults.
  bool any_normals = false, any_colors = false;
  std::size_t texcoord_sets = 0;
  for (const TakenPrimitive& part : parts) {
    const StoredPrimitive& p = part.geometry;
    any_normals = any_normals || !p.normals.empty();
    any_colors = any_colors || !p.colors.empty();
    for (std::size_t s = 0; s < p.texcoords.size(); ++s)
      if (!p.texcoords[s].empty()) texcoord_sets = std::max(texcoord_sets, s + 1);
  }
  std::size_t corners = 0;
  for (const TakenPrimitive& part : parts) corners += 3 * part.geometry.triangles.size();

  out.points.clear();
  out.faces.clear();
  out.faces.reserve(corners / 3);
  out.face_materials.clear();
  out.face_materials.reserve(corners / 3);
  out.corner_normals.clear();
  out.corner_colors.clear();
  out.corner_texcoords.assign(texcoord_sets, {});
  if (any_normals) out.corner_normals.reserve(corners);
  if (any_colors) out.corner_colors.reserve(corners);
  for (auto& set : out.corner_texcoords) set.reserve(corners);

  bool filled_normals = false, filled_colors = false;
  std::vector<bool> filled_texcoords(texcoord_sets, false);
  std::unordered_map<PositionKey, int, PositionKeyHash> welded;
  for (const TakenPrimitive& part : parts) {
    const StoredPrimitive& p = part.geometry;
    const int offset = static_cast<int>(out.points.size());
    if (!weld) out.points.insert(out.points.end(), p.positions.begin(), p.positions.end());
    for (const Triangle& t : p.triangles) {
      std::vector<int> face(3);
      for (int k = 0; k < 3; ++k) {
        if (weld) {
          auto [it, inserted] = welded.emplace(key_of(p.positions[t[k]]), static_cast<int>(out.points.size()));
          if (inserted) out.points.push_back(p.positions[t[k]]);
          face[k] = it->second;
        } else {
          face[k] = offset + t[k];
        }
      }
      out.faces.push_back(std::move(face));
      out.face_materials.push_back(part.material);
      const Vec3 flat = any_normals && p.normals.empty() ? flat_normal(p, t) : Vec3(0.0, 0.0, 0.0);
      for (int k = 0; k < 3; ++k) {
        if (any_normals) out.corner_normals.push_back(p.normals.empty() ? flat : p.normals[t[k]]);
        if (any_colors) out.corner_colors.push_back(p.colors.empty() ? Vec4(1.0, 1.0, 1.0, 1.0) : p.colors[t[k]]);
        for (std::size_t s = 0; s < texcoord_sets; ++s) {
          const bool has = s < p.texcoords.size() && !p.texcoords[s].empty();
          out.corner_texcoords[s].push_back(has ? p.texcoords[s][t[k]] : Vec2(0.0, 0.0));
          if (!has) filled_texcoords[s] = true;
        }
      }
      filled_normals = filled_normals || (any_normals && p.normals.empty());
      filled_colors = filled_colors || (any_colors && p.colors.empty());
    }
  }
  if (filled_normals)
    out.warnings.push_back("some primitives have no NORMAL: their corners got the flat normal of their triangle");
  if (filled_colors) out.warnings.push_back("some primitives have no COLOR_0: their corners got white (1, 1, 1, 1)");
  for (std::size_t s = 0; s < texcoord_sets; ++s)
    if (filled_texcoords[s])
      out.warnings.push_back("some primitives have no TEXCOORD_" + std::to_string(s) +
                             ": their corners got texture coordinates (0, 0)");
  return out.points.size();
}

}  // namespace scm::io_detail
