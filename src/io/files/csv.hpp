// Small numeric CSV tables: a header row of column names, then numeric rows. Hand-written (the
// Debian CSV libraries are either header-heavy or string-only).
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace frlio::io {

/// A numeric table stored column-major. Empty cells and "nan" read as NaN.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  ///< data[c][r]

  [[nodiscard]] size_t rows() const { return data.empty() ? 0 : data.front().size(); }
  /// Index of a column by exact name, or nullopt.
  [[nodiscard]] std::optional<size_t> find(const std::string& name) const;
  [[nodiscard]] bool has(const std::string& name) const { return find(name).has_value(); }
  /// Values of a column; throws std::out_of_range naming the column and the ones that exist.
  [[nodiscard]] const std::vector<double>& column(const std::string& name) const;
};

/// Reads a CSV with a header row. Separator ',' (also accepts ';' or tabs when the header uses
/// them); lines starting with '#' and blank lines are skipped; header names are trimmed.
/// Throws FileError "path:line: problem" on a row with the wrong number of cells or a cell that is
/// not a number, and on a missing or duplicate header name.
CsvTable read_csv(const std::string& path);

/// Streaming CSV writer: header on construction, one row per call, 17 significant digits.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& columns);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Appends one row; throws std::invalid_argument when the size differs from the header.
  void write_row(std::span<const double> values);
  void write_row(std::initializer_list<double> values) {
    write_row(std::span<const double>(values.begin(), values.size()));
  }
  /// Flushes and closes; throws FileError if a write failed. Idempotent.
  void close();
  [[nodiscard]] size_t columns() const { return columns_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  size_t columns_ = 0;
};

/// Writes a whole table (columns of equal length; throws std::invalid_argument otherwise).
void write_csv(const std::string& path, const CsvTable& table);

}  // namespace frlio::io
