// Internal. The per-vertex attributes of a .scm file (texture coordinates,
// normals, colours; format-spec/README.md, "Attributes"): their sections in
// BASE and LEVL, written and read. V is Vec2, Vec3 or Vec4.
#pragma once

#include "format/byte_layout.h"
#include "scm/core/mesh.h"
#include "scm/format/scm_header.h"
#include "scm/refine/hierarchy.h"

#include <cstddef>
#include <vector>

namespace scm {

// The bytes of the attribute sections that HEAD's flags announce, for n
// vertices (BASE: the base vertices; LEVL: the new ones): per attribute of
// d components, 8 d n lossless, a step and 4 d n quantized.
std::size_t attribute_section_bytes(const ScmHeader& h, std::size_t n);

// Writes one attribute of the base vertices, keeping what the decoder will
// have in `decoded`: the values (lossless) or, quantized (step > 0), the
// step and the grid coordinates round(value / step). Throws
// Error(InvalidArgument) for a value beyond the grid.
template <class V>
void write_attribute_base(Writer& w, const std::vector<V>& values, std::vector<V>& decoded, std::size_t n, double step);

// Writes one attribute of the new vertices of `L`: residuals against the
// midpoint of the parent edge's decoded values, in byte planes as the
// positions; `block_starts` gets where its planes begin.
template <class V>
void write_attribute_level(Writer& w, const std::vector<V>& values, std::vector<V>& decoded, const ScmLevel& L,
                           double step, std::vector<std::size_t>& block_starts);

// Reads what write_attribute_base wrote for n vertices into `out`; `what`
// names the attribute in errors. Throws ScmDecodeFailure: InvalidValue for
// a step that is not positive or a value that is not finite, CorruptChunk
// if the payload ends first.
template <class V>
void read_attribute_base(Reader& r, std::vector<V>& out, std::size_t n, bool quantized, const char* what);

// Reads what write_attribute_level wrote for the new vertices of `L`,
// predicting from the values `out` holds for the coarser vertices.
template <class V>
void read_attribute_level(Reader& r, std::vector<V>& out, const ScmLevel& L, bool quantized, const char* what);

}  // namespace scm
