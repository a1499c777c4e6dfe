// Layer probe: a law includes the scene (core/ is above the laws): must not build
#include "core/scene.hpp"
int layer_probe_laws_sees_scene() {
    return 0;
}
