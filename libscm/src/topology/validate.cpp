// Topology of a raw triangle soup, computed without a halfedge structure
// (OpenMesh's add_face would refuse exactly the faces we have to report).
//
// Everything rests on one sort of the faces' directed sides ("halfedges") by
// their undirected edge: a run of equal edges gives the edge's faces, hence
// boundary (1), interior (2) and non-manifold (3+) edges, misorientation (an
// interior edge used twice in the same direction) and the face adjacency.
// Two union-find structures finish the job:
//  * over face corners: the corners of a vertex that are joined through an
//    edge at that vertex form a fan; a vertex with two or more fans is
//    non-manifold (a bowtie, or two boundary loops touching);
//  * over the fans: each boundary edge joins the fans at its two ends; each
//    resulting cycle is one boundary loop. Working on fans rather than
//    vertices keeps the count right where loops touch at a vertex.
#include "scm/topology/validate.h"

#include "scm/core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <utility>

namespace scm {
namespace {

/// Union-find with path halving and union by size.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<int> parent_;
  std::vector<int> size_;
};

/// One directed side a->b of a face, stored under its undirected edge lo-hi.
struct Halfedge {
  int lo, hi;
  int face;
  int corner_from, corner_to;  // global corner ids of a and b in `face`
  bool forward;                // a == lo
  int corner_at_lo() const { return forward ? corner_from : corner_to; }
  int corner_at_hi() const { return forward ? corner_to : corner_from; }
  int from() const { return forward ? lo : hi; }
  int to() const { return forward ? hi : lo; }
};

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string face_list(std::vector<int> faces, std::size_t max_shown = 4) {
  std::sort(faces.begin(), faces.end());
  std::string s;
  for (std::size_t i = 0; i < faces.size() && i < max_shown; ++i) {
    if (i > 0) s += (i + 1 == faces.size() ? " and " : ", ");
    s += std::to_string(faces[i]);
  }
  if (faces.size() > max_shown) s += ", ... (" + std::to_string(faces.size()) + " in all)";
  return s;
}

std::string short_number(double v) {
  std::ostringstream out;
  out.precision(3);
  out << v;
  return out.str();
}

/// The report plus the error code each entry of report.errors maps to.
struct Analysis {
  TopologyReport report;
  std::vector<ErrorCode> codes;
  std::vector<char> shape_only;  // per error: only "not a disk" (closed, holes, genus, components)
  void error(ErrorCode code, std::string message, bool shape = false) {
    report.errors.push_back(std::move(message));
    codes.push_back(code);
    shape_only.push_back(shape ? 1 : 0);
  }
  void warning(std::string message) { report.warnings.push_back(std::move(message)); }
};

Analysis analyze(const RawMesh& raw, const DiskCheckOptions& options) {
  Analysis a;
  TopologyReport& r = a.report;
  const std::size_t n_points = raw.points.size();
  const std::size_t n_faces = raw.faces.size();
  r.n_points = n_points;
  r.n_faces = n_faces;
  r.orientable = true;

  // --- Points ---------------------------------------------------------------
  std::vector<char> finite(n_points, 1);
  for (std::size_t v = 0; v < n_points; ++v) {
    const Vec3& p = raw.points[v];
    finite[v] = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    if (!finite[v]) ++r.n_nonfinite_points;
  }

  // --- Faces one by one: corner counts, index range, repeated corners -------
  // usable: the face takes part in the edge/vertex analysis.
  std::vector<char> usable(n_faces, 0);
  std::vector<char> referenced(n_points, 0);  // by any face
  std::vector<int> corner_base(n_faces + 1, 0);
  long first_polygon = -1, first_bad = -1, first_repeated = -1;
  long long bad_value = 0;
  int repeated_value = 0;
  for (std::size_t f = 0; f < n_faces; ++f) {
    const std::vector<int>& face = raw.faces[f];
    corner_base[f + 1] = corner_base[f] + static_cast<int>(face.size());
    if (face.size() != 3) {
      ++r.n_non_triangles;
      if (first_polygon < 0) first_polygon = static_cast<long>(f);
    }
    bool bad = false;
    for (int v : face) {
      if (v < 0 || static_cast<std::size_t>(v) >= n_points) {
        ++r.n_bad_indices;
        bad = true;
        if (first_bad < 0) {
          first_bad = static_cast<long>(f);
          bad_value = v;
        }
      } else {
        referenced[v] = 1;
      }
    }
    if (bad) continue;
    bool repeated = false;
    for (std::size_t i = 0; i < face.size() && !repeated; ++i)
      for (std::size_t j = i + 1; j < face.size(); ++j)
        if (face[i] == face[j]) {
          repeated = true;
          if (first_repeated < 0) {
            first_repeated = static_cast<long>(f);
            repeated_value = face[i];
          }
          break;
        }
    if (repeated) {
      ++r.n_repeated_index_faces;
      continue;
    }
    usable[f] = face.size() >= 3;
  }
  for (std::size_t v = 0; v < n_points; ++v)
    if (!referenced[v]) ++r.n_unreferenced_points;

  // --- Non-finite coordinates -------------------------------------------------
  {
    long first_used = -1, first_unused = -1;
    std::size_t used = 0;
    for (std::size_t v = 0; v < n_points; ++v) {
      if (finite[v]) continue;
      if (referenced[v]) {
        ++used;
        if (first_used < 0) first_used = static_cast<long>(v);
      } else if (first_unused < 0) {
        first_unused = static_cast<long>(v);
      }
    }
    auto what = [&](long v) {
      const Vec3& p = raw.points[v];
      bool nan = std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2]);
      return std::string(nan ? "NaN" : "infinite");
    };
    if (used > 0) {
      std::string m = "vertex " + std::to_string(first_used) + " has " + what(first_used) + " coordinates";
      if (used > 1) m += " (" + std::to_string(used) + " vertices with NaN or Inf coordinates in total)";
      a.error(ErrorCode::InvalidGeometry, m + ": fix or remove them before remeshing");
    }
    if (r.n_nonfinite_points > used)
      a.warning(plural(r.n_nonfinite_points - used, "unreferenced vertex has", "unreferenced vertices have") +
                " NaN or Inf coordinates (e.g. vertex " + std::to_string(first_unused) + "); they are dropped");
  }

  // --- Index errors, in the order of how basic they are -----------------------
  if (first_bad >= 0)
    a.error(ErrorCode::InvalidTopology, "face " + std::to_string(first_bad) + " references vertex " +
                                            std::to_string(bad_value) + ", but there are only " +
                                            std::to_string(n_points) + " vertices (indices are 0-based; " +
                                            plural(r.n_bad_indices, "bad corner", "bad corners") + " in total)");
  if (first_polygon >= 0)
    a.error(ErrorCode::InvalidTopology,
            "face " + std::to_string(first_polygon) + " has " + std::to_string(raw.faces[first_polygon].size()) +
                " corners: only triangle meshes are supported (" +
                plural(r.n_non_triangles, "such face", "such faces") + "; triangulate the mesh first)");
  if (first_repeated >= 0)
    a.error(ErrorCode::InvalidTopology,
            "face " + std::to_string(first_repeated) + " names vertex " + std::to_string(repeated_value) + " twice (" +
                plural(r.n_repeated_index_faces, "such face", "such faces") + "; delete these collapsed faces)");

  // Vertices of the analysed faces; bounding box of the referenced, finite ones.
  std::vector<char> in_topology(n_points, 0);
  std::size_t n_used_faces = 0;
  for (std::size_t f = 0; f < n_faces; ++f)
    if (usable[f]) {
      ++n_used_faces;
      for (int v : raw.faces[f]) in_topology[v] = 1;
    }
  {
    Vec3 lo(0.0, 0.0, 0.0), hi(0.0, 0.0, 0.0);
    bool any = false;
    for (std::size_t v = 0; v < n_points; ++v) {
      if (!referenced[v] || !finite[v]) continue;
      const Vec3& p = raw.points[v];
      if (!any) {
        lo = hi = p;
        any = true;
      }
      lo.minimize(p);
      hi.maximize(p);
    }
    r.bbox_diagonal = any ? (hi - lo).norm() : 0.0;
  }
  if (n_faces == 0) a.error(ErrorCode::InvalidTopology, "no faces: there is no surface to remesh (a point cloud?)");

  // --- Duplicate faces (same vertex set) -------------------------------------
  {
    std::vector<int> sorted_corners(corner_base[n_faces]);
    std::vector<int> order;
    order.reserve(n_used_faces);
    for (std::size_t f = 0; f < n_faces; ++f) {
      if (!usable[f]) continue;
      std::copy(raw.faces[f].begin(), raw.faces[f].end(), sorted_corners.begin() + corner_base[f]);
      std::sort(sorted_corners.begin() + corner_base[f], sorted_corners.begin() + corner_base[f + 1]);
      order.push_back(static_cast<int>(f));
    }
    auto key_less = [&](int x, int y) {
      auto xb = sorted_corners.begin() + corner_base[x], xe = sorted_corners.begin() + corner_base[x + 1];
      auto yb = sorted_corners.begin() + corner_base[y], ye = sorted_corners.begin() + corner_base[y + 1];
      if (xe - xb != ye - yb) return xe - xb < ye - yb;
      return std::lexicographical_compare(xb, xe, yb, ye);
    };
    // Stable: within a run of equal faces the earliest comes first.
    std::stable_sort(order.begin(), order.end(), key_less);
    long dup = -1, original = -1;
    for (std::size_t i = 0; i < order.size();) {
      std::size_t j = i + 1;
      for (; j < order.size() && !key_less(order[i], order[j]); ++j) {
        ++r.n_duplicate_faces;
        if (dup < 0 || order[j] < dup) {
          dup = order[j];
          original = order[i];
        }
      }
      i = j;
    }
    if (dup >= 0)
      a.error(ErrorCode::InvalidTopology,
              "face " + std::to_string(dup) + " repeats the vertices of face " + std::to_string(original) + " (" +
                  plural(r.n_duplicate_faces, "duplicate face", "duplicate faces") + "; delete the copies)");
  }

  // --- Halfedges, sorted by undirected edge -----------------------------------
  std::vector<Halfedge> halfedges;
  halfedges.reserve(static_cast<std::size_t>(corner_base[n_faces]));
  for (std::size_t f = 0; f < n_faces; ++f) {
    if (!usable[f]) continue;
    const std::vector<int>& face = raw.faces[f];
    const int k = static_cast<int>(face.size());
    for (int i = 0; i < k; ++i) {
      int from = face[i], to = face[(i + 1) % k];
      bool forward = from < to;
      halfedges.push_back({forward ? from : to, forward ? to : from, static_cast<int>(f), corner_base[f] + i,
                           corner_base[f] + (i + 1) % k, forward});
    }
  }
  std::sort(halfedges.begin(), halfedges.end(), [](const Halfedge& x, const Halfedge& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    return x.face < y.face;
  });

  DisjointSets fans(static_cast<std::size_t>(corner_base[n_faces]));
  // Components join faces that share a vertex (not only an edge): two parts
  // touching at a vertex are one non-manifold piece, not two pieces.
  DisjointSets components(n_faces);
  {
    std::vector<int> some_face(n_points, -1);
    for (std::size_t f = 0; f < n_faces; ++f) {
      if (!usable[f]) continue;
      for (int v : raw.faces[f]) {
        if (some_face[v] < 0) some_face[v] = static_cast<int>(f);
        else components.unite(some_face[v], static_cast<int>(f));
      }
    }
  }
  std::vector<std::size_t> boundary;                                 // halfedge positions of boundary edges
  std::vector<std::pair<int, int>> edge_runs;                        // [begin, end) of each edge's halfedges
  std::vector<std::pair<int, int>> consistent_pairs, flipped_pairs;  // interior edges' faces
  long nm_edge = -1, mis_edge = -1;
  for (std::size_t b = 0; b < halfedges.size();) {
    std::size_t e = b + 1;
    while (e < halfedges.size() && halfedges[e].lo == halfedges[b].lo && halfedges[e].hi == halfedges[b].hi) ++e;
    edge_runs.emplace_back(static_cast<int>(b), static_cast<int>(e));
    const std::size_t uses = e - b;
    if (uses == 1) {
      boundary.push_back(b);
    } else if (uses == 2) {
      const Halfedge &h0 = halfedges[b], &h1 = halfedges[b + 1];
      if (h0.forward == h1.forward) {
        ++r.n_misoriented_edges;
        if (mis_edge < 0) mis_edge = static_cast<long>(b);
        flipped_pairs.emplace_back(h0.face, h1.face);
      } else {
        consistent_pairs.emplace_back(h0.face, h1.face);
      }
    } else {
      ++r.n_nonmanifold_edges;
      if (nm_edge < 0) nm_edge = static_cast<long>(b);
    }
    for (std::size_t i = b + 1; i < e; ++i) {
      fans.unite(halfedges[b].corner_at_lo(), halfedges[i].corner_at_lo());
      fans.unite(halfedges[b].corner_at_hi(), halfedges[i].corner_at_hi());
    }
    b = e;
  }
  r.n_edges = edge_runs.size();
  r.n_boundary_edges = boundary.size();

  if (nm_edge >= 0) {
    const Halfedge& h = halfedges[nm_edge];
    std::vector<int> faces;
    for (std::size_t i = nm_edge; i < halfedges.size() && halfedges[i].lo == h.lo && halfedges[i].hi == h.hi; ++i)
      faces.push_back(halfedges[i].face);
    a.error(ErrorCode::InvalidTopology,
            "non-manifold edge between vertices " + std::to_string(h.lo) + " and " + std::to_string(h.hi) +
                " (used by " + std::to_string(faces.size()) + " faces: " + face_list(faces) + "; " +
                plural(r.n_nonmanifold_edges, "such edge", "such edges") + "): every edge must be in one or two faces");
  }

  // --- Fans around each vertex ------------------------------------------------
  {
    std::vector<std::pair<int, int>> vertex_fan;  // (vertex, fan root)
    vertex_fan.reserve(static_cast<std::size_t>(corner_base[n_faces]));
    for (std::size_t f = 0; f < n_faces; ++f) {
      if (!usable[f]) continue;
      for (int i = 0; i < corner_base[f + 1] - corner_base[f]; ++i)
        vertex_fan.emplace_back(raw.faces[f][i], fans.find(corner_base[f] + i));
    }
    std::sort(vertex_fan.begin(), vertex_fan.end());
    vertex_fan.erase(std::unique(vertex_fan.begin(), vertex_fan.end()), vertex_fan.end());
    long example = -1;
    std::size_t example_fans = 0;
    for (std::size_t i = 0; i < vertex_fan.size();) {
      std::size_t j = i;
      while (j < vertex_fan.size() && vertex_fan[j].first == vertex_fan[i].first) ++j;
      if (j - i > 1) {
        ++r.n_nonmanifold_vertices;
        if (example < 0) {
          example = vertex_fan[i].first;
          example_fans = j - i;
        }
      }
      i = j;
    }
    if (example >= 0)
      a.error(ErrorCode::InvalidTopology, "non-manifold vertex " + std::to_string(example) + ": its faces form " +
                                              std::to_string(example_fans) +
                                              " separate fans (parts of the surface touch at a single vertex; " +
                                              plural(r.n_nonmanifold_vertices, "such vertex", "such vertices") +
                                              "): split the vertex or delete the faces of all but one fan");
  }

  // --- Orientation: can the faces be oriented consistently, and which are off -
  {
    // Parity 0/1 per face through interior manifold edges: opposite use keeps
    // the parity, same-direction use flips it. A contradiction means no
    // orientation exists (Moebius strip); otherwise the minority parity of a
    // piece is the set of faces to reverse.
    std::vector<int> degree(n_faces + 1, 0);
    for (auto& p : consistent_pairs) ++degree[p.first + 1], ++degree[p.second + 1];
    for (auto& p : flipped_pairs) ++degree[p.first + 1], ++degree[p.second + 1];
    std::partial_sum(degree.begin(), degree.end(), degree.begin());
    std::vector<std::pair<int, char>> adjacency(static_cast<std::size_t>(degree[n_faces]));
    std::vector<int> fill(degree.begin(), degree.end() - 1);
    for (auto& p : consistent_pairs) {
      adjacency[fill[p.first]++] = {p.second, 0};
      adjacency[fill[p.second]++] = {p.first, 0};
    }
    for (auto& p : flipped_pairs) {
      adjacency[fill[p.first]++] = {p.second, 1};
      adjacency[fill[p.second]++] = {p.first, 1};
    }
    std::vector<signed char> parity(n_faces, -1);
    std::vector<int> flipped_faces, piece, stack;
    for (std::size_t seed = 0; seed < n_faces && !flipped_pairs.empty(); ++seed) {
      if (!usable[seed] || parity[seed] >= 0) continue;
      piece.clear();
      parity[seed] = 0;
      stack.assign(1, static_cast<int>(seed));
      std::size_t ones = 0;
      while (!stack.empty()) {
        int f = stack.back();
        stack.pop_back();
        piece.push_back(f);
        ones += parity[f];
        for (int k = degree[f]; k < degree[f + 1]; ++k) {
          auto [g, flip] = adjacency[k];
          signed char want = static_cast<signed char>(parity[f] ^ flip);
          if (parity[g] < 0) {
            parity[g] = want;
            stack.push_back(g);
          } else if (parity[g] != want) {
            r.orientable = false;
          }
        }
      }
      const signed char minority = ones * 2 <= piece.size() ? 1 : 0;  // ties: keep the seed's side
      for (int f : piece)
        if (parity[f] == minority) flipped_faces.push_back(f);
    }
    if (!r.orientable) {
      a.error(ErrorCode::InvalidTopology,
              "not orientable (like a Moebius strip): no consistent orientation of the faces exists");
    } else if (mis_edge >= 0) {
      const Halfedge &h0 = halfedges[mis_edge], &h1 = halfedges[mis_edge + 1];
      a.error(ErrorCode::InvalidTopology,
              "not consistently oriented: edge " + std::to_string(h0.from()) + "-" + std::to_string(h0.to()) +
                  " is used twice in the same direction (faces " + face_list({h0.face, h1.face}) + "; " +
                  plural(r.n_misoriented_edges, "such edge", "such edges") + "): reverse the corner order of " +
                  (flipped_faces.size() == 1 ? "face " : "faces ") + face_list(flipped_faces, 6));
    }
  }

  // --- Components ---------------------------------------------------------------
  std::vector<int> component_of(n_faces, -1);
  {
    std::vector<int> root_index(n_faces, -1);
    std::vector<std::size_t> sizes;
    for (std::size_t f = 0; f < n_faces; ++f) {
      if (!usable[f]) continue;
      int root = components.find(static_cast<int>(f));
      if (root_index[root] < 0) {
        root_index[root] = static_cast<int>(sizes.size());
        sizes.push_back(0);
      }
      component_of[f] = root_index[root];
      ++sizes[root_index[root]];
    }
    r.n_components = static_cast<int>(sizes.size());
    if (sizes.size() > 1)
      a.error(ErrorCode::InvalidTopology,
              std::to_string(sizes.size()) + " connected components: the remesher takes one (the largest has " +
                  std::to_string(*std::max_element(sizes.begin(), sizes.end())) + " of " +
                  std::to_string(n_used_faces) + " faces; split the file or delete the other parts)",
              true);
  }

  // --- Boundary loops (on fans) -----------------------------------------------
  struct Loop {
    std::size_t edges = 0;
    int some_vertex = -1;
    int component = -1;
  };
  std::vector<Loop> loops;
  if (r.n_nonmanifold_edges == 0) {
    DisjointSets loop_sets(static_cast<std::size_t>(corner_base[n_faces]));
    for (std::size_t b : boundary)
      loop_sets.unite(fans.find(halfedges[b].corner_from), fans.find(halfedges[b].corner_to));
    std::vector<int> loop_index(static_cast<std::size_t>(corner_base[n_faces]), -1);
    for (std::size_t b : boundary) {
      const Halfedge& h = halfedges[b];
      int root = loop_sets.find(fans.find(h.corner_from));
      if (loop_index[root] < 0) {
        loop_index[root] = static_cast<int>(loops.size());
        loops.push_back({0, h.lo, component_of[h.face]});
      }
      Loop& loop = loops[loop_index[root]];
      ++loop.edges;
      loop.some_vertex = std::min(loop.some_vertex, h.lo);
    }
    r.n_boundary_loops = static_cast<int>(loops.size());
  } else {
    r.n_boundary_loops = -1;
  }

  // --- Euler characteristic and genus -----------------------------------------
  std::size_t n_used_vertices = 0;
  for (std::size_t v = 0; v < n_points; ++v) n_used_vertices += in_topology[v];
  r.euler_characteristic =
      static_cast<long>(n_used_vertices) - static_cast<long>(r.n_edges) + static_cast<long>(n_used_faces);
  if (r.is_manifold() && r.orientable && r.n_boundary_loops >= 0 && n_used_faces > 0) {
    // chi = 2 - 2g - b per component.
    std::vector<long> chi(r.n_components, 0), loops_in(r.n_components, 0);
    std::vector<int> vertex_component(n_points, -1);
    for (std::size_t f = 0; f < n_faces; ++f) {
      if (!usable[f]) continue;
      chi[component_of[f]] += 1;
      for (int v : raw.faces[f]) vertex_component[v] = component_of[f];
    }
    for (std::size_t v = 0; v < n_points; ++v)
      if (vertex_component[v] >= 0) chi[vertex_component[v]] += 1;
    for (auto& run : edge_runs) chi[component_of[halfedges[run.first].face]] -= 1;
    for (const Loop& loop : loops) loops_in[loop.component] += 1;
    long genus = 0;
    bool valid = true;
    for (int c = 0; c < r.n_components; ++c) {
      long twice = 2 - chi[c] - loops_in[c];
      if (twice < 0 || twice % 2 != 0) valid = false;
      genus += twice / 2;
    }
    r.genus = valid ? static_cast<int>(genus) : -1;
  } else {
    r.genus = -1;
  }

  // --- Boundary verdict ---------------------------------------------------------
  // Only for manifold meshes: where surface parts touch at a vertex, the
  // non-manifold error above is the real problem, and "2 boundary loops"
  // for a bowtie would send the user looking for holes that are not there.
  if (!r.is_manifold()) {
    // nothing to add
  } else if (n_used_faces > 0 && r.n_boundary_loops == 0) {
    a.error(ErrorCode::InvalidTopology,
            "closed surface (no boundary): cut it open into a disk first" +
                (r.genus >= 0 ? " (genus " + std::to_string(r.genus) + ")" : std::string()),
            true);
  } else if (r.n_boundary_loops > 1) {
    std::vector<std::size_t> order(loops.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t x, std::size_t y) { return loops[x].edges > loops[y].edges; });
    std::string sizes;
    for (std::size_t i = 0; i < order.size() && i < 6; ++i)
      sizes += (i ? ", " : "") + std::to_string(loops[order[i]].edges) + " (at vertex " +
               std::to_string(loops[order[i]].some_vertex) + ")";
    if (order.size() > 6) sizes += ", ...";
    a.error(ErrorCode::InvalidTopology, std::to_string(r.n_boundary_loops) +
                                            " boundary loops: holes are not supported yet (fill them or cut the mesh "
                                            "into a disk); loop lengths in edges: " +
                                            sizes,
            true);
  } else if (r.n_boundary_loops == 1 && r.genus > 0) {
    a.error(ErrorCode::InvalidTopology,
            "genus " + std::to_string(r.genus) + " with one boundary loop: not a disk (cut its handles open first)",
            true);
  }

  // --- Degenerate faces ----------------------------------------------------------
  {
    const double threshold = options.degenerate_area_relative * r.bbox_diagonal * r.bbox_diagonal;
    long example = -1;
    double example_area = 0.0;
    // Faces that are small against the box but well shaped against their
    // own edges: a far vertex has stretched the box, the faces are fine.
    std::size_t shaped = 0;
    for (std::size_t f = 0; f < n_faces; ++f) {
      if (!usable[f]) continue;
      const std::vector<int>& face = raw.faces[f];
      bool all_finite = true;
      for (int v : face) all_finite = all_finite && finite[v];
      if (!all_finite) continue;
      // Newell's vector area: the triangle's cross product, any polygon's sum.
      Vec3 area2(0.0, 0.0, 0.0);
      const Vec3& o = raw.points[face[0]];
      for (std::size_t i = 1; i + 1 < face.size(); ++i)
        area2 += OpenMesh::cross(raw.points[face[i]] - o, raw.points[face[i + 1]] - o);
      const double area = 0.5 * area2.norm();
      if (area <= threshold) {
        double longest = 0.0;
        for (std::size_t i = 0; i < face.size(); ++i)
          longest = std::max(longest, (raw.points[face[(i + 1) % face.size()]] - raw.points[face[i]]).sqrnorm());
        if (area > 1e-6 * longest) ++shaped;
        ++r.n_degenerate_faces;
        if (example < 0) {
          example = static_cast<long>(f);
          example_area = area;
        }
      }
    }
    if (example >= 0 && 2 * shaped > r.n_degenerate_faces) {
      // Name the vertex farthest from the points' median: the outlier.
      std::vector<double> axis[3];
      for (std::size_t v = 0; v < raw.points.size(); ++v)
        if (referenced[v] && finite[v])
          for (int k = 0; k < 3; ++k) axis[k].push_back(raw.points[v][k]);
      Vec3 median(0, 0, 0);
      for (int k = 0; k < 3; ++k) {
        std::nth_element(axis[k].begin(), axis[k].begin() + axis[k].size() / 2, axis[k].end());
        median[k] = axis[k][axis[k].size() / 2];
      }
      std::size_t far = 0;
      double far_distance = -1.0;
      for (std::size_t v = 0; v < raw.points.size(); ++v)
        if (referenced[v] && finite[v] && (raw.points[v] - median).norm() > far_distance)
          far = v, far_distance = (raw.points[v] - median).norm();
      const std::string m = "vertex " + std::to_string(far) + " lies far from the rest (" + short_number(far_distance) +
                            " from the points' median, bounding-box diagonal " + short_number(r.bbox_diagonal) +
                            "): against that box " + plural(r.n_degenerate_faces, "face is", "faces are") +
                            " too small to be told from degenerate";
      if (options.reject_degenerate)
        a.error(ErrorCode::InvalidGeometry, m + ": remove the stray vertex (or the faces that use it)");
      else a.warning(m);
    } else if (example >= 0) {
      std::string m = "face " + std::to_string(example) + " is degenerate (" +
                      (example_area == 0.0 ? std::string("zero area")
                                           : "area " + short_number(example_area) + ", at most " +
                                                 short_number(options.degenerate_area_relative) +
                                                 " x the squared bounding-box diagonal") +
                      "; " + plural(r.n_degenerate_faces, "degenerate face", "degenerate faces") + ")";
      if (options.reject_degenerate) a.error(ErrorCode::InvalidGeometry, m + ": collapse or delete them");
      else a.warning(m);
    }
  }

  // --- Warnings: tolerated, but worth knowing -------------------------------------
  if (r.n_unreferenced_points > 0) {
    std::size_t v = 0;
    while (referenced[v]) ++v;
    a.warning(plural(r.n_unreferenced_points, "vertex is", "vertices are") + " not used by any face (e.g. vertex " +
              std::to_string(v) + "); require_disk drops them");
  }
  {
    // Exact equality of the referenced, finite positions, by sorting.
    std::vector<int> order;
    order.reserve(n_points);
    for (std::size_t v = 0; v < n_points; ++v)
      if (referenced[v] && finite[v]) order.push_back(static_cast<int>(v));
    auto less = [&](int x, int y) {
      const Vec3 &p = raw.points[x], &q = raw.points[y];
      if (p[0] != q[0]) return p[0] < q[0];
      if (p[1] != q[1]) return p[1] < q[1];
      if (p[2] != q[2]) return p[2] < q[2];
      return x < y;
    };
    std::sort(order.begin(), order.end(), less);
    int ex_a = -1, ex_b = -1;
    std::size_t run_start = 0;
    for (std::size_t i = 1; i < order.size(); ++i) {
      if (raw.points[order[i]] == raw.points[order[run_start]]) {
        ++r.n_duplicate_positions;
        if (ex_a < 0) ex_a = order[run_start], ex_b = order[i];
      } else {
        run_start = i;
      }
    }
    if (r.n_duplicate_positions > 0)
      a.warning(plural(r.n_duplicate_positions, "vertex has", "vertices have") +
                " the position of an earlier vertex (e.g. vertices " + std::to_string(ex_a) + " and " +
                std::to_string(ex_b) + "); they are kept apart, not welded (a cut seam looks like this)");
  }
  return a;
}

