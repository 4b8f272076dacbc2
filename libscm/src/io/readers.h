// Private to libscm/src/io: the format readers behind read_raw_mesh().
//
// Why not OpenMesh's readers for everything: probing OpenMesh 9.0 (see the
// notes in mesh_io.cpp) showed that its OBJ and OFF readers pass every
// coordinate through float, that the OBJ reader silently drops faces with a
// repeated index or fewer than three corners and vertex lines with missing
// coordinates (shifting every later index), that the OFF reader returns
// success with uninitialised indices on a truncated file, and that the STL
// reader drops zero-area triangles and returns an empty mesh for a truncated
// binary file; its PLY reader allocates from the header (ply_reader.cpp). The
// formats are simple enough to parse here, exactly and strictly, with every
// count from a file checked against the bytes left before it sizes anything.
#pragma once

#include "scm/core/mesh.h"
#include "scm/io/mesh_io.h"

#include <cstdint>
#include <string>
#include <string_view>

namespace scm::io_detail {

/// Each reader gets the whole file (`bytes`) and the path for messages, and
/// throws Error(Io) naming the file (and the line, for text formats).
RawMesh parse_obj(std::string_view bytes, const std::string& path);
RawMesh parse_off(std::string_view bytes, const std::string& path);
RawMesh parse_stl(std::string_view bytes, const std::string& path);

/// PLY in ascii and both binary byte orders, any scalar types; vertex
/// positions, normals and texture coordinates, the face element's vertex
/// lists; every other element and property is read past.
RawMesh parse_ply(std::string_view bytes, const std::string& path);

/// The whole file, refused (Error(Io) naming it) when it cannot be read,
/// is empty or has more than max_bytes (ReadLimits::max_bytes).
std::string load_mesh_file(const std::string& path, std::uint64_t max_bytes);

/// Error(Io) naming the file when it has more than max_bytes; else its size.
std::uint64_t check_file_size(const std::string& path, std::uint64_t max_bytes);

/// Error(Io) when `mesh` has more vertices or faces than `limits` allow.
void check_mesh_size(const RawMesh& mesh, const std::string& path, const ReadLimits& limits);

/// True when `text` is one or more ASCII digits (a glTF index or set number).
inline bool is_decimal(std::string_view text) {
  if (text.empty()) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  return true;
}

/// Error(Io) with the message "<path>: <what>".
[[noreturn]] void throw_io(const std::string& path, const std::string& what);

}  // namespace scm::io_detail
