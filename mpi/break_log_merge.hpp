#pragma once
// The break logs of all ranks as one: each rank's records since `from`,
// gathered on `root` and put in (step, bond id) order, the order a one-rank
// run's log has (its breaks step by step, a step's sorted by bond id), so
// the merged log, and the AE events made from it, do not depend on the
// decomposition. A bond breaks once, so the order is strict.
#include "core/break_log.hpp"

#include <mpi.h>

#include <cstddef>
#include <vector>

namespace aedem {

// On `root` the merged records; on the other ranks an empty vector.
// Collective: every rank of `comm` calls it.
std::vector<BreakRecord> merge_break_logs(MPI_Comm comm, const BreakLog &log, std::size_t from, int root);

} // namespace aedem
