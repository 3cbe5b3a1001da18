#include "snapshot/isolated_check.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include "twcore/error.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define TWMOCK_ISOLATED_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define TWMOCK_ISOLATED_SANITIZED 1
#endif
#ifdef TWMOCK_ISOLATED_SANITIZED
#include <sanitizer/common_interface_defs.h>
#endif

namespace mock::detail {

namespace {

// Exit codes of the child: anything else (a signal, a sanitizer's exit 1,
// an uncaught exception's abort) means the library failed.
constexpr int child_ok = 0;
constexpr int child_clean_error = 86;

[[noreturn]] void child(const std::function<void()>& check) {
  // The child's report, if it dies, is the parent's one line: nothing of its
  // own on the terminal (a sanitizer's report of a bug inside the library
  // would read as one of ours), and a crash kills it, whatever handler the
  // host program (a test framework, a sanitizer) installed for it.
  const int null = open("/dev/null", O_WRONLY);
  if (null >= 0) {
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
  }
  for (const int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) std::signal(sig, SIG_DFL);
#ifdef TWMOCK_ISOLATED_SANITIZED
  // Under libFuzzer, its death callback would record the library's bug as a
  // finding of the fuzzed process; the parent reports it instead.
  __sanitizer_set_death_callback(nullptr);
#endif
  int code = child_ok;
  try {
    check();
  } catch (const twcore::Error&) {
    code = child_clean_error;
  } catch (...) {
    code = 1;
  }
  _exit(code);  // no atexit handlers, no flush of the parent's stdio buffers
}

}  // namespace

std::optional<std::string> run_isolated(const std::function<void()>& check) {
  const pid_t pid = fork();
  if (pid < 0) return std::nullopt;
  if (pid == 0) child(check);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return std::nullopt;
  }
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    if (code == child_ok || code == child_clean_error) return std::nullopt;
    return "exit " + std::to_string(code);
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    // A signal sent to the whole process group (Ctrl-C, a batch system's
    // SIGTERM) is not the library's failure: the parent has it too.
    if (sig == SIGINT || sig == SIGTERM || sig == SIGHUP || sig == SIGQUIT) return std::nullopt;
    const char* name = strsignal(sig);
    return "killed by signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : "");
  }
  return "stopped";
}

}  // namespace mock::detail
