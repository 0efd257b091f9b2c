// test_io.cpp — atomic files and CSV tables (the VTU is read back by an independent Python reader in
// tests/python/test_vtu_reader.py).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "detfrac/io/atomic_file.hpp"
#include "detfrac/io/csv.hpp"

namespace fs = std::filesystem;

TEST(AtomicFile, UncommittedLeavesTheOldFile) {
  const fs::path dir = fs::temp_directory_path() / "detfrac_atomic_test";
  fs::create_directories(dir);
  detfrac::io::write_text_file(dir / "a.txt", "old");
  {
    detfrac::io::AtomicFile f(dir / "a.txt");
    f.stream() << "half-written";
    // destroyed without commit(): a killed or failed writer
  }
  std::ifstream in(dir / "a.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "old");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u) << "the temporary file was left behind";
  fs::remove_all(dir);
}

TEST(Csv, HeaderRowsAndWidthCheck) {
  detfrac::io::CsvTable t({"time_s", "a"});
  t.add_row({0.0, 1.5});
  t.add_row({1e-6, -2.0});
  EXPECT_THROW(t.add_row({1.0}), std::invalid_argument);
  const fs::path p = fs::temp_directory_path() / "detfrac_csv_test.csv";
  t.write(p);
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "time_s,a\n0,1.5\n1e-06,-2\n");
  fs::remove(p);
}
