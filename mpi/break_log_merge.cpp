#include "mpi/break_log_merge.hpp"

#include <algorithm>
#include <climits>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace aedem {

static_assert(std::is_trivially_copyable_v<BreakRecord>, "break records travel as bytes");

std::vector<BreakRecord> merge_break_logs(MPI_Comm comm, const BreakLog &log, std::size_t from, int root) {
    int rank = 0, size = 0;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const std::size_t n = log.size() > from ? log.size() - from : 0;
    std::vector<BreakRecord> mine(n);
    for (std::size_t k = 0; k < n; ++k)
        mine[k] = log[from + k];
    // every rank learns the total before any sends: one that is too large is refused everywhere
    unsigned long long count = n, total = 0;
    MPI_Allreduce(&count, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    if (total * sizeof(BreakRecord) > static_cast<unsigned long long>(INT_MAX))
        throw std::length_error("break log merge: " + std::to_string(total) +
                                " records exceed one gather; merge more often (a shorter output interval)");
    const int bytes = static_cast<int>(n * sizeof(BreakRecord));
    std::vector<int> sizes(rank == root ? static_cast<std::size_t>(size) : 0), offsets(sizes.size());
    MPI_Gather(&bytes, 1, MPI_INT, sizes.data(), 1, MPI_INT, root, comm);
    std::vector<BreakRecord> merged;
    if (rank == root) {
        int at = 0;
        for (std::size_t r = 0; r < sizes.size(); ++r) {
            offsets[r] = at;
            at += sizes[r];
        }
        merged.resize(static_cast<std::size_t>(at) / sizeof(BreakRecord));
    }
    MPI_Gatherv(mine.data(), bytes, MPI_BYTE, merged.data(), sizes.data(), offsets.data(), MPI_BYTE, root, comm);
    std::sort(merged.begin(), merged.end(), [](const BreakRecord &a, const BreakRecord &b) {
        return a.step < b.step || (a.step == b.step && a.bond < b.bond);
    });
    return merged;
}

} // namespace aedem
