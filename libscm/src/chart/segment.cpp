// segment_into_disks: validate, grow charts from seeds (Lloyd iterations with
// a normal-cone cost, then a last growth that only lets a face join a chart
// when the chart stays a disk), merge small charts, split distorted ones.
#include "scm/chart/charts.h"

#include "chart/curves.h"
#include "core/parallel.h"
#include "chart/submesh.h"
#include "scm/core/error.h"
#include "scm/param/parametrize.h"
#include "scm/topology/boundary.h"
#include "scm/topology/validate.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <string>
#include <tuple>

namespace scm {
namespace chart_detail {

SurfaceAdjacency surface_adjacency(const TriangleMesh& mesh) {
  SurfaceAdjacency adj;
  const std::size_t n_vertices = std::max(mesh.points.size(), vertex_count(mesh.triangles));
  adj.twin = halfedge_twins(mesh.triangles, outgoing_halfedges(n_vertices, mesh.triangles));
  adj.vertex_faces = vertex_triangles(n_vertices, mesh.triangles);
  const std::size_t n = mesh.triangles.size();
  adj.normal.resize(n);
  adj.centroid.resize(n);
  adj.area.resize(n);
  for (std::size_t f = 0; f < n; ++f) {
    const Vec3& a = mesh.points[mesh.triangles[f][0]];
    const Vec3& b = mesh.points[mesh.triangles[f][1]];
    const Vec3& c = mesh.points[mesh.triangles[f][2]];
    const Vec3 cr = OpenMesh::cross(b - a, c - a);
    const double len = cr.norm();
    adj.area[f] = 0.5 * len;
    adj.normal[f] = len > 0 ? cr / len : Vec3(0, 0, 0);
    adj.centroid[f] = (a + b + c) / 3.0;
  }
  return adj;
}

}  // namespace chart_detail

namespace {

using namespace chart_detail;

constexpr double kPi = 3.14159265358979323846;

/// Refuses what the charts cannot be made of, naming the element.
void require_manifold_oriented(const TriangleMesh& mesh) {
  RawMesh raw;
  raw.points = mesh.points;
  raw.faces.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) raw.faces.push_back({t[0], t[1], t[2]});
  const TopologyReport r = analyze_mesh(raw);
  auto first_error_with = [&](std::initializer_list<const char*> words) -> std::string {
    for (const std::string& e : r.errors)
      for (const char* w : words)
        if (e.find(w) != std::string::npos) return e;
    return r.errors.empty() ? std::string("invalid mesh") : r.errors.front();
  };
  const std::string what = " (" + summary(r) + "); segment_into_disks needs a manifold, consistently oriented mesh";
  if (r.n_bad_indices > 0 || r.n_repeated_index_faces > 0 || !r.is_manifold() || !r.orientable ||
      r.n_misoriented_edges > 0 || r.n_duplicate_faces > 0)
    throw Error(ErrorCode::InvalidTopology,
                "cannot segment into charts: " +
                    first_error_with({"index", "repeat", "manifold", "orient", "duplicate"}) + what);
  if (r.n_nonfinite_points > 0 || r.n_degenerate_faces > 0)
    throw Error(ErrorCode::InvalidGeometry,
                "cannot segment into charts: " + first_error_with({"NaN", "Inf", "finite", "degenerate"}) + what);
}

/// Faces connected through edges, each component ascending.
std::vector<std::vector<int>> edge_components(const SurfaceAdjacency& adj, std::size_t n_faces) {
  std::vector<int> comp(n_faces, -1);
  std::vector<std::vector<int>> out;
  for (std::size_t s = 0; s < n_faces; ++s) {
    if (comp[s] >= 0) continue;
    std::vector<int> faces{static_cast<int>(s)}, stack{static_cast<int>(s)};
    comp[s] = static_cast<int>(out.size());
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int t = adj.twin[3 * f + k];
        if (t >= 0 && comp[t / 3] < 0) comp[t / 3] = comp[s], faces.push_back(t / 3), stack.push_back(t / 3);
      }
    }
    std::sort(faces.begin(), faces.end());
    out.push_back(std::move(faces));
  }
  return out;
}

/// The state of region growing over the faces of one region (a component,
/// or a chart being split): labels are global, region faces start at -1.
struct Grower {
  const TriangleMesh& mesh;
  const SurfaceAdjacency& adj;
  const ChartOptions& options;
  std::vector<int>& label;
  double radius = 1.0;  ///< expected chart radius: the distance scale of the compactness term
  std::vector<int> seed;
  std::vector<Vec3> proxy_normal;
  std::vector<int> ids;  ///< global chart id of each local chart
  double crease_cos = 0.0;

