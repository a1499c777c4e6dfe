// Layer probe: the MPI layer includes the stepping loop (it steps kernels; the loop sits above it): must not build
#include "sim/simulation.hpp"
int layer_probe_mpi_sees_sim() {
    return 0;
}
