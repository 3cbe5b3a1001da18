#pragma once
// A small CSV table writer shared by twcore and pipelines (results.csv,
// slits.csv), optionally as ECSV (a CSV body under a YAML header). Numbers are printed with the shortest
// representation that round-trips (std::to_chars); a missing value is an empty field, never "nan" (say why in
// a reason column). Strings are quoted when they need it (RFC 4180).
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "twcore/enum_names.hpp"

namespace twcore {

// How a table is written: csv (RFC 4180, a header line and rows) or ecsv,
// the Enhanced Character Separated Values format 1.0 (astropy APE 6,
// "ECSV: Enhanced Character Separated Values", Aldcroft 2014,
// github.com/astropy/astropy-APEs APE6.rst): the same comma-delimited
// lines under a YAML header in '# ' comment lines that gives each column's
// datatype, unit and description, so that astropy.table.Table.read gives
// a table with units. An empty field is a missing value in both (ECSV:
// astropy reads it as masked).
enum class TableFormat { csv, ecsv };
inline constexpr EnumName<TableFormat> table_format_names[] = {{"csv", TableFormat::csv},
                                                               {"ecsv", TableFormat::ecsv}};
constexpr std::span<const EnumName<TableFormat>> enum_names(TableFormat) { return table_format_names; }

// "results" -> "results.csv" or "results.ecsv".
std::string table_file_name(std::string_view stem, TableFormat format);

// One column of an ECSV header. datatype: an APE 6 type (int64, float64,
// string, ...); unit: text astropy.units parses ("km/s/kpc"), empty when the
// column has none.
struct ColumnSpec {
  std::string name, datatype, unit, description;
};

// The ECSV 1.0 header of a comma-delimited table with these columns, in
// order: "# %ECSV 1.0", "# ---", then the YAML lines (delimiter, datatype
// list), each "# "-prefixed and '\n'-ended. Prepended to the CSV text
// (CsvTable::to_string, CsvWriter), it makes the file ECSV.
std::string ecsv_header(const std::vector<ColumnSpec>& columns);

// One cell: empty, text, an integer or a floating-point number.
class CsvValue {
 public:
  CsvValue() = default;
  CsvValue(std::nullopt_t) {}
  CsvValue(const char* text) : value_(std::string(text)) {}
  CsvValue(std::string text) : value_(std::move(text)) {}
  CsvValue(double number) : value_(number) {}
  CsvValue(int number) : value_(static_cast<long long>(number)) {}
  CsvValue(long long number) : value_(number) {}
  CsvValue(std::size_t number) : value_(static_cast<long long>(number)) {}
  CsvValue(bool flag) : value_(static_cast<long long>(flag ? 1 : 0)) {}
  CsvValue(const std::optional<double>& number) {
    if (number) value_ = *number;
  }

  // The cell's text, unquoted: throws NumericalError for a non-finite number.
  std::string text() const;

  using Value = std::variant<std::monostate, std::string, double, long long>;
  // The typed cell (for callers that want numbers, not text: the Python module).
  const Value& value() const { return value_; }

 private:
  Value value_;
};

// How many digits a number's text keeps. shortest: the shortest text that
// reads back as the same double (std::to_chars), for measured values.
// config: 12 significant digits ("%.12g", -0 written as 0), the canonical
// text of config values (sweep labels, task hashes, resolved_config.yaml,
// the parameter columns of results.csv), so that 0.4 * 3 prints as 1.2.
enum class Digits { shortest, config };

// The one number formatter of twmock's text outputs. Throws NumericalError
// naming `what` if the value is NaN or infinite (leave the cell empty and
// give a reason instead).
std::string format_number(double value, const std::string& what = "value", Digits digits = Digits::shortest);
inline std::string format_number(double value, Digits digits) { return format_number(value, "value", digits); }

class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns);

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t n_rows() const { return rows_.size(); }
  // The cells of each row as text, unquoted (quoting happens in to_string).
  const std::vector<std::vector<std::string>>& rows() const { return rows_; }
  // The same cells, typed as they were added.
  const std::vector<std::vector<CsvValue>>& cells() const { return cells_; }

  // Appends a row; throws Error if it has not one value per column.
  void add_row(std::vector<CsvValue> row);

  // The whole table, header line first, '\n' line ends; `preamble` (an
  // ECSV header) before it.
  std::string to_string(std::string_view preamble = {}) const;

  // Writes to `path` through a temporary file in the same directory, renamed
  // when complete; throws InputError naming the path if it cannot.
  void write(const std::filesystem::path& path, std::string_view preamble = {}) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::vector<CsvValue>> cells_;
};

// Writes `text` to `path` atomically (temporary name in the same directory,
// then rename); throws InputError naming the path on failure.
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

// A file written in pieces under a temporary name in its directory (never
// through a symbolic link) and renamed over `path` by commit(); removed if
// never committed. Throws InputError naming `path` on failure.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void append(std::string_view text);  // buffered up to 1 MB
  void commit();                       // flush, fsync, rename

 private:
  void flush();
  void write_all(std::string_view text);
  std::filesystem::path path_, tmp_;
  int fd_ = -1;
  std::string buffer_;
};

// A CSV table written row by row as CsvTable::write would write it, without
// holding the table: for campaign outputs that hold their rows already.
class CsvWriter {
 public:
  // `preamble` (an ECSV header, or nothing) goes before the header line.
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns,
            std::string_view preamble = {});
  // One row of unquoted text cells; throws Error if it has not one per column.
  void add_row(const std::vector<std::string>& cells);
  void commit() { file_.commit(); }

 private:
  AtomicFile file_;
  std::size_t n_columns_;
  std::size_t n_rows_ = 0;
};

}  // namespace twcore
