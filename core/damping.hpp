#pragma once
// Damping ratio of the contact dashpots from the coefficient of restitution.
#include <cmath>
#include <numbers>

namespace aedem {

// model.md §3 closed form, exact for a dashpot that may pull at the end of impact.
inline double damping_ratio_closed_form(double e) {
    const double l = std::log(e);
    return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

// Restitution of the no-tension spring-dashpot (the normal force is clamped at
// zero, so the spheres separate when kn d + cn d' = 0, before the overlap is
// gone). Closed form of the damped oscillator, omega = 1.
inline double restitution_no_tension(double zeta) {
    if (zeta <= 0.0)
        return 1.0;
    const double wd = std::sqrt(1.0 - zeta * zeta);
    const double phase = std::numbers::pi - std::atan2(2.0 * zeta * wd, 1.0 - 2.0 * zeta * zeta);
    const double t = phase / wd;
    return -std::exp(-zeta * t) * (wd * std::cos(phase) - zeta * std::sin(phase)) / wd;
}

// Below critical damping the no-tension contact cannot bounce less than e^-2.
inline constexpr double min_restitution_no_tension = 0.1353352832366127;

// The damping ratio whose no-tension collision gives restitution e exactly,
// found by bisection (restitution falls monotonically with zeta).
inline double damping_ratio_no_tension(double e) {
    if (e >= 1.0)
        return 0.0;
    double lo = 0.0, hi = 0.999999;
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (restitution_no_tension(mid) > e ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

} // namespace aedem
