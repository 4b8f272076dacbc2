// Consistent orientation: a surface that is orientable but has faces stored
// the wrong way round (a flipped triangle in a scan or a CAD export) turned
// the same way as its neighbours.
#pragma once

#include "scm/core/mesh.h"

#include <cstddef>

namespace scm {

/// Reverses the corner order of every face of `raw` that is turned against
/// its neighbours, component by component (faces joined through edges that
/// exactly two faces share), keeping in each component the orientation that
/// most of its faces already have; per-corner attributes are reversed with
/// their faces. Returns the number of faces reversed. Faces with an index
/// out of range or a repeated vertex, and edges in three or more faces, are
/// left to validation (they join nothing here). Throws
/// Error(InvalidTopology) when a component cannot be oriented at all (a
/// Moebius strip), naming a face where the orientation runs into itself.
std::size_t fix_orientation(RawMesh& raw);

}  // namespace scm
