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

void require_platen_servo(const LoadingCase &c, const std::string &name, const std::string &ends) {
    if (!c.platens || c.tension)
        c.keys.fail("loading.protocol", "\"" + name + "\" drives the platens in compression (platens.enabled)");
    if (c.confined)
        c.keys.fail("loading.protocol", "\"" + name + "\" is an unconfined test (confinement.pressure = 0)");
    if (c.end_time > 0.0)
        c.keys.fail("loading.end_time", ends);
}

std::unique_ptr<LoadProtocol> make_load_protocol(const LoopSettings &settings, const LoopState &state) {
    if (settings.confinement)
        return make_confined_protocol(*settings.confinement, state);
    if (settings.protocol)
        return settings.protocol(state);
    return make_monotonic_protocol();
}

} // namespace aedem
