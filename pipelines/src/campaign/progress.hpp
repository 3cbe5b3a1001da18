#pragma once
// Progress of a campaign on stderr: on a terminal, one live line (tasks done /
// total, rate, ETA) redrawn at most 5 times a second; in a log, a plain line
// every few seconds; nothing when quiet. Not thread-safe: one caller.
// A hook, if given, sees every update (RunOptions::on_progress).
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <utility>

namespace pipelines {

class Progress {
 public:
  // log_interval_s: seconds between plain lines when `stream` is not a terminal.
  Progress(std::size_t total, bool quiet, std::FILE* stream = stderr, double log_interval_s = 5.0);
  // Called at every update, whatever `quiet`; what it throws propagates to
  // the caller of update().
  void set_hook(std::function<void(std::size_t, std::size_t)> hook) { hook_ = std::move(hook); }
  // Tasks already done before this run (resume), not counted in the rate.
  void set_initial(std::size_t done);
  void update(std::size_t done);
  void finish();

 private:
  void print(std::size_t done, bool final);
  std::size_t total_;
  std::size_t initial_ = 0;
  bool quiet_;
  bool tty_;
  double log_interval_s_;
  std::FILE* stream_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
  std::function<void(std::size_t, std::size_t)> hook_;
};

}  // namespace pipelines
