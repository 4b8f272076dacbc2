// glTF's tangent space on a triangle: the tangent points along +u, the
// bitangent (the normal map's green axis, +Y) along -v, i.e. up the image,
// because glTF's v grows down the image; both are orthonormalized against
// the shading normal. The bitangent's sign is the triangle's UV orientation,
// so a mirrored UV island gets a left-handed frame, as MikkTSpace gives it.
#pragma once

#include "scm/core/mesh.h"

#include <array>

namespace scm::texture {

struct TangentFrame {
  Vec3 t, b, n;  ///< orthonormal: tangent (+X, red), bitangent (+Y, green), normal (+Z, blue)
};

/// The frame of a triangle with corners p and texture coordinates uv at a
/// point with shading normal n (unit). A triangle whose UVs are degenerate,
/// or whose +u direction is along n, gets some frame around n.
TangentFrame tangent_frame(const std::array<Vec3, 3>& p, const std::array<Vec2, 3>& uv, const Vec3& n);

/// A tangent-space vector of frame `from` re-expressed in frame `to`
/// (normalized; both frames share their normal where the baker uses this).
Vec3 reexpress(const Vec3& v, const TangentFrame& from, const TangentFrame& to);

}  // namespace scm::texture
