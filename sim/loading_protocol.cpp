#include "sim/loading_protocol.hpp"

#include <algorithm>

namespace aedem {

double LoadController::speed(double strain, double stress) {
    if (done_)
        return 0.0;
    const std::size_t legs = p_.peaks.size();
    if (!unloading_) {
        leg_peak_stress_ = std::max(leg_peak_stress_, stress);
        // The end strain ends the test in any loading leg (a stress level the
        // specimen cannot reach any more must not load it forever).
        if (strain >= p_.final_strain) {
            done_ = true;
            return 0.0;
        }
        const std::size_t k = static_cast<std::size_t>(cycle_);
        if (k < legs) {
            const double level = p_.control == CyclicLoading::Control::strain ? strain : stress;
            if (level >= p_.peaks[k]) {
                unloading_ = true;
                return -p_.unload_speed;
            }
        }
        return p_.load_speed;
    }
    // Unloading ends at a small residual stress (the platen keeps touching), or
    // back at zero strain if the specimen has lost its stiffness.
    if (stress <= p_.unload_stress_ratio * leg_peak_stress_ || strain <= 0.0) {
        unloading_ = false;
        ++cycle_;
        leg_peak_stress_ = 0.0;
        return p_.load_speed;
    }
    return -p_.unload_speed;
}

} // namespace aedem
