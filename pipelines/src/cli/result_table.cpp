#include "cli/result_table.hpp"

#include <fmt/format.h>

namespace pipelines::cli {

void print_result_table(std::FILE* out, const std::vector<std::string>& label_columns,
                        const std::vector<PrintedRow>& rows, bool with_truth, std::size_t max_rows,
                        std::size_t total_rows, const std::string& where) {
  std::string head;
  for (const auto& l : label_columns) head += fmt::format("{:>7} ", l);
  head += fmt::format("{:<10} {:>20} {:<30}", "method", "Omega_p +- err", "err_method");
  if (with_truth) head += fmt::format(" {:>10} {:>8}", "Omega_true", "rel_err");
  head += " status";
  std::fprintf(out, "%s\n", head.c_str());
  std::size_t printed = 0;
  for (const auto& r : rows) {
    if (printed >= max_rows) break;
    ++printed;
    std::string line;
    for (std::size_t k = 0; k < label_columns.size(); ++k)
      line += fmt::format("{:>7} ", k < r.labels.size() ? r.labels[k] : "");
    std::string value = "-";
    if (r.omega_p)
      value = r.omega_err ? fmt::format("{:.2f} +- {:.2f}", *r.omega_p, *r.omega_err)
                          : fmt::format("{:.2f} +- ?", *r.omega_p);
    line += fmt::format("{:<10} {:>20} {:<30}", r.method, value,
                        r.omega_err_method.empty() ? "-" : r.omega_err_method);
    if (with_truth)
      line += fmt::format(" {:>10} {:>8}", r.omega_true ? fmt::format("{:.2f}", *r.omega_true) : "-",
                          r.rel_error ? fmt::format("{:+.1f}%", 100.0 * *r.rel_error) : "-");
    line += " " + r.status;
    std::fprintf(out, "%s\n", line.c_str());
    if (r.status != "ok" && !r.reason.empty()) std::fprintf(out, "    reason: %s\n", r.reason.c_str());
  }
  if (total_rows > printed)
    std::fprintf(out, "... %zu more rows in %s\n", total_rows - printed, where.c_str());
}

}  // namespace pipelines::cli
