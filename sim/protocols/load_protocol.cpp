#include "sim/protocols/load_protocol.hpp"

#include <stdexcept>

namespace aedem {

// Each mode's declaration, in its file.
LoadingMode monotonic_mode();
LoadingMode cyclic_mode();
LoadingMode lateral_servo_mode();
LoadingMode stress_rate_mode();

const std::vector<LoadingMode> &loading_modes() {
    static const std::vector<LoadingMode> modes{monotonic_mode(), cyclic_mode(), lateral_servo_mode(),
                                                stress_rate_mode()};
    return modes;
}

const LoadingMode &find_loading_mode(const std::string &name) {
    for (const LoadingMode &m : loading_modes())
        if (m.name == name)
            return m;
    throw std::invalid_argument("no loading mode \"" + name + "\"");
}

std::unique_ptr<LoadProtocol> make_load_protocol(const LoopSettings &settings, const LoopState &state) {
    if (settings.confinement)
        return make_confined_protocol(*settings.confinement, state);
    if (settings.protocol)
        return settings.protocol(state);
    return make_monotonic_protocol();
}

} // namespace aedem
