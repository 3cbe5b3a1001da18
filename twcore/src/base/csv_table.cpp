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

std::string quoted_if_needed(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

}  // namespace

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
  require<Error>(!columns_.empty(), "CsvTable: a table needs at least one column");
}

void CsvTable::add_row(std::vector<CsvValue> row) {
  if (row.size() != columns_.size()) {
    throw Error("CsvTable: row " + std::to_string(rows_.size() + 1) + " has " + std::to_string(row.size()) +
                " values but the table has " + std::to_string(columns_.size()) + " columns");
  }
  std::vector<std::string> text;
  text.reserve(row.size());
  for (const auto& value : row) text.push_back(value.text());
  rows_.push_back(std::move(text));
  cells_.push_back(std::move(row));
}

std::string CsvTable::to_string() const {
  std::string out;
  auto append_line = [&out](const std::vector<std::string>& fields) {
    for (std::size_t k = 0; k < fields.size(); ++k) {
      if (k > 0) out += ',';
      out += quoted_if_needed(fields[k]);
    }
    out += '\n';
  };
  append_line(columns_);
  for (const auto& row : rows_) append_line(row);
  return out;
}

void CsvTable::write(const std::filesystem::path& path) const { write_text_atomically(path, to_string()); }

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  // A fresh name (O_EXCL, never through a symbolic link: a link planted
  // under the temporary's name must not redirect the write), written,
  // flushed to disk, then renamed over the target.
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(path.string() + ": cannot create " + tmp.filename().string() + ": " + std::strerror(errno));
  std::size_t done = 0;
  int error = 0;
  while (done < text.size() && error == 0) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno != EINTR) error = errno;
    if (n > 0) done += static_cast<std::size_t>(n);
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    throw InputError(path.string() + ": write failed: " + std::strerror(error));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw InputError(path.string() + ": cannot rename the completed temporary file into place: " +
                     std::strerror(e));
  }
}

}  // namespace twcore
