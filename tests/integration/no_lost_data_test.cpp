// No run destroys data: an output never replaces an input or another
// output of the same run, and a signal while writing leaves the previous
// output intact and no temporary file behind.
#include "scm/core/files.h"
#include "support/robustness_record.h"
#include "support/run_tool.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;
using scm::test::TempDir;

namespace {

/// The names in `dir` that are temporary files of write_file_atomically.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) found.push_back(e.path().string());
  return found;
}

// The name of a signal this file sends, for a record.
const char* signal_name(int signal_number) {
  switch (signal_number) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
  }
  return "another signal";
}

}  // namespace

TEST_CASE("no tool writes over its input or puts two outputs on one path", "[tools]") {
  TempDir dir;
  const std::string square = dir.file("square.obj");
  fs::copy_file(scm::test::project_corpus_file("tiny_square.obj"), square);
  fs::create_symlink(square, dir.file("alias.obj"));
  const std::string original = scm::test::read_bytes(square);
  const std::string remesh = scm::test::tool_path("scm-remesh"), convert = scm::test::tool_path("scm-convert"),
                    metrics = scm::test::tool_path("scm-metrics"), extract = scm::test::tool_path("scm-extract-lod");
  const std::string err = dir.file("err.txt");
  struct Case {
    std::string tool;
    std::vector<std::string> arguments;
    std::string message_part;
  };
  const std::string other = dir.file("other.obj");
  const Case cases[] = {
      {remesh, {square, "-o", square}, "-o " + square + " is the input"},
      {remesh, {square, "-o", dir.file("alias.obj")}, "is the input"},  // through a symbolic link
      {remesh, {square, "-o", dir.file("./sub/../square.obj")}, "is the input"},
      {remesh, {square, "-o", other, "--base-obj", square}, "--base-obj"},
      {remesh, {square, "-o", other, "--stats", square}, "--stats"},
      {remesh, {square, "-o", other, "--param-obj", other}, "-o and --param-obj both name"},
      {remesh,
       {square, "-o", other, "--base-obj", dir.file("b.obj"), "--param-obj", dir.file("b.obj")},
       "--param-obj and --base-obj both name"},
      {convert, {square, square}, "OUT " + square + " is the input"},
      {metrics, {square, square, "--json", square}, "--json"},
      {metrics, {"--quality-only", square, "--json", square}, "--json"},
      {extract, {dir.file("x.scm"), "-o", dir.file("x_alias.obj")}, "is the input"},
      // Files named after the output: OUT_level<k>.EXT, NAME_LOD<n>.EXT.
      {remesh, {dir.file("m_level2.obj"), "-o", dir.file("m.obj"), "--all-levels"}, "--all-levels"},
      {convert, {dir.file("m_level2.obj"), dir.file("m.obj"), "--remesh", "--all"}, "OUT (--all)"},
      {extract, {dir.file("x.scm"), "-o", dir.file("x.obj"), "--lod-files", "--levels", "0,1"}, "--lod-files"},
  };
  fs::create_directories(dir.file("sub"));
  fs::copy_file(std::string(SCM_TEST_DATA) + "/scm/heightfield_corners_2pct.scm", dir.file("x.scm"));
  fs::copy_file(square, dir.file("m_level2.obj"));
  fs::create_symlink(dir.file("x.scm"), dir.file("x_LOD1.obj"));
  fs::create_symlink(dir.file("x.scm"), dir.file("x_alias.obj"));
  const std::string in_dir = dir.path().string() + "/";
  for (const Case& c : cases) {
    std::string shown;
    for (const std::string& a : c.arguments) shown += " " + a;
    INFO(fs::path(c.tool).filename().string() << shown);
    const scm::test::MeasuredRun run = scm::test::run_tool_measured(c.tool, c.arguments, err);
    const std::string message = scm::test::read_bytes(err);
    INFO(message);
    CHECK(run.exit_code == 2);
    CHECK(message.find(c.message_part) != std::string::npos);
    CHECK(scm::test::read_bytes(square) == original);
    CHECK(!fs::exists(other));
    scm::test::record_robustness("outputs", "an output path naming an input or another output",
                                 scm::test::record_excerpt(fs::path(c.tool).filename().string() + shown),
                                 "exit " + std::to_string(run.exit_code) + ", the input unchanged, nothing written: '" +
                                     scm::test::record_excerpt(message) + "'");
  }
}

TEST_CASE("a signal while a file is written leaves the old file and no temporary one", "[io]") {
  TempDir dir;
  const std::string target = dir.file("out.bin");
  std::ofstream(target) << "the previous output";
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    INFO("signal " << signal_number);
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      scm::remove_temporary_files_on_signal();
      scm::write_file_atomically(target, [&](const std::string& temporary) {
        std::ofstream(temporary) << std::string(1 << 20, 'x');
        ::raise(signal_number);  // mid-write
      });
      _exit(0);  // not reached: the signal ends the process
    }
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == signal_number);
    CHECK(scm::test::read_bytes(target) == "the previous output");
    CHECK(temporaries(dir.path()).empty());
    scm::test::record_robustness("outputs", "a signal while write_file_atomically writes", signal_name(signal_number),
                                 std::string("ended by ") + signal_name(WTERMSIG(status)) +
                                     ": the previous file intact, no temporary file left");
  }
}

