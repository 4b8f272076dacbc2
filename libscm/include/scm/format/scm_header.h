// What the writer and the reader of a .scm file share: the version, the
// limits a reader enforces, and the HEAD chunk (format-spec/README.md).
#pragma once

#include <array>
#include <cstdint>

namespace scm {

constexpr std::uint16_t kScmVersionMajor = 3;
constexpr std::uint16_t kScmVersionMinor = 1;

/// Limits every reader enforces before it allocates (format-spec/README.md).
struct ScmLimits {
  std::uint32_t max_levels = 21;  ///< levels including the base
  std::uint32_t max_base_vertices = 1u << 24;
  std::uint32_t max_base_triangles = 1u << 25;
  std::uint64_t max_triangles_per_level = 1u << 24;  // 16.7M: above what scm-remesh makes (8.4M)
  std::uint64_t max_chunk_bytes = 1ull << 32;        ///< raw (inflated) size of one chunk
};

/// The HEAD chunk.
struct ScmHeader {
  std::uint16_t version_major = kScmVersionMajor;
  std::uint16_t version_minor = kScmVersionMinor;
  static constexpr std::uint32_t kTexcoords = 1, kNormals = 2, kDracoBase = 4, kColors = 8;  ///< bits of flags
  std::uint32_t flags = 0;
  bool has_texcoords() const { return (flags & kTexcoords) != 0; }
  bool has_normals() const { return (flags & kNormals) != 0; }
  bool has_colors() const { return (flags & kColors) != 0; }
  bool draco_base() const { return (flags & kDracoBase) != 0; }
  std::uint32_t level_count = 0;  ///< levels in the complete file, base included
  std::uint32_t base_vertices = 0;
  std::uint32_t base_triangles = 0;
  std::array<double, 3> bbox_min{}, bbox_max{};  ///< of the finest level's vertices
  std::uint8_t units = 0;                        ///< 0 unknown, 1 metre, 2 centimetre, 3 millimetre, 4 inch
  std::uint8_t position_coding = 0;              ///< 0 lossless, 1 quantized, 2 quantized in local frames
  std::uint8_t predictor = 0;                    ///< 0 edge midpoint, 1 butterfly
  /// Position coding 2: the two tangential frame residuals are on a step
  /// 2^tangent_shift times the level's (0 .. kMaxTangentShift); else 0.
  std::uint8_t tangent_shift = 0;
  static constexpr int kMaxTangentShift = 8;
  double diagonal() const;
};

}  // namespace scm
