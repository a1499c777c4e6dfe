#include "app/disk_space.hpp"

#include "io/h5_writer.hpp"

#include <fmt/format.h>

#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>

namespace aedem {

std::uint64_t free_bytes(const std::string &folder) {
    struct statvfs v {};
    if (statvfs(folder.c_str(), &v) != 0)
        return std::numeric_limits<std::uint64_t>::max(); // unknown: never stop for it
    return static_cast<std::uint64_t>(v.f_bavail) * static_cast<std::uint64_t>(v.f_frsize);
}

DiskReserve::DiskReserve(std::string folder, std::uint64_t checkpoint_estimate)
    : folder_(std::move(folder)), checkpoint_(checkpoint_estimate) {}

std::uint64_t DiskReserve::reserve() const {
    return 2 * checkpoint_ + 8 * growth_ + (std::uint64_t(1) << 20);
}

void DiskReserve::check() {
    free_ = free_bytes(folder_);
    low_ = free_ < reserve();
}

void DiskReserve::results_written(std::uint64_t bytes) {
    if (last_results_ > 0 && bytes > last_results_)
        growth_ = std::max(growth_, bytes - last_results_);
    last_results_ = bytes;
    check();
}

void DiskReserve::checkpoint_written(std::uint64_t bytes) {
    checkpoint_ = std::max(checkpoint_, bytes);
    check();
}

void DiskReserve::require(const std::string &what) {
    check();
    if (low_)
        throw H5Error(fmt::format("{}: {:.2f} MB free on its disk, {} needs at least {:.2f} MB; free some space",
                                  folder_, static_cast<double>(free_) / 1e6, what,
                                  static_cast<double>(reserve()) / 1e6));
}

} // namespace aedem
