// Layer probe: a file of core/ includes the Kernel interface (kernels/ is above core): must not build
#include "kernels/kernel.hpp"
int layer_probe_core_sees_kernels() {
    return 0;
}
