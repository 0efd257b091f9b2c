// state_archive.hpp — the state of a run as named, typed 2D arrays (rows × columns), in memory. The solver
// classes save into it and restore from it (checkpoint/restart, DESIGN.md "io/"); io/checkpoint.* writes it
// to and reads it from an HDF5 file, so no physics class knows the file format and the format knows no
// physics.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace detfrac {

class StateArchive {
 public:
  using Array = std::variant<std::vector<double>, std::vector<std::int64_t>, std::vector<std::uint8_t>>;
  struct Entry {
    Array data;
    std::size_t cols = 1;
  };

  template <class T>
  void put(const std::string& name, std::vector<T> values, std::size_t cols = 1) {
    entries_[name] = Entry{Array(std::move(values)), cols};
  }
  void put_scalar(const std::string& name, double v) { put(name, std::vector<double>{v}); }
  void put_int(const std::string& name, std::int64_t v) { put(name, std::vector<std::int64_t>{v}); }
  // Fixed-size Eigen vectors and matrices (column-major), one row each.
  template <class M>
  void put_eigen(const std::string& name, const std::vector<M>& values) {
    constexpr auto k = static_cast<std::size_t>(M::SizeAtCompileTime);
    std::vector<double> flat(values.size() * k);
    for (std::size_t i = 0; i < values.size(); ++i)
      for (std::size_t c = 0; c < k; ++c) flat[i * k + c] = values[i].data()[c];
    put(name, std::move(flat), k);
  }
  void put_text(const std::string& name, const std::string& text) {
    put(name, std::vector<std::uint8_t>(text.begin(), text.end()));
  }

  // One call for any per-particle array: scalars (double, uint8) as one column, fixed-size Eigen types as one
  // row each. Lets a class list its arrays once for both directions (Solid::state_arrays).
  template <class T>
  void put_array(const std::string& name, const std::vector<T>& values) {
    if constexpr (std::is_arithmetic_v<T>)
      put(name, values);
    else
      put_eigen(name, values);
  }
  template <class T>
  void get_array(const std::string& name, std::vector<T>& out, std::size_t rows = kAnyRows) const {
    if constexpr (std::is_arithmetic_v<T>)
      out = get<T>(name, 1, rows);
    else
      get_eigen(name, out, rows);
  }

  bool has(const std::string& name) const { return entries_.count(name) != 0; }
  // Drops an entry (no-op if absent): how a test makes a checkpoint of an older layout.
  void erase(const std::string& name) { entries_.erase(name); }
  std::size_t columns(const std::string& name) const { return entry(name).cols; }
  // Throws std::runtime_error naming the entry when it is missing, of another type, or (with rows given)
  // of another shape.
  template <class T>
  const std::vector<T>& get(const std::string& name, std::size_t cols = 1,
                            std::size_t rows = kAnyRows) const {
    const Entry& e = entry(name);
    const auto* v = std::get_if<std::vector<T>>(&e.data);
    if (!v) throw std::runtime_error("checkpoint entry '" + name + "' has another type");
    if (e.cols != cols || (rows != kAnyRows && v->size() != rows * cols))
      throw std::runtime_error("checkpoint entry '" + name + "' has " + std::to_string(v->size() / e.cols) +
                               " x " + std::to_string(e.cols) + " values, expected " +
                               (rows == kAnyRows ? std::string("any") : std::to_string(rows)) + " x " +
                               std::to_string(cols));
    return *v;
  }
  double get_scalar(const std::string& name) const { return get<double>(name, 1, 1)[0]; }
  std::int64_t get_int(const std::string& name) const { return get<std::int64_t>(name, 1, 1)[0]; }
  template <class M>
  void get_eigen(const std::string& name, std::vector<M>& out, std::size_t rows = kAnyRows) const {
    constexpr auto k = static_cast<std::size_t>(M::SizeAtCompileTime);
    const auto& flat = get<double>(name, k, rows);
    out.resize(flat.size() / k);
    for (std::size_t i = 0; i < out.size(); ++i)
      for (std::size_t c = 0; c < k; ++c) out[i].data()[c] = flat[i * k + c];
  }
  std::string get_text(const std::string& name) const {
    const auto& b = get<std::uint8_t>(name);
    return std::string(b.begin(), b.end());
  }

  const std::map<std::string, Entry>& entries() const { return entries_; }
  static constexpr std::size_t kAnyRows = static_cast<std::size_t>(-1);

 private:
  const Entry& entry(const std::string& name) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) throw std::runtime_error("checkpoint has no entry '" + name + "'");
    return it->second;
  }
  std::map<std::string, Entry> entries_;
};

}  // namespace detfrac
