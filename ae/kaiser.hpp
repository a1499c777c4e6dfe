#pragma once
// AE onset (the end of the Kaiser effect in a first loading, paper Fig. 5 and
// 7): the first time at which the cumulative AE count, or the cumulative AE
// energy, reaches `fraction` of its final value. The rule ignores a few early
// isolated events (the paper reads "AE number approaches zero" before the
// point) and needs no rate threshold; the fraction is a parameter (default 1 %).
#include <vector>

namespace aedem::ae {

struct KaiserPoint {
    double fraction = 0.01;
    double time_by_count = 0.0, strain_by_count = 0.0, stress_by_count = 0.0;
    double time_by_energy = 0.0, strain_by_energy = 0.0, stress_by_energy = 0.0;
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
    double reload_time = 0.0;        // start of the reload leg (s)
    double previous_max_stress = 0.0; // Pa
    double onset_stress = 0.0;        // Pa; 0 if AE did not resume on the leg
    double ratio = 0.0;               // onset / previous max; 0 if AE did not resume
    int events_on_leg = 0;
};

// The series (time, stress, cycle, loading = +1 / -1) are the sampled observables.
std::vector<FelicityRatio> felicity_ratios(const std::vector<double> &event_time, const std::vector<double> &series_time,
                                           const std::vector<double> &stress, const std::vector<double> &cycle,
                                           const std::vector<double> &loading, int events_to_resume = 3);

// Linear interpolation of y(x) at x0 (x ascending; clamped at the ends).
double interpolate(const std::vector<double> &x, const std::vector<double> &y, double x0);

} // namespace aedem::ae
