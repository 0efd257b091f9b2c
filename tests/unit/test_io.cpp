// test_io.cpp — atomic files, CSV tables and HDF5 checkpoints (the VTU is read back by an independent Python
// reader in tests/python/test_vtu_reader.py). A checkpoint must give back every value bit for bit (restarts
// are exact, tests/cli/test_restart.sh), including ±inf and NaN, and refuse what it does not hold.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "detfrac/core/state_archive.hpp"
#include "detfrac/io/atomic_file.hpp"
#include "detfrac/io/checkpoint.hpp"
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

TEST(Checkpoint, RoundTripIsBitExactAndRefusesWhatItLacks) {
  const fs::path dir = fs::temp_directory_path() / "detfrac_checkpoint_test";
  fs::create_directories(dir);
  detfrac::StateArchive a;
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> d{0.1, -1e-300, inf, -inf, std::nextafter(1.0, 2.0)};
  a.put("solid.d", d);
  a.put("fracture.i", std::vector<std::int64_t>{-3, 0, std::numeric_limits<std::int64_t>::max()}, 3);
  a.put("fracture.alive", std::vector<std::uint8_t>{0, 1, 255});
  a.put("empty", std::vector<double>{}, 3);
  std::vector<Eigen::Matrix3d> F{Eigen::Matrix3d::Random(), Eigen::Matrix3d::Identity()};
  a.put_eigen("solid.F", F);
  a.put_text("run.toml", "[case]\nname = \"x\"\n");
  a.put("nan", std::vector<double>{std::nan("")});
  detfrac::io::write_checkpoint(dir / "c.h5", a);
  EXPECT_FALSE(fs::exists(dir / "c.h5.tmp"));
  const auto b = detfrac::io::read_checkpoint(dir / "c.h5");
  EXPECT_EQ(b.entries().size(), a.entries().size());
  const auto& db = b.get<double>("solid.d", 1, 5);
  for (std::size_t k = 0; k < d.size(); ++k)
    EXPECT_EQ(std::memcmp(&db[k], &d[k], sizeof(double)), 0) << "entry " << k;
  EXPECT_EQ(b.get<std::int64_t>("fracture.i", 3, 1)[2], std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(b.get<std::uint8_t>("fracture.alive")[2], 255);
  EXPECT_TRUE(b.get<double>("empty", 3).empty());
  std::vector<Eigen::Matrix3d> G;
  b.get_eigen("solid.F", G, 2);
  EXPECT_EQ(G[0], F[0]);
  EXPECT_EQ(b.get_text("run.toml"), "[case]\nname = \"x\"\n");
  EXPECT_TRUE(std::isnan(b.get_scalar("nan")));
  // What it does not hold, or holds in another shape or type, is an error naming the entry.
  auto message = [&](auto&& f) {
    try {
      f();
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { b.get<double>("solid.x"); }).find("'solid.x'"), std::string::npos);
  EXPECT_NE(message([&] { b.get<double>("solid.d", 1, 4); }).find("expected 4 x 1"), std::string::npos);
  EXPECT_NE(message([&] { b.get<std::int64_t>("solid.d"); }).find("another type"), std::string::npos);
  EXPECT_NE(message([&] { detfrac::io::read_checkpoint(dir / "none.h5"); }).find("no such file"),
            std::string::npos);
  detfrac::io::write_text_file(dir / "junk.h5", "not hdf5");
  EXPECT_NE(message([&] { detfrac::io::read_checkpoint(dir / "junk.h5"); }).find("not an HDF5 file"),
            std::string::npos);
  fs::remove_all(dir);
}
