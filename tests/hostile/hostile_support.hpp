#pragma once
// The hostile-input corpus (docs/RELIABILITY.md): each test writes a
// malformed or hostile input, runs the twmock executable on it as a child
// process and checks the promise of DESIGN.md "Errors and bad input": one
// clear line naming the file, key or value, a non-zero exit, and never a
// crash, a hang, a memory blow-up, an "internal error" or a sanitizer report.
#include <filesystem>
#include <string>
#include <vector>

namespace hostile {

struct Outcome {
  std::vector<std::string> args;
  int exit_code = -1;      // when the child exited
  int signal = 0;          // when it was killed by a signal
  bool timed_out = false;  // killed by us after the time limit
  double seconds = 0.0;
  long max_rss_mb = 0;  // peak resident memory of the child
  std::string out, err;
};

// Runs `twmock args...` in `dir` (no shell), stdout and stderr captured,
// killed after timeout_s.
Outcome run(const std::vector<std::string>& args, const std::filesystem::path& dir, double timeout_s = 60.0);

// The limits every hostile input must respect: memory from an input under
// 1 MB (the acceptance: no > 1 GB RSS), and time (a hang is a
// defect; the slowest input here takes ~1 s in Release, so 60 s leaves room
// for an ASan + UBSan Debug build on a loaded machine).
inline constexpr long max_rss_mb = 1024;

// CHECKs that the run ended by itself, within the limits, without a
// sanitizer report or an "internal error".
void check_clean(const Outcome& o);
// check_clean, then: exit code `code`, and stderr one line
// "twmock: error: ..." containing every piece of `message`.
void check_rejected(const Outcome& o, const std::vector<std::string>& message, int code = 1);

// Writes `text` to `path` (binary).
void write_file(const std::filesystem::path& path, const std::string& text);

}  // namespace hostile
