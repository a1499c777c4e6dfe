// Layer probe: the MPI layer includes a kernel (it moves particles; the kernels sit above it): must not build
#include "kernels/kernel.hpp"
int layer_probe_dist_sees_kernels() { return 0; }
