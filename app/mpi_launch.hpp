#pragma once
// `mpirun -np N aedem run CASE`: the ranks of the run. A process started by
// mpirun (its environment says so) with more than one rank sets MPI up; any
// other is rank 0 of 1 and never touches MPI, so a plain `aedem run` behaves
// as it always has. Rank 0 reads the case, writes every output and prints;
// the others step their parts of the scene (mpi/) and follow its decisions
// (stop, checkpoint), which these helpers broadcast.
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/kernel.hpp"

#include <cstdint>
#include <memory>

namespace aedem {

struct Ranks {
    int rank = 0, size = 1;
    int local_size = 1; // ranks on this machine (for the default thread count)
};

// MPI_Init when started by mpirun with several ranks. Throws when this build
// has no MPI and mpirun started several ranks.
Ranks start_ranks(int &argc, char **&argv);
// This process's rank and the count (0 of 1 unless start_ranks set MPI up).
Ranks world_ranks();
// MPI_Finalize if start_ranks set MPI up.
void end_ranks();
// Rank 0's value on every rank (one rank: v itself).
int broadcast_from_root(int v);
// Every rank's value's largest.
int max_over_ranks(int v);
// The fast kernel's physics split over the ranks, the whole scene mirrored on
// rank 0 (mpi/mirrored_kernel.hpp). Collective.
// The steps the loop's recorders read particles on (mpi/mirrored_kernel.hpp:
// the mirror gathers them then); 0: that recorder is off.
struct ParticleReads {
    std::int64_t sensor_interval = 0, kinetic_interval = 0;
    double kinetic_window = 0.0;
};
// `saved`: a checkpoint's kernel state (its decomposition, if made for this many ranks).
std::unique_ptr<Kernel> make_distributed_kernel(Scene &whole, const fast::Features &features,
                                                const fast::FastOptions &options, const KernelState *saved,
                                                const ParticleReads &reads);
// Whether this build can run on several ranks.
bool mpi_built();

} // namespace aedem
