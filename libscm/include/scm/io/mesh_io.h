// Plain mesh files in and out (OBJ, PLY, OFF, STL; parsers and writers of
// our own). Nothing is welded or repaired: a file is read as it is stored,
// because a disk such as a closed surface cut along a seam is a disk only with
// its duplicated seam vertices kept apart.
#pragma once

#include "scm/core/files.h"
#include "scm/core/mesh.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace scm {

/// The largest input a reader takes. A file over max_bytes is refused
/// before it is read (a .gltf's buffer and image files each too); a mesh
/// over max_vertices or max_faces as soon as it is read (its allocations
/// are bounded by the bytes already). The refusal is an Error(Io) naming
/// the count and the limit. The defaults keep indices far inside int and
/// are beyond what fits in the memory of a machine the remesher runs on.
struct ReadLimits {
  std::uint64_t max_bytes = std::uint64_t{1} << 31;  ///< 2 GiB
  std::size_t max_vertices = std::size_t{1} << 26;   ///< 67 million
  std::size_t max_faces = std::size_t{1} << 27;      ///< 134 million
};

/// Reads OBJ, PLY (ASCII or binary), OFF or STL, chosen by extension
/// (case-insensitive); .gltf, .glb and .drc go to read_gltf and read_drc
/// (io/gltf_read.h) with their default options: the default scene in world
/// space, welded by position, attributes per corner (see there; what follows
/// is about the other formats). Vertices keep the file's order, faces keep their order,
/// orientation and corner count (also faces with a repeated or out-of-range
/// index: validation reports them).
/// Precision: OBJ, OFF, ASCII STL and PLY are read as double, exactly (PLY
/// values of any of its scalar types); binary STL is float by definition.
/// STL stores no indices: its corners are merged where positions are exactly
/// equal, in order of first appearance (glTF input is welded the same way).
/// Per-vertex attributes (RawMesh::texcoords, normals; empty when absent):
///  * OBJ: `vt` and `vn` lines referenced by face corners (v/vt, v//vn,
///    v/vt/vn), exact doubles. An attribute is kept only when it is
///    per-vertex: every corner of a vertex has the same value (values are
///    compared, not indices) and every corner gives one. Otherwise (a UV
///    seam, a crease in the normals, corners without) it is dropped and
///    RawMesh::warnings says why; the read still succeeds. Vertices no face
///    uses get zeros. A vt / vn index that names no earlier vt / vn line is
///    an Error(Io) with the line.
///  * PLY: vertex properties nx ny nz, and texture coordinates as u v, s t,
///    texture_u texture_v or texture_s texture_t (the first complete pair),
///    of any scalar type, exactly like positions; incomplete ones are
///    dropped with a warning. Other elements and properties (colours,
///    edges, lists) are read past; data after the last declared element is
///    an Error(Io), since the header's counts would then be wrong.
///  * OFF, STL: none are read.
/// Throws Error(Io) if the file is missing, unreadable, of an unknown
/// extension, or the reader rejects it (truncated where the format can tell:
/// a line cut short, fewer elements than the header declares, a binary size
/// that does not match, a count no larger than the bytes left could hold;
/// malformed); the message names the file and, for text formats, the line.
/// No count read from a file sizes an allocation before it is checked
/// against the bytes that remain; nothing over `limits` is read.
RawMesh read_raw_mesh(const std::string& path, const ReadLimits& limits = {});

/// Writes a triangle mesh; the format follows the extension (.obj .ply .off
/// .stl). OBJ and OFF get the shortest decimal that reads back as the same
/// double, PLY is binary little-endian with double coordinates, STL binary
/// (float). The file is written to a temporary name beside `path` and renamed,
/// so a failed write leaves nothing behind. Throws Error(Io), or
/// Error(InvalidArgument) for a triangle index outside the points.
void write_mesh(const std::string& path, const TriangleMesh& mesh);

/// write_mesh with per-vertex attributes (each empty, or one per point):
/// OBJ gets `vt` and `vn` lines (shortest round-trip decimals, numbered like
/// the vertices) and faces `f a/a/a`, `a/a` or `a//a`; PLY gets double
/// vertex properties nx ny nz and s t. OFF and STL cannot represent them
/// here: geometry only, silently. read_raw_mesh gives back the same values
/// at every vertex a triangle uses (exactly, for OBJ and PLY alike). Throws as write_mesh, and Error(InvalidArgument) when an
/// attribute has neither 0 nor one value per point.
void write_mesh(const std::string& path, const TriangleMesh& mesh, const VertexAttributes& attributes);

/// Writes an OBJ whose `vt` lines are per-vertex texture coordinates (one per
/// point, same order) and whose faces reference them (`f a/a b/b c/c`). Used
/// to export a parametrization. Atomic like write_mesh. Throws Error(Io).
void write_obj_with_uv(const std::string& path, const TriangleMesh& mesh, const std::vector<Vec2>& uv);

}  // namespace scm

namespace scm {

/// The faces of `raw` as indexed triangles with per-vertex attributes, for
/// writing: polygons fanned from their first corner; where the file has
/// per-corner attributes (glTF), a vertex is made for each distinct
/// (position, attributes) tuple, so vertices split again exactly at the
/// seams; per-vertex attributes (OBJ, PLY) are kept as they are. Vertices
/// no face uses are dropped. Throws Error(InvalidArgument) for a face index
/// outside the points or attribute arrays of the wrong size.
TriangleMesh triangles_with_attributes(const RawMesh& raw, VertexAttributes& attributes);

}  // namespace scm
