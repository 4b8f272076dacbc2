// extract_chart: a chart as a TriangleMesh of its own.
#include "scm/chart/charts.h"
#include "scm/core/error.h"

#include <string>

namespace scm {

ChartMesh extract_chart(const TriangleMesh& mesh, const Charts& charts, int chart) {
  if (chart < 0 || chart >= charts.count || charts.chart_of_face.size() != mesh.triangles.size())
    throw Error(ErrorCode::InvalidArgument, "extract_chart: chart " + std::to_string(chart) + " of " +
                                                std::to_string(charts.count) +
                                                " (the charts must come from segment_into_disks on this mesh)");
  ChartMesh out;
  std::vector<int> local(mesh.points.size(), -1);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    if (charts.chart_of_face[f] == chart) {
      out.input_faces.push_back(static_cast<int>(f));
      for (int v : mesh.triangles[f]) local[v] = 0;
    }
  // Ascending input order, so that the smallest vertex stays the smallest.
  for (std::size_t v = 0; v < local.size(); ++v)
    if (local[v] == 0) {
      local[v] = static_cast<int>(out.input_vertices.size());
      out.input_vertices.push_back(static_cast<int>(v));
      out.mesh.points.push_back(mesh.points[v]);
    }
  for (int f : out.input_faces) {
    const Triangle& t = mesh.triangles[f];
    out.mesh.triangles.push_back({local[t[0]], local[t[1]], local[t[2]]});
  }
  return out;
}

}  // namespace scm
