// Layer probe: the simulation includes a file format: must not build
#include "io/results_file.hpp"
int layer_probe_sim_sees_io() {
    return 0;
}
