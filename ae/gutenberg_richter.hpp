#pragma once
// Magnitudes and the Gutenberg-Richter relation lg N(>= M) = a - b M
// (paper eqs. 4, 5), with the paper's least-squares b and the
// maximum-likelihood b of Aki (1965) and Utsu, its magnitude of completeness,
// Shi & Bolt (1982) uncertainty and a bootstrap interval.
#include <cstdint>
#include <limits>
#include <vector>

namespace aedem::ae {

// Paper eq. 5 with lg = log10 and the energy in joules: M = 2/3 (lg E - 4.8).
double magnitude_from_energy(double joules);

// The fewest events N(>= M) a bin of the least-squares fit holds.
inline constexpr std::int64_t lsq_fewest = 10;

struct GutenbergRichter {
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    double bin_width = 0.1;
    std::vector<double> magnitude;        // bin centres, ascending
    std::vector<std::int64_t> count;      // events per bin
    std::vector<std::int64_t> cumulative; // events with M >= bin centre - half a bin
    // Magnitude of completeness: maximum curvature (the fullest bin of the 1-2-1 smoothed histogram) + 0.2,
    // and by goodness of fit (Wiemer & Wyss 2000: the smallest Mc whose GR
    // model explains 90 % of the observed distribution above it, else the best one).
    // NaN where a value cannot be computed (no events, too few above Mc, fewer than two bins): never a 0 that reads
    // like one
    double mc_max_curvature = nan, mc = nan, mc_goodness_of_fit = nan, goodness_of_fit = nan;
    bool goodness_of_fit_valid = false; // false: no Mc had the 10 events a fit needs (mc_goodness_of_fit = mc, NaN %)
    std::int64_t events_above_mc = 0;
    // Aki-Utsu b with the binning correction: b = lg e / (mean M - (Mc - dM/2)).
    double b_mle = nan, a_mle = nan;                      // from 2 events above Mc on (valid: 10)
    double b_shi_bolt = nan;                              // 1-sigma uncertainty of b_mle
    double b_bootstrap_low = nan, b_bootstrap_high = nan; // 2.5 and 97.5 percentiles
    // The paper's least-squares fit of lg N(>=M) against M over the
    // high-magnitude portion, an objective range: bins from Mc (the maximum
    // likelihood's, maximum curvature + 0.2) up to the last bin with
    // N >= lsq_fewest (10): the top tail of a few events, which alone moved
    // the fit's upper end and its b, is left out. Fewer than three bins: NaN.
    double b_lsq = nan, a_lsq = nan, lsq_from = nan, lsq_to = nan;
    bool valid = false; // enough events above Mc for a b value (>= 10)
};

GutenbergRichter gutenberg_richter(const std::vector<double> &magnitudes, double bin_width = 0.1,
                                   int bootstrap_samples = 1000, std::uint64_t seed = 1);

// b(t): Aki-Utsu b over sliding windows of `window` consecutive events (by
// time), advanced by `step` events, each with its own Mc (maximum curvature +
// 0.2); windows with fewer than 25 events above their Mc are skipped.
struct BValueSeries {
    std::vector<double> time;     // median event time of the window
    std::vector<double> b, sigma; // MLE b and its Shi-Bolt uncertainty
    std::vector<double> mc;
    std::vector<std::int64_t> events_above_mc;
};
BValueSeries b_value_series(const std::vector<double> &time, const std::vector<double> &magnitudes, int window = 200,
                            int step = 50, double bin_width = 0.1);

// Aki-Utsu b of the magnitudes >= mc (binning correction dm/2); NaN below two of them.
double b_value_mle(const std::vector<double> &magnitudes, double mc, double bin_width);

} // namespace aedem::ae
