#include "io/analysis_location.hpp"

#include "ae/location.hpp"
#include "ae/wave_speed.hpp"
#include "io/analysis_parts.hpp"
#include "sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aedem::analysis {

namespace {

double quantile(std::vector<double> v, double q) {
    if (v.empty())
        return std::nan("");
    std::sort(v.begin(), v.end());
    const double pos = q * static_cast<double>(v.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(pos);
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

bool inside(const Vec3d &x, const Vec3d &lo, const Vec3d &hi) {
    return x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y && x.z >= lo.z && x.z <= hi.z;
}

// The noise of each sensor's record over the `quiet` samples before `from`;
// a silent stretch (round-off only): a millionth of the window's largest value.
std::vector<double> noise_levels(const SensorRecords &r, std::size_t from, std::size_t to, std::size_t quiet) {
    std::vector<double> noise;
    for (const std::vector<double> &a : r.acceleration) {
        double n = ae::robust_noise(a, from > quiet ? from - quiet : 0, from);
        if (!(n > 0.0)) {
            double largest = 0.0;
            for (std::size_t k = from; k < std::min(to, a.size()); ++k)
                largest = std::max(largest, std::abs(a[k]));
            n = 1e-6 * largest;
        }
        noise.push_back(n);
    }
    return noise;
}

// Each sensor's first lobe in [from[s], to[s]) (none where the noise is 0).
std::vector<ae::Pick> first_lobes(const SensorRecords &r, const std::vector<std::size_t> &from,
                                  const std::vector<std::size_t> &to, const std::vector<double> &noise,
                                  const ae::LobePicker &picker) {
    std::vector<ae::Pick> picks;
    for (std::size_t s = 0; s < r.acceleration.size(); ++s)
        if (noise[s] > 0.0)
            for (std::size_t k : ae::lobe_picks(r.acceleration[s], from[s], to[s], noise[s], picker, 1))
                picks.push_back({s, r.time[k]});
    return picks;
}

// The sample at or after time t.
std::size_t sample_at(const SensorRecords &r, double t) {
    return static_cast<std::size_t>(std::lower_bound(r.time.begin(), r.time.end(), t) - r.time.begin());
}

// A second pass from a first location: every sensor picked again near its
// predicted arrival (a sensor whose first lobe was another wave's gets its P
// wave), those the wave reaches at grazing incidence left out. The first
// location stands if fewer than `fewest` sensors remain.
ae::RobustLocation second_pass(const SensorRecords &r, const ae::RobustLocation &first,
                               const std::vector<double> &noise, const LocationRules &rules, double tolerance) {
    const std::size_t ns = r.position.size();
    const ae::SourceLocation &l = first.location;
    std::vector<std::size_t> near_from(ns), near_to(ns);
    std::vector<double> predicted(ns);
    for (std::size_t k = 0; k < ns; ++k) {
        predicted[k] = l.origin_time + norm(r.position[k] - l.x) / rules.speed;
        near_from[k] = sample_at(r, predicted[k] - 3.0 * tolerance);
        near_to[k] = sample_at(r, predicted[k] + 2.0 * tolerance);
    }
    std::vector<ae::Arrival> second;
    for (const ae::Pick &p : first_lobes(r, near_from, near_to, noise, rules.picker)) {
        const Vec3d ray = r.position[p.sensor] - l.x;
        const bool grazing =
            r.normal.size() == ns && std::abs(dot(ray, r.normal[p.sensor])) < rules.grazing * norm(ray);
        if (!grazing && std::abs(p.time - predicted[p.sensor]) <= 2.0 * tolerance)
            second.push_back({r.position[p.sensor], p.time});
    }
    if (second.size() < rules.fewest)
        return first;
    const ae::RobustLocation again = ae::locate_rejecting(second, ae::LocationSettings{rules.speed}, l.x, l.origin_time,
                                                          rules.fewest, 2.0 * r.sample_dt);
    return std::isfinite(again.location.rms) ? again : first;
}

} // namespace

LocationOutcome locate_sources(H5File &f, const std::string &g, const std::vector<SourceWindow> &sources,
                               const std::vector<double> &others, double alone, const SensorRecords &r,
                               const LocationRules &rules) {
    LocationOutcome out;
    const double dt = r.sample_dt, travel = sensor_span(r.position) / rules.speed;
    const std::size_t quiet = static_cast<std::size_t>(std::max(20.0, std::round(alone / dt)));
    ae::AssociationSettings as;
    as.speed = rules.speed;
    as.tolerance = 4.0 * dt; // a pick's scatter is a few samples of a pulse tens of samples wide
    as.lo = rules.lo;
    as.hi = rules.hi;
    std::vector<std::int64_t> source, picked, used;
    std::vector<std::uint8_t> in;
    std::vector<double> x, y, z, error, origin, rms, located_errors;
    for (std::size_t e = 0; e < sources.size(); ++e) {
        const SourceWindow &w = sources[e];
        const auto first = std::lower_bound(others.begin(), others.end(), w.start - alone);
        const auto last = std::upper_bound(others.begin(), others.end(), w.end + alone);
        if (last - first != 1)
            continue; // another source's waves would be in its window
        ++out.isolated;
        as.t0_from = w.start - rules.origin_before;
        as.t0_to = w.end + rules.origin_after;
        const auto sample = [&](double t) { return sample_at(r, t); };
        const std::size_t from = sample(as.t0_from), to = sample(as.t0_to + travel + rules.origin_after);
        const std::vector<double> noise = noise_levels(r, from, to, quiet);
        const std::size_t ns = r.position.size();
        const std::vector<ae::Pick> picks =
            first_lobes(r, std::vector<std::size_t>(ns, from), std::vector<std::size_t>(ns, to), noise, rules.picker);
        std::vector<std::uint8_t> seen(r.position.size(), 0);
        std::size_t sensors_picked = 0;
        for (const ae::Pick &p : picks)
            sensors_picked += seen[p.sensor]++ == 0 ? 1 : 0;
        if (sensors_picked < rules.fewest)
            continue;
        ++out.picked;
        const ae::Association a = ae::associate(picks, r.position, as);
        if (a.picks.size() < rules.fewest)
            continue;
        std::vector<ae::Arrival> arrivals;
        for (std::size_t q : a.picks)
            arrivals.push_back({r.position[picks[q].sensor], picks[q].time});
        ae::RobustLocation l =
            ae::locate_rejecting(arrivals, ae::LocationSettings{rules.speed}, a.node, a.origin, rules.fewest, 2.0 * dt);
        if (std::isfinite(l.location.rms))
            l = second_pass(r, l, noise, rules, as.tolerance);
        const bool ok = std::isfinite(l.location.rms) && inside(l.location.x, rules.lo, rules.hi);
        source.push_back(static_cast<std::int64_t>(e));
        picked.push_back(static_cast<std::int64_t>(sensors_picked));
        used.push_back(static_cast<std::int64_t>(l.kept.size()));
        x.push_back(l.location.x.x);
        y.push_back(l.location.x.y);
        z.push_back(l.location.x.z);
        error.push_back(norm(l.location.x - w.truth));
        origin.push_back(l.location.origin_time);
        rms.push_back(l.location.rms);
        in.push_back(ok ? 1 : 0);
        if (ok)
            located_errors.push_back(error.back());
    }
    out.located = located_errors.size();
    out.error_median = quantile(located_errors, 0.5);
    out.error_p90 = quantile(located_errors, 0.9);
    f.write_array(g + "source", source, "1");
    f.write_array(g + "x", x, "m");
    f.write_array(g + "y", y, "m");
    f.write_array(g + "z", z, "m");
    f.write_array(g + "error", error, "m");
    f.write_array(g + "sensors_picked", picked, "1");
    f.write_array(g + "sensors_used", used, "1");
    f.write_array(g + "origin_time", origin, "s");
    f.write_array(g + "rms_residual", rms, "s");
    f.write_array(g + "inside", in, "1");
    write_scalar(f, g + "isolated", static_cast<double>(out.isolated), "1");
    write_scalar(f, g + "picked", static_cast<double>(out.picked), "1");
    write_scalar(f, g + "located_inside", static_cast<double>(out.located), "1");
    write_scalar(f, g + "error_median", out.error_median, "m");
    write_scalar(f, g + "error_p90", out.error_p90, "m");
    write_scalar(f, g + "isolation_window", alone, "s");
    write_scalar(f, g + "p_wave_speed", rules.speed, "m/s");
    f.set_attribute(g + "isolated", "rule",
                    "sources with no other source (break, event or softening onset) starting within "
                    "isolation_window of their start and end; only these are located");
    f.set_attribute(g + "picked", "rule", "isolated sources with first-lobe picks on at least 6 sensors");
    f.set_attribute(g + "x", "rule",
                    "each sensor's first lobe (from 5 x the noise before the window, peak at least 10 x, picked at "
                    "0.2 of its peak) between the earliest origin and the latest arrival; the grid node (21 per "
                    "axis over the specimen) and origin that gather the most sensors within 4 sample intervals of "
                    "t0 + distance / Vp; Geiger's method from it on those picks, the worst dropped while its "
                    "residual exceeds 2 sample intervals and more than 6 remain; then every sensor picked again "
                    "within 8 sample intervals of its predicted arrival, those at incidence cosine below 0.2 left "
                    "out, and located once more (kept if 6 picks or more)");
    f.set_attribute(g + "inside", "rule", "1: located inside the specimen's box (only these count as located)");
    f.set_attribute(g + "error", "meaning", "distance from the located source to the source's true position");
    return out;
}

double active_source_speed(H5File &f, const std::vector<Vec3d> &sensors, const ae::LobePicker &picker) {
    const std::string g = "/sensors/active_source/";
    if (!f.exists(g + "normal_velocity"))
        return 0.0;
    const std::vector<std::int64_t> source = f.read<std::int64_t>(g + "source");
    const std::vector<double> v = f.read<double>(g + "normal_velocity");
    const std::size_t steps = static_cast<std::size_t>(f.read_integer(g + "steps")), ns = sensors.size();
    const double dt = f.read_scalar(g + "dt");
    if (ns < 2 || steps < 3 || v.size() < source.size() * steps * ns)
        return 0.0;
    std::vector<std::int64_t> shot, receiver;
    std::vector<double> distance, arrival;
    for (std::size_t k = 0; k < source.size(); ++k) {
        const std::size_t src = static_cast<std::size_t>(source[k]);
        if (src >= ns)
            continue;
        for (std::size_t s = 0; s < ns; ++s) {
            if (s == src)
                continue;
            std::vector<double> a(steps - 1);
            for (std::size_t t = 0; t + 1 < steps; ++t)
                a[t] = (v[(k * steps + t + 1) * ns + s] - v[(k * steps + t) * ns + s]) / dt;
            const std::size_t on = ae::first_arrival(a, picker);
            if (on >= a.size())
                continue;
            shot.push_back(static_cast<std::int64_t>(src));
            receiver.push_back(static_cast<std::int64_t>(s));
            distance.push_back(norm(sensors[s] - sensors[src]));
            arrival.push_back(static_cast<double>(on + 2) * dt); // sample t + 1 of the record, a step after the pulse
        }
    }
    const ae::WaveSpeedFit fit = ae::fit_wave_speed(distance, arrival, 4.0 * dt);
    const std::string a = "/analysis/active_source/";
    f.write_array(a + "source", shot, "1");
    f.write_array(a + "receiver", receiver, "1");
    f.write_array(a + "distance", distance, "m");
    f.write_array(a + "arrival_time", arrival, "s");
    f.write_array(a + "kept", fit.kept, "1");
    write_scalar(f, a + "p_wave_speed", fit.speed, "m/s");
    write_scalar(f, a + "intercept", fit.intercept, "s");
    write_scalar(f, a + "rms_residual", fit.rms, "s");
    f.set_attribute(a + "p_wave_speed", "rule",
                    "1 / slope of the least-squares line of the first-lobe arrival times (the location picker's) "
                    "against the source-receiver distances, arrivals off by more than 3 median absolute residuals "
                    "dropped");
    return fit.speed;
}

} // namespace aedem::analysis
