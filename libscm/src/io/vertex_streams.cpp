#include "io/vertex_streams.h"

#include "scm/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scm {

namespace {

[[noreturn]] void invalid(const std::string& what, const std::string& message) {
  throw Error(ErrorCode::InvalidArgument, what + ": " + message);
}

void check_size(std::size_t size, std::size_t points, const std::string& what, const char* attribute) {
  if (size != 0 && size != points)
    invalid(what, std::string("has ") + std::to_string(size) + " " + attribute + " for " + std::to_string(points) +
                      " points: give none or one per point");
}

/// Area-weighted vertex normals (the cross products summed unnormalized).
std::vector<Vec3> triangle_normal_sums(const TriangleMesh& mesh) {
  std::vector<Vec3> sums(mesh.points.size(), Vec3(0, 0, 0));
  for (const Triangle& t : mesh.triangles) {
    const Vec3 n = OpenMesh::cross(mesh.points[t[1]] - mesh.points[t[0]], mesh.points[t[2]] - mesh.points[t[0]]);
    for (int k = 0; k < 3; ++k) sums[t[k]] += n;
  }
  return sums;
}

bool finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

/// A unit vector as float that is unit length in float as well.
void append_unit(std::vector<float>& out, const Vec3& v) {
  const double n = v.norm();
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(v[k] / n));
}

/// Some unit vector perpendicular to unit n (for a tangent without a UV gradient).
Vec3 any_perpendicular(const Vec3& n) {
  const Vec3 axis = std::abs(n[0]) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  Vec3 t = OpenMesh::cross(axis, n);
  return t / t.norm();
}

}  // namespace

ComponentRange component_range(const std::vector<float>& values, int components) {
  ComponentRange range;
  range.min.assign(components, std::numeric_limits<double>::infinity());
  range.max.assign(components, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const int k = static_cast<int>(i % components);
    range.min[k] = std::min(range.min[k], static_cast<double>(values[i]));
    range.max[k] = std::max(range.max[k], static_cast<double>(values[i]));
  }
  return range;
}

VertexStreams make_vertex_streams(const LodMesh& level, bool with_tangents, const std::string& what) {
  const TriangleMesh& mesh = level.mesh;
  const VertexAttributes& attributes = level.attributes;
  const std::size_t n = mesh.points.size();
  if (n == 0 || mesh.triangles.empty()) invalid(what, "has no triangles: every level needs some");
  if (n > std::numeric_limits<std::uint32_t>::max() - 1u) invalid(what, "has more points than 32-bit indices reach");
  check_size(attributes.texcoords.size(), n, what, "texture coordinates");
  check_size(attributes.normals.size(), n, what, "normals");
  check_size(attributes.colors.size(), n, what, "colours");
  if (with_tangents && attributes.texcoords.empty())
    invalid(what, "has no texture coordinates, which the material's normal texture needs");

  VertexStreams s;
  s.positions.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = mesh.points[i];
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(p[k]);
      if (!std::isfinite(f))
        throw Error(ErrorCode::InvalidGeometry,
                    what + ": point " + std::to_string(i) + " has a coordinate that is not a finite float");
      s.positions.push_back(f);
    }
  }
  s.indices.reserve(3 * mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[f][k];
      if (v < 0 || static_cast<std::size_t>(v) >= n)
        invalid(what,
                "triangle " + std::to_string(f) + " refers to point " + std::to_string(v) + " of " + std::to_string(n));
      s.indices.push_back(static_cast<std::uint32_t>(v));
    }

  for (const Vec2& uv : attributes.texcoords)
    for (int k = 0; k < 2; ++k) {
      const float f = static_cast<float>(uv[k]);
      if (!std::isfinite(f)) invalid(what, "has a texture coordinate that is not a finite float");
      s.texcoords.push_back(f);
    }
  for (const Vec4& c : attributes.colors)
    for (int k = 0; k < 4; ++k) {
      if (std::isnan(c[k])) invalid(what, "has a colour component that is NaN");
      s.colors.push_back(static_cast<float>(std::clamp(c[k], 0.0, 1.0)));
    }

  // Normals: the given ones normalized, the triangles' where they are
  // missing or unusable (glTF requires unit normals).
  std::vector<Vec3> normals;
  if (!attributes.normals.empty() || with_tangents) {
    const std::vector<Vec3> sums = triangle_normal_sums(mesh);
    normals.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 v = attributes.normals.empty() ? Vec3(0, 0, 0) : attributes.normals[i];
      if (!finite(v) || !(v.norm() > 1e-30)) v = sums[i];
      if (!finite(v) || !(v.norm() > 1e-30)) v = Vec3(0, 0, 1);
      normals[i] = v / v.norm();
      append_unit(s.normals, normals[i]);
    }
  }

  if (with_tangents) {
    std::vector<Vec3> tangent_sums(n, Vec3(0, 0, 0)), bitangent_sums(n, Vec3(0, 0, 0));
    for (const Triangle& t : mesh.triangles) {
      const Vec3 e1 = mesh.points[t[1]] - mesh.points[t[0]], e2 = mesh.points[t[2]] - mesh.points[t[0]];
      const Vec2 d1 = attributes.texcoords[t[1]] - attributes.texcoords[t[0]];
      const Vec2 d2 = attributes.texcoords[t[2]] - attributes.texcoords[t[0]];
      const double det = d1[0] * d2[1] - d2[0] * d1[1];
      if (!(std::abs(det) > 1e-300)) continue;
      // Lengyel's gradients times |det|: each triangle weighted by its UV area.
      const double sign = det > 0 ? 1.0 : -1.0;
      const Vec3 tangent = (e1 * d2[1] - e2 * d1[1]) * sign;
      const Vec3 bitangent = (e2 * d1[0] - e1 * d2[0]) * sign;
      for (int k = 0; k < 3; ++k) {
        tangent_sums[t[k]] += tangent;
        bitangent_sums[t[k]] += bitangent;
      }
    }
    s.tangents.reserve(4 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& nrm = normals[i];
      Vec3 t = tangent_sums[i] - nrm * OpenMesh::dot(nrm, tangent_sums[i]);
      t = finite(t) && t.norm() > 1e-30 * (1.0 + tangent_sums[i].norm()) ? t / t.norm() : any_perpendicular(nrm);
      // glTF: bitangent = cross(normal, tangent.xyz) * w points up the image
      // (normal maps are +Y up), i.e. against the gradient of v, whose origin
      // is the top-left corner: w = +1 for an unmirrored mapping.
      const double w = OpenMesh::dot(OpenMesh::cross(nrm, t), bitangent_sums[i]) > 0 ? -1.0 : 1.0;
      append_unit(s.tangents, t);
      s.tangents.push_back(static_cast<float>(w));
    }
  }
  return s;
}

}  // namespace scm
