#pragma once
// Progress of a campaign on stderr: on a terminal, one live line (tasks done /
// total, rate, ETA) redrawn at most 5 times a second; in a log, a plain line
// every few seconds; nothing when quiet. Not thread-safe: one caller.
#include <chrono>
#include <cstddef>
#include <cstdio>

namespace pipelines {

class Progress {
 public:
  // log_interval_s: seconds between plain lines when `stream` is not a terminal.
  Progress(std::size_t total, bool quiet, std::FILE* stream = stderr, double log_interval_s = 5.0);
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
};

}  // namespace pipelines
