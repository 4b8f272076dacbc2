#include <scm/scm.h>

#include <algorithm>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  scm::RemeshToScmOptions options;  // scm-remesh's defaults
  options.remesh.refine.levels = 5;
  options.encode.quantization_bits = 11;  // as draco_encoder -qp 11
  const scm::RemeshToScmResult file = scm::remesh_to_scm(scm::read_raw_mesh(argv[1]), options);
  scm::write_file_atomically(argv[2], file.bytes);
  scm::ScmDecoder decoder;  // progressive: each level as soon as its chunk is in
  for (std::size_t fed = 0, n; fed < file.bytes.size(); fed += n) {
    n = std::min<std::size_t>(1024, file.bytes.size() - fed);
    decoder.feed(file.bytes.data() + fed, n);
    std::printf("%zu bytes: level %d\n", fed + n, decoder.levels_decoded());
  }
  return decoder.status() == scm::ScmDecoder::Status::Complete ? 0 : 1;
}