  double cost(int f, int local, int via_halfedge) const {
    const double dev = 1.0 - OpenMesh::dot(adj.normal[f], proxy_normal[local]);
    const double d = (adj.centroid[f] - adj.centroid[seed[local]]).norm() / radius;
    double c = dev + options.compactness * d * d;
    const int t = adj.twin[via_halfedge];
    if (t >= 0 && OpenMesh::dot(adj.normal[f], adj.normal[t / 3]) < crease_cos) c += options.crease_penalty;
    return c;
  }

  bool vertex_in_chart(int v, int id) const {
    for (const int* f = adj.vertex_faces.row_begin(v); f != adj.vertex_faces.row_end(v); ++f)
      if (label[*f] == id) return true;
    return false;
  }

  /// Adding f to chart `id` keeps it a disk: f shares one edge with it and
  /// its third vertex is new (no pinch), or f shares two edges (it closes the
  /// boundary at their common vertex). Three would close a sphere.
  bool keeps_disk(int f, int id) const {
    int shared = 0, shared_k = -1;
    for (int k = 0; k < 3; ++k) {
      const int t = adj.twin[3 * f + k];
      if (t >= 0 && label[t / 3] == id) ++shared, shared_k = k;
    }
    if (shared == 2) return true;
    if (shared != 1) return false;
    return !vertex_in_chart(mesh.triangles[f][(shared_k + 2) % 3], id);
  }

  /// Taking f out of its chart (a disk) leaves a disk: f is an ear (one
  /// edge inside the chart), or it has two edges inside and their common
  /// vertex m is inside the chart (else m would pinch). With three, it would
  /// leave a hole; with none, nothing.
  bool removal_keeps_disk(int f, const std::vector<char>& on_mesh_boundary) const {
    const int id = label[f];
    int shared = 0, outside_k = -1;
    for (int k = 0; k < 3; ++k) {
      const int t = adj.twin[3 * f + k];
      if (t >= 0 && label[t / 3] == id) ++shared;
      else outside_k = k;
    }
    if (shared == 1) return true;
    if (shared != 2) return false;
    const int m = mesh.triangles[f][(outside_k + 2) % 3];
    if (on_mesh_boundary[m]) return false;
    for (const int* g = adj.vertex_faces.row_begin(m); g != adj.vertex_faces.row_end(m); ++g)
      if (label[*g] != id) return false;
    return true;
  }

  /// Straightens the zigzag boundaries growth leaves: a face moves to the
  /// neighbouring chart it shares more boundary with (crease edges count a
  /// tenth: a boundary on a crease is where it should be) when both charts
  /// stay disks. Every move lowers that weighted length, so it ends.
  void smooth_boundaries(const std::vector<int>& region, const std::vector<int>& chart_ids,
                         const std::vector<char>& on_mesh_boundary) {
    auto in_ids = [&](int id) { return std::find(chart_ids.begin(), chart_ids.end(), id) != chart_ids.end(); };
    auto weight = [&](int h) {
      const int t = adj.twin[h];
      const Vec3& a = mesh.points[mesh.triangles[h / 3][h % 3]];
      const Vec3& b = mesh.points[mesh.triangles[h / 3][(h % 3 + 1) % 3]];
      const bool crease = OpenMesh::dot(adj.normal[h / 3], adj.normal[t / 3]) < crease_cos;
      return (a - b).norm() * (crease ? 0.1 : 1.0);
    };
    for (int pass = 0; pass < 20; ++pass) {
      int moves = 0;
      for (int f : region) {
        const int own = label[f];
        double own_length = 0;
        std::map<int, double> other_length;
        for (int k = 0; k < 3; ++k) {
          const int t = adj.twin[3 * f + k];
          if (t < 0) continue;
          if (label[t / 3] == own) own_length += weight(3 * f + k);
          else if (in_ids(label[t / 3])) other_length[label[t / 3]] += weight(3 * f + k);
        }
        for (const auto& [other, length] : other_length) {
          if (length <= own_length * (1 + 1e-9) || !removal_keeps_disk(f, on_mesh_boundary) || !keeps_disk(f, other))
            continue;
          label[f] = other;
          ++moves;
          break;
        }
      }
      if (moves == 0) break;
    }
  }

  /// Grows every local chart from its seed over unlabeled faces of the
  /// region (label -1). `constrained`: only disk-preserving additions.
  void grow(bool constrained) {
    using Entry = std::tuple<double, int, int>;  // cost, face, local chart
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    auto push_neighbours = [&](int f, int local) {
      for (int k = 0; k < 3; ++k) {
        const int t = adj.twin[3 * f + k];
        if (t >= 0 && label[t / 3] == -1) queue.emplace(cost(t / 3, local, t), t / 3, local);
      }
    };
    for (std::size_t i = 0; i < seed.size(); ++i)
      if (label[seed[i]] == -1) label[seed[i]] = ids[i];
    for (std::size_t i = 0; i < seed.size(); ++i)
      if (label[seed[i]] == ids[i]) push_neighbours(seed[i], static_cast<int>(i));
    while (!queue.empty()) {
      const auto [c, f, local] = queue.top();
      queue.pop();
      (void)c;
      if (label[f] != -1) continue;
      if (constrained && !keeps_disk(f, ids[local])) continue;
      label[f] = ids[local];
      push_neighbours(f, local);
    }
  }
};

