// csv.cpp — see csv.hpp.
#include "detfrac/io/csv.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "detfrac/io/atomic_file.hpp"

namespace detfrac::io {

void CsvTable::add_row(const std::vector<double>& row) {
  if (row.size() != columns_.size())
    throw std::invalid_argument(
        fmt::format("CSV row has {} values for {} columns", row.size(), columns_.size()));
  data_.insert(data_.end(), row.begin(), row.end());
}

void CsvTable::write(const std::filesystem::path& path) const {
  AtomicFile f(path);
  auto& os = f.stream();
  for (std::size_t j = 0; j < columns_.size(); ++j) os << (j ? "," : "") << columns_[j];
  os << "\n";
  const std::size_t w = columns_.size();
  std::string line;
  for (std::size_t i = 0; w && i < data_.size() / w; ++i) {
    line.clear();
    for (std::size_t j = 0; j < w; ++j) {
      if (j) line += ',';
      line += fmt::format("{:.10g}", data_[i * w + j]);
    }
    os << line << "\n";
  }
  f.commit();
}

}  // namespace detfrac::io
