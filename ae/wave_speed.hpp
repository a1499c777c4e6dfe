#pragma once
// The P-wave speed from active-source shots (sim/active_source.hpp): each
// receiver's first arrival on a record that is quiet before the wave, then a
// straight-line fit of the arrival times against the source-receiver distances.
#include "ae/picking.hpp"

#include <cstddef>
#include <vector>

namespace aedem::ae {

// The first arrival on the acceleration record `a` of a shot, by the picker
// the events are located with (ae/picking.hpp); the record is silent before
// the wave, so its noise is taken as 1e-6 of its largest value (round-off
// dust below that is no arrival). No arrival: a.size().
std::size_t first_arrival(const std::vector<double> &a, const LobePicker &picker);

struct WaveSpeedFit {
    double speed = 0.0;     // m/s: 1 / slope of t = t0 + d / v
    double intercept = 0.0; // s: t0 (the picker's delay, if the shot was at t = 0)
    double rms = 0.0;       // s: of the kept arrivals' residuals
    std::size_t used = 0;   // arrivals kept
    std::vector<unsigned char> kept;
};

// Least squares of t on d; arrivals whose residual exceeds three times the
// median absolute residual (and one sample interval `resolution`) are dropped
// and the line fitted again, until none is. Fewer than 3 arrivals, or a
// non-positive slope: speed 0.
WaveSpeedFit fit_wave_speed(const std::vector<double> &distance, const std::vector<double> &time, double resolution);

} // namespace aedem::ae
