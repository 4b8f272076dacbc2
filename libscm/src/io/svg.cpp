#include "scm/io/svg.h"

#include "scm/core/error.h"
#include "scm/core/files.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <utility>

namespace scm {

void write_svg(const std::string& path, const std::vector<SvgLayer>& layers, double width_px,
               const std::string& title) {
  Vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  for (const SvgLayer& l : layers)
    for (const Vec2& p : l.points) {
      lo.minimize(p);
      hi.maximize(p);
    }
  if (!(hi[0] >= lo[0])) lo = hi = Vec2(0, 0);
  const double margin = 10.0;
  const double ext_x = std::max(hi[0] - lo[0], 1e-300), ext_y = std::max(hi[1] - lo[1], 1e-300);
  const double scale = (width_px - 2 * margin) / std::max(ext_x, ext_y);
  const double height_px = ext_y * scale + 2 * margin;
  const double page_w = ext_x * scale + 2 * margin;
  write_file_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    if (!out) throw Error(ErrorCode::Io, "cannot write " + tmp);
    char buf[256];
    std::snprintf(
        buf, sizeof buf,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.2f %.2f\">\n", page_w,
        height_px, page_w, height_px);
    out << buf << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    if (!title.empty()) out << "<title>" << title << "</title>\n";
    auto X = [&](const Vec2& p) { return margin + (p[0] - lo[0]) * scale; };
    auto Y = [&](const Vec2& p) { return height_px - margin - (p[1] - lo[1]) * scale; };
    for (const SvgLayer& l : layers) {
      if (l.fill != "none" && l.loop.empty()) {
        out << "<g fill=\"" << l.fill << "\" stroke=\"none\" opacity=\"" << l.opacity << "\">\n";
        for (const Triangle& t : l.triangles) {
          std::snprintf(buf, sizeof buf, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fZ\"/>\n", X(l.points[t[0]]),
                        Y(l.points[t[0]]), X(l.points[t[1]]), Y(l.points[t[1]]), X(l.points[t[2]]), Y(l.points[t[2]]));
          out << buf;
        }
        out << "</g>\n";
      }
      if (!l.loop.empty()) {
        out << "<path fill=\"" << l.fill << "\" stroke=\"" << l.stroke << "\" stroke-width=\"" << l.stroke_width
            << "\" opacity=\"" << l.opacity << "\" d=\"";
        for (std::size_t i = 0; i < l.loop.size(); ++i) {
          const Vec2& p = l.points[l.loop[i]];
          std::snprintf(buf, sizeof buf, "%c%.2f %.2f", i == 0 ? 'M' : 'L', X(p), Y(p));
          out << buf;
        }
        out << "Z\"/>\n";
      }
      if (l.triangles.empty()) continue;
      // Each undirected edge once: one path element per layer keeps files small.
      std::set<std::pair<int, int>> edges;
      for (const Triangle& t : l.triangles)
        for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
      out << "<path fill=\"none\" stroke=\"" << l.stroke << "\" stroke-width=\"" << l.stroke_width
          << "\" stroke-linecap=\"round\" opacity=\"" << l.opacity << "\" d=\"";
      for (const auto& [a, b] : edges) {
        std::snprintf(buf, sizeof buf, "M%.2f %.2fL%.2f %.2f", X(l.points[a]), Y(l.points[a]), X(l.points[b]),
                      Y(l.points[b]));
        out << buf;
      }
      out << "\"/>\n";
    }
    out << "</svg>\n";
    out.close();  // the last flush happens here: check after it
    if (!out) throw Error(ErrorCode::Io, "write failed: " + tmp);
  });
}

}  // namespace scm
