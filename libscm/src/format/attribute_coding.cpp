// Texture coordinates, normals and colours in .scm chunks.
#include "format/attribute_coding.h"

#include "scm/core/error.h"

#include <cmath>
#include <string>

namespace scm {

std::size_t attribute_section_bytes(const ScmHeader& h, std::size_t n) {
  const bool quantized = h.position_coding != kPositionsLosslessXor;
  auto one = [&](bool present, std::size_t d) -> std::size_t {
    return !present ? 0 : quantized ? 8 + 4 * d * n : 8 * d * n;
  };
  return one(h.has_texcoords(), 2) + one(h.has_normals(), 3) + one(h.has_colors(), 4);
}

template <class V>
void write_attribute_base(Writer& w, const std::vector<V>& values, std::vector<V>& decoded, std::size_t n,
                          double step) {
  constexpr int dim = V::size_;
  if (step > 0.0) w.f64(step);
  for (std::size_t v = 0; v < n; ++v)
    for (int c = 0; c < dim; ++c) {
      if (!(step > 0.0)) {
        w.f64(values[v][c]);
        continue;
      }
      const double q = std::nearbyint(values[v][c] / step);
      if (!(std::abs(q) < 2147483647.0)) throw Error(ErrorCode::InvalidArgument, "an attribute overflows its grid");
      w.u32(static_cast<std::uint32_t>(static_cast<std::int32_t>(q)));
      decoded[v][c] = q * step;
    }
}

// Writes one attribute of the new vertices of `L`: residuals against the
// midpoint of the parent edge's decoded values, in byte planes as the
// positions; `block_starts` gets where its planes begin.
template <class V>
void write_attribute_level(Writer& w, const std::vector<V>& values, std::vector<V>& decoded, const ScmLevel& L,
                           double step, std::vector<std::size_t>& block_starts) {
  constexpr int dim = V::size_;
  const bool quantized = step > 0.0;
  const std::size_t n_new = L.n_vertices - L.first_new_vertex;
  std::vector<std::uint64_t> x(dim * n_new);
  if (quantized) w.f64(step);
  for (std::size_t i = 0; i < n_new; ++i) {
    const std::size_t v = L.first_new_vertex + i;
    const auto [a, b] = L.parent_edge[i];
    for (int c = 0; c < dim; ++c) {
      const double pred = 0.5 * (decoded[a][c] + decoded[b][c]);
      if (!quantized) {
        x[dim * i + c] = bits_of(values[v][c]) ^ bits_of(pred);
        continue;
      }
      const double q = std::nearbyint((values[v][c] - pred) / step);
      if (!(std::abs(q) < 2147483647.0)) throw Error(ErrorCode::InvalidArgument, "an attribute overflows its grid");
      x[dim * i + c] = zigzag(static_cast<std::int32_t>(q));
      decoded[v][c] = pred + q * step;
    }
  }
  append_planes(w, x, dim, n_new, quantized ? 4 : 8, block_starts);
}

namespace {

double checked_step(Reader& r, bool quantized, const char* what) {
  const double step = quantized ? r.f64() : 0.0;
  if (quantized && !(step > 0.0 && std::isfinite(step)))
    decode_failure(ScmDecodeError::InvalidValue, r.what() + ": the " + what + " step is not a positive number");
  return step;
}

[[noreturn]] void not_finite(const Reader& r, const char* what) {
  decode_failure(ScmDecodeError::InvalidValue, r.what() + ": a vertex's " + what + " is not finite");
}

}  // namespace

template <class V>
void read_attribute_base(Reader& r, std::vector<V>& out, std::size_t n, bool quantized, const char* what) {
  constexpr int dim = V::size_;
  const double step = checked_step(r, quantized, what);
  out.resize(n);
  for (V& value : out)
    for (int c = 0; c < dim; ++c) {
      value[c] = quantized ? static_cast<double>(static_cast<std::int32_t>(r.u32())) * step : r.f64();
      if (!std::isfinite(value[c])) not_finite(r, what);
    }
}

template <class V>
void read_attribute_level(Reader& r, std::vector<V>& out, const ScmLevel& L, bool quantized, const char* what) {
  constexpr int dim = V::size_;
  const std::size_t n_new = L.n_vertices - L.first_new_vertex;
  const double step = checked_step(r, quantized, what);
  const int bytes_per = quantized ? 4 : 8;
  const std::uint8_t* planes = r.take(static_cast<std::size_t>(dim * bytes_per) * n_new);
  out.resize(L.n_vertices);
  std::vector<std::uint64_t> x(dim * n_new);
  gather_planes(planes, dim, n_new, bytes_per, 0, n_new, x.data());
  for (std::size_t i = 0; i < n_new; ++i) {
    const auto [a, b] = L.parent_edge[i];
    V& value = out[L.first_new_vertex + i];
    for (int c = 0; c < dim; ++c) {
      const std::uint64_t coefficient = x[dim * i + c];
      const double pred = 0.5 * (out[a][c] + out[b][c]);
      value[c] = quantized ? pred + static_cast<double>(unzigzag(static_cast<std::uint32_t>(coefficient))) * step
                           : double_of(bits_of(pred) ^ coefficient);
      if (!std::isfinite(value[c])) not_finite(r, what);
    }
  }
}

#define SCM_ATTRIBUTE_CODING(V)                                                                                    \
  template void write_attribute_base<V>(Writer&, const std::vector<V>&, std::vector<V>&, std::size_t, double);     \
  template void write_attribute_level<V>(Writer&, const std::vector<V>&, std::vector<V>&, const ScmLevel&, double, \
                                         std::vector<std::size_t>&);                                               \
  template void read_attribute_base<V>(Reader&, std::vector<V>&, std::size_t, bool, const char*);                  \
  template void read_attribute_level<V>(Reader&, std::vector<V>&, const ScmLevel&, bool, const char*);
SCM_ATTRIBUTE_CODING(Vec2)
SCM_ATTRIBUTE_CODING(Vec3)
SCM_ATTRIBUTE_CODING(Vec4)
#undef SCM_ATTRIBUTE_CODING

}  // namespace scm
