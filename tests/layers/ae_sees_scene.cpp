// Layer probe: the AE statistics include the scene (they see catalogues only): must not build
#include "core/scene.hpp"
int layer_probe_ae_sees_scene() {
    return 0;
}
