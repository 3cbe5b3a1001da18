#include "cli/interrupt.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>

#include "campaign/run_directory.hpp"

namespace pipelines::cli {
namespace {

std::mutex dir_mutex;
std::filesystem::path interrupt_dir;

sigset_t interrupt_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

}  // namespace

void handle_interrupts() {
  static std::once_flag once;
  std::call_once(once, [] {
    const sigset_t set = interrupt_signals();
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      int sig = 0;
      while (sigwait(&set, &sig) != 0) {
      }
      std::filesystem::path dir;
      {
        const std::lock_guard<std::mutex> lock(dir_mutex);
        dir = interrupt_dir;
      }
      std::string note;
      if (!dir.empty()) {
        detail::remove_own_temporaries(dir);
        note = "; the groups journaled so far are kept in " + dir.string() +
               ": the same command with --resume continues";
      }
      const char* name = sigabbrev_np(sig);
      std::fprintf(stderr, "%stwmock: interrupted by SIG%s%s\n", ::isatty(2) ? "\n" : "", name ? name : "?",
                   note.c_str());
      std::fflush(stderr);
      ::_exit(128 + sig);
    }).detach();
  });
}

void set_interrupt_directory(const std::filesystem::path& dir) {
  const std::lock_guard<std::mutex> lock(dir_mutex);
  interrupt_dir = dir;
}

}  // namespace pipelines::cli
