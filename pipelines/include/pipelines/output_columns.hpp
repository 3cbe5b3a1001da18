#pragma once
// What each column of twmock's tables holds: its datatype, unit and
// description, listed once (output_columns.cpp) for every table a campaign
// or `twmock measure` writes, as docs/OUTPUTS.md describes them
// (tests/python/test_display.py checks the two agree). The ECSV writer
// (output.table_format: ecsv) puts them in each file's header, and the
// Python module's to_table() takes its units from here.
#include <span>
#include <string>
#include <vector>

#include "twcore/csv_table.hpp"

namespace pipelines {

// table: "results", "slits", "profiles", "pa_scan", "radial_tw", or "task"
// (every table's task columns); datatype: int64, float64 or string; unit:
// astropy.units text ("km / (kpc s)"), "" without one (counts, text, the
// map's flux unit).
struct OutputColumn {
  const char* table;
  const char* name;
  const char* datatype;
  const char* unit;
  const char* description;
};

// Every entry, in docs/OUTPUTS.md's order.
std::span<const OutputColumn> output_columns();

// The spec of column `name` of table `table` (a file's stem: "results"):
// the table's entry, else a task column's, else a swept config key's (its
// schema unit and help), else a string column without unit or description.
twcore::ColumnSpec column_spec(const std::string& table, const std::string& name);

// The ECSV header of table `table` with these columns (twcore::ecsv_header).
std::string ecsv_header(const std::string& table, const std::vector<std::string>& columns);

// `stem`'s file in `format` with its preamble (empty for csv).
struct TableFile {
  std::string name, preamble;
};
TableFile table_file(const std::string& stem, const std::vector<std::string>& columns,
                     twcore::TableFormat format);

}  // namespace pipelines
