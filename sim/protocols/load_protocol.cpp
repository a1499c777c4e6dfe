#include "sim/protocols/load_protocol.hpp"

namespace aedem {

std::unique_ptr<LoadProtocol> make_load_protocol(const LoopSettings &settings, const LoopState &state) {
    if (settings.cycles)
        return make_cyclic_protocol(*settings.cycles, state);
    if (settings.confinement)
        return make_confined_protocol(*settings.confinement, state);
    if (settings.lateral_servo)
        return make_lateral_servo_protocol(*settings.lateral_servo, state);
    return make_monotonic_protocol();
}

} // namespace aedem
