#include "hostile_support.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "test_support.hpp"

namespace hostile {

namespace fs = std::filesystem;

Outcome run(const std::vector<std::string>& args, const fs::path& dir, double timeout_s) {
  Outcome o;
  o.args = args;
  const fs::path out = dir / ".hostile-stdout", err = dir / ".hostile-stderr";
  // TWMOCK_HOSTILE_EXE runs the corpus against another build (e.g. an older
  // twmock, to see which inputs it fails).
  const char* other = std::getenv("TWMOCK_HOSTILE_EXE");
  const std::string exe = other ? std::string(other) : twmock_test::twmock_executable().string();
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fo = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int fe = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int fi = ::open("/dev/null", O_RDONLY);
    if (fo < 0 || fe < 0 || fi < 0 || ::chdir(dir.c_str()) != 0) ::_exit(127);
    ::dup2(fi, 0);
    ::dup2(fo, 1);
    ::dup2(fe, 2);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  REQUIRE(pid > 0);
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t r = ::wait4(pid, &status, WNOHANG, &usage);
    if (r == pid) break;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (elapsed > timeout_s && !o.timed_out) {
      o.timed_out = true;
      ::kill(pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.max_rss_mb = usage.ru_maxrss / 1024;  // kB on Linux
  if (WIFEXITED(status)) o.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
  o.out = twmock_test::slurp(out);
  o.err = twmock_test::slurp(err);
  return o;
}

namespace {
std::string describe(const Outcome& o) {
  std::string s = "twmock";
  for (const auto& a : o.args) s += " " + a;
  s += "\n  exit " + std::to_string(o.exit_code) + ", signal " + std::to_string(o.signal) + ", " +
       std::to_string(o.seconds) + " s, " + std::to_string(o.max_rss_mb) + " MB\n  stderr: " + o.err;
  return s;
}
}  // namespace

void check_clean(const Outcome& o) {
  INFO(describe(o));
  CHECK_FALSE(o.timed_out);
  CHECK(o.signal == 0);
  CHECK(o.max_rss_mb < max_rss_mb);
  CHECK(o.err.find("internal error") == std::string::npos);
  CHECK(o.err.find("Sanitizer") == std::string::npos);
  CHECK(o.err.find("runtime error") == std::string::npos);
  // Never a NaN or an infinity printed as a value.
  for (const char* bad : {"nan,", ",nan", " nan ", "inf,"}) CHECK(o.out.find(bad) == std::string::npos);
}

void check_rejected(const Outcome& o, const std::vector<std::string>& message, int code) {
  check_clean(o);
  INFO(describe(o));
  CHECK(o.exit_code == code);
  CHECK(o.err.rfind("twmock: error: ", 0) == 0);
  CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
  for (const auto& piece : message) CHECK_THAT(o.err, Catch::Matchers::Contains(piece));
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  REQUIRE(f.good());
}

}  // namespace hostile
