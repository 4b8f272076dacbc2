#include "scm/core/mesh.h"

#include <algorithm>

namespace scm {

int main_material(const RawMesh& raw, std::size_t* used) {
  if (used) *used = raw.materials.empty() ? 0 : 1;
  if (raw.materials.empty()) return -1;
  if (raw.face_materials.empty()) return 0;
  std::vector<std::size_t> faces(raw.materials.size(), 0);
  for (int m : raw.face_materials)
    if (m >= 0 && static_cast<std::size_t>(m) < faces.size()) ++faces[m];
  if (used)
    *used = static_cast<std::size_t>(std::count_if(faces.begin(), faces.end(), [](std::size_t n) { return n > 0; }));
  return static_cast<int>(std::max_element(faces.begin(), faces.end()) - faces.begin());
}

}  // namespace scm
