#include "support/test_meshes.h"

#include "scm/io/mesh_io.h"
#include "scm/topology/validate.h"
#include "support/corpus_registry.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace scm::test {

std::optional<std::string> shared_corpus_file(const std::string& relative) {
  if (!corpus::find(relative) || relative != corpus::find(relative)->file)
    throw std::logic_error("'" + relative + "' is not a file of the corpus registry (support/corpus_registry.cpp)");
  const std::string p = corpus::path(relative);
  if (!std::filesystem::exists(p)) return std::nullopt;
  return p;
}

std::string shared_corpus_missing(const std::string& relative) {
  if (!corpus::present()) return "the shared corpus is absent (" + corpus::root() + "): " + relative + " not checked";
  return "shared corpus file " + relative + " not found under " + corpus::root();
}

std::string project_corpus_file(const std::string& relative) {
  return (std::filesystem::path(SCM_PROJECT_CORPUS) / relative).string();
}

const std::vector<std::string>& shared_disk_meshes() {
  static const std::vector<std::string> meshes = [] {
    std::vector<std::string> files;
    for (const corpus::Entry& e : corpus::with_tags(corpus::kDisk)) files.push_back(e.file);
    return files;
  }();
  return meshes;
}

void for_each_shared_disk(const std::function<void(const std::string& name, const TriangleMesh& disk)>& check) {
  for (const std::string& name : shared_disk_meshes()) {
    const std::optional<std::string> path = shared_corpus_file(name);
    SKIP_WITHOUT_SHARED_CORPUS(path, name);
    check(name, require_disk(read_raw_mesh(*path)));
  }
}

TriangleMesh grid_mesh(int nx, int ny, double w, double h) {
  TriangleMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.points.push_back(Vec3(w * i / nx, h * j / ny, 0.0));
  auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

TriangleMesh torus_mesh(int nu, int nv, const Vec3& offset) {
  TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = 2 * M_PI * i / nu, b = 2 * M_PI * j / nv;
      m.points.push_back(offset + Vec3((1 + 0.4 * std::cos(b)) * std::cos(a),
                                       (1 + 0.4 * std::cos(b)) * std::sin(a), 0.4 * std::sin(b)));
    }
  auto at = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

void write_bumpy_grid_with_uv(const std::string& path) {
  TriangleMesh grid = grid_mesh(12, 9, 2.0, 1.5);
  VertexAttributes uv;
  for (Vec3& p : grid.points) {
    p[2] = 0.1 * std::sin(3.0 * p[0]) * std::cos(2.0 * p[1]);
    uv.texcoords.push_back(Vec2(p[0], p[1]));
  }
  write_mesh(path, grid, uv);
}

RawMesh raw_of(const TriangleMesh& m) {
  RawMesh raw;
  raw.points = m.points;
  for (const Triangle& t : m.triangles) raw.faces.push_back({t[0], t[1], t[2]});
  return raw;
}

}  // namespace scm::test
