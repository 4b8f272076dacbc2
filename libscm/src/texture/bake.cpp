// bake_textures: lay the charts out, find per texel the remesh triangle it
// lies under, walk the parameter domain to the input point there and read
// the input's textures; then the gutter. See docs/design/texture_baking.md.
#include "scm/texture/bake.h"

#include "scm/core/error.h"
#include "texture/atlas_layout.h"
#include "texture/color.h"
#include "texture/gutter.h"
#include "texture/input_surface.h"
#include "texture/material_slots.h"
#include "texture/tangent_frame.h"
#include "texture/texel_raster.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <set>
#include <string>
#include <thread>

namespace scm {

using namespace texture;

namespace {

[[noreturn]] void invalid(const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, "bake_textures: " + what);
}

/// What the bake does with one slot.
struct SlotPlan {
  Slot slot = Slot::BaseColor;
  bool present = false;       // some material of the faces has a texture there
  bool carry_factors = true;  // every material of the faces has the same factors there
  int image = -1;             // index of its baked image
};

/// A remesh triangle under a texel: chart and triangle index.
struct Owner {
  int chart = -1;
  int triangle = -1;
  bool operator==(const Owner& o) const { return chart == o.chart && triangle == o.triangle; }
};

/// The neutral colour of each slot outside the charts: mid grey; occlusion
/// 1, roughness 1, metallic 0 (the same bytes for both, so a packed
/// occlusion-roughness-metallic image still bakes to one); no emission; the
/// flat normal.
std::array<std::uint8_t, 4> neutral_colour(Slot s) {
  switch (s) {
    case Slot::BaseColor: return {128, 128, 128, 255};
    case Slot::MetallicRoughness:
    case Slot::Occlusion: return {255, 255, 0, 255};
    case Slot::Emissive: return {0, 0, 0, 255};
    case Slot::Normal: return {128, 128, 255, 255};
  }
  return {0, 0, 0, 255};
}

int input_face(const BakeChart& chart, int triangle) {
  return chart.input_faces.empty() ? triangle : chart.input_faces[triangle];
}

void check_charts(const RawMesh& input, const std::vector<BakeChart>& charts) {
  if (charts.empty()) invalid("no chart to bake");
  for (std::size_t c = 0; c < charts.size(); ++c) {
    const BakeChart& chart = charts[c];
    const std::string name = "chart " + std::to_string(c);
    if (!chart.domain || !chart.locations) invalid(name + " has no domain or no vertex locations");
    if (!input.face_materials.empty() && input.face_materials.size() != input.faces.size())
      invalid("the input has " + std::to_string(input.face_materials.size()) + " face materials for " +
              std::to_string(input.faces.size()) + " faces (give one per face, or none)");
    const std::size_t n_triangles = chart.domain->surface().triangles.size();
    if (!chart.input_faces.empty() && chart.input_faces.size() != n_triangles)
      invalid(name + ": input_faces has " + std::to_string(chart.input_faces.size()) + " entries for " +
              std::to_string(n_triangles) + " domain triangles (give one per triangle, or none)");
    for (std::size_t t = 0; t < n_triangles; ++t) {
      const int f = input_face(chart, static_cast<int>(t));
      if (f < 0 || static_cast<std::size_t>(f) >= input.faces.size() || input.faces[f].size() != 3)
        invalid(name + ": domain triangle " + std::to_string(t) + " has no triangle face " + std::to_string(f) +
                " in the input (is this the mesh that was remeshed?)");
    }
    const std::size_t n_vertices = chart.locations->size();
    for (const Location& l : *chart.locations)
      if (l.triangle < 0 || static_cast<std::size_t>(l.triangle) >= n_triangles)
        invalid(name + ": a remesh vertex lies in no triangle of the domain");
    for (const Triangle& t : chart.triangles)
      for (int v : t)
        if (v < 0 || static_cast<std::size_t>(v) >= n_vertices)
          invalid(name + ": a triangle names vertex " + std::to_string(v) + " of " + std::to_string(n_vertices));
  }
}

/// The materials the charts' faces use, and what to do with every slot.
std::vector<SlotPlan> plan_slots(const InputSurface& surface, const std::vector<BakeChart>& charts,
                                 std::vector<int>* used_materials) {
  const RawMesh& raw = surface.raw();
  std::set<int> used;
  for (const BakeChart& chart : charts)
    for (std::size_t t = 0; t < chart.domain->surface().triangles.size(); ++t) {
      const int m = surface.material_index(input_face(chart, static_cast<int>(t)));
      if (raw.materials.empty()) invalid("the input has no material (nothing to bake)");
      if (m < 0 || static_cast<std::size_t>(m) >= raw.materials.size())
        invalid("face " + std::to_string(input_face(chart, static_cast<int>(t))) + " uses material " +
                std::to_string(m) + " of " + std::to_string(raw.materials.size()) + " (give every face one)");
      used.insert(m);
    }
  used_materials->assign(used.begin(), used.end());
  std::vector<SlotPlan> plans;
  for (Slot s : kSlots) {
    SlotPlan p;
    p.slot = s;
    for (int m : used) {
      const Material& material = raw.materials[m];
      p.carry_factors = p.carry_factors && same_factors(s, material, raw.materials[used_materials->front()]);
      const TextureRef& ref = slot_ref(material, s);
      if (!ref.present()) continue;
      p.present = true;
      const std::string where =
          std::string(slot_name(s)) + " texture of material " + std::to_string(m) + " '" + material.name + "'";
      if (static_cast<std::size_t>(ref.image) >= raw.images.size() || raw.images[ref.image].empty())
        invalid("the " + where + " refers to image " + std::to_string(ref.image) + ", which the input does not have " +
                "(or it is empty)");
      if (!surface.has_texcoords(ref.texcoord))
        invalid("the " + where + " reads TEXCOORD_" + std::to_string(ref.texcoord) +
                ", which the input does not have at every corner");
    }
    plans.push_back(p);
  }
  if (std::none_of(plans.begin(), plans.end(), [](const SlotPlan& p) { return p.present; }))
    invalid("no material of the input has a texture (nothing to bake; keep its factors instead)");
  return plans;
}

ChartBox chart_box(const ParamDomain& domain, bool alone) {
  std::vector<Vec2> outline;
  for (int v : domain.boundary_loop()) outline.push_back(domain.uv()[v]);
  ChartBox b = best_turned_box(domain.uv(), outline, alone);
  b.surface_area = domain.surface_area();
  b.param_area = std::abs(domain.param_area());
  return b;
}

/// Everything the per-texel work reads.
struct BakeJob {
  const InputSurface* surface = nullptr;
  const std::vector<BakeChart>* charts = nullptr;
  std::vector<ChartPlacement> placements;
  std::vector<std::vector<Vec2>> texels;  // per chart, per remesh vertex: its texel position
  std::vector<SlotPlan> plans;
  // Per texel, the remesh triangle it bakes for: an index into all charts'
  // triangles in turn (first_triangle[c] is chart c's first), -1 for none.
  // Four bytes a texel: 256 MB at 8192 x 8192.
  std::vector<std::int32_t> owner;
  std::vector<std::int64_t> first_triangle;
  int size = 0;

