#include "dist/gather.hpp"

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

} // namespace aedem
