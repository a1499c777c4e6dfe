#include "ae/wave_speed.hpp"

#include "ae/line_fit.hpp"

#include <algorithm>
#include <cmath>

namespace aedem::ae {

std::size_t first_arrival(const std::vector<double> &a, const LobePicker &picker) {
    double largest = 0.0;
    for (double v : a)
        largest = std::max(largest, std::abs(v));
    if (!(largest > 0.0))
        return a.size();
    // a lobe counts from 1 % of the record's largest (a round-off wiggle ahead of the wave is none)
    LobePicker shot = picker;
    shot.quality = std::max(shot.quality, 1e4);
    const std::vector<std::size_t> p = lobe_picks(a, 0, a.size(), 1e-6 * largest, shot, 1);
    return p.empty() ? a.size() : p.front();
}

WaveSpeedFit fit_wave_speed(const std::vector<double> &d, const std::vector<double> &t, double resolution) {
    WaveSpeedFit fit;
    const std::size_t n = std::min(d.size(), t.size());
    fit.kept.assign(n, 1);
    for (int round = 0; round < 20; ++round) {
        std::vector<double> kd, kt;
        for (std::size_t k = 0; k < n; ++k)
            if (fit.kept[k]) {
                kd.push_back(d[k]);
                kt.push_back(t[k]);
            }
        const Line line = fit_line(kd, kt);
        if (kd.size() < 3 || !line.valid) {
            if (round == 0)
                return WaveSpeedFit{0.0, 0.0, 0.0, kd.size(), fit.kept};
            break; // the last round's drops left too few: the fit before them stands
        }
        const double slope = line.slope, t0 = line.intercept, m = static_cast<double>(kd.size());
        std::vector<double> residual(n), kept_abs;
        double ss = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
            residual[k] = t[k] - t0 - slope * d[k];
            if (fit.kept[k]) {
                kept_abs.push_back(std::abs(residual[k]));
                ss += residual[k] * residual[k];
            }
        }
        std::nth_element(kept_abs.begin(), kept_abs.begin() + static_cast<std::ptrdiff_t>(kept_abs.size() / 2),
                         kept_abs.end());
        const double limit = std::max(3.0 * kept_abs[kept_abs.size() / 2], resolution);
        bool dropped = false;
        for (std::size_t k = 0; k < n; ++k)
            if (fit.kept[k] && std::abs(residual[k]) > limit) {
                fit.kept[k] = 0;
                dropped = true;
            }
        fit.speed = slope > 0.0 ? 1.0 / slope : 0.0;
        fit.intercept = t0;
        fit.rms = std::sqrt(ss / m);
        fit.used = static_cast<std::size_t>(m);
        if (!dropped)
            break;
    }
    return fit;
}

} // namespace aedem::ae
