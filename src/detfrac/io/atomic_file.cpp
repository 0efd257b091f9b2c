// atomic_file.cpp — see atomic_file.hpp.
#include "detfrac/io/atomic_file.hpp"

#include <unistd.h>

#include <stdexcept>

namespace detfrac::io {

namespace {
// ".name.tmp<pid>" beside the final file, so the rename stays on one file system.
std::filesystem::path temp_name(const std::filesystem::path& final_path) {
  std::string name = ".";
  name += final_path.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  return final_path.parent_path() / name;
}
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path final_path, bool binary)
    : final_(std::move(final_path)), temp_(temp_name(final_)) {
  out_.open(temp_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + temp_.string());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw std::runtime_error("write failed: " + temp_.string());
  out_.close();
  std::filesystem::rename(temp_, final_);
  committed_ = true;
}

void write_text_file(const std::filesystem::path& path, std::string_view text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

}  // namespace detfrac::io
