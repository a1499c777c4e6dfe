// Layer probe: a file format includes the commands: must not build
#include "app/run_driver.hpp"
int layer_probe_io_sees_app() {
    return 0;
}
