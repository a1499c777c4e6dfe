#pragma once
// AE source location from arrival times (Geiger's method): the source point
// and origin time that minimise the squared residuals of the picks,
// t_k - t0 - |x - s_k| / v, by damped Gauss-Newton (Levenberg-Marquardt)
// from several starting points, keeping the best.
#include "core/vec3.hpp"

#include <vector>

namespace aedem::ae {

struct Arrival {
    Vec3d sensor; // m
    double time;  // s
};

struct SourceLocation {
    Vec3d x{};                // m
    double origin_time = 0.0; // s
    double rms = 0.0;         // root mean square of the time residuals (s)
    int iterations = 0;
    bool converged = false; // the step fell below the tolerance before the iteration limit
};

struct LocationSettings {
    double speed = 0.0; // wave speed (m/s), > 0
    int max_iterations = 100;
    double tolerance = 1e-9; // m: converged when a step moves the source less
};

// Needs four arrivals or more (four unknowns); fewer: converged = false and x NaN.
SourceLocation locate(const std::vector<Arrival> &arrivals, const LocationSettings &s);

} // namespace aedem::ae
