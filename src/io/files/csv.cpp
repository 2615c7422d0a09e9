// Numeric CSV reading and writing (see csv.hpp).
#include "io/files/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "io/files/file_error.hpp"
#include "io/files/text_number.hpp"

namespace frlio::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '"'))
    s.remove_prefix(1);
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '"')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> split_cells(std::string_view line, char separator) {
  std::vector<std::string_view> cells;
  size_t start = 0;
  while (true) {
    const size_t end = line.find(separator, start);
    cells.push_back(
        trim(line.substr(start, end == std::string_view::npos ? line.npos : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return cells;
}

bool is_skippable(std::string_view line) {
  const size_t first = line.find_first_not_of(" \t\r");
  return first == std::string_view::npos || line[first] == '#';
}

}  // namespace

std::optional<size_t> CsvTable::find(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  return std::nullopt;
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const auto index = find(name);
  if (!index) {
    std::string known;
    for (const auto& c : columns) known += (known.empty() ? "" : ", ") + c;
    throw std::out_of_range("CSV has no column '" + name + "' (columns: " + known + ")");
  }
  return data[*index];
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path + ": cannot open for reading: " + std::strerror(errno));
  CsvTable table;
  std::string line;
  size_t line_no = 0;
  char separator = ',';
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (is_skippable(line)) continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (!have_header) {
      if (line.find(',') == std::string::npos) {
        if (line.find(';') != std::string::npos)
          separator = ';';
        else if (line.find('\t') != std::string::npos)
          separator = '\t';
      }
      for (std::string_view cell : split_cells(line, separator)) {
        if (cell.empty()) throw FileError(where + "empty column name in header");
        if (table.find(std::string(cell))) {
          throw FileError(where + "duplicate column name '" + std::string(cell) + "'");
        }
        table.columns.emplace_back(cell);
      }
      table.data.resize(table.columns.size());
      have_header = true;
      continue;
    }
    const auto cells = split_cells(line, separator);
    if (cells.size() != table.columns.size()) {
      throw FileError(where + "expected " + std::to_string(table.columns.size()) +
                      " cells, found " + std::to_string(cells.size()));
    }
    for (size_t c = 0; c < cells.size(); ++c) {
      double value = std::numeric_limits<double>::quiet_NaN();
      if (!cells[c].empty()) {
        const auto parsed = detail::parse_double(cells[c]);
        if (!parsed) {
          throw FileError(where + "column '" + table.columns[c] + "': not a number '" +
                          std::string(cells[c]) + "'");
        }
        value = *parsed;
      }
      table.data[c].push_back(value);
    }
  }
  if (!have_header) throw FileError(path + ": no header row (empty file)");
  return table;
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), columns_(columns.size()) {
  if (columns.empty()) throw std::invalid_argument("CsvWriter: no columns for " + path);
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr)
    throw FileError(path + ": cannot open for writing: " + std::strerror(errno));
  for (size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) std::fputc(',', file_);
    std::fputs(columns[i].c_str(), file_);
  }
  std::fputc('\n', file_);
}

CsvWriter::~CsvWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void CsvWriter::write_row(std::span<const double> values) {
  if (values.size() != columns_) {
    throw std::invalid_argument("CsvWriter(" + path_ + "): row has " +
                                std::to_string(values.size()) + " values, header has " +
                                std::to_string(columns_));
  }
  if (file_ == nullptr) throw FileError(path_ + ": write after close");
  for (size_t i = 0; i < values.size(); ++i) {
    if (i > 0) std::fputc(',', file_);
    if (std::isnan(values[i])) {
      std::fputs("nan", file_);
    } else {
      std::fprintf(file_, "%.17g", values[i]);
    }
  }
  std::fputc('\n', file_);
}

void CsvWriter::close() {
  if (file_ == nullptr) return;
  const bool failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw FileError(path_ + ": write failed (disk full?)");
}

void write_csv(const std::string& path, const CsvTable& table) {
  if (table.data.size() != table.columns.size()) {
    throw std::invalid_argument("write_csv: " + std::to_string(table.columns.size()) +
                                " names but " + std::to_string(table.data.size()) + " columns");
  }
  const size_t rows = table.rows();
  for (const auto& column : table.data) {
    if (column.size() != rows) throw std::invalid_argument("write_csv: columns of unequal length");
  }
  CsvWriter writer(path, table.columns);
  std::vector<double> row(table.columns.size());
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < row.size(); ++c) row[c] = table.data[c][r];
    writer.write_row(row);
  }
  writer.close();
}

}  // namespace frlio::io
