#include "scm/atlas/atlas.h"

#include "core/parallel.h"
#include "refine/budget_search.h"
#include "scm/core/error.h"
#include "scm/core/geometry.h"
#include "scm/refine/adaptive_refine.h"
#include "scm/refine/uniform_refine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <unordered_map>

namespace scm {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A curve's samples: arc lengths from its first vertex, ascending, with the
// id every sample has in the whole atlas (ids are also the first merged
// base vertices). An open curve's first and last samples are its corners;
// a closed one's first sample is its start, and it has no last.
struct CurveSamples {
  double length = 0.0;  // 3D arc length
  bool closed = false;
  std::vector<double> sigma;
  std::vector<int> id;
};

// Dyadic address of a point on a base boundary edge: the edge (by its two
// merged base vertices, smaller first) and the position along it from the
// smaller one in units of 2^-30. Every vertex border adaption makes has an
// exact one (levels are at most 20), the same from both charts.
using Address = std::tuple<int, int, std::int64_t>;
constexpr double kDyadic = 1073741824.0;  // 2^30

std::string chart_name(int c) { return "chart " + std::to_string(c); }

// What a chart needs between the steps.
struct ChartWork {
  std::vector<int> loop_index;  // per chart vertex: its index in the domain's boundary loop, or -1
  std::vector<double> s;        // the fixed boundary: arc lengths, ascending
  std::vector<int> sample;      // per entry of s: its sample id
  int target_triangles = 8;
  std::set<std::pair<int, int>> edges;  // base boundary edges as sample pairs, smaller first
  std::set<Address> produced;           // boundary midpoints its refinement made
};

double forward(double a, double b, double L) { return b >= a ? b - a : b + L - a; }

// f(c) for every chart c on the atlas' threads: in every step that runs
// this, a chart reads only its own data and what was fixed before the step.
template <class F>
void for_each_chart(int n, int threads, F&& f) {
  parallel_for(static_cast<std::size_t>(n), threads, [&](std::size_t c) { f(static_cast<int>(c)); });
}

class AtlasBuilder {
 public:
  AtlasBuilder(const TriangleMesh& surface, const ParametrizeOptions& param, const BaseMeshOptions& base,
               const RefineOptions& refine, const AtlasOptions& options, const ProgressCallback& progress)
      : surface_(surface), param_(param), base_(base), refine_(refine), options_(options), progress_(progress) {}

  AtlasRemesh run();

 private:
  /// A chart's map options: `p` with AtlasOptions::conformal_start.
  ParametrizeOptions with_atlas_start(ParametrizeOptions p) const {
    p.conformal_start = p.conformal_start || options_.conformal_start;
    return p;
  }
  /// Per chart, per chart vertex: on a seam (its boundary where another
  /// chart meets it), as refine_adaptive's certification wants it.
  std::vector<std::vector<char>> seam_vertices() const;
  void segment();
  void parametrize_charts();
  void split_curves_at_sharp_turns();
  void sample_curves();
  void place_chart_boundaries();
  void build_base_meshes();
  void split_chords(int c, const std::vector<std::size_t>& split, std::vector<char>& dirty);
  void separate_duplicate_base_edges();
  void refine_uniformly();
  void refine_adaptively(const RefineOptions& refine);
  void refine_to_budget();
  void merge();

  void chart_boundary(int c);
  Address address(int c, double s) const;
  double sample_s(int c, int curve, std::size_t j) const;

  const TriangleMesh& surface_;
  const ParametrizeOptions& param_;
  const BaseMeshOptions& base_;
  const RefineOptions& refine_;
  const AtlasOptions& options_;
  const ProgressCallback& progress_;

