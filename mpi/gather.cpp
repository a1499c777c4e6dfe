#include "mpi/gather.hpp"

#include <climits>
#include <stdexcept>

namespace aedem {

void gather_doubles(MPI_Comm comm, const std::vector<double> &mine, int root, std::vector<double> &all,
                    std::vector<int> &counts, std::vector<int> &offsets) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const int count = static_cast<int>(mine.size());
    counts.resize(static_cast<std::size_t>(size));
    offsets.resize(counts.size());
    MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm);
    if (rank == root) {
        int at = 0;
        for (std::size_t r = 0; r < counts.size(); ++r) {
            offsets[r] = at;
            at += counts[r];
        }
        all.resize(static_cast<std::size_t>(at));
    }
    MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, root, comm);
}

std::vector<double> gather_checked(MPI_Comm comm, const std::vector<double> &mine, int root, std::vector<int> *counts) {
    unsigned long long n = mine.size(), total = 0;
    MPI_Allreduce(&n, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    if (total > static_cast<unsigned long long>(INT_MAX))
        throw std::length_error("gathering on one rank: " + std::to_string(total) + " values exceed one MPI message");
    std::vector<double> all;
    std::vector<int> c, offsets;
    gather_doubles(comm, mine, root, all, counts ? *counts : c, offsets);
    return all;
}

} // namespace aedem
