#pragma once
// AE onset (the end of the Kaiser effect in a first loading, paper Fig. 5 and
// 7): the first time at which the cumulative AE count, or the cumulative AE
// energy, reaches `fraction` of its final value. The rule ignores a few early
// isolated events (the paper reads "AE number approaches zero" before the
// point) and needs no rate threshold; the fraction is a parameter (default 1 %).
#include <limits>
#include <vector>

namespace aedem::ae {

struct KaiserPoint {
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    double fraction = 0.01;
    // NaN without events (and strain or stress NaN where the series has none)
    double time_by_count = nan, strain_by_count = nan, stress_by_count = nan;
    double time_by_energy = nan, strain_by_energy = nan, stress_by_energy = nan;
    bool valid = false; // at least one event
};

// Events by start time and energy; the series give strain and stress against
// time (to interpolate at the onset).
KaiserPoint kaiser_point(const std::vector<double> &event_time, const std::vector<double> &event_energy,
                         const std::vector<double> &series_time, const std::vector<double> &strain,
                         const std::vector<double> &stress, double fraction = 0.01);

// Felicity ratio of each reload (cycle >= 1) of a cyclic test: the stress at
// which AE resumes on the reload, over the largest stress reached before it.
// AE resumes at the `events_to_resume`-th event that starts on the reload leg
// (3 by default: one or two stray events do not count). Below 1: the Kaiser
// effect has broken down (damage lets AE start before the previous maximum).
struct FelicityRatio {
    int cycle = 0;
    double reload_time = 0.0;                                       // start of the reload leg (s)
    double previous_max_stress = 0.0;                               // Pa
    double onset_stress = std::numeric_limits<double>::quiet_NaN(); // Pa; NaN if AE did not resume on the leg
    double ratio = std::numeric_limits<double>::quiet_NaN();        // onset / previous max; NaN if AE did not resume
    int events_on_leg = 0;
};

// The series (time, stress, cycle, loading = +1 / -1) are the sampled observables.
std::vector<FelicityRatio> felicity_ratios(const std::vector<double> &event_time,
                                           const std::vector<double> &series_time, const std::vector<double> &stress,
                                           const std::vector<double> &cycle, const std::vector<double> &loading,
                                           int events_to_resume = 3);

// Linear interpolation of y(x) at x0 (x ascending; clamped at the ends; NaN for an empty x).
double interpolate(const std::vector<double> &x, const std::vector<double> &y, double x0);

} // namespace aedem::ae
