#include "sim/confinement.hpp"

#include <algorithm>
#include <cmath>

namespace aedem {

void ConfinementController::update(Scene &s, const LoadFrame &f) {
    bool all_held = true;
    for (int w = 0; w < (stage_ == 0 ? 6 : 4); ++w) { // after the hydrostatic stage the platens load
        const double sigma = wall_stress(s, f, w);
        all_held = all_held && std::abs(sigma - p_.pressure) <= p_.tolerance * p_.pressure;
        const double area = wall_area(s, f, w);
        const std::size_t k = static_cast<std::size_t>(w);
        const double inward =
            std::clamp(p_.gain * (p_.pressure - sigma) * area / (p_.stiffness[k] * s.dt + p_.damping[k]), -p_.max_speed,
                       p_.max_speed);
        Platen &pl = wall_platen(s, f, w);
        pl.velocity = pl.normal * inward;
    }
    if (stage_ != 0)
        return;
    held_ = all_held ? held_ + 1 : 0;
    if (held_ < p_.hold_steps)
        return;
    stage_ = 1;
    Platen &top = s.platens[static_cast<std::size_t>(f.top)], &bottom = s.platens[static_cast<std::size_t>(f.bottom)];
    top.velocity = top.normal * p_.top_speed;
    bottom.velocity = bottom.normal * p_.bottom_speed;
}

} // namespace aedem
