// atomic_file.hpp — every output file is written to a temporary name in the same folder and renamed
// over the final name when complete (DESIGN.md "Contracts"), so a killed run never leaves a
// half-written file under the final name.
#pragma once
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace detfrac::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path, bool binary = false);
  ~AtomicFile();  // removes the temporary if commit() was not called
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  void commit();  // flush, close, rename; throws std::runtime_error on failure

 private:
  std::filesystem::path final_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

void write_text_file(const std::filesystem::path& path, std::string_view text);

}  // namespace detfrac::io
