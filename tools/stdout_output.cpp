#include "stdout_output.h"

#include "cli_common.h"
#include "scm/core/error.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace scm::cli {

namespace {

[[noreturn]] void throw_stdout_error(const char* what) {
  throw Error(ErrorCode::Io, std::string("standard output: ") + what + ": " + std::strerror(errno));
}

// Writes all of [data, data + size) to stdout's file descriptor. A reader
// that closed the pipe is an error (EPIPE, exit 6), not a silent SIGPIPE.
void write_all(const char* data, std::size_t size) {
  std::signal(SIGPIPE, SIG_IGN);
  while (size > 0) {
    const ssize_t n = ::write(STDOUT_FILENO, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw_stdout_error("write failed");
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

}  // namespace

void require_stdout_not_a_terminal(const std::string& what) {
  if (::isatty(STDOUT_FILENO))
    throw UsageError("-o - writes " + what +
                     " to standard output, which is a terminal: redirect it to a file or a "
                     "pipe");
}

void write_stdout(const std::vector<std::uint8_t>& bytes) {
  std::fflush(stdout);
  write_all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

StdoutStaging::StdoutStaging(const std::string& ext) {
  // A folder of its own (mode 0700, a name no one can guess or take first).
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/scm-stdout-XXXXXX";
  if (!::mkdtemp(pattern.data()))
    throw Error(ErrorCode::Io,
                pattern + ": cannot make a temporary folder for standard output: " + std::strerror(errno));
  dir_ = pattern;
  path_ = dir_ + "/output." + ext;
}

StdoutStaging::~StdoutStaging() {
  if (!path_.empty()) ::unlink(path_.c_str());
  if (!dir_.empty()) ::rmdir(dir_.c_str());
}

void StdoutStaging::send() {
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(ErrorCode::Io, path_ + ": cannot open the staged output: " + std::strerror(errno));
  ::unlink(path_.c_str());
  ::rmdir(dir_.c_str());
  path_.clear();
  dir_.clear();
  std::fflush(stdout);
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      throw Error(ErrorCode::Io, std::string("reading the staged output: ") + std::strerror(errno));
    }
    if (n == 0) break;
    try {
      write_all(buffer, static_cast<std::size_t>(n));
    } catch (...) {
      ::close(fd);
      throw;
    }
  }
  ::close(fd);
}

}  // namespace scm::cli
