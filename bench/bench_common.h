// What the corpus benchmarks share: their command line and the corpus disks.
#pragma once

#include <cstdlib>
#include <string>
#include <vector>

namespace scm::bench {

/// The disks of the shared corpus in the order of Fig. 10's discussion.
inline std::vector<std::string> shared_disks() {
  std::vector<std::string> paths;
  for (const char* m : {"hand_lowres.obj", "camel_b.obj", "inspired_mesh.obj", "alligator.obj",
                        "demosthenes-low-res.obj", "camelhead.off", "mountain.obj", "face.obj", "igea_front.ply"})
    paths.push_back(std::string(SCM_SHARED_CORPUS) + "/disk/" + m);
  return paths;
}

/// `[--levels N] [MESH ...]`; without meshes, every shared corpus disk.
inline void parse_levels_and_meshes(int argc, char** argv, int& levels, std::vector<std::string>& meshes) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--levels" && i + 1 < argc) levels = std::atoi(argv[++i]);
    else meshes.push_back(a);
  }
  if (meshes.empty()) meshes = shared_disks();
}

}  // namespace scm::bench
