// Reading a .scm file (format/scm_file.h tells what the file is): a
// streaming decoder that shows each level once its chunk has been checked,
// read_scm for a whole file, and the classes of error a reader reports.
#pragma once

#include "scm/core/mesh.h"
#include "scm/format/scm_header.h"
#include "scm/format/scm_material.h"
#include "scm/refine/hierarchy.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace scm {

/// Why a reader stopped: one class per kind of fault, for programs to act
/// on (error() / ScmFile::error say where and what in words). The classes
/// are those of format-spec/README.md, "Errors a reader reports".
enum class ScmDecodeError {
  None,                ///< no error (yet): the bytes so far are a valid prefix, or the whole file
  BadMagic,            ///< the first 8 bytes are not the .scm magic: not a .scm file
  UnsupportedVersion,  ///< HEAD's version_major is not the one this reader reads
  Unsupported,         ///< a feature this reader lacks: an unknown critical chunk, a Draco base in a
                       ///< library built without Draco
  BadHeader,           ///< HEAD missing, repeated or malformed (size, codec, flags, coding, predictor,
                       ///< tangent shift, a count of 0)
  CorruptChunk,        ///< a chunk's bytes are damaged: CRC-32 mismatch, a zlib stream that does not
                       ///< inflate to its stated size, a tag, codec or reserved byte that cannot be,
                       ///< sizes inconsistent with the header's counts, a Draco stream that does not decode
  Truncated,           ///< the file ends before END (read_scm only; a decoder fed a prefix says NeedMore)
  LimitExceeded,       ///< a count or size beyond ScmLimits
  MalformedHierarchy,  ///< chunks out of order, level numbers, a bad adaptivity mask (unbalanced,
                       ///< padding bits), triangle indices out of range, a base that is not a disk
  InvalidValue,        ///< a value that cannot be: a non-finite position or attribute, a step that is
                       ///< not positive, an error bound that is neither unknown nor a distance
  TrailingBytes,       ///< bytes after the END chunk
  Spent,               ///< take_hierarchy() moved the levels out: the decoder takes no more bytes
};

/// The enumerator's name, e.g. "CorruptChunk".
const char* to_string(ScmDecodeError code);

/// What a file has told so far.
struct ScmChunkInfo {
  std::string tag;
  std::size_t offset = 0;      ///< of the chunk's first byte in the file
  std::size_t file_bytes = 0;  ///< header + payload + CRC
  std::size_t raw_bytes = 0;   ///< payload after inflating
  int level = -1;              ///< the level it completes, -1 for none
};

/// A streaming decoder: feed it bytes as they arrive; after each call the
/// levels decoded so far are available, and a level is never shown before
/// its chunk has been checked. Once an error is found the decoder stops and
/// keeps what it had. It throws nothing for any bytes (std::bad_alloc aside).
class ScmDecoder {
 public:
  enum class Status {
    NeedMore,  ///< a valid prefix: more bytes will complete more levels
    Complete,  ///< the END chunk was read: every level is there
    Failed,    ///< the bytes are not a valid .scm file (see error_code() and error())
  };

  explicit ScmDecoder(ScmLimits limits = {});

  /// Appends bytes and decodes every chunk they complete.
  Status feed(const std::uint8_t* data, std::size_t size);
  Status feed(const std::vector<std::uint8_t>& bytes) { return feed(bytes.data(), bytes.size()); }

  Status status() const { return status_; }
  /// Failed: the class of the fault; otherwise ScmDecodeError::None.
  ScmDecodeError error_code() const { return error_code_; }
  /// Failed: the fault in words, naming the chunk (and level) it is in.
  const std::string& error() const { return error_; }
  bool has_header() const { return has_header_; }
  const ScmHeader& header() const { return header_; }
  /// The finest level decoded so far (-1: not even the base).
  int levels_decoded() const { return hierarchy().finest_level(); }
  /// The hierarchy of the levels decoded so far, with final positions.
  const ScmHierarchy& hierarchy() const;
  /// Per decoded level, its error as the file states it (NaN: unknown).
  const std::vector<double>& level_error() const { return level_error_; }
  /// Per decoded level, its quantization step (0: lossless).
  const std::vector<double>& level_step() const { return level_step_; }
  /// The per-vertex attributes the header announces, for every vertex of
  /// the levels decoded so far (each empty when absent).
  const VertexAttributes& attributes() const { return attributes_; }
  /// The material of the `mtrl` chunk, once read (it follows BASE).
  const std::optional<ScmMaterial>& material() const { return material_; }
  const std::vector<ScmChunkInfo>& chunks() const { return chunks_; }
  /// Moves the decoded levels and attributes out (read_scm, without a
  /// copy); the decoder is then spent (Failed, ScmDecodeError::Spent): it
  /// holds no levels and takes no bytes.
  ScmHierarchy take_hierarchy();
  VertexAttributes take_attributes() { return std::move(attributes_); }

 private:
  // A chunk's payload after inflating: bytes the decoder owns for as long
  // as the chunk is being decoded.
  struct Payload {
    const std::uint8_t* bytes;
    std::size_t n;
    const std::uint8_t* data() const { return bytes; }
    std::size_t size() const { return n; }
  };
  // Decodes the chunk at the start of [data, data + size): its size, or 0
  // if it is not complete yet.
  std::size_t parse_chunk(const std::uint8_t* data, std::size_t size);
  void decode_base(Payload raw);
  void decode_level(Payload raw);
  void decode_positions(Payload raw, std::size_t at, double step, int coefficient_bytes);
  void fail(ScmDecodeError code, const std::string& why);

  ScmLimits limits_;
  Status status_ = Status::NeedMore;
  ScmDecodeError error_code_ = ScmDecodeError::None;
  std::string error_;
  std::vector<std::uint8_t> buffer_;  // bytes fed but not yet consumed (an incomplete chunk)
  std::size_t consumed_ = 0;          // bytes of the file consumed before buffer_
  bool has_magic_ = false, has_header_ = false;
  ScmHeader header_;
  // The levels shown, numbered and positioned; it holds a level only once
  // its chunk has been checked and decoded whole.
  std::unique_ptr<HierarchyBuilder> builder_;
  std::vector<double> level_error_;
  std::vector<double> level_step_;
  VertexAttributes attributes_;
  std::optional<ScmMaterial> material_;
  std::vector<ScmChunkInfo> chunks_;
};

/// Reads a whole file. The result's status says whether it was complete;
/// a truncated file gives its complete levels, Status::NeedMore and
/// ScmDecodeError::Truncated; an empty file is Failed with BadMagic (no
/// byte says it was meant to be a .scm file). Throws Error(Io) when the file
/// cannot be read.
struct ScmFile {
  ScmDecoder::Status status = ScmDecoder::Status::NeedMore;
  /// None for a complete file, Truncated for NeedMore, the decoder's for Failed.
  ScmDecodeError error_code = ScmDecodeError::None;
  std::string error;  ///< for Failed and, for NeedMore, what was missing
  ScmHeader header;
  ScmHierarchy hierarchy;
  std::vector<double> level_error;
  std::vector<double> level_step;
  VertexAttributes attributes;
  std::optional<ScmMaterial> material;
  std::vector<ScmChunkInfo> chunks;
  std::size_t file_bytes = 0;
};
ScmFile read_scm(const std::string& path, const ScmLimits& limits = {});

}  // namespace scm
