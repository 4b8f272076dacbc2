// Adaptive red-green refinement with an error bound (paper Sec. 5.4).
//
// Level by level, every leaf triangle of the remesh is checked against the
// input: each input vertex (eq. 3), each area-uniform sample of the input
// and, with ErrorCheck::Crossings, each point where an input edge crosses a
// remesh edge in the domain, is assigned to the remesh triangle its
// parameter position lies in (found by descending the hierarchy, then
// walking across the level mesh), and a leaf is red-split when one of its
// points is farther than the bound from its lifted triangle. A point in no
// triangle (near the boundary, where the remesh polygon does not cover the
// domain, or in a fold) goes with the triangle nearest to it in 3D among
// those around its parameter position; so does a point that misses its own
// triangle only sideways (within the bound of its plane). The distance to
// some triangles is at least the distance to the whole remesh, so when no
// leaf fails, the one-sided Hausdorff distance input -> remesh is within
// the bound at every checked point, and with the crossings nearly
// everywhere in between (refine.h, ErrorCheck). What the paper leaves out
// and this adds:
//   * the check runs on the final geometry of every leaf, green halves
//     included, and again after every change, not once per triangle;
//   * points between the input vertices: a remesh triangle can cut a
//     corner of the input without any input vertex being far from it.
//
// Balance and closure (hierarchy.h): splitting a triangle whose neighbour
// is a level coarser first splits that neighbour; an unrefined triangle
// with two split edges is split itself; one split edge makes it green.
//
// Smoothing (eq. 2 as adapted in Sec. 5.4): after level l+1 is made, the
// vertices whose whole star consists of red triangles of level l+1 are
// smoothed. The paper measures densities "on the lowest level of all
// adjacent triangles" so that neighbours of different levels compare; here
// every triangle's area counts in units of a level-(l+1) triangle (a level-k
// triangle covers 4^(l+1-k) of them, a green half half that), which puts all
// densities on one level without coarsening the finer ones (density_scale
// in smoothing.h). Every other vertex keeps where it was made: in
// particular a vertex where a green split meets a red one stays at its edge
// midpoint. Because smoothing never moves a vertex of a coarser leaf, a leaf
// that passed the check keeps passing.
#pragma once

#include "scm/refine/refine.h"

#include <functional>

namespace scm {

/// Refines `base` adaptively to options.max_error, at most to
/// options.max_level. Throws Error(InvalidArgument) as check_refine_options
/// does, and when more than options.max_triangles red triangles would be
/// needed.
RefinedRemesh refine_adaptive(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options = {});

/// Boundary edges that must be split whatever their error: the charts of an
/// atlas (atlas/atlas.h) split the curve they share alike on both sides.
/// Called with the arc lengths of an edge's ends, in loop order (the
/// triangle's side); true: red-split the triangle that has it.
using BoundarySplitRule = std::function<bool(double s_from, double s_to)>;

/// refine_adaptive that also splits every boundary edge `must_split` names
/// (below max_level), with the balance and closure that follow. On a chart,
/// an input triangle at a seam (a boundary shared with another chart) is
/// partly nearer the neighbour's remesh, so the certification of the bound
/// (ErrorCheck::Crossings) leaves out the input triangles with a vertex
/// marked in `seam_vertices` (per vertex of domain.surface(); empty: every
/// boundary vertex), and their checked points stand.
RefinedRemesh refine_adaptive(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options,
                              const BoundarySplitRule& must_split, const std::vector<char>& seam_vertices = {});

}  // namespace scm
