// `rayform report`: every variant against the exact reference, per primitive and suite family,
// with run time beside error, as Markdown, JSON and plots.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rayform::cases {

struct ReportOptions {
  std::vector<std::string> families;  ///< built-in families, or empty when `file` is given
  std::string file;                   ///< a JSON-lines file of the user's own cases
  std::size_t cases = 1000;           ///< cases per primitive and family
  std::uint64_t seed = 1;
  std::string out = "report";  ///< directory for report.md, report.json and the plots
};

/// Runs the report and writes its files (each written to a temporary name and renamed, so an
/// interrupted run leaves complete files or none). Returns the process exit status: 0, or 130
/// when interrupted by SIGINT.
int run_report(const ReportOptions& options);

}  // namespace rayform::cases
