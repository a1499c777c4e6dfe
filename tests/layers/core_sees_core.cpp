// Layer probe: a file of core/ includes its own layer: builds
#include "core/scene.hpp"
int layer_probe_core_sees_core() {
    return 0;
}
