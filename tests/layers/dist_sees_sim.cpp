// Layer probe: the MPI layer includes the stepping loop (it steps kernels; the loop sits above it): must not build
#include "sim/simulation.hpp"
int layer_probe_dist_sees_sim() { return 0; }
