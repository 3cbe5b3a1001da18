#include "journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <string_view>

#include "pipelines/config_value.hpp"
#include "pipelines/tasks.hpp"
#include "twcore/error.hpp"

namespace pipelines {
namespace {

// Version 2: inputs in the header, a checksum on every end line.
const std::string magic = "twmock-journal 2";

// Cells are tab-separated; backslash, tab and newline are escaped.
std::string escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out;
}

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells(1);
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (c == '\t') {
      cells.emplace_back();
    } else if (c == '\\' && k + 1 < line.size()) {
      const char n = line[++k];
      cells.back() += n == 't' ? '\t' : n == 'n' ? '\n' : n;
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

std::string join_cells(const std::vector<std::string>& cells) {
  // append() rather than `literal + std::string`: GCC 12 reports a false
  // -Wrestrict on operator+ with a short literal.
  std::string s;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k) s.push_back('\t');
    s.append(escape(cells[k]));
  }
  return s;
}

void write_all(int fd, const std::string& text, const std::filesystem::path& path) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw twcore::InputError(path.string() + ": cannot write the journal: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0)
    throw twcore::InputError(path.string() + ": cannot fsync the journal: " + std::strerror(errno));
}

// A whole unsigned number, or false (a damaged line, never an exception).
bool parse_count(std::string_view s, std::uint64_t& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string header(std::uint64_t hash, const std::vector<JournalInput>& inputs) {
  std::string h = magic;
  h.append(" ").append(std::to_string(hash)).push_back('\n');
  h.append("inputs ").append(std::to_string(inputs.size())).push_back('\n');
  for (const auto& in : inputs) h.append("input\t").append(join_cells({in.name, in.fingerprint})).push_back('\n');
  return h;
}

// Opens the journal without following a symbolic link, and only if it is a
// regular file (a planted link or a FIFO would write or read elsewhere).
int open_journal(const std::filesystem::path& path, int flags) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer.
  const int fd = ::open(path.c_str(), flags | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK, 0644);
  if (fd < 0) {
    if (errno == ELOOP)
      throw twcore::InputError(path.string() +
                               ": is a symbolic link: refusing to follow it (twmock writes only inside --out)");
    throw twcore::InputError(path.string() + ": cannot open the journal: " + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw twcore::InputError(path.string() + ": not a regular file: expected twmock's journal");
  }
  return fd;
}

// Lines of a file descriptor; each at most max_line bytes (a row is a few kB).
class LineReader {
 public:
  explicit LineReader(int fd) : fd_(fd) {}
  // false at the end; `complete` false for a last line without its newline.
  bool next(std::string& line, bool& complete) {
    line.clear();
    for (;;) {
      if (pos_ == end_) {
        const ssize_t n = ::read(fd_, buf_, sizeof buf_);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
          complete = false;
          return !line.empty();
        }
        pos_ = 0;
        end_ = static_cast<std::size_t>(n);
      }
      const char* nl = static_cast<const char*>(std::memchr(buf_ + pos_, '\n', end_ - pos_));
      const std::size_t take = nl ? static_cast<std::size_t>(nl - (buf_ + pos_)) : end_ - pos_;
      if (line.size() + take > max_line) {
        complete = false;
        return true;  // a damaged line: the caller stops here
      }
      line.append(buf_ + pos_, take);
      pos_ += take;
      if (nl) {
        ++pos_;
        complete = true;
        return true;
      }
    }
  }

 private:
  static constexpr std::size_t max_line = std::size_t{64} << 20;
  int fd_;
  char buf_[1 << 16];
  std::size_t pos_ = 0, end_ = 0;
};

