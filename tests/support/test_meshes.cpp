#include "support/test_meshes.h"

#include <filesystem>

namespace scm::test {

std::optional<std::string> shared_corpus_file(const std::string& relative) {
  std::filesystem::path p = std::filesystem::path(SCM_SHARED_CORPUS) / relative;
  if (!std::filesystem::exists(p)) return std::nullopt;
  return p.string();
}

std::string project_corpus_file(const std::string& relative) {
  return (std::filesystem::path(SCM_PROJECT_CORPUS) / relative).string();
}

const std::vector<std::string>& shared_disk_meshes() {
  static const std::vector<std::string> meshes = {
      "disk/hand_lowres.obj",  "disk/camel_b.obj",  "disk/inspired_mesh.obj",
      "disk/alligator.obj",    "disk/demosthenes-low-res.obj", "disk/camelhead.off",
      "disk/mountain.obj",     "disk/face.obj",     "disk/igea_front.ply"};
  return meshes;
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

}  // namespace scm::test
