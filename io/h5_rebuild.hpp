#pragma once
// Resuming a run starts from a results.h5 its run may have been killed in the
// middle of writing. Cutting the columns back in place asks HDF5 to rewrite
// chunks and indices that the kill may have left half-written; instead the
// file is written anew from what it holds: every group, dataset and attribute
// copied, each column cut to the rows the checkpoint recorded and checked
// against the checkpoint's digest of them, then renamed over the old file.
// A kill during the rebuild leaves the old file as it was. It needs free disk
// space for one more copy of the file, checked before it starts.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

namespace aedem {

// What a checkpoint records of a results.h5 column: its rows and their digest
// (io/row_digest.hpp). Checkpoints written before digests existed have none.
struct ColumnMark {
    std::size_t rows = 0;
    std::uint64_t digest = 0;
    bool digest_known = true;
};
using ColumnMarks = std::map<std::string, ColumnMark>;

// Rewrites the HDF5 file at `path` with every column named in `marks` cut to
// its rows. A column whose kept rows HDF5 cannot read with its chunk checksums
// is read again without them and kept when its digest matches the mark;
// anything else unreadable, or a digest that differs, throws H5Error naming
// the dataset, and the file at `path` is left untouched.
void rebuild_cut_back(const std::string &path, const ColumnMarks &marks);

} // namespace aedem
