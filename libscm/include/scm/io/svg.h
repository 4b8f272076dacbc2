// A minimal SVG writer for pictures of the parameter domain: layers of
// triangle edges drawn over each other, scaled to fit the page.
#pragma once

#include "scm/core/mesh.h"

#include <string>
#include <vector>

namespace scm {

struct SvgLayer {
  std::vector<Vec2> points;
  std::vector<Triangle> triangles;  ///< drawn as edges (each shared edge once)
  std::vector<int> loop;            ///< a closed polygon through these points, filled and stroked
  std::string stroke = "#000000";
  double stroke_width = 1.0;  ///< in pixels of the page
  std::string fill = "none";  ///< fill of the triangles, e.g. "#eef"
  double opacity = 1.0;
};

/// Writes the layers (first = bottom) to an SVG of the given width; the
/// height follows the aspect ratio of all points. y points up as in the
/// parameter plane. Atomic like every writer (io/mesh_io.h). Throws Error(Io).
void write_svg(const std::string& path, const std::vector<SvgLayer>& layers, double width_px = 1000.0,
               const std::string& title = "");

}  // namespace scm
