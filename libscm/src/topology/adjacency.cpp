#include "topology/adjacency.h"

#include "scm/core/error.h"

#include <algorithm>
#include <string>

namespace scm {

namespace {

[[noreturn]] void bad_index(std::size_t t, int v, std::size_t n_vertices) {
  throw Error(ErrorCode::InvalidTopology, "adjacency: triangle " + std::to_string(t) + " names vertex " +
                                              std::to_string(v) + ", but there are " + std::to_string(n_vertices) +
                                              " vertices");
}

/// Row sizes counted into offset[v + 1], then turned into offsets.
void check_and_count(std::size_t n_vertices, const std::vector<Triangle>& triangles, std::vector<int>& offset) {
  offset.assign(n_vertices + 1, 0);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int v : triangles[t]) {
      if (v < 0 || static_cast<std::size_t>(v) >= n_vertices) bad_index(t, v, n_vertices);
      ++offset[v + 1];
    }
  for (std::size_t v = 0; v < n_vertices; ++v) offset[v + 1] += offset[v];
}

}  // namespace

std::size_t vertex_count(const std::vector<Triangle>& triangles) {
  int top = -1;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int v : triangles[t]) {
      if (v < 0) bad_index(t, v, 0);
      top = std::max(top, v);
    }
  return static_cast<std::size_t>(top + 1);
}

Csr vertex_neighbors(const std::vector<Triangle>& triangles, const Csr& vertex_tris) {
  const std::size_t nv = vertex_tris.rows();
  Csr c;
  c.offset.assign(nv + 1, 0);
  // At most two neighbours per incident triangle.
  c.items.reserve(2 * vertex_tris.items.size());
  std::vector<int> ring;
  for (std::size_t v = 0; v < nv; ++v) {
    ring.clear();
    for (const int* t = vertex_tris.row_begin(v); t != vertex_tris.row_end(v); ++t)
      for (int w : triangles[*t])
        if (w != static_cast<int>(v)) ring.push_back(w);
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    c.items.insert(c.items.end(), ring.begin(), ring.end());
    c.offset[v + 1] = static_cast<int>(c.items.size());
  }
  return c;
}

Csr outgoing_halfedges(std::size_t n_vertices, const std::vector<Triangle>& triangles) {
  Csr c;
  check_and_count(n_vertices, triangles, c.offset);
  c.items.resize(c.offset.back());
  std::vector<int> fill(c.offset.begin(), c.offset.end() - 1);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) c.items[fill[triangles[t][k]]++] = static_cast<int>(3 * t + k);
  return c;
}

// A vertex's outgoing halfedges are its corners: halfedge 3t + k starts at
// triangles[t][k], so the same rows with each item's triangle.
Csr vertex_triangles(std::size_t n_vertices, const std::vector<Triangle>& triangles) {
  Csr c = outgoing_halfedges(n_vertices, triangles);
  for (int& h : c.items) h = halfedge_triangle(h);
  return c;
}

int find_halfedge(const std::vector<Triangle>& triangles, const Csr& outgoing, int a, int b) {
  if (a < 0 || static_cast<std::size_t>(a) >= outgoing.rows()) return -1;
  for (const int* h = outgoing.row_begin(a); h != outgoing.row_end(a); ++h)
    if (triangles[*h / 3][(*h % 3 + 1) % 3] == b) return *h;
  return -1;
}

std::vector<int> halfedge_twins(const std::vector<Triangle>& triangles, const Csr& outgoing) {
  std::vector<int> twin(3 * triangles.size(), -1);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      twin[3 * t + k] = find_halfedge(triangles, outgoing, triangles[t][(k + 1) % 3], triangles[t][k]);
  return twin;
}

std::vector<std::array<int, 3>> triangle_neighbors(const std::vector<int>& twins) {
  std::vector<std::array<int, 3>> n(twins.size() / 3);
  for (std::size_t h = 0; h < twins.size(); ++h) n[h / 3][h % 3] = twins[h] < 0 ? -1 : twins[h] / 3;
  return n;
}

std::vector<int> boundary_halfedges(const std::vector<int>& twins) {
  std::vector<int> out;
  for (std::size_t h = 0; h < twins.size(); ++h)
    if (twins[h] < 0) out.push_back(static_cast<int>(h));
  return out;
}

}  // namespace scm
