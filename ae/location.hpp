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
// The same from one given start (a grid node and its origin time).
SourceLocation locate_from(const std::vector<Arrival> &arrivals, const LocationSettings &s, const Vec3d &x0, double t0);

// Picks of one source told from the others by their moveout: over the nodes
// of a grid spanning [lo, hi] and the origin times in [t0_from, t0_to], the
// node and origin for which the most sensors hold a pick within `tolerance`
// of t0 + |node - sensor| / speed (ties: the smallest spread of those picks'
// reduced times). A sensor's other picks, and the picks of a sensor none of
// whose picks fits, are not the source's.
struct Pick {
    std::size_t sensor = 0;
    double time = 0.0; // s
};
struct AssociationSettings {
    double speed = 0.0;     // m/s
    double tolerance = 0.0; // s
    double t0_from = 0.0, t0_to = 0.0;
    Vec3d lo{}, hi{}; // the grid's box (the specimen)
    int nodes = 21;   // per axis
};
struct Association {
    Vec3d node{};
    double origin = 0.0;
    std::vector<std::size_t> picks; // into the given picks, one per sensor
};
Association associate(const std::vector<Pick> &picks, const std::vector<Vec3d> &sensors, const AssociationSettings &s);

// Geiger from `x0`, then while more than `fewest` arrivals remain and the
// largest residual exceeds `limit`, that arrival is dropped and the rest
// located again. `kept`: the arrivals used, by index.
struct RobustLocation {
    SourceLocation location;
    std::vector<std::size_t> kept;
};
RobustLocation locate_rejecting(const std::vector<Arrival> &arrivals, const LocationSettings &s, const Vec3d &x0,
                                double t0, std::size_t fewest, double limit);

} // namespace aedem::ae
