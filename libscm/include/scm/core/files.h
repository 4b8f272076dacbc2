// Writing files so that a reader never sees half of one: every writer of the
// library (meshes, SVG, .scm) and of the tools goes through this.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace scm {

/// Runs `write(temporary_path)` and renames the temporary file onto `path`
/// on success; removes it on any exception and rethrows. The temporary file
/// is hidden beside `path`, so the rename stays within one file system.
/// Throws Error(Io) when the file cannot be moved into place.
void write_file_atomically(const std::string& path,
                           const std::function<void(const std::string& temporary_path)>& write);

/// For programs (the tools call it first): SIGINT, SIGTERM and SIGHUP
/// remove the temporary files write_file_atomically is writing at that
/// moment, then end the process as the signal would have. A signal that is
/// ignored when this is called (nohup) stays ignored. A previous
/// output at the target path stays intact (it is replaced only by the final
/// rename). A library never installs signal handlers by itself.
void remove_temporary_files_on_signal();

/// `bytes` as the whole file at `path`, atomically. Throws Error(Io).
void write_file_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes);

/// Lower-case extension of a path without the dot ("" if none).
std::string file_extension(const std::string& path);

}  // namespace scm
