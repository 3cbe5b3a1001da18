#pragma once
// The results table `twmock run` and `twmock measure` print: one line per
// row with Omega_p +- omega_err (and how the error was obtained), and the
// reason of a flagged or undefined row on the line below it.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace pipelines::cli {

struct PrintedRow {
  std::vector<std::string> labels;  // one cell per label column (e.g. phi_bar, incl)
  std::string method;
  std::optional<double> omega_p, omega_err;
  std::string omega_err_method;
  std::optional<double> omega_true, rel_error;
  std::string status, reason;
};

// label_columns: headers of PrintedRow::labels. with_truth: print Omega_true
// and the relative error. At most max_rows rows; the number left out is said.
void print_result_table(std::FILE* out, const std::vector<std::string>& label_columns,
                        const std::vector<PrintedRow>& rows, bool with_truth, std::size_t max_rows,
                        std::size_t total_rows, const std::string& where);

}  // namespace pipelines::cli
