#include "twcore/csv_table.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "twcore/error.hpp"

namespace twcore {

namespace {

// One CSV line: the fields quoted where they need it (RFC 4180), '\n' ended.
void append_line(std::string& out, const std::vector<std::string>& fields) {
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k > 0) out += ',';
    const std::string& text = fields[k];
    if (text.find_first_of(",\"\n\r") == std::string::npos) {
      out += text;
      continue;
    }
    out += '"';
    for (const char c : text) {
      if (c == '"') out += '"';
      out += c;
    }
    out += '"';
  }
  out += '\n';
}

// The checks CsvTable and CsvWriter share.
void require_columns(std::size_t n_columns) {
  require<Error>(n_columns > 0, "CsvTable: a table needs at least one column");
}

std::string row_size_error(std::size_t row, std::size_t n_values, std::size_t n_columns) {
  return "CsvTable: row " + std::to_string(row) + " has " + std::to_string(n_values) +
         " values but the table has " + std::to_string(n_columns) + " columns";
}

// A YAML double-quoted scalar (YAML 1.2, Sect. 7.3.1): backslash and quote
// escaped, control characters as \xNN; everything else as it is (UTF-8).
std::string yaml_quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

std::string table_file_name(std::string_view stem, TableFormat format) {
  return std::string(stem) + (format == TableFormat::ecsv ? ".ecsv" : ".csv");
}

std::string ecsv_header(const std::vector<ColumnSpec>& columns) {
  require_columns(columns.size());
  // APE 6: the version line, the YAML document start, then the header; the
  // column list in the order of the CSV header line that follows it.
  std::string out = "# %ECSV 1.0\n# ---\n# delimiter: ','\n# datatype:\n";
  for (const ColumnSpec& c : columns) {
    require<Error>(!c.name.empty() && !c.datatype.empty(),
                   "ecsv_header: a column without a name or datatype");
    out += "# - {name: " + yaml_quote(c.name);
    if (!c.unit.empty()) out += ", unit: " + yaml_quote(c.unit);
    out += ", datatype: " + c.datatype;
    if (!c.description.empty()) out += ", description: " + yaml_quote(c.description);
    out += "}\n";
  }
  return out;
}

std::string format_number(double value, const std::string& what, Digits digits) {
  if (!std::isfinite(value)) {
    throw NumericalError(what +
                         ": non-finite number cannot be written to a table (leave it empty "
                         "and give a reason)");
  }
  char buffer[64];
  if (digits == Digits::config) {
    std::snprintf(buffer, sizeof buffer, "%.12g", value);
    const std::string text(buffer);
    return text == "-0" ? "0" : text;
  }
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (result.ec != std::errc()) throw NumericalError(what + ": number formatting failed");
  return std::string(buffer, result.ptr);
}

std::string CsvValue::text() const {
  if (std::holds_alternative<std::monostate>(value_)) return {};
  if (const auto* s = std::get_if<std::string>(&value_)) return *s;
  if (const auto* d = std::get_if<double>(&value_)) return format_number(*d);
  return std::to_string(std::get<long long>(value_));
}

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {
  require_columns(columns_.size());
}

void CsvTable::add_row(std::vector<CsvValue> row) {
  if (row.size() != columns_.size())
    throw Error(row_size_error(rows_.size() + 1, row.size(), columns_.size()));
  std::vector<std::string> text;
  text.reserve(row.size());
  for (const auto& value : row) text.push_back(value.text());
  rows_.push_back(std::move(text));
  cells_.push_back(std::move(row));
}

std::string CsvTable::to_string(std::string_view preamble) const {
  std::string out(preamble);
  append_line(out, columns_);
  for (const auto& row : rows_) append_line(out, row);
  return out;
}

void CsvTable::write(const std::filesystem::path& path, std::string_view preamble) const {
  write_text_atomically(path, to_string(preamble));
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile file(path);
  file.append(text);
  file.commit();
}

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  // A fresh name (O_EXCL, never through a symbolic link: a link planted
  // under the temporary's name must not redirect the write), written,
  // flushed to disk, then renamed over the target.
  static std::atomic<unsigned> counter{0};
  tmp_ = path_;
  tmp_ += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(path_.string() + ": cannot create " + tmp_.filename().string() + ": " +
                     std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {  // not committed: nothing half-written is left
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::append(std::string_view text) {
  constexpr std::size_t buffer_bytes = std::size_t{1} << 20;
  if (buffer_.size() + text.size() < buffer_bytes) {
    buffer_.append(text);
    return;
  }
  flush();
  write_all(text);  // a large piece goes to the file as it is, not copied
}

void AtomicFile::flush() {
  write_all(buffer_);
  buffer_.clear();
}

void AtomicFile::write_all(std::string_view text) {
  std::size_t done = 0;
  int error = 0;
  while (done < text.size() && error == 0) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno != EINTR) error = errno;
    if (n > 0) done += static_cast<std::size_t>(n);
  }
  if (error != 0) throw InputError(path_.string() + ": write failed: " + std::strerror(error));
}

void AtomicFile::commit() {
  require<Error>(fd_ >= 0, "AtomicFile: committed twice");
  flush();
  int error = ::fsync(fd_) != 0 ? errno : 0;
  if (::close(fd_) != 0 && error == 0) error = errno;
  fd_ = -1;
  if (error != 0) {
    ::unlink(tmp_.c_str());
    throw InputError(path_.string() + ": write failed: " + std::strerror(error));
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp_.c_str());
    throw InputError(path_.string() + ": cannot rename the completed temporary file into place: " +
                     std::strerror(e));
  }
}

CsvWriter::CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns,
                     std::string_view preamble)
    : file_(path), n_columns_(columns.size()) {
  require_columns(columns.size());
  std::string line(preamble);
  append_line(line, columns);
  file_.append(line);
}

void CsvWriter::add_row(const std::vector<std::string>& cells) {
  ++n_rows_;
  if (cells.size() != n_columns_) throw Error(row_size_error(n_rows_, cells.size(), n_columns_));
  std::string line;
  append_line(line, cells);
  file_.append(line);
}

}  // namespace twcore
