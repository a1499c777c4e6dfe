#include "app/mpi_launch.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#ifdef AEDEM_HAVE_MPI
#include "mpi/mirrored_kernel.hpp"

#include <mpi.h>
#endif

namespace aedem {

namespace {

// The world size mpirun (Open MPI, MPICH / PMI) announces, 1 when none.
int announced(const char *const *names) {
    for (const char *const *n = names; *n; ++n)
        if (const char *v = std::getenv(*n)) {
            const int k = std::atoi(v);
            if (k > 0)
                return k;
        }
    return 1;
}

const char *const world_size_vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", nullptr};
const char *const local_size_vars[] = {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", nullptr};

bool initialised = false;

} // namespace

bool mpi_built() {
#ifdef AEDEM_HAVE_MPI
    return true;
#else
    return false;
#endif
}

Ranks start_ranks(int &argc, char **&argv) {
    Ranks r;
    if (announced(world_size_vars) <= 1)
        return r;
#ifdef AEDEM_HAVE_MPI
    MPI_Init(&argc, &argv);
    initialised = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &r.size);
    r.local_size = announced(local_size_vars);
    return r;
#else
    (void)argc;
    (void)argv;
    throw std::runtime_error("started by mpirun on " + std::to_string(announced(world_size_vars)) +
                             " ranks, but this aedem was built without MPI (configure with -DAEDEM_MPI=ON, "
                             "libopenmpi-dev installed)");
#endif
}

Ranks world_ranks() {
    Ranks r;
#ifdef AEDEM_HAVE_MPI
    if (initialised) {
        MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
        MPI_Comm_size(MPI_COMM_WORLD, &r.size);
        r.local_size = announced(local_size_vars);
    }
#endif
    return r;
}

void end_ranks() {
#ifdef AEDEM_HAVE_MPI
    if (initialised)
        MPI_Finalize();
    initialised = false;
#endif
}

int broadcast_from_root(int v) {
#ifdef AEDEM_HAVE_MPI
    if (initialised)
        MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
    return v;
}

int max_over_ranks(int v) {
#ifdef AEDEM_HAVE_MPI
    int all = v;
    if (initialised)
        MPI_Allreduce(&v, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return all;
#else
    return v;
#endif
}

std::unique_ptr<Kernel> make_distributed_kernel(Scene &whole, const fast::Features &features,
                                                const fast::FastOptions &options, const KernelState *saved,
                                                const ParticleReads &reads) {
#ifdef AEDEM_HAVE_MPI
    auto k = std::make_unique<MirroredKernel>(MPI_COMM_WORLD, whole, options, features, saved);
    k->set_particle_reads({reads.sensor_interval, reads.kinetic_interval, reads.kinetic_window});
    return k;
#else
    (void)whole;
    (void)features;
    (void)options;
    (void)saved;
    (void)reads;
    throw std::logic_error("make_distributed_kernel: built without MPI");
#endif
}

} // namespace aedem
