#pragma once
// A run stops before the disk is full, not when a write fails: HDF5 cannot
// be trusted to leave a file readable after a failed flush, and a checkpoint
// needs room too. The reserve is what the next checkpoints and samples take,
// learned from the sizes the run has written so far.
#include <cstdint>
#include <string>

namespace aedem {

// Bytes this process may still write on the file system holding `folder`.
std::uint64_t free_bytes(const std::string &folder);

class DiskReserve {
  public:
    // `checkpoint_estimate`: bytes of a checkpoint before the first is written.
    DiskReserve(std::string folder, std::uint64_t checkpoint_estimate);
    // After each flush of results.h5 (its size now) and each checkpoint.
    void results_written(std::uint64_t results_bytes);
    void checkpoint_written(std::uint64_t checkpoint_bytes);
    // Two checkpoints (the new one is written beside the old), eight samples' growth and 1 MiB.
    std::uint64_t reserve() const;
    // True when the free space fell below the reserve (checked by the last call).
    bool low() const { return low_; }
    std::uint64_t last_free() const { return free_; }
    // Throws H5Error (exit 5) when the folder lacks the reserve; `what` says for what.
    void require(const std::string &what);

  private:
    void check();
    std::string folder_;
    std::uint64_t checkpoint_ = 0, growth_ = 0, last_results_ = 0, free_ = 0;
    bool low_ = false;
};

} // namespace aedem
