#include "ae/picking.hpp"

#include <algorithm>
#include <cmath>

namespace aedem::ae {

std::vector<std::size_t> sta_lta_picks(const std::vector<double> &r, const PickerSettings &s) {
    std::vector<std::size_t> picks;
    const std::size_t sta = static_cast<std::size_t>(std::max(s.sta, 1)),
                      lta = static_cast<std::size_t>(std::max(s.lta, 1));
    if (r.size() < sta + lta)
        return picks;
    // prefix sums: every window mean in O(1)
    std::vector<double> sum(r.size() + 1, 0.0);
    for (std::size_t k = 0; k < r.size(); ++k)
        sum[k + 1] = sum[k] + r[k];
    bool armed = true;
    for (std::size_t k = sta + lta - 1; k < r.size(); ++k) {
        const double short_mean = (sum[k + 1] - sum[k + 1 - sta]) / static_cast<double>(sta);
        const double long_mean = (sum[k + 1 - sta] - sum[k + 1 - sta - lta]) / static_cast<double>(lta);
        // a silent long window (particles at rest) triggers on any motion
        const double ratio = long_mean > 0.0 ? short_mean / long_mean : (short_mean > 0.0 ? HUGE_VAL : 0.0);
        if (armed && ratio >= s.trigger) {
            picks.push_back(k);
            armed = false;
        } else if (!armed && ratio < s.detrigger) {
            armed = true;
        }
    }
    return picks;
}

std::size_t aic_onset(const std::vector<double> &x, std::size_t from, std::size_t to) {
    to = std::min(to, x.size());
    if (to < from + 6)
        return to;
    const std::size_t n = to - from;
    // prefix sums of x and x^2 give every variance in O(1)
    std::vector<double> s1(n + 1, 0.0), s2(n + 1, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
        s1[k + 1] = s1[k] + x[from + k];
        s2[k + 1] = s2[k] + x[from + k] * x[from + k];
    }
    const auto variance = [&](std::size_t a, std::size_t b) {
        const double m = static_cast<double>(b - a), mean = (s1[b] - s1[a]) / m;
        return std::max((s2[b] - s2[a]) / m - mean * mean, 0.0);
    };
    double best = HUGE_VAL;
    std::size_t onset = to;
    const double tiny = 1e-300; // a silent stretch (exact zeros) is the quietest noise there is
    for (std::size_t k = 2; k + 2 <= n; ++k) {
        const double aic = static_cast<double>(k) * std::log(variance(0, k) + tiny) +
                           static_cast<double>(n - k) * std::log(variance(k, n) + tiny);
        if (aic < best) {
            best = aic;
            onset = from + k;
        }
    }
    return onset;
}

double robust_noise(const std::vector<double> &x, std::size_t from, std::size_t to) {
    to = std::min(to, x.size());
    if (to <= from)
        return 0.0;
    std::vector<double> v(x.begin() + static_cast<std::ptrdiff_t>(from), x.begin() + static_cast<std::ptrdiff_t>(to));
    const auto median = [](std::vector<double> &u) {
        const auto mid = u.begin() + static_cast<std::ptrdiff_t>(u.size() / 2);
        std::nth_element(u.begin(), mid, u.end());
        return *mid;
    };
    const double centre = median(v);
    for (double &u : v)
        u = std::abs(u - centre);
    return 1.4826 * median(v);
}

std::vector<std::size_t> lobe_picks(const std::vector<double> &x, std::size_t from, std::size_t to, double noise,
                                    const LobePicker &s, std::size_t most) {
    std::vector<std::size_t> picks;
    to = std::min(to, x.size());
    std::size_t k = from;
    while (k < to && picks.size() < most) {
        if (!(std::abs(x[k]) > s.trigger * noise)) {
            ++k;
            continue;
        }
        const double sign = x[k] > 0.0 ? 1.0 : -1.0;
        std::size_t end = k, peak = k;
        while (end < to && sign * x[end] > 0.0) {
            if (sign * x[end] > sign * x[peak])
                peak = end;
            ++end;
        }
        const double height = sign * x[peak];
        if (height >= s.quality * noise) {
            std::size_t q = k;
            while (sign * x[q] < s.fraction * height)
                ++q;
            picks.push_back(q);
        }
        k = end + 1;
    }
    return picks;
}

std::vector<std::int64_t> match_picks(const std::vector<double> &pick_time, double sx, double sy, double sz,
                                      const std::vector<EventWindow> &events, const MatchRule &rule) {
    // events by start time; a pick looks back over those that started before it
    std::vector<std::size_t> order(events.size());
    for (std::size_t e = 0; e < order.size(); ++e)
        order[e] = e;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return events[a].start < events[b].start; });
    std::vector<double> starts, distance(events.size());
    double reach = 0.0; // the longest an event can still be matched after its start
    for (std::size_t e = 0; e < events.size(); ++e) {
        const EventWindow &w = events[e];
        distance[e] = std::sqrt((w.x - sx) * (w.x - sx) + (w.y - sy) * (w.y - sy) + (w.z - sz) * (w.z - sz));
        reach = std::max(reach, w.end - w.start + distance[e] / rule.speed + rule.slack);
    }
    for (std::size_t e : order)
        starts.push_back(events[e].start);
    std::vector<std::int64_t> match(pick_time.size(), -1);
    for (std::size_t q = 0; q < pick_time.size(); ++q) {
        const double t = pick_time[q];
        std::size_t k = static_cast<std::size_t>(std::upper_bound(starts.begin(), starts.end(), t) - starts.begin());
        while (k-- > 0) {
            const EventWindow &e = events[order[k]];
            if (t - e.start > reach)
                break; // nothing earlier can qualify
            if (t <= e.end + distance[order[k]] / rule.speed + rule.slack) {
                match[q] = static_cast<std::int64_t>(order[k]);
                break;
            }
        }
    }
    return match;
}

std::vector<double> detection_rate(const std::vector<std::vector<std::uint8_t>> &detected,
                                   const std::vector<std::size_t> &sensor_counts,
                                   const std::vector<std::uint8_t> &counted) {
    std::vector<double> rate;
    const std::size_t events = counted.size();
    for (std::size_t k : sensor_counts) {
        std::size_t seen = 0, total = 0;
        for (std::size_t e = 0; e < events; ++e) {
            if (!counted[e])
                continue;
            ++total;
            bool any = false;
            for (std::size_t s = 0; s < std::min(k, detected.size()) && !any; ++s)
                any = detected[s][e] != 0;
            seen += any ? 1 : 0;
        }
        rate.push_back(total ? static_cast<double>(seen) / static_cast<double>(total) : 0.0);
    }
    return rate;
}

} // namespace aedem::ae