/// The index of every raw vertex in require_disk's mesh: referenced vertices
/// numbered in their file order, unreferenced ones -1. The one rule that
/// both require_disk and disk_attributes follow.
std::vector<int> kept_vertex_index(const RawMesh& raw) {
  const long long n = static_cast<long long>(raw.points.size());
  std::vector<int> new_index(raw.points.size(), -1);
  for (const std::vector<int>& face : raw.faces)
    for (int v : face)
      if (v >= 0 && v < n) new_index[v] = 0;
  int next = 0;
  for (int& i : new_index)
    if (i == 0) i = next++;
  return new_index;
}

template <typename V>
std::vector<V> keep_referenced(const std::vector<V>& values, const std::vector<int>& new_index) {
  if (values.empty()) return {};
  std::vector<V> out;
  out.reserve(values.size());
  for (std::size_t v = 0; v < values.size(); ++v)
    if (new_index[v] >= 0) out.push_back(values[v]);
  return out;
}

}  // namespace

TopologyReport analyze_mesh(const RawMesh& raw, const DiskCheckOptions& options) {
  return analyze(raw, options).report;
}

namespace {

TriangleMesh kept_triangles(const RawMesh& raw) {
  // A valid disk: every face is a triangle with indices in range.
  const std::vector<int> new_index = kept_vertex_index(raw);
  TriangleMesh mesh;
  mesh.points = keep_referenced(raw.points, new_index);
  mesh.triangles.reserve(raw.faces.size());
  for (const std::vector<int>& face : raw.faces)
    mesh.triangles.push_back({new_index[face[0]], new_index[face[1]], new_index[face[2]]});
  return mesh;
}

}  // namespace

