#include "ae/gutenberg_richter.hpp"

#include "ae/line_fit.hpp"
#include "core/random.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace aedem::ae {

namespace {

constexpr double log10_e = 0.43429448190325182765;

std::vector<double> above(const std::vector<double> &m, double mc, double dm) {
    std::vector<double> out;
    for (double v : m)
        if (v >= mc - 0.5 * dm - 1e-9)
            out.push_back(v);
    return out;
}

double mean(const std::vector<double> &v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

} // namespace

double magnitude_from_energy(double joules) {
    return 2.0 / 3.0 * (std::log10(joules) - 4.8);
}

double b_value_mle(const std::vector<double> &m, double mc, double dm) {
    const std::vector<double> top = above(m, mc, dm);
    if (top.size() < 2)
        return std::numeric_limits<double>::quiet_NaN();
    const double denominator = mean(top) - (mc - 0.5 * dm);
    return denominator > 0.0 ? log10_e / denominator : std::numeric_limits<double>::quiet_NaN();
}

GutenbergRichter gutenberg_richter(const std::vector<double> &magnitudes, double dm, int samples, std::uint64_t seed) {
    GutenbergRichter g;
    g.bin_width = dm;
    std::vector<double> m;
    for (double v : magnitudes)
        if (std::isfinite(v))
            m.push_back(v);
    if (m.empty())
        return g;
    // bins centred on multiples of dm
    const auto bin = [dm](double v) { return static_cast<std::int64_t>(std::floor(v / dm + 0.5)); };
    std::int64_t lo = bin(m[0]), hi = lo;
    for (double v : m) {
        lo = std::min(lo, bin(v));
        hi = std::max(hi, bin(v));
    }
    for (std::int64_t k = lo; k <= hi; ++k)
        g.magnitude.push_back(static_cast<double>(k) * dm);
    g.count.assign(g.magnitude.size(), 0);
    for (double v : m)
        ++g.count[static_cast<std::size_t>(bin(v) - lo)];
    g.cumulative.assign(g.count.size(), 0);
    std::int64_t running = 0;
    for (std::size_t k = g.count.size(); k-- > 0;)
        g.cumulative[k] = running += g.count[k];

    // The fullest bin of the histogram smoothed over three bins (1 2 1): near its
    // peak a frequency-magnitude histogram is flat, and the raw maximum jumps
    // between neighbouring bins with the counting noise (by 0.3 on the paper
    // run between round-off-different builds).
    std::size_t fullest = 0;
    double best = -1.0;
    for (std::size_t k = 0; k < g.count.size(); ++k) {
        const double left = k > 0 ? static_cast<double>(g.count[k - 1]) : 0.0;
        const double right = k + 1 < g.count.size() ? static_cast<double>(g.count[k + 1]) : 0.0;
        const double smoothed = left + 2.0 * static_cast<double>(g.count[k]) + right;
        if (smoothed > best) {
            best = smoothed;
            fullest = k;
        }
    }
    // ... then the fullest raw bin next to it: a catalogue cut off sharply
    // (no events below some magnitude) peaks at its first bin, which the
    // smoothing alone would move up by one.
    if (fullest > 0 && g.count[fullest - 1] > g.count[fullest])
        --fullest;
    g.mc_max_curvature = g.magnitude[fullest];
    g.mc = g.mc_max_curvature + 0.2;

    // Goodness of fit: residual between observed and modelled counts above each Mc.
    double best_r = -1e300, best_mc = g.mc;
    g.mc_goodness_of_fit = 0.0;
    bool found = false;
    for (std::size_t k = 0; k < g.magnitude.size() && !found; ++k) {
        const double mc = g.magnitude[k];
        const std::vector<double> top = above(m, mc, dm);
        if (top.size() < 10)
            break;
        const double b = b_value_mle(m, mc, dm);
        const double a = std::log10(static_cast<double>(top.size())) + b * (mc - 0.5 * dm);
        double residual = 0.0;
        for (std::size_t q = k; q < g.magnitude.size(); ++q) {
            const double model = std::pow(10.0, a - b * (g.magnitude[q] - 0.5 * dm)) -
                                 std::pow(10.0, a - b * (g.magnitude[q] + 0.5 * dm));
            residual += std::abs(static_cast<double>(g.count[q]) - model);
        }
        const double r = 100.0 - 100.0 * residual / static_cast<double>(top.size());
        if (r > best_r) {
            best_r = r;
            best_mc = mc;
        }
        if (r >= 90.0) {
            g.mc_goodness_of_fit = mc;
            g.goodness_of_fit = r;
            found = true;
        }
    }
    if (!found) {
        g.mc_goodness_of_fit = best_mc;
        g.goodness_of_fit = best_r;
    }
    g.goodness_of_fit_valid = best_r > -1e300;
    if (!g.goodness_of_fit_valid) {
        g.mc_goodness_of_fit = g.mc;
        g.goodness_of_fit = std::numeric_limits<double>::quiet_NaN();
    }

    const std::vector<double> top = above(m, g.mc, dm);
    g.events_above_mc = static_cast<std::int64_t>(top.size());
    g.valid = top.size() >= 10;
    if (top.size() >= 2) {
        g.b_mle = b_value_mle(m, g.mc, dm);
        g.a_mle = std::log10(static_cast<double>(top.size())) + g.b_mle * (g.mc - 0.5 * dm);
        const double mm = mean(top);
        double ss = 0.0;
        for (double v : top)
            ss += (v - mm) * (v - mm);
        const double n = static_cast<double>(top.size());
        g.b_shi_bolt = 2.30 * g.b_mle * g.b_mle * std::sqrt(ss / (n * (n - 1.0)));
        // bootstrap: resample the events above Mc
        Random rng(seed);
        std::vector<double> bs;
        std::vector<double> draw(top.size());
        for (int s = 0; s < samples; ++s) {
            for (double &v : draw)
                v = top[static_cast<std::size_t>(rng.uniform() * static_cast<double>(top.size()))];
            bs.push_back(b_value_mle(draw, g.mc, dm));
        }
        std::sort(bs.begin(), bs.end());
        if (!bs.empty()) {
            g.b_bootstrap_low = bs[static_cast<std::size_t>(0.025 * static_cast<double>(bs.size() - 1))];
            g.b_bootstrap_high = bs[static_cast<std::size_t>(0.975 * static_cast<double>(bs.size() - 1))];
        }
    }
    // least squares over the high-magnitude portion: from the Mc the maximum likelihood uses (both estimators
    // over the same complete part) to the largest magnitude still counting 10 events (the sparse top tail
    // moves a fit by its last points alone); three bins at least
    const double from = g.mc;
    std::vector<double> x, y;
    for (std::size_t k = 0; k < g.magnitude.size(); ++k)
        if (g.magnitude[k] >= from - 1e-9 * dm && g.cumulative[k] >= lsq_fewest) {
            x.push_back(g.magnitude[k]);
            y.push_back(std::log10(static_cast<double>(g.cumulative[k])));
        }
    if (x.size() >= 3) {
        const Line line = fit_line(x, y);
        g.a_lsq = line.intercept;
        g.b_lsq = -line.slope;
        g.lsq_from = x.front();
        g.lsq_to = x.back();
    }
    return g;
}

BValueSeries b_value_series(const std::vector<double> &time, const std::vector<double> &m, int window, int step,
                            double dm) {
    BValueSeries out;
    std::vector<std::size_t> order(time.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return time[a] < time[b]; });
    const std::size_t w = static_cast<std::size_t>(std::max(window, 1)),
                      s = static_cast<std::size_t>(std::max(step, 1));
    for (std::size_t first = 0; first + w <= order.size(); first += s) {
        std::vector<double> mags;
        for (std::size_t q = first; q < first + w; ++q)
            mags.push_back(m[order[q]]);
        const GutenbergRichter g = gutenberg_richter(mags, dm, 0);
        if (g.events_above_mc < 25)
            continue;
        out.time.push_back(time[order[first + w / 2]]);
        out.b.push_back(g.b_mle);
        out.sigma.push_back(g.b_shi_bolt);
        out.mc.push_back(g.mc);
        out.events_above_mc.push_back(g.events_above_mc);
    }
    return out;
}

} // namespace aedem::ae
