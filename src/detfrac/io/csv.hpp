// csv.hpp — column-oriented CSV tables (history.csv, probes.csv): a header of named columns with
// units in the names, rows of full-precision numbers, written atomically.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace detfrac::io {

class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}
  void add_row(const std::vector<double>& row);  // throws std::invalid_argument on a width mismatch
  void reserve(std::size_t rows) { data_.reserve(rows * columns_.size()); }
  std::size_t rows() const { return data_.size() / std::max<std::size_t>(1, columns_.size()); }
  const std::vector<std::string>& columns() const { return columns_; }
  void write(const std::filesystem::path& path) const;
  // The rows, row by row (checkpoint/restart). set_data copies into the reserved storage, so a restarted
  // run still appends without reallocating.
  const std::vector<double>& data() const { return data_; }
  void set_data(const std::vector<double>& rows) { data_.assign(rows.begin(), rows.end()); }

 private:
  std::vector<std::string> columns_;
  std::vector<double> data_;
};

}  // namespace detfrac::io
