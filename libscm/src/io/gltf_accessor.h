// Private to libscm/src/io: glTF accessors read into plain numbers, every
// offset, stride and count checked against the bytes actually there before
// anything is read or allocated (an accessor comes straight from the file).
#pragma once

#include <tiny_gltf.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace scm::io_detail::gltf {

/// The glTF component types (accessor.componentType).
enum ComponentType : int {
  kByte = 5120,
  kUnsignedByte = 5121,
  kShort = 5122,
  kUnsignedShort = 5123,
  kUnsignedInt = 5125,
  kFloat = 5126,
};

/// Bytes per component of a type this reader takes, 0 for any other.
int component_size(int component_type);

/// One component at `p` as a double: integers as they are, or normalized as
/// glTF defines it (unsigned c / max; signed max(c / max, -1)).
double component_value(const std::uint8_t* p, int component_type, bool normalized);

/// An accessor's elements as doubles, `components` per element, row by row,
/// sparse substitutions applied.
struct AccessorValues {
  std::size_t count = 0;
  int components = 0;
  std::vector<double> values;
};

/// Reads accessor `index` for `role` (e.g. "POSITION of primitive 0 of mesh
/// 'x'"). Throws Error(Io) "<path>: accessor <index> (<role>): ..." when the
/// index, type, component type or any byte range is invalid.
AccessorValues read_accessor(const tinygltf::Model& model, int index, const std::string& role, const std::string& path);

/// Reads an index accessor (SCALAR, unsigned byte, short or int). Throws as
/// read_accessor.
std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index, const std::string& role,
                                        const std::string& path);

/// The `length` bytes at `offset` of bufferView `index`, checked to lie in
/// the view and the view in its buffer. Throws Error(Io) naming `what`.
const std::uint8_t* buffer_view_bytes(const tinygltf::Model& model, int index, std::size_t offset, std::size_t length,
                                      const std::string& what, const std::string& path);

}  // namespace scm::io_detail::gltf