// Closes a file descriptor when it goes out of scope.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// Reads and checks the header of an existing journal against the one this
// run would write; returns its length in bytes.
std::size_t check_header(LineReader& reader, const std::string& expected, const std::vector<JournalInput>& inputs,
                         const std::filesystem::path& path, const std::filesystem::path& dir) {
  const std::string different = path.string() +
                                ": --resume: this output directory was written by a run with a different config "
                                "(or twmock version); run without --resume to start over";
  const std::string damaged =
      path.string() + ": --resume: the journal's header is damaged; run without --resume to start over";
  std::string line, head;
  bool complete = false;
  if (!reader.next(line, complete) || !complete || line + "\n" != expected.substr(0, expected.find('\n') + 1))
    throw twcore::ConfigError(different);
  head = line + "\n";
  std::uint64_t n_inputs = 0;
  if (!reader.next(line, complete) || !complete || line.compare(0, 7, "inputs ") != 0 ||
      !parse_count(std::string_view(line).substr(7), n_inputs) || n_inputs > 100000)
    throw twcore::ConfigError(damaged);
  head += line + "\n";
  std::map<std::string, std::string> had;  // input -> fingerprint, as the interrupted run saw them
  for (std::uint64_t k = 0; k < n_inputs; ++k) {
    if (!reader.next(line, complete) || !complete || line.compare(0, 6, "input\t") != 0)
      throw twcore::ConfigError(damaged);
    const std::vector<std::string> cells = split_cells(line.substr(6));
    if (cells.size() == 2) had[cells[0]] = cells[1];
    head += line + "\n";
  }
  for (const auto& in : inputs) {
    const auto it = had.find(in.name);
    if (it == had.end() || it->second != in.fingerprint)
      throw twcore::ConfigError("--resume: snapshot " + in.name + " is not the file the interrupted run in " +
                                dir.string() + " read (" +
                                (it == had.end() ? std::string("not read then") : "then " + it->second) +
                                "; now " + in.fingerprint +
                                "): its rows would mix two inputs; run without --resume to start over");
  }
  if (head != expected) throw twcore::ConfigError(different);
  return head.size();
}

// Reads entries up to the first incomplete or unsound one, giving each to
// `take`: a kill cuts only the last one short. Returns the bytes of the
// entries taken; `damaged` says why an unsound entry stopped it, `cut_short`
// whether the last one was incomplete.
std::uintmax_t read_entries(LineReader& reader, const Journal::Validator& validate, const std::filesystem::path& path,
                            std::string& damaged, bool& cut_short, const std::function<void(GroupRows&&)>& take) {
  std::uintmax_t kept = 0;
  std::string line, entry;
  bool complete = false;
  while (reader.next(line, complete)) {
    if (!complete) break;  // no newline: a partial line
    entry.append(line).push_back('\n');
    if (line.compare(0, 4, "end ") != 0) continue;
    GroupRows rows;
    std::string why;
    if (!deserialize_group(entry, rows)) {
      why = "its checksum or format does not match";
    } else if (validate) {
      why = validate(rows);
    }
    if (!why.empty()) {
      const std::string first = entry.substr(0, entry.find('\n'));
      damaged = path.string() + ": the entry '" + first.substr(0, 40) + "' is damaged (" + why + ")";
      return kept;
    }
    kept += entry.size();
    take(std::move(rows));
    entry.clear();
  }
  cut_short = !entry.empty() || !line.empty();
  return kept;
}

}  // namespace

std::vector<JournalInput> read_journal(const std::filesystem::path& dir, std::uint64_t config_hash,
                                       const Journal::Validator& validate,
                                       const std::function<void(GroupRows&&)>& take) {
  const std::filesystem::path path = Journal::path_in(dir);
  const Fd fd{open_journal(path, O_RDONLY)};
  LineReader reader(fd.fd);
  // The header names its inputs; the hash must be this plan's.
  std::string line;
  bool complete = false;
  std::vector<JournalInput> inputs;
  const std::string first = std::string(magic) + " " + std::to_string(config_hash);
  if (!reader.next(line, complete) || !complete || line != first)
    throw twcore::ConfigError(path.string() + ": written by a run of another config, shard or twmock version");
  std::uint64_t n = 0;
  if (!reader.next(line, complete) || !complete || line.compare(0, 7, "inputs ") != 0 ||
      !parse_count(std::string_view(line).substr(7), n) || n > 100000)
    throw twcore::ConfigError(path.string() + ": the journal's header is damaged");
  for (std::uint64_t k = 0; k < n; ++k) {
    std::vector<std::string> cells;
    if (reader.next(line, complete) && complete && line.compare(0, 6, "input\t") == 0) cells = split_cells(line.substr(6));
    if (cells.size() != 2) throw twcore::ConfigError(path.string() + ": the journal's header is damaged");
    inputs.push_back({cells[0], cells[1]});
  }
  std::string damaged;
  bool cut_short = false;
  read_entries(reader, validate, path, damaged, cut_short, take);
  if (damaged.empty() && cut_short) damaged = path.string() + ": its last entry is cut short";
  if (!damaged.empty()) throw twcore::ConfigError(damaged);
  return inputs;
}

