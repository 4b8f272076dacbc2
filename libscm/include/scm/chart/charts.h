// Segmentation of any manifold, oriented triangle mesh into disk charts: the
// first step of "any topology" (paper, Sec. 7: segment the object, remesh the
// segments separately, merge them along the vertices of shared boundaries).
//
// Every chart is a topological disk as a submesh: connected through edges,
// one boundary loop, Euler characteristic 1, and no vertex where its boundary
// touches itself. Charts are grown so that this holds by construction (a
// face joins a chart only if the chart stays a disk), then checked exactly.
// A chart whose free-boundary MIPS parametrization (param/parametrize.h) is
// too distorted, flipped or overlapping is split again.
#pragma once

#include "scm/core/mesh.h"
#include "scm/param/parametrize.h"

#include <cstddef>
#include <vector>

namespace scm {

struct ChartOptions {
  /// Charts the region growing starts with over the whole mesh, shared among
  /// components by area (every component that is not already a disk gets at
  /// least one). Topology repair and the MIPS check may add charts, merging
  /// small ones removes some. 8 gave the fewest charts over the corpus
  /// before the merge of checked charts (docs/design/charts.md): fewer seeds
  /// leave more to the bisections of the MIPS check, which cut worse than
  /// Lloyd's charts.
  int target_charts = 8;
  /// A chart whose mean MIPS energy (eq. 1 per triangle, 2 = isometric up to
  /// scale) exceeds this is split in two and each half checked again.
  double max_mips_energy = 3.0;
  /// A chart cut out of a larger surface is also split when its map is far
  /// from preserving area: exp of the area-weighted mean |ln r|, r = parameter
  /// area / 3D area per triangle (maps scaled to equal total area; 1 =
  /// equiareal). MIPS measures angles only, and a sphere minus a triangle
  /// maps almost conformally (energy 2.04) with a factor of 75000 in area.
  /// A component that is a disk already is exempt (keep_disks_whole): it is
  /// the remesher's input class as it is (corpus disks measure 1.1 .. 425).
  double max_area_distortion = 4.0;
  /// Start a component that is a disk as one chart, exempt from
  /// max_area_distortion. The atlas (atlas/atlas.h) turns this off: there a
  /// disk component is one part of a larger surface, seeded like the others,
  /// and a map that blows its area up by 10^7 (a body with its fingers)
  /// leaves whole parts unresolved at every level.
  bool keep_disks_whole = true;
  /// After the check, merge neighbouring charts whose union is a disk that
  /// passes it too and whose common boundary is mostly not a crease (41
  /// charts instead of 88 on seven corpus meshes, four times the time: a
  /// parametrization per pair tried).
  bool merge_checked_charts = true;
  /// Try a pair whose union failed the check again after one of its charts
  /// grew by a merge. Off: a union that failed mostly fails larger too, and
  /// the retries took a quarter to a third of the segmentation's time
  /// (lionstatue 12.3 -> 8.6 s for 16 instead of 12 charts, bun_zipper 8.2
  /// -> 6.1 s for the same 6; docs/design/charts.md).
  bool retry_failed_merges = false;
  /// Set false to skip the MIPS check (segmentation only, no parametrization).
  bool check_mips = true;
  /// The parametrization the check runs on every chart and on every pair the
  /// merge tries: nearly all of the segmentation's time. The check of a
  /// chart larger than min_split_faces stops on the second finest MIPS level
  /// when the map there already fails (three or more boundary crossings, or,
  /// cut out of a larger surface, 1.25 times max_area_distortion).
  ParametrizeOptions check_param;
  /// The merge of checked charts tries this many candidate pairs at once,
  /// one per thread (1 .. 64); the charts do not depend on it.
  int threads = 2;
  /// Edges whose dihedral angle (between face normals) exceeds this are
  /// creases: growing across one costs crease_penalty, so chart boundaries
  /// follow them.
  double crease_angle_degrees = 40.0;
  double crease_penalty = 4.0;
  /// Weight of the squared distance to a chart's seed (in expected chart
  /// radii) in the growing cost, against 1 - cos of the normal deviation:
  /// higher gives rounder, less planar charts. 1 gave the fewest charts
  /// before the merge of checked charts (six corpus meshes: 0: 106, 0.3: 67,
  /// 1: 60, 2: 73).
  double compactness = 1.0;
  /// Lloyd iterations (reassign faces, move seeds and proxy normals).
  int lloyd_iterations = 6;
  /// A chart smaller than this fraction of its component's mean chart area is
  /// merged into a neighbour when the union is still a disk.
  double small_chart_fraction = 0.15;
  /// Neighbouring charts whose mean normals differ by less than this are
  /// merged when the union is a disk (a plane needs one chart, not two).
  double merge_normal_angle_degrees = 10.0;
  /// Charts of at most this many faces are never split by the MIPS check.
  std::size_t min_split_faces = 16;
  /// A mesh boundary vertex whose two boundary edges meet at an angle
  /// smaller than this (180 = straight) is a corner that ends a curve (the
  /// corpus README's "sharp boundary corner"). Not applied between charts:
  /// those boundaries follow triangle edges and zigzag at every vertex.
  double curve_corner_angle_degrees = 120.0;
};

/// A piece of chart boundary between two corners, shared by the same two
/// sides all along: vertices in order, left_chart on the left of that order
/// (as seen from the outside of an oriented surface), right_chart on the
/// right or -1 where the piece is a mesh boundary. Both ends are corners; a
/// closed curve (a loop with no corner) starts and ends at the same vertex.
struct ChartCurve {
  std::vector<int> vertices;
  int left_chart = -1;
  int right_chart = -1;
};

struct Chart {
  std::vector<int> faces;        ///< input faces, ascending
  std::vector<int> boundary;     ///< its one boundary loop, chart on the left, smallest vertex first
  double mips_energy = 0.0;      ///< mean eq. (1) of its free-boundary MIPS map (0 if not checked)
  double area_distortion = 0.0;  ///< of that map, as ChartOptions::max_area_distortion measures it
  double area = 0.0;
  /// The map the MIPS check judged (ChartOptions::check_param), on the
  /// vertices of extract_chart(); empty if the chart was not checked. The
  /// atlas moves it into AtlasChart::param instead of solving the same map
  /// again (or drops it when its own options differ).
  Parametrization map;
};

struct Charts {
  std::vector<int> chart_of_face;  ///< per input face
  int count = 0;
  std::vector<Chart> charts;
  std::vector<ChartCurve> curves;  ///< cover every chart boundary edge exactly once
  std::vector<int> corners;        ///< ascending: vertices that end curves
  int mips_splits = 0;             ///< charts split because of their MIPS energy
  int topology_splits = 0;
  /// Charts that failed the final exact disk test and were grown again (0
  /// unless the growth rules have a bug: a guard, not a step of the method).
  int disk_repairs = 0;
  int checked_merges = 0;  ///< pairs of checked charts merged (ChartOptions::merge_checked_charts)  ///< faces left
                           ///< over by disk-constrained growing that started new charts
};

/// Segments `mesh` (manifold, consistently oriented; closed or with
/// boundary, any genus, any number of components; unreferenced vertices
/// are ignored) into disk charts. Throws Error(InvalidTopology) naming the
/// first non-manifold or misoriented element, Error(InvalidGeometry) for
/// degenerate faces (as analyze_mesh finds them).
Charts segment_into_disks(const TriangleMesh& mesh, const ChartOptions& options = {});

/// A chart as a mesh of its own.
struct ChartMesh {
  TriangleMesh mesh;                ///< passes require_disk
  std::vector<int> input_vertices;  ///< per chart vertex: its index in the input
  std::vector<int> input_faces;     ///< per chart triangle: its index in the input
};

/// Chart `chart` of `charts` (made from `mesh`) as its own disk, vertices in
/// ascending input order. Throws Error(InvalidArgument) for a bad index.
ChartMesh extract_chart(const TriangleMesh& mesh, const Charts& charts, int chart);

/// Whether `faces` of `mesh` form a topological disk as a submesh: connected
/// through edges, one boundary loop, chi 1, no pinched vertex. Exact; the
/// check segment_into_disks() guarantees. Faces must be distinct.
bool is_disk_submesh(const TriangleMesh& mesh, const std::vector<int>& faces);

}  // namespace scm
