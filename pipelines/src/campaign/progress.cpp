#include "progress.hpp"

#include <unistd.h>

#include <string>

namespace pipelines {
namespace {

std::string duration_text(double s) {
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else if (t >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", t);
  }
  return buf;
}

}  // namespace

Progress::Progress(std::size_t total, bool quiet, std::FILE* stream, double log_interval_s)
    : total_(total),
      quiet_(quiet),
      tty_(::isatty(::fileno(stream)) != 0),
      log_interval_s_(log_interval_s),
      stream_(stream) {
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::set_initial(std::size_t done) { initial_ = done; }

void Progress::update(std::size_t done) {
  if (hook_) hook_(done, total_);
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.2 : log_interval_s_)) return;
  last_ = now;
  print(done, false);
}

void Progress::finish() {
  if (quiet_) return;
  print(total_, true);
}

void Progress::print(std::size_t done, bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done - initial_) / elapsed : 0.0;
  std::string eta = "?";
  if (rate > 0.0) eta = duration_text(static_cast<double>(total_ - done) / rate);
  char line[160];
  if (final) {
    std::snprintf(line, sizeof line, "twmock: %zu/%zu tasks done in %s (%.1f tasks/s)", done, total_,
                  duration_text(elapsed).c_str(), rate);
  } else {
    std::snprintf(line, sizeof line, "twmock: %zu/%zu tasks, %.1f tasks/s, ETA %s", done, total_, rate,
                  eta.c_str());
  }
  if (tty_) {
    std::fprintf(stream_, "\r\033[K%s%s", line, final ? "\n" : "");
  } else {
    std::fprintf(stream_, "%s\n", line);
  }
  std::fflush(stream_);
  printed_ = true;
}

}  // namespace pipelines
