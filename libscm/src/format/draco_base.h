// Internal. Draco coding of a .scm base mesh (the optional compressed form of the
// BASE chunk, format-spec/README.md Part 1): positions and triangles as one
// Draco mesh that decodes to the same vertex order, the same triangle order
// and the same corner order in every triangle as were encoded, because the
// numbering of every finer level of the hierarchy depends on all three.
//
// Why that holds: the stream is always Draco's sequential mesh coding
// (MESH_SEQUENTIAL_ENCODING, bitstream 2.2), which writes the faces in
// their order, each with its three point ids in corner order, and the
// attribute values of points 0 .. V-1 in point order (one linear sequence,
// no deduplication). Draco's edgebreaker coding would be smaller but
// renumbers points and faces and rotates corners, so it is never used.
// Every encode decodes its own output and compares before returning.
//
// No Draco type appears here; the stream is opaque bytes. In a library
// built without Draco (SCM_WITH_DRACO 0 or undefined) these functions do
// not exist: their callers check SCM_WITH_DRACO.
#pragma once

#include "scm/core/mesh.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace scm {

/// Grid coordinates of a quantized base vertex: q = round((p - bbox_min) / step).
using GridPoint = std::array<std::int32_t, 3>;

/// A decoded quantized base, in the order it was encoded.
struct DracoGridBase {
  std::vector<GridPoint> grid_points;
  std::vector<Triangle> triangles;
};


/// The base mesh of a quantized .scm file as a Draco stream. Exact: any
/// int32 coordinates come back unchanged. The positions are one INT32
/// attribute with 3 components. When all coordinates lie in a range of
/// less than 2^22 - 2 (grids of up to 22 bits) they are delta coded in
/// vertex order and entropy coded; wider ranges are stored unpredicted, the
/// zigzag of each value in the fewest whole bytes (3 for 23-bit grids, 4
/// above), because Draco's entropy coder allocates 4 bytes per possible
/// symbol value at encoding (16 MB at 2^22) and its delta coding refuses
/// ranges of 2^31 - 1. The triangle indices are stored plain or delta +
/// entropy coded, whichever is smaller (delta coded only below 2^21
/// vertices, for the same reason).
///
/// Preconditions (else Error(InvalidArgument)): 1 <= V <= 2^24 vertices,
/// 1 <= F <= 2^25 triangles, V <= 3 F (Draco's decoder refuses more points
/// than corners), every index in [0, V). Throws Error(NumericalFailure) if
/// libdraco fails or its stream does not decode back to the input (a
/// libdraco whose sequential coding changed).
std::vector<std::uint8_t> encode_base_draco(const std::vector<GridPoint>& grid_points,
                                            const std::vector<Triangle>& triangles);

/// Decodes a stream of encode_base_draco. `expected_vertices` and
/// `expected_triangles` are the counts of the .scm header; the stream must
/// state exactly these. Safe on any bytes: its layout (header, counts,
/// connectivity, the one attribute's descriptor) is checked here before
/// libdraco parses it, so what Draco allocates is a small multiple of
/// `size` (its own guards then hold: F <= size / 3, V <= 3 F), and Draco's
/// result is checked again (counts, attribute, every index < V, no trailing
/// bytes). Throws ScmDecodeFailure(CorruptChunk) naming the first fault: not a
/// Draco stream, an unsupported Draco version, geometry type, method or
/// flags, counts other than expected, truncation, an index out of range, an
/// attribute other than 3 x INT32 positions, Draco's own decoding failure,
/// trailing bytes. The triangles are not validated further (degenerate,
/// duplicate or non-manifold triangles come back as stored): the caller
/// checks the base as it checks a raw BASE.
DracoGridBase decode_base_draco(const std::uint8_t* data, std::size_t size, std::uint32_t expected_vertices,
                                std::uint32_t expected_triangles);

}  // namespace scm
