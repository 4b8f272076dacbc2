// Reads a .scm file with scm::codec alone and prints its levels.
#include <scm/format/scm_file.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const scm::ScmFile file = scm::read_scm(argv[1]);
  for (int l = 0; l <= file.hierarchy.finest_level(); ++l)
    std::printf("level %d: %zu triangles\n", l, file.hierarchy.level_mesh(l).triangles.size());
  return file.status == scm::ScmDecoder::Status::Complete ? 0 : 1;
}
