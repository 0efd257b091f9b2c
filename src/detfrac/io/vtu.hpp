// vtu.hpp — our own small writer of VTK XML UnstructuredGrid files (binary, appended raw data,
// UInt64 headers) and of the .pvd time-series index ParaView 5.11 opens. Libvtk would add 770 MB of
// dependencies for this. Points become VTK_VERTEX cells so every ParaView representation shows them.
// Points and fields are stored as Float32: 7 significant digits resolve 2 nm on a 20 mm tube, and the
// snapshots of a 155k-particle run stay near 10 MB each.
// Format: "VTK File Formats", VTK User's Guide (Kitware), XML section.
#pragma once
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace detfrac::io {

struct PointField {
  std::string name;
  int components = 1;            // 1 scalar, 3 vector, 6 symmetric tensor (xx yy zz xy yz xz), 9 tensor
  std::span<const double> data;  // components * points values, point-major
};

// Writes one snapshot. `points_xyz` holds 3 * n coordinates. Throws std::runtime_error on I/O failure
// or std::invalid_argument when a field's size does not match the point count.
void write_vtu(const std::filesystem::path& path, std::span<const double> points_xyz,
               const std::vector<PointField>& fields, double time_s);

class PvdSeries {
 public:
  explicit PvdSeries(std::filesystem::path path) : path_(std::move(path)) {}
  // Records a snapshot (file name relative to the .pvd) and rewrites the index, so the series can be
  // opened while a long run is still going.
  void add(double time_s, const std::string& file_name);
  // The snapshots so far (checkpoint/restart); restore() does not rewrite the index.
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  void restore(std::vector<std::pair<double, std::string>> entries) { entries_ = std::move(entries); }

 private:
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace detfrac::io