std::string serialize_group(const GroupRows& rows) {
  std::string s;
  auto line = [&s](const char* tag, const std::vector<std::string>& cells) {
    s.append(tag).append("\t").append(join_cells(cells)).push_back('\n');
  };
  s.append("group ").append(std::to_string(rows.group)).push_back('\n');
  for (const auto& r : rows.results) line("R", r);
  for (const auto& r : rows.slits) line("S", r);
  for (const auto& r : rows.profiles) line("P", r);
  for (const auto& r : rows.pa_scan) line("A", r);
  for (const auto& r : rows.radial_tw) line("W", r);
  for (const auto& [stage, seconds] : rows.stage_seconds) line("T", {stage, config_text(seconds)});
  // The checksum covers the entry's text, so a row removed or edited is seen.
  const std::uint64_t sum = fnv1a64(s);
  s.append("end ").append(std::to_string(rows.group)).append(" ").append(hex64(sum)).push_back('\n');
  return s;
}

bool deserialize_group(const std::string& text, GroupRows& rows) {
  const std::size_t end_at = text.rfind("end ", text.size() >= 2 ? text.size() - 2 : 0);
  if (end_at == std::string::npos || (end_at > 0 && text[end_at - 1] != '\n') || text.back() != '\n')
    return false;
  const std::string body = text.substr(0, end_at);
  const std::string end_line = text.substr(end_at + 4, text.size() - end_at - 5);
  const std::size_t space = end_line.find(' ');
  std::uint64_t end_group = 0;
  if (space == std::string::npos || !parse_count(end_line.substr(0, space), end_group) ||
      end_line.substr(space + 1) != hex64(fnv1a64(body)))
    return false;
  std::istringstream in(body);
  std::string line;
  if (!std::getline(in, line) || line.compare(0, 6, "group ") != 0) return false;
  rows = GroupRows{};
  std::uint64_t group = 0;
  if (!parse_count(std::string_view(line).substr(6), group) || group != end_group) return false;
  rows.group = static_cast<std::size_t>(group);
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[1] != '\t') return false;
    std::vector<std::string> cells = split_cells(line.substr(2));
    switch (line[0]) {
      case 'R':
        rows.results.push_back(std::move(cells));
        break;
      case 'S':
        rows.slits.push_back(std::move(cells));
        break;
      case 'P':
        rows.profiles.push_back(std::move(cells));
        break;
      case 'A':
        rows.pa_scan.push_back(std::move(cells));
        break;
      case 'W':
        rows.radial_tw.push_back(std::move(cells));
        break;
      case 'T': {
        if (cells.size() != 2) return false;
        char* stop = nullptr;
        const double seconds = std::strtod(cells[1].c_str(), &stop);
        if (stop == cells[1].c_str() || *stop != '\0' || !std::isfinite(seconds)) return false;
        rows.stage_seconds[cells[0]] = seconds;
        break;
      }
      default:
        return false;
    }
  }
  return true;
}

Journal::Journal(const std::filesystem::path& dir, std::uint64_t config_hash, bool resume,
                 const std::vector<JournalInput>& inputs, const Validator& validate)
    : path_(path_in(dir)) {
  std::uintmax_t keep = 0;  // bytes of the header and the sound entries
  const std::string expected = header(config_hash, inputs);
  if (resume) {
    std::error_code ec;
    if (!std::filesystem::exists(std::filesystem::symlink_status(path_, ec)))
      throw twcore::ConfigError(dir.string() + ": --resume: no .twmock-journal here, so this is not an "
                                               "interrupted twmock run: run without --resume");
    const Fd fd{open_journal(path_, O_RDONLY)};
    LineReader reader(fd.fd);
    keep = check_header(reader, expected, inputs, path_, dir);
    bool cut_short = false;  // a kill's partial entry: run again without a warning
    keep += read_entries(reader, validate, path_, damaged_, cut_short,
                         [&](GroupRows&& rows) { recovered_.push_back(std::move(rows)); });
    if (!damaged_.empty()) damaged_ += ": it and any entries after it are run again";
  }
  fd_ = open_journal(path_, O_WRONLY | O_CREAT);
  if (::ftruncate(fd_, static_cast<off_t>(keep)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0)
    throw twcore::InputError(path_.string() + ": cannot truncate the journal: " + std::strerror(errno));
  if (keep == 0) write_all(fd_, expected, path_);
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::append(const std::string& entry) { write_all(fd_, entry, path_); }

}  // namespace pipelines
