// vtu.cpp — see vtu.hpp.
#include "detfrac/io/vtu.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "detfrac/io/atomic_file.hpp"

namespace detfrac::io {
namespace {

struct Block {
  std::string xml_head;  // DataArray opening with everything but the offset
  std::vector<char> bytes;
};

template <class T>
Block make_block(const std::string& type, const std::string& name, int components, const T* data,
                 std::size_t count) {
  Block b;
  b.xml_head = fmt::format(R"(<DataArray type="{}" Name="{}" NumberOfComponents="{}" format="appended")",
                           type, name, components);
  const std::uint64_t nbytes = count * sizeof(T);
  b.bytes.resize(sizeof(nbytes) + nbytes);
  std::memcpy(b.bytes.data(), &nbytes, sizeof(nbytes));
  if (nbytes) std::memcpy(b.bytes.data() + sizeof(nbytes), data, nbytes);
  return b;
}

}  // namespace

void write_vtu(const std::filesystem::path& path, std::span<const double> points_xyz,
               const std::vector<PointField>& fields, double time_s) {
  static_assert(std::endian::native == std::endian::little, "the VTU writer declares LittleEndian");
  if (points_xyz.size() % 3 != 0) throw std::invalid_argument("write_vtu: point array is not 3 * n");
  const std::size_t n = points_xyz.size() / 3;
  std::vector<Block> point_data;
  for (const auto& f : fields) {
    if (f.data.size() != n * static_cast<std::size_t>(f.components))
      throw std::invalid_argument(
          fmt::format("write_vtu: field {} has {} values for {} points x {} components", f.name,
                      f.data.size(), n, f.components));
    const std::vector<float> single(f.data.begin(), f.data.end());
    point_data.push_back(make_block("Float32", f.name, f.components, single.data(), single.size()));
  }
  const std::vector<float> pts_single(points_xyz.begin(), points_xyz.end());
  Block pts = make_block("Float32", "Points", 3, pts_single.data(), pts_single.size());
  std::vector<std::int64_t> conn(n), offs(n);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::size_t i = 0; i < n; ++i) {
    conn[i] = static_cast<std::int64_t>(i);
    offs[i] = static_cast<std::int64_t>(i + 1);
  }
  Block bc = make_block("Int64", "connectivity", 1, conn.data(), n);
  Block bo = make_block("Int64", "offsets", 1, offs.data(), n);
  Block bt = make_block("UInt8", "types", 1, types.data(), n);
  Block btime = make_block("Float64", "TimeValue", 1, &time_s, 1);

  std::uint64_t offset = 0;
  auto head = [&](Block& b) {
    std::string s = fmt::format(R"({} offset="{}"/>)", b.xml_head, offset);
    offset += b.bytes.size();
    return s;
  };
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml +=
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n";
  xml += "<UnstructuredGrid>\n<FieldData>\n";
  xml += head(btime) + "\n";
  xml += "</FieldData>\n";
  xml += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  // Offsets accumulate in call order, so each head() is its own statement (operand order of + is
  // unspecified).
  xml += "<PointData>\n";
  for (auto& b : point_data) xml += head(b) + "\n";
  xml += "</PointData>\n<Points>\n";
  xml += head(pts);
  xml += "\n</Points>\n<Cells>\n";
  for (Block* b : {&bc, &bo, &bt}) xml += head(*b) + "\n";
  xml += "</Cells>\n";
  xml += "</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";

  AtomicFile f(path, true);
  auto& os = f.stream();
  os.write(xml.data(), static_cast<std::streamsize>(xml.size()));
  os.write(btime.bytes.data(), static_cast<std::streamsize>(btime.bytes.size()));
  for (auto& b : point_data) os.write(b.bytes.data(), static_cast<std::streamsize>(b.bytes.size()));
  for (Block* b : {&pts, &bc, &bo, &bt})
    os.write(b->bytes.data(), static_cast<std::streamsize>(b->bytes.size()));
  const std::string tail = "\n</AppendedData>\n</VTKFile>\n";
  os.write(tail.data(), static_cast<std::streamsize>(tail.size()));
  f.commit();
}

void PvdSeries::add(double time_s, const std::string& file_name) {
  entries_.emplace_back(time_s, file_name);
  std::string xml =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
      "byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& [t, name] : entries_)
    xml += fmt::format("  <DataSet timestep=\"{:.9g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, name);
  xml += "</Collection>\n</VTKFile>\n";
  write_text_file(path_, xml);
}

}  // namespace detfrac::io
