#include "scm/lift/attributes.h"

#include "scm/core/error.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>

namespace scm {
namespace {

void check_count(std::size_t n_values, std::size_t n_points, const char* what) {
  if (n_values != 0 && n_values != n_points)
    throw Error(ErrorCode::InvalidArgument, "lift_attributes: " + std::to_string(n_values) + " input " + what +
                                                " for " + std::to_string(n_points) +
                                                " input vertices (give one per vertex, or none; from a file, take "
                                                "them through disk_attributes())");
}

/// The triangle of location `l` of remesh vertex `v`, checked.
const Triangle& checked_triangle(const Location& l, std::size_t v, const TriangleMesh& mesh) {
  auto fail = [&](const std::string& what) {
    throw Error(ErrorCode::InvalidArgument, "lift_attributes: remesh vertex " + std::to_string(v) + " " + what);
  };
  if (l.triangle < 0 || static_cast<std::size_t>(l.triangle) >= mesh.triangles.size())
    fail("lies in input triangle " + std::to_string(l.triangle) + ", but the input has " +
         std::to_string(mesh.triangles.size()) + " (the locations belong to another mesh, or none was found)");
  for (double w : l.bary)
    if (!std::isfinite(w)) fail("has non-finite barycentric coordinates");
  const Triangle& t = mesh.triangles[l.triangle];
  for (int c : t)
    if (c < 0 || static_cast<std::size_t>(c) >= mesh.points.size())
      fail("lies in input triangle " + std::to_string(l.triangle) + ", which references vertex " + std::to_string(c) +
           " of " + std::to_string(mesh.points.size()));
  return t;
}

template <typename V>
V interpolate(const std::vector<V>& values, const Triangle& t, const std::array<double, 3>& w) {
  return values[t[0]] * w[0] + values[t[1]] * w[1] + values[t[2]] * w[2];
}

/// Below this fraction of the weighted length of the corner normals, the
/// interpolated normal is mostly cancellation: its direction means nothing.
constexpr double kZeroNormalFraction = 1e-9;

Vec3 interpolated_normal(const std::vector<Vec3>& normals, const TriangleMesh& mesh, const Triangle& t,
                         const std::array<double, 3>& w) {
  const Vec3 n = interpolate(normals, t, w);
  const double scale = std::abs(w[0]) * normals[t[0]].norm() + std::abs(w[1]) * normals[t[1]].norm() +
                       std::abs(w[2]) * normals[t[2]].norm();
  const double len = n.norm();
  if (len > kZeroNormalFraction * scale && len > 0.0) return n / len;
  const Vec3& a = mesh.points[t[0]];
  const Vec3 g = OpenMesh::cross(mesh.points[t[1]] - a, mesh.points[t[2]] - a);
  const double g_len = g.norm();
  // A validated input has no degenerate triangle; if one slips through,
  // zero says "no direction" rather than inventing one.
  return g_len > 0.0 && std::isfinite(g_len) ? g / g_len : Vec3(0.0, 0.0, 0.0);
}

}  // namespace

VertexAttributes lift_attributes(const VertexAttributes& input, const TriangleMesh& input_mesh,
                                 const std::vector<Location>& locations) {
  check_count(input.texcoords.size(), input_mesh.points.size(), "texture coordinates");
  check_count(input.normals.size(), input_mesh.points.size(), "normals");
  check_count(input.colors.size(), input_mesh.points.size(), "colours");
  VertexAttributes out;
  if (input.empty()) return out;
  if (!input.texcoords.empty()) out.texcoords.reserve(locations.size());
  if (!input.normals.empty()) out.normals.reserve(locations.size());
  if (!input.colors.empty()) out.colors.reserve(locations.size());
  for (std::size_t v = 0; v < locations.size(); ++v) {
    const Location& l = locations[v];
    const Triangle& t = checked_triangle(l, v, input_mesh);
    if (!input.texcoords.empty()) out.texcoords.push_back(interpolate(input.texcoords, t, l.bary));
    if (!input.normals.empty()) out.normals.push_back(interpolated_normal(input.normals, input_mesh, t, l.bary));
    if (!input.colors.empty()) out.colors.push_back(interpolate(input.colors, t, l.bary));
  }
  return out;
}

bool has_corner_attributes(const RawMesh& raw) {
  return !raw.corner_texcoords.empty() || !raw.corner_normals.empty() || !raw.corner_colors.empty();
}

std::size_t texcoord_seam_vertices(const RawMesh& raw, int set) {
  if (set < 0 || static_cast<std::size_t>(set) >= raw.corner_texcoords.size()) return 0;
  const std::vector<Vec2>& uv = raw.corner_texcoords[set];
  std::vector<int> first_corner(raw.points.size(), -1);
  std::vector<char> seam(raw.points.size(), 0);
  std::size_t corner = 0, seams = 0;
  for (const std::vector<int>& face : raw.faces)
    for (int v : face) {
      if (v >= 0 && static_cast<std::size_t>(v) < raw.points.size() && corner < uv.size()) {
        if (first_corner[v] < 0) first_corner[v] = static_cast<int>(corner);
        else if (!seam[v] && uv[first_corner[v]] != uv[corner]) seam[v] = 1, ++seams;
      }
      ++corner;
    }
  return seams;
}

VertexAttributes lift_corner_attributes(const RawMesh& raw, const TriangleMesh& input_mesh,
                                        const std::vector<Location>& locations, bool texcoords) {
  const std::size_t corners = 3 * input_mesh.triangles.size();
  if (raw.faces.size() != input_mesh.triangles.size())
    throw Error(ErrorCode::InvalidArgument, "lift_corner_attributes: the raw mesh has " +
                                                std::to_string(raw.faces.size()) + " faces, the disk " +
                                                std::to_string(input_mesh.triangles.size()) + " triangles");
  auto check = [&](std::size_t n, const char* what) {
    if (n != 0 && n != corners)
      throw Error(ErrorCode::InvalidArgument, "lift_corner_attributes: " + std::to_string(n) + " " + what + " for " +
                                                  std::to_string(corners) + " triangle corners");
  };
  const std::vector<Vec2>* uv = texcoords && !raw.corner_texcoords.empty() ? &raw.corner_texcoords[0] : nullptr;
  if (uv) check(uv->size(), "texture coordinates");
  check(raw.corner_normals.size(), "normals");
  check(raw.corner_colors.size(), "colours");
  // The corner values of one triangle as a small per-vertex array, so the
  // per-vertex interpolation (and its zero-normal fallback) applies as is.
  VertexAttributes out;
  for (std::size_t v = 0; v < locations.size(); ++v) {
    const Location& l = locations[v];
    const Triangle& t = checked_triangle(l, v, input_mesh);
    const std::size_t c = 3 * static_cast<std::size_t>(l.triangle);
    const Triangle local{{0, 1, 2}};
    if (uv) {
      const std::vector<Vec2> corner{(*uv)[c], (*uv)[c + 1], (*uv)[c + 2]};
      out.texcoords.push_back(interpolate(corner, local, l.bary));
    }
    if (!raw.corner_normals.empty()) {
      const std::vector<Vec3> corner{raw.corner_normals[c], raw.corner_normals[c + 1], raw.corner_normals[c + 2]};
      const TriangleMesh one{{input_mesh.points[t[0]], input_mesh.points[t[1]], input_mesh.points[t[2]]}, {local}};
      out.normals.push_back(interpolated_normal(corner, one, local, l.bary));
    }
    if (!raw.corner_colors.empty()) {
      const std::vector<Vec4> corner{raw.corner_colors[c], raw.corner_colors[c + 1], raw.corner_colors[c + 2]};
      out.colors.push_back(interpolate(corner, local, l.bary));
    }
  }
  return out;
}

VertexAttributes first_vertices(const VertexAttributes& attributes, std::size_t n) {
  auto take = [&](const auto& values, const char* what) {
    using Values = std::decay_t<decltype(values)>;
    if (values.empty()) return Values{};
    if (values.size() < n)
      throw Error(ErrorCode::InvalidArgument, "first_vertices: " + std::to_string(n) +
                                                  " vertices asked for, but only " + std::to_string(values.size()) +
                                                  " " + what + " are given");
    return Values(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n));
  };
  VertexAttributes out;
  out.texcoords = take(attributes.texcoords, "texture coordinates");
  out.normals = take(attributes.normals, "normals");
  out.colors = take(attributes.colors, "colours");
  return out;
}

}  // namespace scm
