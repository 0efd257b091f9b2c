// checkpoint.cpp — StateArchive to and from HDF5 with the C API of HDF5 1.10 (see checkpoint.hpp).
#include "detfrac/io/checkpoint.hpp"

#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace detfrac::io {

namespace {

// Closes an HDF5 handle at scope exit.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error("checkpoint " + path.string() + ": " + what);
}

template <class T>
hid_t native_type();
template <>
hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
hid_t native_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
hid_t native_type<std::uint8_t>() {
  return H5T_NATIVE_UINT8;
}

template <class T>
void read_into(hid_t dset, hsize_t count, StateArchive& out, const std::string& name, std::size_t cols,
               const std::filesystem::path& path) {
  std::vector<T> v(count);
  if (count > 0 && H5Dread(dset, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail(path, "cannot read '" + name + "'");
  out.put(name, std::move(v), cols);
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const StateArchive& archive) {
  const std::filesystem::path temp = path.string() + ".tmp";
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by exceptions, not printed
  {
    Handle file(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.ok()) fail(temp, "cannot create the file");
    for (const auto& [name, e] : archive.entries()) {
      std::visit(
          [&](const auto& v) {
            using T = typename std::decay_t<decltype(v)>::value_type;
            const hsize_t dims[2] = {e.cols > 0 ? v.size() / e.cols : 0, e.cols};
            Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
            Handle dset(H5Dcreate2(file.get(), name.c_str(), native_type<T>(), space.get(), H5P_DEFAULT,
                                   H5P_DEFAULT, H5P_DEFAULT),
                        H5Dclose);
            if (!space.ok() || !dset.ok()) fail(temp, "cannot create dataset '" + name + "'");
            if (!v.empty() &&
                H5Dwrite(dset.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
              fail(temp, "cannot write dataset '" + name + "'");
          },
          e.data);
    }
    if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) fail(temp, "cannot flush");
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) fail(path, "cannot rename " + temp.string() + ": " + ec.message());
}

StateArchive read_checkpoint(const std::filesystem::path& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!std::filesystem::exists(path)) fail(path, "no such file");
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) fail(path, "not an HDF5 file");
  H5G_info_t info;
  if (H5Gget_info(file.get(), &info) < 0) fail(path, "cannot list its datasets");
  StateArchive out;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len =
        H5Lget_name_by_idx(file.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail(path, "cannot read a dataset name");
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(file.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(),
                       static_cast<std::size_t>(len) + 1, H5P_DEFAULT);
    Handle dset(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dset.ok()) fail(path, "cannot open '" + name + "'");
    Handle space(H5Dget_space(dset.get()), H5Sclose);
    hsize_t dims[2] = {0, 0};
    if (H5Sget_simple_extent_ndims(space.get()) != 2 ||
        H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0)
      fail(path, "'" + name + "' is not a 2D dataset");
    Handle type(H5Dget_type(dset.get()), H5Tclose);
    const H5T_class_t cls = H5Tget_class(type.get());
    const std::size_t size = H5Tget_size(type.get());
    const hsize_t count = dims[0] * dims[1];
    const auto cols = static_cast<std::size_t>(dims[1]);
    if (cls == H5T_FLOAT && size == 8)
      read_into<double>(dset.get(), count, out, name, cols, path);
    else if (cls == H5T_INTEGER && size == 8)
      read_into<std::int64_t>(dset.get(), count, out, name, cols, path);
    else if (cls == H5T_INTEGER && size == 1)
      read_into<std::uint8_t>(dset.get(), count, out, name, cols, path);
    else
      fail(path, "'" + name + "' has a type other than double, int64 or uint8");
  }
  return out;
}

}  // namespace detfrac::io
