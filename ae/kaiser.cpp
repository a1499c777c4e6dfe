#include "ae/kaiser.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace aedem::ae {

double interpolate(const std::vector<double> &x, const std::vector<double> &y, double x0) {
    if (x.empty())
        return std::numeric_limits<double>::quiet_NaN();
    if (x0 <= x.front())
        return y.front();
    if (x0 >= x.back())
        return y.back();
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), x0) - x.begin());
    const double t = (x0 - x[k - 1]) / (x[k] - x[k - 1]);
    return y[k - 1] + t * (y[k] - y[k - 1]);
}

KaiserPoint kaiser_point(const std::vector<double> &time, const std::vector<double> &energy,
                         const std::vector<double> &series_time, const std::vector<double> &strain,
                         const std::vector<double> &stress, double fraction) {
    KaiserPoint k;
    k.fraction = fraction;
    if (time.empty())
        return k;
    std::vector<std::size_t> order(time.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return time[a] < time[b]; });
    const double total_count = static_cast<double>(time.size());
    const double total_energy = std::accumulate(energy.begin(), energy.end(), 0.0);
    double count = 0.0, e = 0.0;
    bool have_count = false, have_energy = false;
    for (std::size_t q : order) {
        count += 1.0;
        e += energy[q];
        if (!have_count && count >= fraction * total_count) {
            k.time_by_count = time[q];
            have_count = true;
        }
        if (!have_energy && e >= fraction * total_energy) {
            k.time_by_energy = time[q];
            have_energy = true;
        }
    }
    k.strain_by_count = interpolate(series_time, strain, k.time_by_count);
    k.stress_by_count = interpolate(series_time, stress, k.time_by_count);
    k.strain_by_energy = interpolate(series_time, strain, k.time_by_energy);
    k.stress_by_energy = interpolate(series_time, stress, k.time_by_energy);
    k.valid = true;
    return k;
}

std::vector<FelicityRatio> felicity_ratios(const std::vector<double> &event_time, const std::vector<double> &t,
                                           const std::vector<double> &stress, const std::vector<double> &cycle,
                                           const std::vector<double> &loading, int events_to_resume) {
    std::vector<FelicityRatio> out;
    std::vector<double> events(event_time);
    std::sort(events.begin(), events.end());
    const std::size_t n = std::min({t.size(), stress.size(), cycle.size(), loading.size()});
    for (std::size_t k = 0; k < n; ++k) {
        const bool leg_start =
            cycle[k] >= 1.0 && loading[k] > 0.0 && (k == 0 || cycle[k - 1] != cycle[k] || loading[k - 1] < 0.0);
        if (!leg_start)
            continue;
        // the leg lasts while the cycle and the loading direction stay
        std::size_t end = k;
        while (end + 1 < n && cycle[end + 1] == cycle[k] && loading[end + 1] > 0.0)
            ++end;
        FelicityRatio f;
        f.cycle = static_cast<int>(cycle[k]);
        f.reload_time = t[k];
        for (std::size_t q = 0; q < k; ++q)
            f.previous_max_stress = std::max(f.previous_max_stress, stress[q]);
        const double t_end = end + 1 < n ? t[end + 1] : t[end];
        const auto first = std::lower_bound(events.begin(), events.end(), t[k]);
        const auto last = std::upper_bound(events.begin(), events.end(), t_end);
        f.events_on_leg = static_cast<int>(last - first);
        if (f.events_on_leg >= events_to_resume) {
            f.onset_stress = interpolate(t, stress, *(first + (events_to_resume - 1)));
            f.ratio = f.previous_max_stress > 0.0 ? f.onset_stress / f.previous_max_stress
                                                  : std::numeric_limits<double>::quiet_NaN();
        }
        out.push_back(f);
    }
    return out;
}

} // namespace aedem::ae