TriangleMesh require_disk(const RawMesh& raw, const DiskCheckOptions& options, TopologyReport* report) {
  Analysis a = analyze(raw, options);
  if (report) *report = a.report;
  if (!a.report.errors.empty()) throw Error(a.codes.front(), a.report.errors.front());
  return kept_triangles(raw);
}

TriangleMesh require_manifold(const RawMesh& raw, const DiskCheckOptions& options, TopologyReport* report) {
  Analysis a = analyze(raw, options);
  if (report) *report = a.report;
  for (std::size_t i = 0; i < a.report.errors.size(); ++i)
    if (!a.shape_only[i]) throw Error(a.codes[i], a.report.errors[i]);
  return kept_triangles(raw);
}

VertexAttributes disk_attributes(const RawMesh& raw) {
  auto check = [&](std::size_t n, const char* what) {
    if (n != 0 && n != raw.points.size())
      throw Error(ErrorCode::InvalidArgument, "disk_attributes: the mesh has " + std::to_string(n) + " " + what +
                                                  " for " + std::to_string(raw.points.size()) +
                                                  " vertices (give one per vertex, or none)");
  };
  check(raw.texcoords.size(), "texture coordinates");
  check(raw.normals.size(), "normals");
  const std::vector<int> new_index = kept_vertex_index(raw);
  VertexAttributes out;
  out.texcoords = keep_referenced(raw.texcoords, new_index);
  out.normals = keep_referenced(raw.normals, new_index);
  return out;
}

std::string summary(const TopologyReport& r) {
  std::string s =
      std::to_string(r.n_points - r.n_unreferenced_points) + " vertices, " + plural(r.n_faces, "face", "faces") + ", ";
  s += r.n_boundary_loops >= 0 ? plural(static_cast<std::size_t>(r.n_boundary_loops), "boundary loop", "boundary loops")
                               : std::string("boundary loops n/a");
  s += ", chi " + std::to_string(r.euler_characteristic);
  s += r.genus >= 0 ? ", genus " + std::to_string(r.genus) : std::string(", genus n/a");
  if (r.n_components != 1) s += ", " + plural(static_cast<std::size_t>(r.n_components), "component", "components");
  if (!r.is_manifold()) s += ", non-manifold";
  if (!r.orientable) s += ", not orientable";
  else if (r.n_misoriented_edges > 0) s += ", not consistently oriented";
  return s;
}

}  // namespace scm
