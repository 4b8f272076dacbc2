// The chart boundaries cut into curves between corners (charts.h, ChartCurve).
#pragma once

#include "chart/submesh.h"
#include "scm/chart/charts.h"

namespace scm::chart_detail {

/// Fills charts.curves and charts.corners from charts.chart_of_face.
void chart_curves(const TriangleMesh& mesh, const SurfaceAdjacency& adj, const ChartOptions& options, Charts& charts);

}  // namespace scm::chart_detail
