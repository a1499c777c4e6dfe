// Layer probe: a kernel includes the simulation above it: must not build
#include "sim/measurements.hpp"
int layer_probe_kernels_sees_sim() {
    return 0;
}
