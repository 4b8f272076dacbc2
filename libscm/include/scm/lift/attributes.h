// Per-vertex attributes of the input (texture coordinates, normals, colours) carried
// onto the remesh. Every remesh vertex has a Location on the input (an input
// triangle and barycentric coordinates, param/param_domain.h): its attributes
// are the barycentric interpolation of that triangle's corner values, the
// same linear map F that lifts its position (paper, Sec. 5.3). So an
// attribute that is a linear function of the input positions comes out as
// the same linear function of the remesh positions.
#pragma once

#include "scm/core/mesh.h"
#include "scm/param/param_domain.h"

#include <cstddef>
#include <vector>

namespace scm {

/// The attributes of the remesh vertices at `locations` (usually
/// RemeshResult::remesh.locations, one per vertex of the finest level).
/// `input` holds the attributes of `input_mesh` (the mesh given to
/// remesh(); from a RawMesh use disk_attributes() of topology/validate.h,
/// which keeps them aligned with require_disk's points). Each attribute that
/// `input` has is interpolated, the others stay empty:
///  * texture coordinates: w0 t0 + w1 t1 + w2 t2;
///  * normals: the same, then normalized; where the interpolated normal is
///    (nearly) zero (opposite corner normals) it falls back to the input
///    triangle's geometric normal (counter-clockwise corners);
///  * colours: w0 c0 + w1 c1 + w2 c2.
/// Throws Error(InvalidArgument) when an attribute of `input` has neither 0
/// nor input_mesh.points.size() values, or a location is invalid (triangle
/// outside input_mesh, a corner index outside its points, or barycentric
/// coordinates that are not finite); the message names the remesh vertex.
VertexAttributes lift_attributes(const VertexAttributes& input, const TriangleMesh& input_mesh,
                                 const std::vector<Location>& locations);

/// Whether `raw` has per-corner attributes (glTF input).
bool has_corner_attributes(const RawMesh& raw);

/// The vertices of `raw` whose corners do not all have the same texture
/// coordinates of set `set`: the vertices on a UV seam (0 without that set).
std::size_t texcoord_seam_vertices(const RawMesh& raw, int set = 0);

/// lift_attributes for per-corner attributes (RawMesh::corner_*): each
/// remesh vertex takes the barycentric interpolation of the corner values
/// of the input triangle it lies in, so normals and colours follow creases
/// and seams of the input. Texture coordinates (set 0) only when
/// `texcoords`: across a UV seam a remesh triangle would interpolate
/// between two islands, so callers take them only from inputs without one
/// (texcoord_seam_vertices), and bake otherwise (texture/bake.h).
/// `input_mesh` is require_disk(raw) (same triangles, in order). Throws
/// Error(InvalidArgument) for corner arrays of the wrong size or invalid
/// locations.
VertexAttributes lift_corner_attributes(const RawMesh& raw, const TriangleMesh& input_mesh,
                                        const std::vector<Location>& locations, bool texcoords);

/// The attributes of the first `n` vertices: those of a coarser level
/// (ScmHierarchy::level_mesh(l) uses vertices [0, n_vertices(l)) of the
/// finest level), ready for write_mesh. Throws Error(InvalidArgument) when
/// a non-empty attribute has fewer than `n` values.
VertexAttributes first_vertices(const VertexAttributes& attributes, std::size_t n);

}  // namespace scm
