#include "gcm/analysis/report.hpp"

#include <fmt/format.h>

#include "gcm/core/atomic_file.hpp"
#include "gcm/core/error.hpp"

namespace gcm::analysis {

void write_report(const Report& report, const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    throw IoError(
        fmt::format("{}: cannot create the output directory ({})", dir.string(), error.message()));
  }
  write_file_atomically(dir / "report.json", report_json(report));
  write_file_atomically(dir / "tables.md", tables_markdown(report));
  write_file_atomically(dir / "tables.tex", tables_latex(report));
}

}  // namespace gcm::analysis
