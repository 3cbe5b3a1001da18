#pragma once
// The append-only journal of a campaign (DIR/.twmock-journal), which makes
// `twmock run --resume` possible after any kill, even SIGKILL: one entry per
// completed task group with its output rows and a checksum, written with one
// write() and fsync'd. An entry cut short by a kill has no end line, and a
// damaged one fails its checksum (or the runner's check of its rows): it and
// everything after it are dropped and run again. The header carries a hash
// of the resolved config and the identity of every input snapshot (size,
// modification time, a digest of its beginning, middle and end), so a resume
// with another config or a replaced snapshot is refused. The file is never
// followed through a symbolic link.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace pipelines {

// The output rows of one task group, as CSV cells, plus its stage timings.
struct GroupRows {
  std::size_t group = 0;
  std::vector<std::vector<std::string>> results;
  std::vector<std::vector<std::string>> slits;
  std::vector<std::vector<std::string>> profiles;
  std::vector<std::vector<std::string>> pa_scan;
  std::vector<std::vector<std::string>> radial_tw;
  std::map<std::string, double> stage_seconds;
};

// Text form of a GroupRows (the journal entry; also the MPI message).
std::string serialize_group(const GroupRows& rows);
// Parses one entry; returns false if it is incomplete, malformed or fails its
// checksum.
bool deserialize_group(const std::string& text, GroupRows& rows);

// One input of a run and its identity (a snapshot path and its fingerprint).
struct JournalInput {
  std::string name;
  std::string fingerprint;
  bool operator==(const JournalInput&) const = default;
};

class Journal {
 public:
  // Checks a recovered entry against the plan: "" if it is sound, else why not.
  using Validator = std::function<std::string(const GroupRows&)>;

  // Opens DIR/.twmock-journal. With resume, reads the complete entries of an
  // existing journal (which must carry config_hash and the same inputs:
  // ConfigError otherwise), keeps those that pass their checksum and
  // `validate`, and truncates the rest; without, starts a fresh journal.
  Journal(const std::filesystem::path& dir, std::uint64_t config_hash, bool resume,
          const std::vector<JournalInput>& inputs = {}, const Validator& validate = {});
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // Groups found complete in the existing journal (resume only).
  const std::vector<GroupRows>& recovered() const { return recovered_; }
  // Why entries of the existing journal were dropped ("" if none was damaged).
  const std::string& damaged() const { return damaged_; }

  // Appends one entry (serialize_group's text) and fsyncs it. Not
  // thread-safe: call from one thread.
  void append(const std::string& entry);

  static std::filesystem::path path_in(const std::filesystem::path& dir) { return dir / ".twmock-journal"; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::vector<GroupRows> recovered_;
  std::string damaged_;
};

// Reads a finished journal without changing it (twmock merge): checks its
// header's hash, gives every entry (checked by `validate`) to `take`, and
// returns the inputs its header names. ConfigError for another hash, a
// damaged header or entry, or a last entry cut short.
std::vector<JournalInput> read_journal(const std::filesystem::path& dir, std::uint64_t config_hash,
                                       const Journal::Validator& validate,
                                       const std::function<void(GroupRows&&)>& take);

}  // namespace pipelines
