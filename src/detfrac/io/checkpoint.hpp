// checkpoint.hpp — checkpoint files for restartable long runs (DESIGN.md "io/": checkpoint/restart, HDF5).
// A StateArchive (core/state_archive.hpp) becomes one HDF5 file: every entry a 2D dataset (rows × columns)
// of IEEE doubles, 64-bit integers or bytes at the root, named like the entry ("solid.x"). The file is
// written under a temporary name and renamed (like every output, io/atomic_file.hpp), so a run killed while
// writing keeps its previous checkpoint. h5dump and h5py read it directly.
#pragma once
#include <filesystem>

#include "detfrac/core/state_archive.hpp"

namespace detfrac::io {

// Throws std::runtime_error naming the file on any HDF5 failure.
void write_checkpoint(const std::filesystem::path& path, const StateArchive& archive);
StateArchive read_checkpoint(const std::filesystem::path& path);

}  // namespace detfrac::io
