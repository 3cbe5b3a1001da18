#include "run_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "journal.hpp"
#include "runner_detail.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"

namespace pipelines::detail {
namespace {

namespace fs = std::filesystem;

const char* const marker_magic = "twmock-complete 1";

// The pid of a temporary's name ("results.csv.tmp-123-4", ".task_000001.fits.
// tmp-123-0-456789"), or -1 when the name is not one of twmock's temporaries.
long temporary_pid(const std::string& name) {
  const std::size_t at = name.rfind(".tmp-");
  if (at == std::string::npos || at + 5 >= name.size()) return -1;
  const std::string tail = name.substr(at + 5);
  if (!std::isdigit(static_cast<unsigned char>(tail[0])) ||
      !std::all_of(tail.begin(), tail.end(), [](unsigned char c) { return std::isdigit(c) || c == '-'; }))
    return -1;
  return std::stol(tail.substr(0, tail.find('-')));
}

// Removes the temporaries in `dir` (of process `pid`, or of any when -1).
void remove_temporaries(const fs::path& dir, long pid) {
  std::error_code ec;
  for (const fs::path& d : {dir, dir / "maps"}) {
    if (!fs::is_directory(fs::symlink_status(d, ec))) continue;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      const long p = temporary_pid(it->path().filename().string());
      if (p >= 0 && (pid < 0 || p == pid)) fs::remove(it->path(), ec);
    }
  }
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

const std::vector<std::string>& RunDirectory::output_names() {
  static const std::vector<std::string> names = {
      "results.csv",          "slits.csv",     "profiles.csv",  "pa_scan.csv",     "radial_tw.csv",
      "results.ecsv",         "slits.ecsv",    "profiles.ecsv", "pa_scan.ecsv",    "radial_tw.ecsv",
      "resolved_config.yaml", "manifest.json", "maps",          ".twmock-journal", ".twmock-complete",
      ".twmock-fft-wisdom",   ".twmock-shard"};
  return names;
}

fs::path RunDirectory::marker_path(const fs::path& dir) { return dir / ".twmock-complete"; }

RunDirectory::RunDirectory(const fs::path& dir, bool resume, bool maps)
    : dir_(dir), resume_(resume), maps_(maps) {
  const std::string d = dir.string();
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw twcore::InputError(d + ": exists and is not a directory: expected an output directory (--out)");
  if (!fs::exists(st)) {
    if (resume)
      throw twcore::ConfigError(d +
                                ": --resume: no such directory, so there is no interrupted run to continue");
    fs::create_directories(dir, ec);
    if (ec) throw twcore::InputError(d + ": cannot create the output directory: " + ec.message());
    created_ = true;
  }
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw twcore::InputError(d + ": cannot open the output directory: " + errno_text());
  // flock is released by the kernel when the process ends, however it ends.
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    if (created_) fs::remove(dir, ec);
    if (e == EWOULDBLOCK)
      throw twcore::InputError(d +
                               ": another twmock run is writing this directory (it is locked): wait for it "
                               "to finish or choose another --out");
    // Without the lock two runs could interleave their files: refuse.
    throw twcore::InputError(d + ": cannot lock the output directory: " + std::strerror(e) +
                             ": twmock locks it (flock) so that no second run writes into it at once; choose an "
                             "--out on a filesystem with locks (a local disk, NFS with lockd)");
  }
  try {
    check_contents(resume);
  } catch (...) {
    // A refused directory keeps no lock (and, if this run made it, goes).
    ::close(fd_);
    fd_ = -1;
    if (created_) fs::remove(dir, ec);
    throw;
  }
}

void RunDirectory::check_contents(bool resume) {
  const fs::path& dir = dir_;
  const std::string d = dir.string();
  std::error_code ec;
  if (::access(dir.c_str(), W_OK) != 0)
    throw twcore::InputError(d + ": cannot write in the output directory: " + errno_text());
  // A symbolic link among the names written here would send the writes
  // (or the maps) elsewhere: twmock writes only inside --out.
  bool ours = false, theirs = false;
  std::string foreign;
  for (const auto& name : output_names()) {
    const fs::file_status ls = fs::symlink_status(dir / name, ec);
    if (fs::is_symlink(ls))
      throw twcore::InputError((dir / name).string() +
                               ": is a symbolic link: twmock writes only inside --out; remove it or choose "
                               "another --out");
    if (!fs::exists(ls)) continue;
    if (name == ".twmock-journal" || name == ".twmock-complete") {
      ours = true;
    } else if (name != ".twmock-fft-wisdom" && name != "maps" && name != ".twmock-shard") {
      theirs = true;
      if (foreign.empty()) foreign = name;
    }
  }
  if (!resume && theirs && !ours)
    throw twcore::InputError(d + ": holds " + foreign +
                             " that no twmock run wrote here (no .twmock-journal): refusing to overwrite it; "
                             "choose another --out or remove it");
  // Temporaries of killed runs, in a directory twmock runs wrote (never a
  // user's files elsewhere); the lock says no other run is writing them.
  if (ours || created_) remove_temporaries(dir, -1);
}

void RunDirectory::begin() {
  std::error_code ec;
  // The marker, and a shard's description: rewritten when the run is done.
  for (const fs::path& p : {marker_path(dir_), dir_ / ".twmock-shard"}) {
    fs::remove(p, ec);
    if (ec) throw twcore::InputError(p.string() + ": cannot remove: " + ec.message());
  }
  if (maps_) {
    fs::create_directory(dir_ / "maps", ec);
    if (ec) throw twcore::InputError((dir_ / "maps").string() + ": cannot create: " + ec.message());
  }
}

RunDirectory::~RunDirectory() {
  if (fd_ >= 0) ::close(fd_);
}

std::string RunDirectory::abandon(std::size_t tasks_journaled, std::size_t tasks_total) {
  remove_temporaries(dir_, ::getpid());
  if (tasks_journaled > 0 || resume_)
    return std::to_string(tasks_journaled) + " of " + std::to_string(tasks_total) +
           " tasks are journaled in " + dir_.string() +
           ": after fixing the cause, the same command with --resume continues";
  std::error_code ec;
  fs::remove(Journal::path_in(dir_), ec);
  fs::remove(run_state_path(dir_), ec);
  fs::remove(dir_ / "maps", ec);  // only if empty
  if (created_) fs::remove(dir_, ec);
  return {};
}

void RunDirectory::commit(const std::vector<std::string>& outputs) {
  std::string text = std::string(marker_magic) + "\n";
  for (const auto& name : outputs) {
    if (name.back() == '/') continue;  // maps/: each map is written atomically
    std::error_code ec;
    const auto size = fs::file_size(dir_ / name, ec);
    if (ec) throw twcore::InputError((dir_ / name).string() + ": missing after the run: " + ec.message());
    text += name + "\t" + std::to_string(size) + "\n";
  }
  twcore::write_text_atomically(marker_path(dir_), text);
}

std::string incomplete_reason(const fs::path& dir) {
  std::ifstream in(RunDirectory::marker_path(dir));
  std::string line;
  if (!in || !std::getline(in, line) || line != marker_magic)
    return "no " + RunDirectory::marker_path(dir).string() + ": the run did not finish writing its outputs";
  while (std::getline(in, line)) {
    const std::size_t tab = line.find('\t');
    if (tab == std::string::npos) return "damaged marker line '" + line + "'";
    std::error_code ec;
    const auto size = fs::file_size(dir / line.substr(0, tab), ec);
    if (ec || std::to_string(size) != line.substr(tab + 1))
      return (dir / line.substr(0, tab)).string() + " is not the file the run wrote";
  }
  return {};
}

void remove_own_temporaries(const fs::path& dir) { remove_temporaries(dir, ::getpid()); }

}  // namespace pipelines::detail