  Owner owner_of(std::size_t texel) const {
    const std::int32_t id = owner[texel];
    if (id < 0) return {};
    const int c =
        static_cast<int>(std::upper_bound(first_triangle.begin(), first_triangle.end(), id) - first_triangle.begin()) -
        1;
    return {c, static_cast<int>(id - first_triangle[c])};
  }
};

/// The normal map's value at an input point, re-expressed from the input's
/// tangent frame to the one the atlas coordinates give the same triangle.
Vec4 bake_normal(const BakeJob& job, const SlotPlan& plan, int chart, const Location& loc, int face,
                 const Material& m) {
  if (!m.normal.present()) return Vec4(0.5, 0.5, 1.0, 1.0);
  const InputSurface& surface = *job.surface;
  const Vec4 texel = sample_slot(surface, m, Slot::Normal, face, loc.bary);
  Vec3 v(2 * texel[0] - 1, 2 * texel[1] - 1, 2 * texel[2] - 1);
  if (!plan.carry_factors) {  // the scale goes into the texels (glTF: it scales X and Y)
    v[0] *= m.normal.scale;
    v[1] *= m.normal.scale;
  }
  const double len = v.norm();
  v = len > 1e-9 ? v / len : Vec3(0, 0, 1);
  const Vec3 n = surface.normal(face, loc.bary);
  const std::array<Vec3, 3> p = surface.corner_points(face);
  const TangentFrame from = tangent_frame(p, surface.corner_texcoords(face, m.normal.texcoord), n);
  const BakeChart& c = (*job.charts)[chart];
  const Triangle& tri = c.domain->surface().triangles[loc.triangle];
  std::array<Vec2, 3> atlas;
  for (int k = 0; k < 3; ++k) atlas[k] = to_texels(job.placements[chart], c.domain->uv()[tri[k]]) / job.size;
  const Vec3 out = reexpress(v, from, tangent_frame(p, atlas, n));
  return Vec4(0.5 * (out[0] + 1), 0.5 * (out[1] + 1), 0.5 * (out[2] + 1), 1.0);
}

/// Bakes the texels of rows [y_begin, y_end).
void bake_rows(const BakeJob& job, int y_begin, int y_end, std::vector<Image>& images,
               std::vector<TexelState>& coverage) {
  const RawMesh& raw = job.surface->raw();
  for (int y = y_begin; y < y_end; ++y) {
    Owner previous;
    Location last;
    for (int x = 0; x < job.size; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * job.size + x;
      const Owner o = job.owner_of(i);
      if (o.chart < 0) {
        previous = o;
        continue;
      }
      const BakeChart& chart = (*job.charts)[o.chart];
      const Vec2 centre(x + 0.5, y + 0.5);
      // Walk from the texel before in the row when it is under the same
      // triangle, else from the triangle's nearest corner: a short walk that
      // stays on the triangle's sheet where the domain overlaps itself.
      Location start = last;
      if (!(o == previous)) {
        const Triangle& t = chart.triangles[o.triangle];
        int best = t[0];
        for (int v : t)
          if ((job.texels[o.chart][v] - centre).sqrnorm() < (job.texels[o.chart][best] - centre).sqrnorm()) best = v;
        start = (*chart.locations)[best];
      }
      const Location loc = chart.domain->walk(from_texels(job.placements[o.chart], centre), start);
      const int face = input_face(chart, loc.triangle);
      const Material& m = raw.materials[job.surface->material_index(face)];
      for (const SlotPlan& plan : job.plans) {
        if (!plan.present) continue;
        Vec4 value;
        if (plan.slot == Slot::Normal) {
          value = bake_normal(job, plan, o.chart, loc, face, m);
        } else {
          value = sample_slot(*job.surface, m, plan.slot, face, loc.bary);
          if (!plan.carry_factors) value = apply_factors(plan.slot, m, value);
        }
        std::uint8_t* out = &images[plan.image].rgba[4 * i];
        for (int c = 0; c < 4; ++c) out[c] = to_byte(value[c]);
      }
      coverage[i] = TexelState::Baked;
      previous = o;
      last = loc;
    }
  }
}

}  // namespace

