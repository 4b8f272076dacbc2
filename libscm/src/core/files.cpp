#include "scm/core/files.h"

#include "scm/core/error.h"

#include <atomic>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>

#if defined(_WIN32)
#include <process.h>
#define SCM_GETPID _getpid
#else
#include <signal.h>
#include <unistd.h>
#define SCM_GETPID getpid
#endif

namespace scm {

namespace fs = std::filesystem;

namespace {

/// The temporary files being written, for the signal handler: fixed slots
/// holding a copy of each path (a handler may neither allocate nor lock,
/// and must not read a string another thread may free). A slot is free
/// (0), being written or cleared (1), or holds a path (2). More writers at
/// once than slots, or longer paths than a slot, go unregistered.
constexpr int kTemporarySlots = 64;
constexpr std::size_t kPathBytes = 4096;
std::atomic<int> g_state[kTemporarySlots];
char g_path[kTemporarySlots][kPathBytes];

/// Holds a slot for the life of one write.
class TemporaryRegistration {
 public:
  explicit TemporaryRegistration(const std::string& path) {
    if (path.size() >= kPathBytes) return;
    for (int i = 0; i < kTemporarySlots; ++i) {
      int expected = 0;
      if (g_state[i].compare_exchange_strong(expected, 1)) {
        std::memcpy(g_path[i], path.c_str(), path.size() + 1);
        g_state[i].store(2);
        slot_ = i;
        return;
      }
    }
  }
  ~TemporaryRegistration() {
    if (slot_ < 0) return;
    g_state[slot_].store(1);
    g_state[slot_].store(0);
  }
  TemporaryRegistration(const TemporaryRegistration&) = delete;
  TemporaryRegistration& operator=(const TemporaryRegistration&) = delete;

 private:
  int slot_ = -1;
};

#if !defined(_WIN32)
extern "C" void remove_temporaries_and_reraise(int signal_number) {
  for (int i = 0; i < kTemporarySlots; ++i)
    if (g_state[i].load() == 2) ::unlink(g_path[i]);  // async-signal-safe
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}
#endif

}  // namespace

void remove_temporary_files_on_signal() {
#if !defined(_WIN32)
  struct sigaction action {};
  action.sa_handler = remove_temporaries_and_reraise;
  sigemptyset(&action.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) {
    // A signal the parent set to be ignored (nohup, a background job's
    // SIGINT) stays ignored.
    struct sigaction old {};
    if (::sigaction(s, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    ::sigaction(s, &action, nullptr);
  }
#endif
}

void write_file_atomically(const std::string& path,
                           const std::function<void(const std::string& temporary_path)>& write) {
  const fs::path target(path);
  if (target.filename().empty()) throw Error(ErrorCode::Io, path + ": not a file name");
  // Beside the target, so the final rename stays within one file system
  // (and is atomic there); hidden, and unique per process and call.
  static std::atomic<unsigned long> counter{0};
  const fs::path temporary =
      target.parent_path() / ("." + target.filename().string() + ".tmp." + std::to_string(SCM_GETPID()) + "." +
                              std::to_string(counter.fetch_add(1)));
  const std::string temporary_path = temporary.string();
  const TemporaryRegistration registration(temporary_path);
  try {
    write(temporary_path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw Error(ErrorCode::Io, path + ": cannot move the written file into place: " + ec.message());
  }
}

void write_file_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  write_file_atomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.close();  // the last flush happens here: check after it
    if (!out) throw Error(ErrorCode::Io, "cannot write " + temporary);
  });
}

std::string file_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty() && ext.front() == '.') ext.erase(0, 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace scm