/// Dijkstra over the region's face graph (centroid distances) from `sources`.
std::vector<double> face_distances(const SurfaceAdjacency& adj, const std::vector<char>& in_region,
                                   const std::vector<int>& sources) {
  std::vector<double> dist(adj.area.size(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (int s : sources) dist[s] = 0, queue.emplace(0.0, s);
  while (!queue.empty()) {
    const auto [d, f] = queue.top();
    queue.pop();
    if (d > dist[f]) continue;
    for (int k = 0; k < 3; ++k) {
      const int t = adj.twin[3 * f + k];
      if (t < 0 || !in_region[t / 3]) continue;
      const double nd = d + (adj.centroid[f] - adj.centroid[t / 3]).norm();
      if (nd < dist[t / 3]) dist[t / 3] = nd, queue.emplace(nd, t / 3);
    }
  }
  return dist;
}

/// k seeds by farthest-point sampling over the region, the first one the
/// face farthest from the region's first face.
std::vector<int> farthest_seeds(const SurfaceAdjacency& adj, const std::vector<int>& region,
                                const std::vector<char>& in_region, int k) {
  std::vector<int> seeds;
  std::vector<double> dist = face_distances(adj, in_region, {region.front()});
  for (int i = 0; i < k; ++i) {
    int best = region.front();
    for (int f : region)
      if (dist[f] > dist[best]) best = f;
    if (!seeds.empty() && dist[best] == 0) break;  // fewer faces than seeds
    seeds.push_back(best);
    const std::vector<double> d = face_distances(adj, in_region, {best});
    if (seeds.size() == 1) dist = d;
    else
      for (int f : region) dist[f] = std::min(dist[f], d[f]);
  }
  return seeds;
}

/// Segments the faces `region` (currently labelled -1 in `label`) into about
/// k disk charts with global ids from next_id on; returns the ids used.
std::vector<int> segment_region(const TriangleMesh& mesh, const SurfaceAdjacency& adj, const ChartOptions& options,
                                const std::vector<int>& region, int k, std::vector<int>& label, int& next_id,
                                int& leftover_charts) {
  std::vector<char> in_region(mesh.triangles.size(), 0);
  double region_area = 0;
  for (int f : region) in_region[f] = 1, region_area += adj.area[f];
  Grower g{mesh, adj, options, label, 1.0, {}, {}, {}, 0.0};
  g.crease_cos = std::cos(options.crease_angle_degrees * kPi / 180.0);
  g.seed = farthest_seeds(adj, region, in_region, std::max(1, k));
  g.radius = std::max(1e-300, std::sqrt(region_area / (kPi * g.seed.size())));
  for (int s : g.seed) g.proxy_normal.push_back(adj.normal[s]);
  for (std::size_t i = 0; i < g.seed.size(); ++i) g.ids.push_back(next_id + static_cast<int>(i));
  // Lloyd: unconstrained growth, then each chart's proxy normal becomes its
  // mean normal and its seed the face that fits it best near its centre.
  for (int it = 0; it < options.lloyd_iterations; ++it) {
    g.grow(false);
    const std::size_t n = g.seed.size();
    std::vector<Vec3> normal_sum(n, Vec3(0, 0, 0)), centre(n, Vec3(0, 0, 0));
    std::vector<double> area(n, 0.0);
    for (int f : region) {
      const int l = label[f] - next_id;
      normal_sum[l] += adj.area[f] * adj.normal[f];
      centre[l] += adj.area[f] * adj.centroid[f];
      area[l] += adj.area[f];
    }
    std::vector<double> best(n, std::numeric_limits<double>::infinity());
    std::vector<int> new_seed = g.seed;
    for (std::size_t l = 0; l < n; ++l) {
      if (normal_sum[l].norm() > 0) g.proxy_normal[l] = normal_sum[l] / normal_sum[l].norm();
      if (area[l] > 0) centre[l] /= area[l];
    }
    for (int f : region) {
      const int l = label[f] - next_id;
      const double d = (adj.centroid[f] - centre[l]).norm() / g.radius;
      const double e = 1.0 - OpenMesh::dot(adj.normal[f], g.proxy_normal[l]) + options.compactness * d * d;
      if (e < best[l]) best[l] = e, new_seed[l] = f;
    }
    g.seed = new_seed;
    for (int f : region) label[f] = -1;
  }
  g.grow(true);
  // Faces no chart could take without losing its disk start charts of their own.
  std::vector<int> ids = g.ids;
  next_id += static_cast<int>(g.seed.size());
  for (int f : region) {
    if (label[f] != -1) continue;
    g.seed = {f};
    g.proxy_normal = {adj.normal[f]};
    g.ids = {next_id};
    g.grow(true);
    ids.push_back(next_id++);
    ++leftover_charts;
  }
  std::vector<char> on_mesh_boundary(adj.vertex_faces.rows(), 0);
  for (int f : region)
    for (int k = 0; k < 3; ++k)
      if (adj.twin[3 * f + k] < 0)
        on_mesh_boundary[mesh.triangles[f][k]] = on_mesh_boundary[mesh.triangles[f][(k + 1) % 3]] = 1;
  g.smooth_boundaries(region, ids, on_mesh_boundary);
  return ids;
}

/// The faces of `region` (labelled -1) in pieces connected through edges.
std::vector<std::vector<int>> region_components(const SurfaceAdjacency& adj, const std::vector<int>& region,
                                                const std::vector<int>& label) {
  std::map<int, int> piece_of;
  std::vector<std::vector<int>> pieces;
  for (int s : region) {
    if (piece_of.count(s)) continue;
    const int id = static_cast<int>(pieces.size());
    pieces.push_back({s});
    piece_of[s] = id;
    for (std::size_t i = 0; i < pieces[id].size(); ++i) {
      const int f = pieces[id][i];
      for (int k = 0; k < 3; ++k) {
        const int t = adj.twin[3 * f + k];
        if (t >= 0 && label[t / 3] == -1 && !piece_of.count(t / 3)) piece_of[t / 3] = id, pieces[id].push_back(t / 3);
      }
    }
    std::sort(pieces[id].begin(), pieces[id].end());
  }
  return pieces;
}

/// Faces per chart id (ascending faces).
std::map<int, std::vector<int>> faces_by_chart(const std::vector<int>& label) {
  std::map<int, std::vector<int>> out;
  for (std::size_t f = 0; f < label.size(); ++f) out[label[f]].push_back(static_cast<int>(f));
  return out;
}

/// Merges charts of less than `small_area` into the neighbour they share the
/// most edges with, whenever the union is a disk.
void merge_small_charts(const TriangleMesh& mesh, const SurfaceAdjacency& adj, std::vector<int>& label,
                        const std::vector<int>& ids, double small_area) {
  bool merged = true;
  while (merged) {
    merged = false;
    std::map<int, std::vector<int>> faces = faces_by_chart(label);
    std::vector<std::pair<double, int>> by_area;
    for (int id : ids) {
      auto it = faces.find(id);
      if (it == faces.end()) continue;
      double a = 0;
      for (int f : it->second) a += adj.area[f];
      if (a < small_area) by_area.emplace_back(a, id);
    }
    std::sort(by_area.begin(), by_area.end());
    for (const auto& [a, id] : by_area) {
      (void)a;
      const std::vector<int>& mine = faces[id];
      if (mine.empty()) continue;
      std::map<int, int> shared;
      for (int f : mine)
        for (int k = 0; k < 3; ++k) {
          const int t = adj.twin[3 * f + k];
          if (t >= 0 && label[t / 3] != id) ++shared[label[t / 3]];
        }
      std::vector<std::pair<int, int>> order;
      for (const auto& [other, n] : shared) order.emplace_back(-n, other);
      std::sort(order.begin(), order.end());
      for (const auto& [n, other] : order) {
        (void)n;
        std::vector<int> both = mine;
        both.insert(both.end(), faces[other].begin(), faces[other].end());
        // Named copies: a lambda may not capture structured bindings in C++17.
        const int o = other, me = id;
        if (!is_disk(mesh, adj, both, [&](int f) { return label[f] == me || label[f] == o; })) continue;
        for (int f : mine) label[f] = other;
        faces[other] = std::move(both);
        faces[id].clear();
        merged = true;
        break;
      }
    }
  }
}

/// How far a map is from preserving area: exp of the area-weighted mean of
/// |ln r| over triangles, r = parameter area / 3D area with the map scaled
/// to the same total area (1 = equiareal). MIPS measures angles
/// only: a sphere minus one triangle maps almost conformally (energy 2.04)
/// with the hole blown up to the outline, which this catches.
double area_distortion(const TriangleMesh& disk, const std::vector<Vec2>& uv) {
  double area_3d = 0, area_uv = 0;
  std::vector<double> a3(disk.triangles.size()), a2(disk.triangles.size());
  for (std::size_t f = 0; f < disk.triangles.size(); ++f) {
    const Triangle& t = disk.triangles[f];
    a3[f] = 0.5 * OpenMesh::cross(disk.points[t[1]] - disk.points[t[0]], disk.points[t[2]] - disk.points[t[0]]).norm();
    const Vec2 e1 = uv[t[1]] - uv[t[0]], e2 = uv[t[2]] - uv[t[0]];
    a2[f] = 0.5 * (e1[0] * e2[1] - e1[1] * e2[0]);
    area_3d += a3[f], area_uv += a2[f];
  }
  double sum = 0;
  for (std::size_t f = 0; f < a3.size(); ++f) {
    if (!(a2[f] > 0)) return std::numeric_limits<double>::infinity();
    const double r = a2[f] / area_uv * area_3d / a3[f];
    sum += a3[f] * std::abs(std::log(r));
  }
  return std::exp(sum / area_3d);
}

/// Merges neighbouring charts whose mean normals differ by less than
/// `max_angle` (two charts on one side of a cube, one plane) whenever the
/// union is a disk: Lloyd places as many seeds as asked, a flat region may
/// not need them.
void merge_coplanar_charts(const TriangleMesh& mesh, const SurfaceAdjacency& adj, std::vector<int>& label,
                           const std::vector<int>& ids, double max_angle_degrees) {
  const double min_cos = std::cos(max_angle_degrees * kPi / 180.0);
  bool merged = true;
  while (merged) {
    merged = false;
    std::map<int, std::vector<int>> faces = faces_by_chart(label);
    std::map<int, Vec3> normal;
    for (int id : ids) {
      auto it = faces.find(id);
      if (it == faces.end()) continue;
      Vec3 n(0, 0, 0);
      for (int f : it->second) n += adj.area[f] * adj.normal[f];
      normal[id] = n.norm() > 0 ? n / n.norm() : n;
    }
    for (const auto& [id, n] : normal) {
      std::map<int, int> shared;
      for (int f : faces[id])
        for (int k = 0; k < 3; ++k) {
          const int t = adj.twin[3 * f + k];
          if (t >= 0 && label[t / 3] != id && normal.count(label[t / 3])) ++shared[label[t / 3]];
        }
      for (const auto& [other, count] : shared) {
        (void)count;
        if (OpenMesh::dot(n, normal[other]) < min_cos) continue;
        std::vector<int> both = faces[id];
        both.insert(both.end(), faces[other].begin(), faces[other].end());
        const int a = id, b = other;
        if (!is_disk(mesh, adj, both, [&](int f) { return label[f] == a || label[f] == b; })) continue;
        for (int f : faces[other]) label[f] = id;
        merged = true;
        break;
      }
      if (merged) break;
    }
  }
}

struct MipsCheck {
  double area_distortion = 0;
  double energy = 0;
  bool ok = true;
  /// The map embeds (no flipped triangle, no boundary crossing), however
  /// distorted: a base mesh can follow it.
  bool valid = true;
  Parametrization map;  ///< the chart's map when valid, else empty
};

/// The check stops at the second finest MIPS level when the map there has
/// this many boundary crossings (on human_neutral one or two were still
/// resolved on the finest level, three or more never; every mesh of the
/// corpus's other/ gets the same charts with the stop as without)...
constexpr std::size_t kCoarseCrossingsToStop = 3;
/// ...or, for a chart cut out of a larger surface, an area distortion over
/// this times ChartOptions::max_area_distortion.
constexpr double kCoarseAreaMarginToStop = 1.25;

/// `cut`: the chart was cut out of a larger surface (not a whole disk
/// component), so its area distortion counts too.
MipsCheck check_chart_mips(const TriangleMesh& mesh, const Charts& charts, int chart, const ChartOptions& options,
                           bool cut) {
  const ChartMesh cm = extract_chart(mesh, charts, chart);
  Parametrization p;
  MipsCheck c;
  // A chart too small to split is kept even if it fails, with the energy of
  // its whole map: only larger ones may stop early.
  MipsLevelCheck keep_going;
  if (cm.mesh.triangles.size() > options.min_split_faces)
    keep_going = [cut, &options](int level, const TriangleMesh& level_mesh, const std::vector<Vec2>& level_uv) {
      // The verdict from the second finest level, where a failing map
      // already fails: its boundary crossings and its area distortion
      // differ little from the finest level's (human_neutral, area
      // distortion there and on the finest level: 3.4 and 3.4, 8.2 and
      // 8.2, 10.9 and 11.2), and the finest level costs up to thousands of sweeps
      // (71 of 239 checks of human_neutral stop here; none of them would have
      // passed).
      if (level != 1) return true;
      if (count_boundary_crossings(level_mesh, level_uv) >= kCoarseCrossingsToStop) return false;
      return !cut || area_distortion(level_mesh, level_uv) <= kCoarseAreaMarginToStop * options.max_area_distortion;
    };
  try {
    p = parametrize(cm.mesh, options.check_param, keep_going);
  } catch (const Error& e) {
    // A solver that gives up on a chart is a reason to split it, not to
    // fail the segmentation: the halves are smaller and better shaped.
    if (e.code() != ErrorCode::NumericalFailure) throw;
    c.energy = c.area_distortion = std::numeric_limits<double>::infinity();
    c.ok = c.valid = false;
    return c;
  }
  if (p.stopped) {
    c.energy = c.area_distortion = std::numeric_limits<double>::infinity();
    c.ok = c.valid = false;
    return c;
  }
  c.area_distortion = area_distortion(cm.mesh, p.uv);
  c.energy = p.mean_energy;
  c.valid = std::isfinite(p.mean_energy) && p.flipped_triangles == 0 && p.boundary_crossings == 0;
  c.ok =
      c.valid && p.mean_energy <= options.max_mips_energy && (!cut || c.area_distortion <= options.max_area_distortion);
  if (c.valid) c.map = std::move(p);
  return c;
}

/// Merges neighbouring charts, those sharing the most edges first, whenever
/// the union is a disk whose MIPS map passes the same check and their
/// common boundary is mostly not a crease: seeds and
/// bisections make more charts than the check needs. Every merge lowers the
/// count. A pair that failed is not tried again when one of its charts grows
/// by a merge, unless ChartOptions::retry_failed_merges. Returns the number
/// of merges.
int merge_checked_charts(const TriangleMesh& mesh, const SurfaceAdjacency& adj, const ChartOptions& options,
                         std::vector<int>& label, std::map<int, MipsCheck>& check_of) {
  int merges = 0;
  // Pairs tried in turn that failed: not tried again. Verdicts found ahead
  // of their turn (the rest of a batch) wait in `ahead`, valid while neither
  // chart changes: what counts as tried is what one thread would have
  // tried, so the charts do not depend on the thread count.
  std::set<std::pair<int, int>> failed;
  std::map<std::pair<int, int>, MipsCheck> ahead;
  const double crease_cos = std::cos(options.crease_angle_degrees * kPi / 180.0);
  for (;;) {
    // Shared edges per pair, and how many of them are creases: a boundary
    // that is mostly crease is where a boundary should be, never merged.
    std::map<std::pair<int, int>, std::pair<int, int>> shared;
    for (std::size_t h = 0; h < adj.twin.size(); ++h) {
      const int t = adj.twin[h];
      if (t < 0) continue;
      const int a = label[h / 3], b = label[t / 3];
      if (a >= b) continue;
      auto& [n, creases] = shared[{a, b}];
      ++n;
      if (OpenMesh::dot(adj.normal[h / 3], adj.normal[t / 3]) < crease_cos) ++creases;
    }
    std::vector<std::pair<int, std::pair<int, int>>> order;
    for (const auto& [pair, counts] : shared)
      if (!failed.count(pair) && 2 * counts.second < counts.first) order.push_back({-counts.first, pair});
    std::sort(order.begin(), order.end());
    bool merged = false;
    // Candidates are checked a batch at a time, one per thread, in order;
    // the first that passes is merged, the verdicts after it wait in `ahead`.
    const std::size_t batch = static_cast<std::size_t>(std::max(1, options.threads));
    for (std::size_t first = 0; first < order.size() && !merged; first += batch) {
      const std::size_t last = std::min(order.size(), first + batch);
      std::vector<std::vector<int>> both(last - first);
      std::vector<MipsCheck> result(last - first);
      std::vector<char> evaluate(last - first, 0);
      for (std::size_t i = first; i < last; ++i) {
        const int a = order[i].second.first, b = order[i].second.second;
        if (const auto it = ahead.find(order[i].second); it != ahead.end()) {
          result[i - first] = std::move(it->second);
          ahead.erase(it);
          continue;
        }
        for (std::size_t f = 0; f < label.size(); ++f)
          if (label[f] == a || label[f] == b) both[i - first].push_back(static_cast<int>(f));
        const auto in_union = [&](int f) { return label[f] == a || label[f] == b; };
        if (!is_disk(mesh, adj, both[i - first], in_union)) result[i - first].ok = false;
        else evaluate[i - first] = 1;
      }
      auto check = [&](std::size_t k) {
        const int a = order[first + k].second.first, b = order[first + k].second.second;
        Charts view;
        view.chart_of_face = label;
        for (int f : both[k]) view.chart_of_face[f] = a;
        view.count = std::max(a, b) + 1;
        result[k] = check_chart_mips(mesh, view, a, options, true);
      };
      parallel_for(evaluate.size(), options.threads, [&](std::size_t k) {
        if (evaluate[k]) check(k);
      });

      for (std::size_t i = first; i < last && !merged; ++i) {
        const std::pair<int, int> pair = order[i].second;
        const MipsCheck& c = result[i - first];
        if (!c.ok) {
          failed.insert(pair);
          continue;
        }
        const int a = pair.first, b = pair.second;
        for (std::size_t j = i + 1; j < last; ++j) ahead[order[j].second] = std::move(result[j - first]);
        if (both[i - first].empty())
          for (std::size_t f = 0; f < label.size(); ++f)
            if (label[f] == a || label[f] == b) both[i - first].push_back(static_cast<int>(f));
        for (int f : both[i - first]) label[f] = a;
        check_of[a] = std::move(result[i - first]);
        check_of.erase(b);
        // Pairs with a or b are new charts now.
        const auto touches = [&](const std::pair<int, int>& p) {
          return p.first == a || p.second == a || p.first == b || p.second == b;
        };
        // A chart that failed with a or b fails with their union too, unless
        // asked to try again.
        std::vector<int> still_failing;
        if (!options.retry_failed_merges)
          for (const std::pair<int, int>& p : failed) {
            if (p.first == a || p.first == b) still_failing.push_back(p.second);
            if (p.second == a || p.second == b) still_failing.push_back(p.first);
          }
        for (auto it = failed.begin(); it != failed.end();) it = touches(*it) ? failed.erase(it) : std::next(it);
        for (int other : still_failing)
          if (other != a && other != b) failed.insert({std::min(a, other), std::max(a, other)});
        for (auto it = ahead.begin(); it != ahead.end();) it = touches(it->first) ? ahead.erase(it) : std::next(it);
        ++merges;
        merged = true;
      }
    }
    if (!merged) return merges;
  }
}

/// Renumbers `label` to 0..n-1 in the order of each chart's first face and
/// fills the per-chart lists.
void finish_charts(const std::vector<int>& label, const SurfaceAdjacency& adj, Charts& charts) {
  std::map<int, int> renumber;
  charts.chart_of_face.assign(label.size(), -1);
  charts.charts.clear();
  for (std::size_t f = 0; f < label.size(); ++f) {
    auto it = renumber.find(label[f]);
    if (it == renumber.end()) {
      it = renumber.emplace(label[f], static_cast<int>(charts.charts.size())).first;
      charts.charts.emplace_back();
    }
    charts.chart_of_face[f] = it->second;
    charts.charts[it->second].faces.push_back(static_cast<int>(f));
    charts.charts[it->second].area += adj.area[f];
  }
  charts.count = static_cast<int>(charts.charts.size());
}

}  // namespace

bool is_disk_submesh(const TriangleMesh& mesh, const std::vector<int>& faces) {
  const SurfaceAdjacency adj = surface_adjacency(mesh);
  std::vector<char> in(mesh.triangles.size(), 0);
  for (int f : faces) {
    if (f < 0 || static_cast<std::size_t>(f) >= in.size())
      throw Error(ErrorCode::InvalidArgument, "is_disk_submesh: face " + std::to_string(f) + " is not in the mesh");
    in[f] = 1;
  }
  return is_disk(mesh, adj, faces, [&](int f) { return in[f] != 0; });
}

Charts segment_into_disks(const TriangleMesh& mesh, const ChartOptions& options) {
  if (options.target_charts < 1 || !(options.max_mips_energy >= 2.0) || options.lloyd_iterations < 0 ||
      !(options.compactness >= 0) || !(options.crease_penalty >= 0) || options.threads < 1 || options.threads > 64)
    throw Error(ErrorCode::InvalidArgument,
                "ChartOptions: target_charts must be >= 1, max_mips_energy >= 2 (the isometric minimum), "
                "lloyd_iterations, compactness and crease_penalty >= 0, threads in [1, 64]");
  require_manifold_oriented(mesh);
  Charts charts;
  if (mesh.triangles.empty()) return charts;
  const SurfaceAdjacency adj = surface_adjacency(mesh);
  const std::size_t n_faces = mesh.triangles.size();
  std::vector<int> label(n_faces, -1);
  double total_area = 0;
  for (double a : adj.area) total_area += a;

  int next_id = 0;
  std::vector<char> whole_disk;  // per initial chart id: a disk component kept whole
  for (const std::vector<int>& comp : edge_components(adj, n_faces)) {
    // A component that is a disk already starts as one chart (the MIPS check
    // below splits it if it must); as a part of a larger surface it is
    // seeded like the others, since bisections cut worse than Lloyd's charts
    // (human_neutral's body: 54 bisections and 38 merges to 21 charts from
    // one chart, 31 and 24 to 18 from its share of the seeds, in half the
    // time).
    if (options.keep_disks_whole && is_disk(mesh, adj, comp, [](int) { return true; })) {
      for (int f : comp) label[f] = next_id;
      ++next_id;
      whole_disk.resize(next_id, 0);
      whole_disk.back() = 1;
      continue;
    }
    double area = 0;
    for (int f : comp) area += adj.area[f];
    const int k = std::max(1, static_cast<int>(std::lround(options.target_charts * area / total_area)));
    const std::vector<int> ids = segment_region(mesh, adj, options, comp, k, label, next_id, charts.topology_splits);
    merge_small_charts(mesh, adj, label, ids, options.small_chart_fraction * area / k);
    merge_coplanar_charts(mesh, adj, label, ids, options.merge_normal_angle_degrees);
    whole_disk.resize(next_id, 0);
  }

  std::vector<char> cut(next_id, 1);
  for (std::size_t f = 0; f < n_faces; ++f) cut[label[f]] = !whole_disk[label[f]];
  finish_charts(label, adj, charts);
  // finish_charts renumbers: which of the new ids were cut out.
  std::vector<char> is_cut(charts.count);
  for (int c = 0; c < charts.count; ++c) is_cut[c] = cut[label[charts.charts[c].faces.front()]];
  // Every chart checked exactly (a disk by construction; a chart that is not
  // is grown again, piece by piece), then its MIPS map: what is too
  // distorted is split in two and the halves checked again.
  std::deque<int> todo;
  for (int c = 0; c < charts.count; ++c) todo.push_back(c);
  std::vector<int> work_label = charts.chart_of_face;
  next_id = charts.count;
  std::map<int, MipsCheck> check_of;
  // In waves: every chart in the queue is examined at once (its region, the
  // exact disk test, its MIPS map; on the threads, since each reads only its
  // own faces), then the verdicts are applied in queue order, which numbers
  // the new charts as one at a time would.
  struct Examined {
    std::vector<int> region;
    bool disk = false;
    MipsCheck check;
  };
  while (!todo.empty()) {
    const std::vector<int> wave(todo.begin(), todo.end());
    todo.clear();
    std::vector<Examined> examined(wave.size());
    Charts view;  // extract_chart needs a Charts view of the current labels
    view.chart_of_face = work_label;
    view.count = next_id;
    auto examine = [&](std::size_t i) {
      const int c = wave[i];
      Examined& e = examined[i];
      for (std::size_t f = 0; f < n_faces; ++f)
        if (work_label[f] == c) e.region.push_back(static_cast<int>(f));
      e.disk = is_disk(mesh, adj, e.region, [&](int f) { return work_label[f] == c; });
      if (e.disk && options.check_mips)
        e.check = check_chart_mips(mesh, view, c, options, c >= charts.count || is_cut[c]);
    };
    parallel_for(wave.size(), options.threads, examine);
    for (std::size_t i = 0; i < wave.size(); ++i) {
      const int c = wave[i];
      Examined& e = examined[i];
      if (!e.disk) {
        ++charts.disk_repairs;
        for (int f : e.region) work_label[f] = -1;
        for (const std::vector<int>& piece : region_components(adj, e.region, work_label))
          for (int id : segment_region(mesh, adj, options, piece, 1, work_label, next_id, charts.topology_splits))
            todo.push_back(id);
        continue;
      }
      if (!options.check_mips) continue;
      // A chart too small to split for its distortion is kept, but not one
      // whose map overlaps itself (a 16-face strip of human_neutral did):
      // no base mesh can follow that map, and halves down to one triangle
      // always embed (a single triangle cannot be split: kept whatever its
      // check says, so the splitting ends).
      if (e.check.ok || (e.region.size() <= options.min_split_faces && e.check.valid) || e.region.size() == 1) {
        check_of[c] = std::move(e.check);
        continue;
      }
      ++charts.mips_splits;
      for (int f : e.region) work_label[f] = -1;
      const std::vector<int> ids =
          segment_region(mesh, adj, options, e.region, 2, work_label, next_id, charts.topology_splits);
      for (int id : ids) todo.push_back(id);
    }
  }
  if (options.check_mips && options.merge_checked_charts)
    charts.checked_merges = merge_checked_charts(mesh, adj, options, work_label, check_of);
  finish_charts(work_label, adj, charts);
  // finish_charts numbers charts by first face: carry the energies over.
  if (options.check_mips)
    for (int c = 0; c < charts.count; ++c) {
      MipsCheck& check = check_of[work_label[charts.charts[c].faces.front()]];
      charts.charts[c].mips_energy = check.energy;
      charts.charts[c].area_distortion = check.area_distortion;
      charts.charts[c].map = std::move(check.map);
    }
  for (int c = 0; c < charts.count; ++c) {
    const ChartMesh cm = extract_chart(mesh, charts, c);
    for (int v : boundary_loop(cm.mesh)) charts.charts[c].boundary.push_back(cm.input_vertices[v]);
  }
  chart_curves(mesh, adj, options, charts);
  return charts;
}

}  // namespace scm
