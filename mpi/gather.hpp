#pragma once
// Every rank's values gathered on one rank, in rank order.
#include <mpi.h>

#include <string>
#include <vector>

namespace aedem {

// `mine` from every rank of `comm` into `all` on `root` (left alone on the
// others). `counts` and `offsets` are scratch: a caller that gathers every
// step keeps them, and `all`, so the step allocates nothing. The caller makes
// sure the total fits one MPI message (2^31 values).
void gather_doubles(MPI_Comm comm, const std::vector<double> &mine, int root, std::vector<double> &all,
                    std::vector<int> &counts, std::vector<int> &offsets);

// The same for a gather made once in a while (the whole scene, the ranks'
// states), checked first: one too large for an MPI message is refused on
// every rank (std::length_error). `counts` holds each rank's count on root.
std::vector<double> gather_checked(MPI_Comm comm, const std::vector<double> &mine, int root,
                                   std::vector<int> *counts = nullptr);

} // namespace aedem