TEST_CASE("scm-remesh interrupted at any moment leaves the previous output whole and no temporary file", "[tools]") {
  // Wherever the signal lands (reading, remeshing, writing), the output is
  // the previous one or the new one complete; never a temporary beside it.
  TempDir dir;
  const std::string input = scm::test::project_corpus_file("hemisphere_cap.obj");
  const std::string out = dir.file("out.obj");
  std::ofstream(out) << "the previous output";
  const std::string tool = scm::test::tool_path("scm-remesh");
  auto start = [&] {
    const pid_t pid = fork();
    if (pid == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, 1), ::dup2(null, 2);
      ::execl(tool.c_str(), tool.c_str(), input.c_str(), "-o", out.c_str(), "--levels", "6", "-q",
              static_cast<char*>(nullptr));
      _exit(127);
    }
    return pid;
  };
  // One whole run first: the signals then land at fractions of its time,
  // the last ones while the output (7 MB) is being written.
  const auto t0 = std::chrono::steady_clock::now();
  {
    const pid_t pid = start();
    REQUIRE(pid > 0);
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == 0);
  }
  const double full_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const std::string whole = scm::test::read_bytes(out);
  REQUIRE(whole.find("\nf ") != std::string::npos);
  std::ofstream(out) << "the previous output";
  for (double fraction : {0.05, 0.5, 0.8, 0.9, 0.95, 0.98}) {
    const int delay_ms = static_cast<int>(fraction * full_ms);
    INFO("SIGINT after " << delay_ms << " ms of a " << full_ms << " ms run");
    const pid_t pid = start();
    REQUIRE(pid > 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(pid, SIGINT);
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    CHECK(temporaries(dir.path()).empty());
    const std::string now = scm::test::read_bytes(out);
    const std::string case_name = "SIGINT at " + std::to_string(std::lround(100 * fraction)) + "% of a run";
    if (now != "the previous output") {
      // The output was in place before the signal: the whole new remesh,
      // and the tool either finished or was ended by the signal after it
      // renamed the file into place (a race the last fractions can lose).
      CHECK(now == whole);
      if (WIFEXITED(status)) CHECK(WEXITSTATUS(status) == 0);
      else CHECK((WIFSIGNALED(status) && WTERMSIG(status) == SIGINT));
      std::ofstream(out) << "the previous output";
      scm::test::record_robustness("outputs", "scm-remesh interrupted by SIGINT", case_name,
                                   WIFEXITED(status)
                                       ? "finished first (exit " + std::to_string(WEXITSTATUS(status)) +
                                             "): the new output whole, no temporary file"
                                       : std::string("ended by SIGINT after the new output was in place: whole, "
                                                     "no temporary file"));
    } else {
      CHECK(WIFSIGNALED(status));
      scm::test::record_robustness(
          "outputs", "scm-remesh interrupted by SIGINT", case_name,
          std::string("ended by ") + signal_name(WTERMSIG(status)) + ": the previous output whole, no temporary file");
    }
  }
}

TEST_CASE("standard output (-o -) gets the .scm, or one level, the same bytes as the file", "[tools]") {
  TempDir dir;
  const std::string input = scm::test::project_corpus_file("cone_patch.obj");
  const std::string remesh = scm::test::tool_path("scm-remesh"), extract = scm::test::tool_path("scm-extract-lod");
  const std::string file = dir.file("cone.scm"), piped = dir.file("piped.scm"), staging = dir.file("tmp");
  fs::create_directory(staging);
  // The tools stage a mesh for standard output in $TMPDIR: this test's own.
  auto shell = [&](const std::string& command) {
    const int status = std::system(("TMPDIR='" + staging + "' " + command).c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  REQUIRE(shell("'" + remesh + "' '" + input + "' -q -o '" + file + "'") == 0);
  REQUIRE(shell("'" + remesh + "' '" + input + "' -q -o - > '" + piped + "'") == 0);
  CHECK(scm::test::read_bytes(piped) == scm::test::read_bytes(file));

  for (const char* format : {"ply", "glb"}) {
    INFO(format);
    const std::string level = dir.file(std::string("level2.") + format), sent = dir.file("sent.bin");
    REQUIRE(shell("'" + extract + "' '" + file + "' -q --level 2 -o '" + level + "'") == 0);
    REQUIRE(shell("'" + extract + "' '" + file + "' -q --level 2 -o - --stdout-format " + format + " > '" + sent +
                  "'") == 0);
    CHECK(scm::test::read_bytes(sent) == scm::test::read_bytes(level));
  }
  // Nothing is left where the levels were staged.
  CHECK(fs::is_empty(staging));
  // Several files cannot go to one stream.
  CHECK(shell("'" + extract + "' '" + file + "' -q --all -o - > /dev/null 2>&1") == 2);
  // A reader that stops early is a write error (exit 6) if the tool notices,
  // never a death by SIGPIPE (which bash reports as 141).
  const int early = shell("bash -c \"'" + remesh + "' '" + input +
                          "' -q -o - 2>/dev/null | head -c 1 >/dev/null; exit \\${PIPESTATUS[0]}\"");
  CHECK((early == 0 || early == 6));
}
