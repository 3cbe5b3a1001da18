#pragma once
// The output directory of one `twmock run` (docs/RELIABILITY.md): checked
// before anything is written in it, held for the run with an exclusive lock
// (a second run into it is refused, not interleaved), cleaned of the
// temporaries killed runs left, and committed by a completion marker
// written after every output, so that a reader can tell a whole output set
// from a half-replaced one.
#include <filesystem>
#include <string>
#include <vector>

namespace pipelines::detail {

class RunDirectory {
 public:
  // The names a run writes in its directory (maps/ is a directory).
  static const std::vector<std::string>& output_names();
  // DIR/.twmock-complete: written last, removed first.
  static std::filesystem::path marker_path(const std::filesystem::path& dir);

  // Makes (or opens) `dir`, locks it, and refuses: a path that is a file, a
  // directory it cannot create or write, a symbolic link among the names it
  // writes, a fresh run over outputs no twmock run wrote. Then removes stale
  // temporaries.
  RunDirectory(const std::filesystem::path& dir, bool resume, bool maps);
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  const std::filesystem::path& path() const { return dir_; }

  // Removes the completion marker (the output set is about to change) and
  // makes maps/ when `maps`. Call once the run is checked and about to write.
  void begin();

  // After the run failed: when nothing was journaled, removes what this run
  // made (journal, wisdom, an empty maps/, the directory if it made it);
  // otherwise keeps the journal for --resume. Returns the note for the
  // error message ("" when nothing is kept).
  std::string abandon(std::size_t tasks_journaled, std::size_t tasks_total);

  // Writes the completion marker: each of `outputs` (names in the directory)
  // with its size. Call after every output is complete.
  void commit(const std::vector<std::string>& outputs);

 private:
  // The checks of the constructor after the lock is taken.
  void check_contents(bool resume);

  std::filesystem::path dir_;
  int fd_ = -1;  // the directory, flock'ed
  bool created_ = false;
  bool resume_ = false;
  bool maps_ = false;
};

// Whether `dir` holds a complete output set: the marker exists and every
// file it lists has the size it records. An empty string when it does, else
// why not.
std::string incomplete_reason(const std::filesystem::path& dir);

// Removes this process's temporaries in `dir` and dir/maps (on SIGTERM).
void remove_own_temporaries(const std::filesystem::path& dir);

}  // namespace pipelines::detail
