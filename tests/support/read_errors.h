// Test fixtures for mesh files that must be refused: the Error(Io) message
// read_raw_mesh gives, and a table of bad files checked against it.
#pragma once

#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "support/temp_files.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

namespace scm::test {

/// The message of the Error(Io) that read_raw_mesh(path) must throw.
inline std::string read_error_message(const std::string& path) {
  try {
    read_raw_mesh(path);
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::Io);
    return e.what();
  }
  FAIL("read_raw_mesh(" << path << ") did not throw");
  return {};
}

/// A file made of a good head and a bad tail, and a part of the message.
struct BadFileCase {
  const char* tail;
  const char* message_part;
};

/// Writes head + tail of each case to `name` in `dir` and checks that
/// reading it fails with a message starting with the path and holding the
/// case's part.
inline void check_read_errors(const TempDir& dir, const std::string& name, const std::string& head,
                              const std::vector<BadFileCase>& cases) {
  for (const BadFileCase& c : cases) {
    INFO(c.tail);
    const std::string path = dir.file(name);
    write_bytes(path, head + c.tail);
    const std::string message = read_error_message(path);
    CHECK(message.find(path) == 0);
    CHECK(message.find(c.message_part) != std::string::npos);
  }
}

}  // namespace scm::test
