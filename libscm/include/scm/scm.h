// libscm's public API in one include. Every header under scm/ is public and
// installed; internal headers live in libscm/src/ and are not. The pipeline
// reads top-down: validate -> parametrize -> base mesh -> refine -> lift ->
// encode. Most users need two calls: remesh_to_scm (a mesh in, the .scm file
// scm-remesh writes out) and read_scm / ScmDecoder (levels back, progressively).
#pragma once

#include "scm/core/error.h"
#include "scm/core/files.h"
#include "scm/core/geometry.h"
#include "scm/core/material.h"
#include "scm/core/mesh.h"
#include "scm/core/progress.h"

#include "scm/io/gltf_read.h"
#include "scm/io/gltf_write.h"
#include "scm/io/image.h"
#include "scm/io/mesh_io.h"
#include "scm/io/svg.h"

#include "scm/topology/boundary.h"
#include "scm/topology/validate.h"

#include "scm/param/fixed_boundary.h"
#include "scm/param/mips.h"
#include "scm/param/mips_multilevel.h"
#include "scm/param/param_domain.h"
#include "scm/param/parametrize.h"

#include "scm/base/base_mesh.h"
#include "scm/base/corners.h"

#include "scm/refine/adaptive_refine.h"
#include "scm/refine/hierarchy.h"
#include "scm/refine/refine.h"
#include "scm/refine/smoothing.h"
#include "scm/refine/uniform_refine.h"

#include "scm/lift/attributes.h"
#include "scm/texture/bake.h"
#include "scm/texture/fidelity.h"

#include "scm/metrics/distance.h"
#include "scm/metrics/quality.h"

#include "scm/format/normal_lift.h"
#include "scm/format/scm_file.h"
#include "scm/format/scm_material.h"

#include "scm/remesh.h"
#include "scm/remesh_to_scm.h"
