// `-o -`: an output sent to standard output, for pipes (a server handing a
// .scm or a LOD straight to its client). Binary data is refused on a
// terminal, and a write that fails sends nothing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace scm::cli {

/// The output path that means standard output.
inline bool is_stdout(const std::string& path) { return path == "-"; }

/// Throws UsageError when standard output is a terminal: binary bytes
/// there help no one ("redirect it to a file or a pipe").
void require_stdout_not_a_terminal(const std::string& what);

/// Writes `bytes` to standard output and flushes it. Throws Error(Io) when
/// the write fails (a closed pipe, a full disk).
void write_stdout(const std::vector<std::uint8_t>& bytes);

/// A file the mesh writers (which write paths, atomically) can write for
/// standard output: output.EXT in a private folder made in $TMPDIR (or
/// /tmp). send() copies it to standard output; file and folder are removed
/// then, or by the destructor if it never was sent.
class StdoutStaging {
 public:
  explicit StdoutStaging(const std::string& ext);
  ~StdoutStaging();
  StdoutStaging(const StdoutStaging&) = delete;
  StdoutStaging& operator=(const StdoutStaging&) = delete;

  const std::string& path() const { return path_; }
  /// Opens the file, unlinks it at once (a signal from then on leaves
  /// nothing behind) and copies it to standard output. Throws Error(Io).
  void send();

 private:
  std::string dir_, path_;
};

}  // namespace scm::cli
