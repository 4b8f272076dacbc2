// Input validation: what kind of surface a triangle soup is, and whether the
// remesher can take it. Runs on the RawMesh as stored (see io/mesh_io.h).
//
// The remesher's input class (paper, Sec. 3): one connected component,
// 2-manifold (every edge in one or two faces, every vertex's faces form one
// fan), consistently oriented, exactly one boundary loop - a topological disk
// (Euler characteristic V - E + F = 1).
#pragma once

#include "scm/core/mesh.h"

#include <cstddef>
#include <string>
#include <vector>

namespace scm {

/// Everything analyze_mesh() finds. Counts refer to the referenced vertices
/// unless named otherwise.
struct TopologyReport {
  std::size_t n_points = 0;               ///< vertices in the file
  std::size_t n_unreferenced_points = 0;  ///< vertices no face uses
  std::size_t n_faces = 0;
  std::size_t n_non_triangles = 0;         ///< faces with other than 3 corners
  std::size_t n_nonfinite_points = 0;      ///< NaN or Inf coordinates (referenced or not)
  std::size_t n_bad_indices = 0;           ///< face corners outside [0, n_points)
  std::size_t n_repeated_index_faces = 0;  ///< a face naming one vertex twice
  std::size_t n_degenerate_faces = 0;      ///< area <= degenerate threshold (see DiskCheckOptions)
  std::size_t n_duplicate_faces = 0;       ///< same vertex set as an earlier face
  std::size_t n_duplicate_positions = 0;   ///< referenced vertices whose position equals an earlier one
  std::size_t n_edges = 0;
  std::size_t n_boundary_edges = 0;
  std::size_t n_nonmanifold_edges = 0;     ///< edges in three or more faces
  std::size_t n_misoriented_edges = 0;     ///< interior edges used twice in the same direction
  std::size_t n_nonmanifold_vertices = 0;  ///< vertices whose faces form several fans
  /// Counted on the vertex fans: two loops that touch at a vertex count as
  /// two (as after splitting that vertex). -1 when some edge is in three or
  /// more faces (loops are not defined then).
  int n_boundary_loops = 0;
  int n_components = 0;           ///< connected components (faces sharing a vertex are connected)
  long euler_characteristic = 0;  ///< V - E + F over referenced vertices
  int genus = -1;                 ///< sum over components; -1 unless manifold and orientable
  bool orientable = true;         ///< a consistent orientation exists (false: Moebius-like)
  double bbox_diagonal = 0.0;     ///< over referenced, finite vertices
  /// Human-readable findings, each naming an example (vertex/face indices,
  /// 0-based), e.g. "non-manifold edge between vertices 12 and 40 (3 faces)".
  std::vector<std::string> errors;    ///< reasons the mesh is not a usable disk
  std::vector<std::string> warnings;  ///< things reported but tolerated

  bool is_manifold() const { return n_nonmanifold_edges == 0 && n_nonmanifold_vertices == 0; }
  bool is_disk() const { return errors.empty(); }
};

struct DiskCheckOptions {
  /// A face counts as degenerate when its area is at most this times the
  /// squared bounding-box diagonal (scale-free; the corpus spans 0.14..1015).
  double degenerate_area_relative = 1e-14;
  /// Degenerate triangles make the MIPS energy (eq. 1) undefined, so by
  /// default they are an error; set false to only report them.
  bool reject_degenerate = true;
};

/// Analyses a triangle soup without changing it. Never throws on bad data.
/// Faces with an index out of range or a repeated vertex are counted and
/// then left out of the edge/vertex/component analysis; faces with more
/// corners take part in it (their edges are the polygon's sides). Runs in
/// O(n log n) (sorting halfedges), fine for the 200k-triangle corpus meshes.
TopologyReport analyze_mesh(const RawMesh& raw, const DiskCheckOptions& options = {});

/// Checks that `raw` is a topological disk the remesher can take and returns
/// it as a TriangleMesh with unreferenced vertices dropped (vertex order
/// otherwise kept). Throws Error(InvalidGeometry) for NaN/Inf or degenerate
/// faces and Error(InvalidTopology) otherwise, with a message that names the
/// first problem precisely, e.g. "3 boundary loops: holes are not supported
/// yet", "closed surface (no boundary): cut it open into a disk first",
/// "non-manifold edge between vertices 12 and 40". `report`, when given,
/// receives the full analysis even when the function throws.
TriangleMesh require_disk(const RawMesh& raw, const DiskCheckOptions& options = {}, TopologyReport* report = nullptr);

/// As require_disk, but any shape: closed or with any number of boundary
/// loops, any genus, several components (remesh_surface in remesh.h takes
/// them through charts). Still refused, with the element named: NaN/Inf and
/// degenerate faces, bad indices, non-triangles, non-manifold edges and
/// vertices, inconsistent orientation and non-orientable surfaces.
TriangleMesh require_manifold(const RawMesh& raw, const DiskCheckOptions& options = {},
                              TopologyReport* report = nullptr);

/// The per-vertex attributes of `raw` aligned with the points of
/// require_disk(raw): require_disk drops unreferenced vertices (and keeps
/// the order of the others), so the attributes of those vertices are
/// dropped the same way. This is what lift_attributes (lift/attributes.h)
/// needs with the mesh given to remesh(). Empty attributes stay empty.
/// Precondition: `raw` passed require_disk (indices outside the points are
/// ignored here). Throws Error(InvalidArgument) when an attribute of `raw`
/// has neither 0 nor raw.points.size() values.
VertexAttributes disk_attributes(const RawMesh& raw);

/// One-line summary, e.g. "2032 vertices, 3576 faces, 1 boundary loop, chi 1, genus 0".
std::string summary(const TopologyReport& report);

}  // namespace scm