void check_bake_options(const BakeOptions& options) {
  if (options.size < 16 || options.size > 8192)
    throw Error(ErrorCode::InvalidArgument,
                "texture size " + std::to_string(options.size) + " is outside 16 .. 8192 texels");
  if (options.gutter < 0 || options.gutter > 64)
    throw Error(ErrorCode::InvalidArgument,
                "texture gutter " + std::to_string(options.gutter) + " is outside 0 .. 64 texels");
  if (4 * (options.gutter + 2) >= options.size)
    throw Error(ErrorCode::InvalidArgument, "texture gutter " + std::to_string(options.gutter) +
                                                " leaves no room in a " + std::to_string(options.size) +
                                                " texture (keep it below size / 4 - 2)");
  if (options.threads < 1 || options.threads > 64)
    throw Error(ErrorCode::InvalidArgument, "bake threads " + std::to_string(options.threads) + " is outside 1 .. 64");
}

BakeChart bake_chart(const ParamDomain& domain, const RefinedRemesh& remesh) {
  BakeChart chart;
  chart.domain = &domain;
  chart.locations = &remesh.locations;
  // Coarser leaves repeat on every finer level: keep each triangle once.
  // Finest first, so that a texel's owner (the first triangle that covers
  // it) is the smallest there: its walk from a corner is short.
  std::set<Triangle> seen;
  for (int l = remesh.hierarchy.finest_level(); l >= 0; --l)
    for (const Triangle& t : remesh.hierarchy.level_mesh(l).triangles) {
      Triangle key = t;
      std::sort(key.begin(), key.end());
      if (seen.insert(key).second) chart.triangles.push_back(t);
    }
  return chart;
}

