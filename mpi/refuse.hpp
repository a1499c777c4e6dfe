#pragma once
// A problem found on some ranks refused on every rank, before any of them
// waits for a message that will not come (collective).
#include <mpi.h>

#include <stdexcept>
#include <string>

namespace aedem {

// `problem`: this rank's, empty when it found none. Every rank throws
// std::invalid_argument when any rank found one: its own problem, or
// `elsewhere` when the problem was another rank's.
inline void refuse_anywhere(MPI_Comm comm, const std::string &problem, const char *elsewhere) {
    int bad = problem.empty() ? 0 : 1, any = 0;
    MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, comm);
    if (any)
        throw std::invalid_argument(problem.empty() ? elsewhere : problem);
}

} // namespace aedem