  AtlasRemesh out_;
  std::vector<CurveSamples> curves_;
  std::vector<std::vector<int>> chart_curves_;  // per chart: the curves beside it
  std::vector<ChartWork> work_;
  std::vector<Vec3> sample_position_;
  std::vector<int> sample_of_corner_;  // per input vertex: its sample id if a corner, else -1
  double area_ = 0.0;
  double diagonal_ = 0.0;
};

void AtlasBuilder::segment() {
  const auto t = Clock::now();
  report(progress_, "charts", 0.0);
  ChartOptions co = options_.charts;
  co.check_param = with_atlas_start(co.check_param);
  co.keep_disks_whole = false;
  co.threads = options_.threads;
  out_.charts = segment_into_disks(surface_, co);
  out_.seconds_segment = seconds_since(t);
  report(progress_, "charts", 1.0);
}

/// Whether the segmentation's check and the charts' own maps are the same
/// solve (the same options, no clock in them): then the map the check judged
/// is the chart's map, and is not solved again.
bool same_map(const ParametrizeOptions& a, const ParametrizeOptions& b) {
  const MipsOptions &x = a.mips, &y = b.mips;
  return a.method == b.method && a.multilevel == b.multilevel && a.conformal_start == b.conformal_start &&
         x.relative_tolerance == y.relative_tolerance && x.max_sweeps == y.max_sweeps &&
         x.newton_steps == y.newton_steps && x.free_boundary == y.free_boundary && x.seed == y.seed &&
         x.time_limit_seconds == 0.0 && y.time_limit_seconds == 0.0;
}

void AtlasBuilder::parametrize_charts() {
  const auto t = Clock::now();
  const int n = out_.charts.count;
  out_.chart.resize(n);
  work_.resize(n);
  report(progress_, "parametrize charts", 0.0);
  for_each_chart(n, options_.threads, [&](int c) {
    AtlasChart& ch = out_.chart[c];
    ch.mesh = extract_chart(surface_, out_.charts, c);
    Chart& checked = out_.charts.charts[c];
    if (!checked.map.uv.empty() && same_map(with_atlas_start(param_), with_atlas_start(options_.charts.check_param))) {
      ch.param = std::move(checked.map);
    } else {
      checked.map = {};
      ParametrizeOptions po = with_atlas_start(param_);
      po.mips.progress = {};
      ch.param = parametrize(ch.mesh.mesh, po);
    }
    if (ch.param.flipped_triangles > 0)
      throw Error(ErrorCode::NumericalFailure,
                  std::string("the ") + to_string(ch.param.method) + " parametrization of " + chart_name(c) +
                      " flips " + std::to_string(ch.param.flipped_triangles) +
                      " triangle(s): use --param mips or --param uniform (both are valid by construction)");
    ch.domain = std::make_unique<ParamDomain>(ch.mesh.mesh, ch.param.uv);
    ChartWork& w = work_[c];
    w.loop_index.assign(ch.mesh.mesh.points.size(), -1);
    const std::vector<int>& loop = ch.domain->boundary_loop();
    for (std::size_t i = 0; i < loop.size(); ++i) w.loop_index[loop[i]] = static_cast<int>(i);
  });
  out_.seconds_parametrize = seconds_since(t);
}

// A curve between two charts that turns sharply in 3D (the corner of a
// cube where two of its sides are one chart) gets a corner there, so that a
// base vertex sits on it: the segmentation makes corners only where charts
// meet and at the mesh boundary's turns. The angle is measured between the
// points 3 mean edge lengths away on either side (at most a quarter of the
// curve), as curves run along input edges and zigzag at every vertex; of
// sharp turns closer than that, the sharpest counts.
void AtlasBuilder::split_curves_at_sharp_turns() {
  Charts& charts = out_.charts;
  const double limit = std::cos(options_.curve_corner_angle_degrees * 3.14159265358979323846 / 180.0);
  if (!(options_.curve_corner_angle_degrees > 0.0)) return;
  std::vector<ChartCurve> out;
  for (const ChartCurve& curve : charts.curves) {
    const std::vector<int>& v = curve.vertices;
    const bool closed = v.front() == v.back();
    const std::size_t n = v.size();
    if (curve.right_chart < 0 || n < 4) {
      out.push_back(curve);
      continue;
    }
    std::vector<double> arc(n, 0.0);
    for (std::size_t k = 1; k < n; ++k) arc[k] = arc[k - 1] + (surface_.points[v[k]] - surface_.points[v[k - 1]]).norm();
    const double length = arc.back();
    const double delta = std::min(3.0 * length / static_cast<double>(n - 1), 0.25 * length);
    // The point at arc length t along the curve (wrapping if closed, else clamped).
    auto at = [&](double t) {
      if (closed) t = std::fmod(std::fmod(t, length) + length, length);
      t = std::clamp(t, 0.0, length);
      const std::size_t k = std::min<std::size_t>(
          n - 2, static_cast<std::size_t>(std::upper_bound(arc.begin(), arc.end(), t) - arc.begin()) - 1);
      const double e = arc[k + 1] - arc[k];
      const double w = e > 0.0 ? (t - arc[k]) / e : 0.0;
      return surface_.points[v[k]] * (1.0 - w) + surface_.points[v[k + 1]] * w;
    };
    std::vector<std::pair<double, std::size_t>> sharp;  // cosine, vertex index
    const std::size_t first = closed ? 0 : 1;
    for (std::size_t k = first; k + 1 < n; ++k) {
      if (!closed && (arc[k] < delta || length - arc[k] < delta)) continue;
      const Vec3 p = surface_.points[v[k]];
      const Vec3 a = at(arc[k] - delta) - p, b = at(arc[k] + delta) - p;
      const double la = a.norm(), lb = b.norm();
      if (!(la > 0.0 && lb > 0.0)) continue;
      const double c = dot(a, b) / (la * lb);  // cos of the angle at p: 1 = folded back, -1 = straight
      if (c > limit) sharp.push_back({c, k});
    }
    // The sharpest first; none within delta (along the curve) of a sharper one.
    std::sort(sharp.begin(), sharp.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    std::vector<std::size_t> cut;
    for (const auto& [c, k] : sharp) {
      bool near = false;
      for (std::size_t j : cut) {
        double d = std::abs(arc[k] - arc[j]);
        if (closed) d = std::min(d, length - d);
        near = near || d < delta;
      }
      if (!near) cut.push_back(k);
    }
    if (cut.empty()) {
      out.push_back(curve);
      continue;
    }
    std::sort(cut.begin(), cut.end());
    // Pieces between the cuts (a closed curve: from the first cut round to it).
    std::vector<std::size_t> ends = cut;
    if (!closed) {
      ends.insert(ends.begin(), 0);
      ends.push_back(n - 1);
    } else {
      ends.push_back(cut.front() + (n - 1));
    }
    for (std::size_t i = 0; i + 1 < ends.size(); ++i) {
      ChartCurve piece{{}, curve.left_chart, curve.right_chart};
      for (std::size_t k = ends[i]; k <= ends[i + 1]; ++k) piece.vertices.push_back(v[closed ? k % (n - 1) : k]);
      out.push_back(std::move(piece));
    }
    ++out_.sharp_turns;
  }
  charts.curves = std::move(out);
  // The corners are the curves' ends (a closed curve cut at a sharp turn no
  // longer ends at the vertex it started from).
  charts.corners.clear();
  for (const ChartCurve& c : charts.curves) charts.corners.push_back(c.vertices.front()), charts.corners.push_back(c.vertices.back());
  std::sort(charts.corners.begin(), charts.corners.end());
  charts.corners.erase(std::unique(charts.corners.begin(), charts.corners.end()), charts.corners.end());
}

// Every curve at the base edge length planned for the whole surface.
void AtlasBuilder::sample_curves() {
  const Charts& charts = out_.charts;
  area_ = 0.0;
  for (const Chart& c : charts.charts) area_ += c.area;
  Vec3 lo = surface_.points.empty() ? Vec3(0, 0, 0) : surface_.points[0], hi = lo;
  for (const Vec3& p : surface_.points) lo.minimize(p), hi.maximize(p);
  diagonal_ = (hi - lo).norm();
  // The base edge length: that of equilateral triangles, base_triangles_per_chart
  // per chart on average, shortened chart by chart until each has room inside
  // its boundary for well-shaped triangles (at least min_chart_fill times as
  // many as its boundary has samples; a long, thin chart with no Steiner
  // point would be fanned into slivers). A curve is sampled at the shorter
  // length of its two charts, so a small chart refines only the curves
  // around it.
  curves_.assign(charts.curves.size(), {});
  for (std::size_t q = 0; q < charts.curves.size(); ++q) {
    const std::vector<int>& v = charts.curves[q].vertices;
    for (std::size_t k = 1; k < v.size(); ++k) curves_[q].length += (surface_.points[v[k]] - surface_.points[v[k - 1]]).norm();
    curves_[q].closed = v.front() == v.back();
  }
  const double equilateral = std::sqrt(3.0) / 4.0;
  const double h0 = std::sqrt(area_ / (equilateral * std::max(1.0, options_.base_triangles_per_chart * charts.count)));
  std::vector<double> chart_h(charts.count, h0);
  auto curve_h = [&](std::size_t q) {
    double h = h0;
    for (int side : {charts.curves[q].left_chart, charts.curves[q].right_chart})
      if (side >= 0) h = std::min(h, chart_h[side]);
    return h;
  };
  // Two curves between the same two corners each need an inner sample, or
  // the merged base mesh would join those corners twice.
  std::map<std::pair<int, int>, int> corner_pairs;
  for (const ChartCurve& curve : charts.curves) {
    const int a = curve.vertices.front(), b = curve.vertices.back();
    ++corner_pairs[{std::min(a, b), std::max(a, b)}];
  }
  auto segments = [&](std::size_t q) {
    const int a = charts.curves[q].vertices.front(), b = charts.curves[q].vertices.back();
    const bool closed = a == b;
    const bool shared_pair = corner_pairs[{std::min(a, b), std::max(a, b)}] > 1;
    const int min_segments = std::max(closed ? 4 : shared_pair ? 2 : 1, options_.min_curve_segments);
    return static_cast<int>(std::max<long>(min_segments, std::lround(curves_[q].length / curve_h(q))));
  };
  // At most 13 steps (a quarter of the length, 16 times the triangles): a
  // sliver of a chart must not refine the whole surface.
  for (int shrink = 0; shrink < 13; ++shrink) {
    std::vector<int> nb(charts.count, 0);
    for (std::size_t q = 0; q < charts.curves.size(); ++q)
      for (int side : {charts.curves[q].left_chart, charts.curves[q].right_chart})
        if (side >= 0) nb[side] += segments(q);
    bool roomy = true;
    for (int c = 0; c < charts.count; ++c)
      if (charts.charts[c].area / (equilateral * chart_h[c] * chart_h[c]) < options_.min_chart_fill * nb[c]) {
        chart_h[c] *= 0.9;
        roomy = false;
      }
    if (roomy) break;
  }
  for (int c = 0; c < charts.count; ++c)
    work_[c].target_triangles = static_cast<int>(
        std::clamp<long>(std::lround(charts.charts[c].area / (equilateral * chart_h[c] * chart_h[c])), 1, 1000));

  sample_of_corner_.assign(surface_.points.size(), -1);
  int next_id = 0;
  sample_position_.clear();
  for (int v : charts.corners) {
    sample_of_corner_[v] = next_id++;
    sample_position_.push_back(surface_.points[v]);
  }
  chart_curves_.assign(charts.count, {});
  for (std::size_t q = 0; q < charts.curves.size(); ++q) {
    const ChartCurve& curve = charts.curves[q];
    CurveSamples& cs = curves_[q];
    // Samples need not be input vertices: border adaption places points
    // inside boundary edges too.
    const int n = segments(q);
    for (int j = 0; j < n; ++j) {
      cs.sigma.push_back(cs.length * j / n);
      cs.id.push_back(j == 0 ? sample_of_corner_[curve.vertices.front()] : next_id++);
      if (j > 0) sample_position_.push_back({0, 0, 0});  // set when a chart places it
    }
    if (!cs.closed) {
      cs.sigma.push_back(cs.length);
      cs.id.push_back(sample_of_corner_[curve.vertices.back()]);
    }
    if (cs.id.front() < 0 || cs.id.back() < 0)
      throw Error(ErrorCode::NumericalFailure, "curve " + std::to_string(q) + " does not " +
                                                   (cs.id.front() < 0 ? "start" : "end") +
                                                   " at a corner (internal error)");
    for (int side : {curve.left_chart, curve.right_chart})
      if (side >= 0) chart_curves_[side].push_back(static_cast<int>(q));
  }
}

// The arc length on chart c's boundary of sample j of curve q. Corners take
// their vertex's own arc length exactly, so the base mesh puts them on it.
double AtlasBuilder::sample_s(int c, int q, std::size_t j) const {
  const ChartCurve& curve = out_.charts.curves[q];
  const CurveSamples& cs = curves_[q];
  const ParamDomain& d = *out_.chart[c].domain;
  const ChartMesh& cm = out_.chart[c].mesh;
  auto local = [&](int input_vertex) {
    const auto it = std::lower_bound(cm.input_vertices.begin(), cm.input_vertices.end(), input_vertex);
    if (it == cm.input_vertices.end() || *it != input_vertex)
      throw Error(ErrorCode::NumericalFailure, "a curve vertex is not in its chart (internal error)");
    return static_cast<int>(it - cm.input_vertices.begin());
  };
  auto vertex_s = [&](int input_vertex) {
    const int li = work_[c].loop_index[local(input_vertex)];
    if (li < 0) throw Error(ErrorCode::NumericalFailure, "a curve vertex is not on its chart's boundary (internal error)");
    return d.boundary_arclength(static_cast<std::size_t>(li));
  };
  const double L = d.boundary_length();
  const bool on_corner = j == 0 || (!cs.closed && j + 1 == cs.sigma.size());
  if (on_corner) return vertex_s(j == 0 ? curve.vertices.front() : curve.vertices.back());
  const double s0 = vertex_s(curve.vertices.front());
  double s = curve.left_chart == c ? s0 + cs.sigma[j] : s0 - cs.sigma[j];
  if (s >= L) s -= L;
  if (s < 0.0) s += L;
  return s < L ? s : 0.0;  // -tiny + L rounds to L
}

void AtlasBuilder::chart_boundary(int c) {
  ChartWork& w = work_[c];
  std::vector<std::pair<double, int>> s_id;
  std::set<int> seen;
  for (int q : chart_curves_[c])
    for (std::size_t j = 0; j < curves_[q].sigma.size(); ++j)
      if (seen.insert(curves_[q].id[j]).second) s_id.push_back({sample_s(c, q, j), curves_[q].id[j]});
  std::sort(s_id.begin(), s_id.end());
  w.s.clear();
  w.sample.clear();
  for (const auto& [s, id] : s_id) {
    if (!w.s.empty() && !(s > w.s.back()))
      throw Error(ErrorCode::NumericalFailure, chart_name(c) + ": two curve samples at the same place of its boundary");
    w.s.push_back(s);
    w.sample.push_back(id);
  }
}

void AtlasBuilder::place_chart_boundaries() {
  for (int c = 0; c < out_.charts.count; ++c) chart_boundary(c);
}

// Each chart's base mesh on its curve samples; where a chart's chord strays
// from its curve or crosses, the curve gets a sample at the arc-length
// midpoint and both charts beside it are built again.
void AtlasBuilder::build_base_meshes() {
  const auto t = Clock::now();
  const int n = out_.charts.count;
  // First the boundaries: only the chord tests, until no chart asks for a
  // split; then every base mesh once.
  std::vector<char> dirty(n, 1);
  // A chart whose map overlaps its boundary would double its splits on
  // every pass, without end: the same limit as for a disk's chords.
  std::vector<std::size_t> limit(n);
  for (int c = 0; c < n; ++c)
    limit[c] = chord_split_limit(work_[c].sample.size(), out_.chart[c].domain->boundary_loop().size());
  for (int pass = 0;; ++pass) {
    bool any = false;
    for (int c = 0; c < n; ++c) {
      if (!dirty[c]) continue;
      dirty[c] = 0;
      ChartWork& w = work_[c];
      BaseMeshOptions bo = base_;
      bo.target_triangles = w.target_triangles;
      std::vector<std::size_t> split;
      try {
        split = chords_to_split(*out_.chart[c].domain, w.s, bo);
      } catch (const Error& e) {
        throw Error(e.code(), chart_name(c) + " of " + std::to_string(n) + ": " + e.what());
      }
      if (split.empty()) continue;
      if (w.sample.size() >= limit[c]) {
        const std::size_t crossings = out_.chart[c].param.boundary_crossings;
        throw Error(ErrorCode::NumericalFailure,
                    "base meshes: the chords of " + chart_name(c) + " of " + std::to_string(n) +
                        " still stray from its curves or cross after " + std::to_string(out_.chord_splits) +
                        " splits (" + std::to_string(w.sample.size()) + " boundary samples)" +
                        (crossings > 0 ? ": its map's boundary overlaps itself (" + std::to_string(crossings) +
                                             " crossings), which a planar base mesh cannot follow; the segmentation "
                                             "check would split such a chart with its default parametrization"
                                       : ""));
      }
      any = true;
      split_chords(c, split, dirty);
      for (int c2 = 0; c2 < n; ++c2)
        if (dirty[c2]) chart_boundary(c2);
    }
    if (!any) break;
    if (pass > 64)
      throw Error(ErrorCode::NumericalFailure, "base meshes: the charts' chords still stray from their curves after " +
                                                   std::to_string(out_.chord_splits) + " splits");
  }
  report(progress_, "base meshes", 0.0);
  for_each_chart(n, options_.threads, [&](int c) {
    BaseMeshOptions bo = base_;
    bo.target_triangles = work_[c].target_triangles;
    bo.farthest_points_on_surface = bo.farthest_points_on_surface || options_.farthest_points_on_surface;
    try {
      out_.chart[c].base = build_base_mesh_with_boundary(*out_.chart[c].domain, work_[c].s, bo);
    } catch (const Error& e) {
      throw Error(e.code(), chart_name(c) + " of " + std::to_string(n) + ": " + e.what());
    }
  });
  for (int c = 0; c < n; ++c) {
    ChartWork& w = work_[c];
    w.edges.clear();
    for (std::size_t i = 0; i < w.sample.size(); ++i) {
      const int a = w.sample[i], b = w.sample[(i + 1) % w.sample.size()];
      w.edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  separate_duplicate_base_edges();
  out_.seconds_base = seconds_since(t);
}

// Chords `split` of chart c (between its boundary samples i and i + 1)
// get a sample at their curve's arc-length midpoint; the charts beside the
// curve are marked dirty.
void AtlasBuilder::split_chords(int c, const std::vector<std::size_t>& split, std::vector<char>& dirty) {
  const ChartWork& w = work_[c];
  for (std::size_t i : split) {
    const int a = w.sample[i], b = w.sample[(i + 1) % w.sample.size()];
    bool done = false;
    for (int q : chart_curves_[c]) {
      CurveSamples& cs = curves_[q];
      const std::size_t m = cs.id.size();
      const std::size_t ia = std::find(cs.id.begin(), cs.id.end(), a) - cs.id.begin();
      const std::size_t ib = std::find(cs.id.begin(), cs.id.end(), b) - cs.id.begin();
      if (ia >= m || ib >= m) continue;
      std::size_t j = m;
      if (ib == ia + 1) j = ia;
      else if (ia == ib + 1) j = ib;
      else if (cs.closed && ((ia == 0 && ib == m - 1) || (ib == 0 && ia == m - 1))) j = m - 1;
      if (j == m) continue;
      const double next = j + 1 < m ? cs.sigma[j + 1] : cs.length;
      cs.sigma.insert(cs.sigma.begin() + j + 1, 0.5 * (cs.sigma[j] + next));
      cs.id.insert(cs.id.begin() + j + 1, static_cast<int>(sample_position_.size()));
      sample_position_.push_back({0, 0, 0});
      ++out_.chord_splits;
      const ChartCurve& curve = out_.charts.curves[q];
      for (int side : {curve.left_chart, curve.right_chart})
        if (side >= 0) dirty[side] = 1;
      done = true;
      break;
    }
    if (!done)
      throw Error(ErrorCode::NumericalFailure, chart_name(c) + ": a base chord joins samples of no one curve (internal error)");
  }
}

// Two charts whose base meshes both join the same two curve samples by an
// inner edge would give the merged mesh an edge with four triangles: the
// later chart splits its edge at the parameter midpoint (the two triangles
// beside it become four).
void AtlasBuilder::separate_duplicate_base_edges() {
  // Every curve edge first: an inner edge may not join its two samples either.
  std::set<std::pair<int, int>> used;
  for (const ChartWork& w : work_) used.insert(w.edges.begin(), w.edges.end());
  for (int c = 0; c < out_.charts.count; ++c) {
    BaseMesh& b = out_.chart[c].base;
    const ChartWork& w = work_[c];
    const int nb = static_cast<int>(w.sample.size());
    auto global = [&](int v) { return v < nb ? w.sample[v] : -1 - v; };
    for (bool again = true; again;) {
      again = false;
      std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> inner;  // edge -> (triangle, corner)
      for (std::size_t t = 0; t < b.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
          const int x = b.triangles[t][k], y = b.triangles[t][(k + 1) % 3];
          if (x < nb && y < nb) inner[{std::min(x, y), std::max(x, y)}].push_back({static_cast<int>(t), k});
        }
      for (const auto& [e, sides] : inner) {
        const std::pair<int, int> g{std::min(global(e.first), global(e.second)),
                                    std::max(global(e.first), global(e.second))};
        if (sides.size() != 2 || !used.count(g) || w.edges.count(g)) continue;
        // Split edge e of triangles (x, y, p) and (y, x, q) at m.
        const int m = static_cast<int>(b.uv.size());
        const Location la = b.location[e.first], lb = b.location[e.second];
        const Location lm = interior_midpoint(*out_.chart[c].domain, la, lb);
        b.uv.push_back(out_.chart[c].domain->uv(lm));
        b.location.push_back(lm);
        b.boundary_s.push_back(-1.0);
        b.is_corner.push_back(0);
        for (const auto& [t, k] : sides) {
          const Triangle tri = b.triangles[t];
          const int x = tri[k], y = tri[(k + 1) % 3], p = tri[(k + 2) % 3];
          b.triangles[t] = {x, m, p};
          b.triangles.push_back({m, y, p});
        }
        again = true;
        break;
      }
    }
    for (const Triangle& tri : b.triangles)
      for (int k = 0; k < 3; ++k) {
        const int x = global(tri[k]), y = global(tri[(k + 1) % 3]);
        if (x >= 0 && y >= 0) used.insert({std::min(x, y), std::max(x, y)});
      }
  }
}

Address AtlasBuilder::address(int c, double s) const {
  const ChartWork& w = work_[c];
  const double L = out_.chart[c].domain->boundary_length();
  const std::size_t nb = w.s.size();
  std::size_t i = static_cast<std::size_t>(std::upper_bound(w.s.begin(), w.s.end(), s) - w.s.begin());
  i = i == 0 ? nb - 1 : i - 1;
  const std::size_t next = (i + 1) % nb;
  const double t = forward(w.s[i], s, L) / forward(w.s[i], w.s[next], L);
  const std::int64_t n = std::llround(t * kDyadic);
  const int a = w.sample[i], b = w.sample[next];
  return a < b ? Address{a, b, n} : Address{b, a, static_cast<std::int64_t>(kDyadic) - n};
}

void AtlasBuilder::refine_uniformly() {
  const auto t = Clock::now();
  const int n = out_.charts.count;
  // The limit is on the whole surface, not on each chart.
  std::size_t base_triangles = 0;
  for (int c = 0; c < n; ++c) base_triangles += out_.chart[c].base.triangles.size();
  check_uniform_size(base_triangles, refine_);
  report(progress_, "refine charts", 0.0);
  for_each_chart(n, options_.threads, [&](int c) {
    RefineOptions ro = refine_;
    ro.progress = {};
    out_.chart[c].remesh = refine_uniform(*out_.chart[c].domain, out_.chart[c].base, ro);
  });
  out_.seconds_refine = seconds_since(t);
}

std::vector<std::vector<char>> AtlasBuilder::seam_vertices() const {
  // An input vertex is on a seam when triangles of two charts have it; on
  // the surface's own boundary, all its triangles are one chart's.
  const std::vector<int>& chart_of = out_.charts.chart_of_face;
  std::vector<int> first_chart(surface_.points.size(), -1);
  std::vector<char> on_seam(surface_.points.size(), 0);
  for (std::size_t t = 0; t < surface_.triangles.size(); ++t)
    for (int v : surface_.triangles[t]) {
      if (first_chart[v] < 0) first_chart[v] = chart_of[t];
      else if (first_chart[v] != chart_of[t]) on_seam[v] = 1;
    }
  std::vector<std::vector<char>> seam(out_.charts.count);
  for (int c = 0; c < out_.charts.count; ++c) {
    const ChartMesh& cm = out_.chart[c].mesh;
    seam[c].assign(cm.mesh.points.size(), 0);
    for (int v : out_.chart[c].domain->boundary_loop()) seam[c][v] = on_seam[cm.input_vertices[v]];
  }
  return seam;
}

// Rounds of adaptive refinement until both charts beside every curve split
// it alike: each round, a chart that lacks a split its neighbour made is
// refined again with that split required. Splits only grow, so this ends.
void AtlasBuilder::refine_adaptively(const RefineOptions& refine) {
  const auto t = Clock::now();
  const int n = out_.charts.count;
  std::set<Address> required;
  std::vector<char> todo(n, 1);
  // The triangle limit is on the whole surface. Each chart refined in a
  // round gets the limit less what the others hold at least (the kept
  // charts' remeshes, the other refined charts' base triangles): a share
  // fixed before the round, so the result does not depend on which thread
  // finishes first. Charts refined at the same time may together go past
  // the limit, which the check after the round refuses. As on a disk, the
  // base mesh itself is always allowed.
  std::size_t bases = 0;
  for (int c = 0; c < n; ++c) bases += out_.chart[c].base.triangles.size();
  const std::size_t limit = std::max(refine.max_triangles, bases);
  auto red_triangles = [](const RefinedRemesh& r) {
    std::size_t red = 0;
    for (const RefineLevelStats& level : r.levels) red += level.n_red;
    return red;
  };
  auto refuse_total = [&](std::size_t total) {
    throw Error(ErrorCode::InvalidArgument, "adaptive refinement needs more than " + std::to_string(limit) +
                                                " triangles over the " + std::to_string(n) + " charts (" +
                                                std::to_string(total) +
                                                " so far): raise the error bound, lower the maximum level, or raise " +
                                                triangle_limit_name(refine));
  };
  const std::vector<std::vector<char>> seams = seam_vertices();
  for (int round = 1;; ++round) {
    out_.consistency_rounds = round;
    report(progress_, "refine charts (round " + std::to_string(round) + ")", 0.0);
    std::size_t held = 0;  // what the charts hold at least during this round
    for (int c = 0; c < n; ++c)
      held += todo[c] ? out_.chart[c].base.triangles.size() : red_triangles(out_.chart[c].remesh);
    if (held > limit) refuse_total(held);
    for_each_chart(n, options_.threads, [&](int c) {
      if (!todo[c]) return;
      AtlasChart& ch = out_.chart[c];
      ChartWork& w = work_[c];
      RefineOptions ro = refine;
      ro.progress = {};
      ro.smoothing.surface_candidate = ro.smoothing.surface_candidate || options_.surface_candidate;
      const std::size_t others = held - ch.base.triangles.size();
      ro.max_triangles = limit - others;
      if (others > 0)
        ro.limit_name = triangle_limit_name(refine) + " (" + std::to_string(limit) +
                        " triangles for all charts, of which the others hold at least " + std::to_string(others) + ")";
      // The error samples are shared among the charts by area.
      ro.error_samples = static_cast<std::size_t>(
          std::ceil(static_cast<double>(refine.error_samples) * out_.charts.charts[c].area / area_));
      const double L = ch.domain->boundary_length();
      const BoundarySplitRule rule = [&, c, L](double from, double to) {
        double mid = from + 0.5 * forward(from, to, L);
        if (mid >= L) mid -= L;
        return required.count(address(c, mid)) > 0;
      };
      ch.remesh = refine_adaptive(*ch.domain, ch.base, ro, rule, seams[c]);
      w.produced.clear();
      for (std::size_t v = ch.base.uv.size(); v < ch.remesh.boundary_s.size(); ++v)
        if (ch.remesh.boundary_s[v] >= 0.0) w.produced.insert(address(c, ch.remesh.boundary_s[v]));
    });
    std::size_t total = 0;
    for (int c = 0; c < n; ++c) total += red_triangles(out_.chart[c].remesh);
    if (total > limit) refuse_total(total);
    for (int c = 0; c < n; ++c) required.insert(work_[c].produced.begin(), work_[c].produced.end());
    bool any = false;
    for (int c = 0; c < n; ++c) {
      todo[c] = 0;
      for (const Address& a : required)
        if (work_[c].edges.count({std::get<0>(a), std::get<1>(a)}) && !work_[c].produced.count(a)) {
          todo[c] = 1;
          any = true;
          break;
        }
    }
    if (!any) break;
    if (round >= options_.max_consistency_rounds)
      throw Error(ErrorCode::NumericalFailure, "adaptive refinement: the charts still split their shared curves "
                                               "differently after " + std::to_string(round) + " rounds");
  }
  out_.seconds_refine = seconds_since(t);
}

// A budget (RefineOptions::target_triangles): the bound searched for all
// charts together, each try a full refine_adaptively; no worst-first top up
// across charts (their shared curves must split alike), so the count lands
// within the tolerance where the bound's steps allow.
void AtlasBuilder::refine_to_budget() {
  RefineOptions ro = budget_run_options(refine_);
  const double target = static_cast<double>(refine_.target_triangles);
  auto triangles = [&] {
    double n = 0.0;
    for (const AtlasChart& ch : out_.chart) n += static_cast<double>(ch.remesh.levels.back().n_triangles);
    return n;
  };
  double last = -1.0;
  const BudgetSearch search =
      search_bound_for_budget(target, refine_.target_tolerance * target, diagonal_, [&](double bound) {
        ro.max_error = last = bound;
        try {
          refine_adaptively(ro);
        } catch (const Error& e) {
          // A bound that needs more than max_triangles (all charts together): over budget.
          if (e.code() != ErrorCode::InvalidArgument) throw;
          last = -1.0;  // the charts' remeshes are not this bound's
          return 4.0 * static_cast<double>(refine_.max_triangles);
        }
        return triangles();
      });
  out_.budget_searches = search.runs;
  if (last != search.bound) {
    ro.max_error = search.bound;
    refine_adaptively(ro);
    ++out_.budget_searches;
  }
  out_.budget_bound = search.bound;
}

void AtlasBuilder::merge() {
  const int n = out_.charts.count;
  // The merged base mesh: the curve samples first (by id), then every
  // chart's inner vertices.
  const int n_samples = static_cast<int>(sample_position_.size());
  std::vector<char> placed(n_samples, 0);
  TriangleMesh base;
  base.points = sample_position_;
  std::vector<std::vector<int>> base_id(n);
  for (int c = 0; c < n; ++c) {
    const AtlasChart& ch = out_.chart[c];
    const ChartWork& w = work_[c];
    const std::size_t nb = w.sample.size();
    for (std::size_t v = 0; v < ch.base.uv.size(); ++v) {
      if (v < nb) {
        base_id[c].push_back(w.sample[v]);
        if (!placed[w.sample[v]]) base.points[w.sample[v]] = ch.remesh.hierarchy.positions[v];
        placed[w.sample[v]] = 1;
      } else {
        base_id[c].push_back(static_cast<int>(base.points.size()));
        base.points.push_back(ch.remesh.hierarchy.positions[v]);
      }
    }
    for (const Triangle& t : ch.base.triangles) {
      base.triangles.push_back({base_id[c][t[0]], base_id[c][t[1]], base_id[c][t[2]]});
      out_.base_chart.push_back(c);
    }
  }
  for (int id = 0; id < n_samples; ++id)
    if (!placed[id]) throw Error(ErrorCode::NumericalFailure, "a curve sample is in no chart's base mesh (internal error)");
  out_.curve_samples = static_cast<std::size_t>(n_samples);

  int finest = 0;
  for (const AtlasChart& ch : out_.chart) finest = std::max(finest, ch.remesh.hierarchy.finest_level());
  std::vector<std::vector<unsigned char>> masks(finest);
  for (int l = 0; l < finest; ++l)
    for (const AtlasChart& ch : out_.chart)
      if (l <= ch.remesh.hierarchy.finest_level())
        masks[l].insert(masks[l].end(), ch.remesh.hierarchy.levels[l].refined.begin(),
                        ch.remesh.hierarchy.levels[l].refined.end());
  RefinedRemesh& r = out_.remesh;
  r.hierarchy = hierarchy_from_masks(base, masks);
  ScmHierarchy& h = r.hierarchy;

  // Merged vertex <-> chart vertex, through the triangles: triangle j of
  // chart c on level l is triangle offset + j of the merged level.
  const std::size_t nv = h.positions.size();
  std::vector<std::pair<int, int>> source(nv, {-1, -1});
  for (int c = 0; c < n; ++c) out_.chart[c].atlas_vertex.assign(out_.chart[c].remesh.hierarchy.positions.size(), -1);
  for (int l = 0; l <= finest; ++l) {
    std::size_t offset = 0;
    for (int c = 0; c < n; ++c) {
      AtlasChart& ch = out_.chart[c];
      if (l > ch.remesh.hierarchy.finest_level()) continue;
      const std::vector<Triangle>& tris = ch.remesh.hierarchy.levels[l].triangles;
      for (std::size_t j = 0; j < tris.size(); ++j)
        for (int k = 0; k < 3; ++k) {
          const int mv = h.levels[l].triangles[offset + j][k], cv = tris[j][k];
          if (ch.atlas_vertex[cv] >= 0 && ch.atlas_vertex[cv] != mv)
            throw Error(ErrorCode::NumericalFailure, "merging the charts: a vertex maps twice (internal error)");
          ch.atlas_vertex[cv] = mv;
          if (source[mv].first < 0) source[mv] = {c, cv};
        }
      offset += tris.size();
    }
    if (offset != h.levels[l].triangles.size())
      throw Error(ErrorCode::NumericalFailure, "merging the charts: level triangle counts differ (internal error)");
  }
  r.locations.resize(nv);
  r.boundary_s.assign(nv, -1.0);
  for (std::size_t v = 0; v < nv; ++v) {
    const auto [c, cv] = source[v];
    if (c < 0) throw Error(ErrorCode::NumericalFailure, "merging the charts: a vertex of no chart (internal error)");
    const AtlasChart& ch = out_.chart[c];
    h.positions[v] = ch.remesh.hierarchy.positions[cv];
    const Location& l = ch.remesh.locations[cv];
    r.locations[v] = {ch.mesh.input_faces[l.triangle], l.bary};
  }
  // Both sides of a curve placed its vertices by the same rule; a gap here
  // would be a bug, not round-off.
  const double tolerance = 1e-9 * std::max(diagonal_, 1e-300);
  for (const AtlasChart& ch : out_.chart)
    for (std::size_t cv = 0; cv < ch.atlas_vertex.size(); ++cv) {
      const int mv = ch.atlas_vertex[cv];
      if (mv >= 0 && (ch.remesh.hierarchy.positions[cv] - h.positions[mv]).norm() > tolerance)
        throw Error(ErrorCode::NumericalFailure, "merging the charts: the two sides of a curve disagree on a vertex "
                                                 "(internal error)");
    }

  for (int l = 0; l <= finest; ++l) {
    RefineLevelStats s = level_counts(h, l);
    for (const AtlasChart& ch : out_.chart) {
      if (l >= static_cast<int>(ch.remesh.levels.size())) continue;
      const RefineLevelStats& cl = ch.remesh.levels[l];
      s.smoothing.iterations = std::max(s.smoothing.iterations, cl.smoothing.iterations);
      s.smoothing.last_max_move = std::max(s.smoothing.last_max_move, cl.smoothing.last_max_move);
      s.smoothing.rejected_moves += cl.smoothing.rejected_moves;
      s.smoothing.clamped_moves += cl.smoothing.clamped_moves;
      s.smoothing.untangled_moves += cl.smoothing.untangled_moves;
      s.seconds += cl.seconds;
    }
    r.levels.push_back(s);
  }
  for (const AtlasChart& ch : out_.chart) {
    r.error_bound = std::max(r.error_bound, ch.remesh.error_bound);
    r.error_samples += ch.remesh.error_samples;
    r.error_crossings += ch.remesh.error_crossings;
    r.over_bound_at_max_level += ch.remesh.over_bound_at_max_level;
    r.certify_rounds = std::max(r.certify_rounds, ch.remesh.certify_rounds);
    r.uncertified_parts += ch.remesh.uncertified_parts;
  }
  r.budget_bound = out_.budget_bound;
  r.budget_searches = out_.budget_searches;
}

AtlasRemesh AtlasBuilder::run() {
  if (!(options_.base_triangles_per_chart >= 1.0 && options_.base_triangles_per_chart <= 1000.0))
    throw Error(ErrorCode::InvalidArgument, "base triangles per chart must be in [1, 1000]");
  if (options_.threads < 1 || options_.threads > 64)
    throw Error(ErrorCode::InvalidArgument, "atlas threads must be in [1, 64]");
  if (!(options_.min_chart_fill >= 0.0 && options_.min_chart_fill <= 100.0))
    throw Error(ErrorCode::InvalidArgument, "the minimum chart fill must be in [0, 100]");
  if (options_.min_curve_segments < 1 || options_.min_curve_segments > 64)
    throw Error(ErrorCode::InvalidArgument, "the minimum of base edges per curve must be in [1, 64]");
  check_base_mesh_options(base_);
  check_refine_options(refine_);
  segment();
  parametrize_charts();
  split_curves_at_sharp_turns();
  sample_curves();
  place_chart_boundaries();
  build_base_meshes();
  if (refine_.target_triangles > 0) refine_to_budget();
  else if (refine_.adaptive) refine_adaptively(refine_);
  else refine_uniformly();
  merge();
  return std::move(out_);
}

}  // namespace

AtlasRemesh remesh_atlas(const TriangleMesh& surface, const ParametrizeOptions& param, const BaseMeshOptions& base,
                         const RefineOptions& refine, const AtlasOptions& options, const ProgressCallback& progress) {
  return AtlasBuilder(surface, param, base, refine, options, progress).run();
}

}  // namespace scm