BakedTextures bake_textures(const RawMesh& input, const std::vector<BakeChart>& charts, const BakeOptions& options) {
  check_bake_options(options);
  check_charts(input, charts);
  const InputSurface surface(input);
  std::vector<int> used_materials;
  BakeJob job;
  job.surface = &surface;
  job.charts = &charts;
  job.size = options.size;
  job.plans = plan_slots(surface, charts, &used_materials);

  // The layout keeps gutter + 2 texels free around each chart's box: the
  // conservative coverage reaches up to 1.5 texels past a triangle, the
  // gutter lies beyond it, and two charts never share a texel.
  std::vector<ChartBox> boxes;
  for (const BakeChart& c : charts) boxes.push_back(chart_box(*c.domain, charts.size() == 1));
  job.placements = layout_charts(boxes, options.size, options.gutter + 2.0);

  BakedTextures out;
  for (std::size_t c = 0; c < charts.size(); ++c) {
    std::vector<Vec2>& texels = job.texels.emplace_back();
    std::vector<Vec2>& uv = out.texcoords.emplace_back();
    for (const Location& l : *charts[c].locations) {
      texels.push_back(to_texels(job.placements[c], charts[c].domain->uv(l)));
      uv.push_back(texels.back() / options.size);
    }
  }

  // Which triangle each texel bakes for: the first that covers it.
  const std::size_t n_texels = static_cast<std::size_t>(options.size) * options.size;
  std::int64_t n_triangles = 0;
  for (const BakeChart& c : charts) {
    job.first_triangle.push_back(n_triangles);
    n_triangles += static_cast<std::int64_t>(c.triangles.size());
  }
  if (n_triangles > std::numeric_limits<std::int32_t>::max())
    invalid("more than 2^31 triangles to bake (bake fewer levels or charts at a time)");
  job.owner.assign(n_texels, -1);
  for (std::size_t c = 0; c < charts.size(); ++c)
    for (std::size_t t = 0; t < charts[c].triangles.size(); ++t) {
      const Triangle& tri = charts[c].triangles[t];
      const std::vector<Vec2>& q = job.texels[c];
      rasterize_conservative(q[tri[0]], q[tri[1]], q[tri[2]], 1.0, options.size, [&](int x, int y) {
        std::int32_t& o = job.owner[static_cast<std::size_t>(y) * options.size + x];
        if (o < 0) o = static_cast<std::int32_t>(job.first_triangle[c] + static_cast<std::int64_t>(t));
      });
    }

  std::vector<Image> images;
  for (SlotPlan& p : job.plans) {
    if (!p.present) continue;
    p.image = static_cast<int>(images.size());
    Image& image = images.emplace_back();
    image.width = image.height = options.size;
    image.rgba.assign(4 * n_texels, 0);
    image.name = std::string("baked_") + slot_name(p.slot);
  }
  out.coverage.assign(n_texels, TexelState::Empty);

  // Rows in blocks, taken in turn by the threads; each texel depends only on
  // its own owner, so the result does not depend on the thread count.
  constexpr int kBlock = 16;
  std::atomic<int> next_block{0}, rows_done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&](bool reports) {
    try {
      for (int b = next_block++; b * kBlock < options.size; b = next_block++) {
        const int y0 = b * kBlock, y1 = std::min(options.size, y0 + kBlock);
        bake_rows(job, y0, y1, images, out.coverage);
        rows_done += y1 - y0;
        if (reports) report(options.progress, "bake textures", static_cast<double>(rows_done) / options.size);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next_block = options.size;  // the others stop at their next block
    }
  };
  std::vector<std::thread> threads;
  for (int k = 1; k < options.threads; ++k) threads.emplace_back(worker, false);
  worker(true);
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);

  std::vector<bool> unit_vectors;
  for (const SlotPlan& p : job.plans)
    if (p.present) unit_vectors.push_back(p.slot == Slot::Normal);
  fill_gutter(images, unit_vectors, out.coverage, options.gutter);
  for (const SlotPlan& p : job.plans)
    if (p.present) fill_empty(images[p.image], out.coverage, neutral_colour(p.slot));

  // The material: the first face's, each baked slot on its image (an image
  // identical to an earlier one is shared), its factors carried or neutral.
  out.material = input.materials[surface.material_index(input_face(charts[0], 0))];
  std::vector<int> image_of_slot(images.size());
  for (std::size_t k = 0; k < images.size(); ++k) {
    image_of_slot[k] = static_cast<int>(out.images.size());
    for (std::size_t j = 0; j < out.images.size(); ++j)
      if (out.images[j].rgba == images[k].rgba) image_of_slot[k] = static_cast<int>(j);
    if (image_of_slot[k] == static_cast<int>(out.images.size())) out.images.push_back(std::move(images[k]));
  }
  for (const SlotPlan& p : job.plans) {
    TextureRef& ref = slot_ref(out.material, p.slot);
    if (!p.present) {
      ref = TextureRef{};
      continue;
    }
    const double scale = ref.scale;
    ref = TextureRef{};
    ref.image = image_of_slot[p.image];
    ref.texcoord = 0;
    ref.wrap_s = ref.wrap_t = TextureWrap::ClampToEdge;
    ref.scale = p.carry_factors ? scale : 1.0;
    if (p.carry_factors) continue;
    switch (p.slot) {
      case Slot::BaseColor: out.material.base_color_factor = {1.0, 1.0, 1.0, 1.0}; break;
      case Slot::MetallicRoughness: out.material.metallic_factor = out.material.roughness_factor = 1.0; break;
      case Slot::Emissive: out.material.emissive_factor = {1.0, 1.0, 1.0}; break;
      case Slot::Normal:
      case Slot::Occlusion: break;
    }
  }
  report(options.progress, "bake textures", 1.0);
  return out;
}

}  // namespace scm
