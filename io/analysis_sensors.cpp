#include "io/analysis_parts.hpp"

#include "ae/location.hpp"
#include "ae/picking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aedem::analysis {

namespace {

// Picks on one record per sensor, matched to the events: which sensor saw
// which event, and when.
struct SensorPicks {
    std::vector<std::int64_t> sensor, event;
    std::vector<double> time;
    std::vector<std::vector<std::uint8_t>> detected; // [sensor][event]
    std::size_t matched = 0;
};

// `records`: the picker's (characteristic) records; `raw`, when given, the
// signed records whose AIC onset before each trigger is the pick's time.
SensorPicks pick_and_match(const std::vector<std::vector<double>> &records, const std::vector<std::vector<double>> *raw,
                           const std::vector<double> &time, const std::vector<double> &xyz,
                           const std::vector<ae::EventWindow> &windows, const ae::PickerSettings &pk,
                           const ae::MatchRule &rule) {
    SensorPicks out;
    out.detected.assign(records.size(), std::vector<std::uint8_t>(windows.size(), 0));
    // the AIC window: 8 STA windows of noise before the trigger, one STA window after it
    const std::size_t before = 8 * static_cast<std::size_t>(std::max(pk.sta, 1)),
                      after = static_cast<std::size_t>(std::max(pk.sta, 1));
    for (std::size_t s = 0; s < records.size(); ++s) {
        std::vector<double> times;
        std::size_t previous = 0;
        for (std::size_t k : ae::sta_lta_picks(records[s], pk)) {
            // the onset lies between the previous pick and the trigger
            const std::size_t from = std::max(k > before ? k - before : 0, previous);
            const std::size_t onset = std::min(raw ? ae::aic_onset((*raw)[s], from, k + after + 1) : k, k);
            times.push_back(time[onset]);
            previous = k + 1;
        }
        const std::vector<std::int64_t> m =
            ae::match_picks(times, xyz[3 * s], xyz[3 * s + 1], xyz[3 * s + 2], windows, rule);
        for (std::size_t q = 0; q < times.size(); ++q) {
            out.sensor.push_back(static_cast<std::int64_t>(s));
            out.time.push_back(times[q]);
            out.event.push_back(m[q]);
            if (m[q] >= 0) {
                out.detected[s][static_cast<std::size_t>(m[q])] = 1;
                ++out.matched;
            }
        }
    }
    return out;
}

// A sensor's acceleration along its face normal: the normal velocity
// differenced between samples. The loading's steady surface motion and a
// fragment that drifts away have none; an arriving wave has. Its square is
// the picker's record.
std::vector<double> normal_acceleration(const std::vector<double> &vn, const std::vector<double> &time, std::size_t ns,
                                        std::size_t s, std::size_t nt) {
    std::vector<double> r(nt, 0.0);
    for (std::size_t t = 1; t < nt; ++t) {
        const double dt = time[t] - time[t - 1];
        r[t] = dt > 0.0 ? (vn[t * ns + s] - vn[(t - 1) * ns + s]) / dt : 0.0;
    }
    return r;
}

double quantile(std::vector<double> v, double q) {
    if (v.empty())
        return std::nan("");
    std::sort(v.begin(), v.end());
    const double pos = q * static_cast<double>(v.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(pos);
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

} // namespace

// Each event seen by four sensors or more is located from the first pick of
// each of them (Geiger's method, P-wave speed `vp`), against its breaks' centroid.
void locate_events(H5File &f, AnalysisSummary &a, const ae::EventCatalog &events, const SensorPicks &picks,
                   const std::vector<double> &xyz, double vp, double sample_dt, double picker_window,
                   const Vec3d &box_lo, const Vec3d &box_hi) {
    const std::size_t ne = events.events.size(), ns = picks.detected.size();
    std::vector<std::vector<double>> first(ne, std::vector<double>(ns, std::numeric_limits<double>::infinity()));
    for (std::size_t q = 0; q < picks.time.size(); ++q)
        if (picks.event[q] >= 0) {
            double &t = first[static_cast<std::size_t>(picks.event[q])][static_cast<std::size_t>(picks.sensor[q])];
            t = std::min(t, picks.time[q]);
        }
    // Only an event alone in time can be told apart at the sensors: no other
    // event starts within the longest travel across the sensor array (plus the
    // picker's window) before its start or after its end.
    Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (std::size_t s = 0; s < ns; ++s) {
        lo = {std::min(lo.x, xyz[3 * s]), std::min(lo.y, xyz[3 * s + 1]), std::min(lo.z, xyz[3 * s + 2])};
        hi = {std::max(hi.x, xyz[3 * s]), std::max(hi.y, xyz[3 * s + 1]), std::max(hi.z, xyz[3 * s + 2])};
    }
    const double alone = norm(hi - lo) / vp + picker_window;
    std::vector<double> starts;
    for (const ae::AeEvent &ev : events.events)
        starts.push_back(ev.start_time);
    std::sort(starts.begin(), starts.end());
    const auto isolated = [&](const ae::AeEvent &ev) {
        const auto from = std::lower_bound(starts.begin(), starts.end(), ev.start_time - alone);
        const auto last = std::upper_bound(starts.begin(), starts.end(), ev.end_time + alone);
        return last - from == 1; // itself only
    };
    std::vector<std::int64_t> event, used;
    std::vector<std::uint8_t> inside;
    std::vector<double> x, y, z, error, origin, rms, error_inside;
    a.isolated_events = 0;
    for (std::size_t e = 0; e < ne; ++e) {
        if (!isolated(events.events[e]))
            continue;
        ++a.isolated_events;
        std::vector<ae::Arrival> arrivals;
        for (std::size_t s = 0; s < ns; ++s)
            if (std::isfinite(first[e][s]))
                arrivals.push_back({{xyz[3 * s], xyz[3 * s + 1], xyz[3 * s + 2]}, first[e][s]});
        if (arrivals.size() < 4)
            continue;
        ae::SourceLocation l = ae::locate(arrivals, ae::LocationSettings{vp});
        // a pick of another wave (a neighbouring event's, a reflection) spoils the fit: while the
        // residuals exceed two sample intervals and five arrivals or more remain, the worst one goes
        while (arrivals.size() > 4 && l.rms > 2.0 * sample_dt) {
            std::size_t worst = 0;
            double largest = -1.0;
            for (std::size_t q = 0; q < arrivals.size(); ++q) {
                const double r = std::abs(arrivals[q].time - l.origin_time - norm(l.x - arrivals[q].sensor) / vp);
                if (r > largest) {
                    largest = r;
                    worst = q;
                }
            }
            arrivals.erase(arrivals.begin() + static_cast<std::ptrdiff_t>(worst));
            l = ae::locate(arrivals, ae::LocationSettings{vp});
        }
        const ae::AeEvent &ev = events.events[e];
        event.push_back(static_cast<std::int64_t>(e));
        used.push_back(static_cast<std::int64_t>(arrivals.size()));
        x.push_back(l.x.x);
        y.push_back(l.x.y);
        z.push_back(l.x.z);
        error.push_back(norm(l.x - Vec3d{ev.x, ev.y, ev.z}));
        origin.push_back(l.origin_time);
        rms.push_back(l.rms);
        // a source outside the specimen is no location (the fit ran off with inconsistent picks)
        const bool in = l.x.x >= box_lo.x && l.x.x <= box_hi.x && l.x.y >= box_lo.y && l.x.y <= box_hi.y &&
                        l.x.z >= box_lo.z && l.x.z <= box_hi.z;
        inside.push_back(in ? 1 : 0);
        if (in)
            error_inside.push_back(error.back());
    }
    a.located = error_inside.size();
    a.p_wave_speed = vp;
    a.location_error_median = quantile(error_inside, 0.5);
    a.location_error_p90 = quantile(error_inside, 0.9);
    const std::string g = "/analysis/location/";
    f.write_array(g + "event", event, "1");
    f.write_array(g + "x", x, "m");
    f.write_array(g + "y", y, "m");
    f.write_array(g + "z", z, "m");
    f.write_array(g + "error", error, "m");
    f.write_array(g + "sensors_used", used, "1");
    f.write_array(g + "origin_time", origin, "s");
    f.write_array(g + "rms_residual", rms, "s");
    f.write_array(g + "inside", inside, "1");
    f.set_attribute(g + "inside", "rule",
                    "1: the source lies inside the specimen's initial bounding box (the only ones "
                    "counted as located; error_median and error_p90 are over these)");
    write_scalar(f, g + "located_inside", static_cast<double>(a.located), "1");
    write_scalar(f, g + "p_wave_speed", vp, "m/s");
    write_scalar(f, g + "isolated_events", static_cast<double>(a.isolated_events), "1");
    write_scalar(f, g + "isolation_window", alone, "s");
    f.set_attribute(
        g + "isolated_events", "rule",
        "events with no other event starting within isolation_window (the "
        "longest travel across the sensor array at the P-wave speed plus the STA window) of their start and end; "
        "only these are located");
    write_scalar(f, g + "error_median", a.location_error_median, "m");
    write_scalar(f, g + "error_p90", a.location_error_p90, "m");
    f.set_attribute(g + "error", "meaning", "distance from the located source to the centroid of the event's breaks");
    f.set_attribute(
        g + "x", "rule",
        "Geiger's method (damped Gauss-Newton on x, y, z and the origin time) on the first acceleration pick "
        "(AIC onset) of each sensor matched to the event, events with 4 sensors or more; while the rms residual "
        "exceeds two sample intervals and 5 arrivals or more remain, the worst arrival is dropped; P-wave speed "
        "from the measured modulus, the Poisson ratio (/analysis/specimen/poisson_ratio_for_wave_speeds) and the bulk "
        "density");
}

// Picks on every sensor, matched to the events (paper Fig. 9), the detection
// rate against the number of sensors (the first k of the spread-out list),
// and the events located from the picks.
void analyse_sensors(H5File &f, AnalysisSummary &a, const ae::EventCatalog &events, double vp) {
    const std::string g = "/sensors/";
    f.remove(g + "picks");
    f.remove(g + "picks_kinetic_energy");
    if (!f.exists(g + "kinetic_energy/value"))
        return;
    const std::vector<std::uint32_t> ids = f.read<std::uint32_t>(g + "particle");
    const std::vector<double> xyz = f.read<double>(g + "position");
    const std::vector<double> time = f.read<double>(g + "kinetic_energy/time");
    const std::vector<double> ke = f.read<double>(g + "kinetic_energy/value");
    const bool velocity = f.exists(g + "normal_velocity/value");
    const std::vector<double> vn = velocity ? f.read<double>(g + "normal_velocity/value") : std::vector<double>{};
    const std::size_t ns = ids.size();
    std::size_t nt = std::min(time.size(), ns ? ke.size() / ns : 0);
    if (velocity)
        nt = std::min(nt, vn.size() / std::max<std::size_t>(ns, 1));
    if (ns == 0 || nt < 2 || xyz.size() != 3 * ns)
        return;
    ae::PickerSettings pk;
    pk.sta = static_cast<int>(f.read_integer(g + "picker/sta_samples"));
    pk.lta = static_cast<int>(f.read_integer(g + "picker/lta_samples"));
    pk.trigger = f.read_scalar(g + "picker/trigger_ratio");
    pk.detrigger = f.read_scalar(g + "picker/detrigger_ratio");
    const double sample_dt = (time[nt - 1] - time[0]) / static_cast<double>(nt - 1);
    // slowest accepted wave: half the shear-wave speed (the speed behind the default Tc)
    const ae::MatchRule rule{a.shear_wave_speed > 0.0 ? 0.5 * a.shear_wave_speed : 1e300, pk.sta * sample_dt};
    std::vector<ae::EventWindow> windows;
    for (const ae::AeEvent &e : events.events)
        windows.push_back({e.start_time, e.end_time, e.x, e.y, e.z});
    const std::size_t ne = windows.size();
    std::vector<std::vector<double>> energy_records(ns, std::vector<double>(nt)), acceleration, squared;
    for (std::size_t s = 0; s < ns; ++s)
        for (std::size_t t = 0; t < nt; ++t)
            energy_records[s][t] = ke[t * ns + s];
    for (std::size_t s = 0; s < ns && velocity; ++s) {
        acceleration.push_back(normal_acceleration(vn, time, ns, s, nt));
        squared.push_back(acceleration.back());
        for (double &v : squared.back())
            v *= v;
    }
    const SensorPicks by_energy = pick_and_match(energy_records, nullptr, time, xyz, windows, pk, rule);
    const SensorPicks picks =
        velocity ? pick_and_match(squared, &acceleration, time, xyz, windows, pk, rule) : by_energy;
    std::vector<std::int64_t> hits(ne, 0);
    for (std::size_t s = 0; s < ns; ++s)
        for (std::size_t e = 0; e < ne; ++e)
            hits[e] += picks.detected[s][e];
    a.sensors = ns;
    a.picks = picks.time.size();
    a.matched_picks = picks.matched;
    a.picks_kinetic = by_energy.time.size();
    a.matched_picks_kinetic = by_energy.matched;
    for (std::size_t k = 1; k < ns; k = k < 5 ? k + 1 : 2 * k)
        a.sensor_counts.push_back(k);
    a.sensor_counts.push_back(ns);
    std::vector<std::uint8_t> all(ne, 1), large(ne, 0);
    for (std::size_t e = 0; e < ne; ++e)
        large[e] =
            ae::magnitude_from_energy(ae::magnitude_energy(events.events[e], a.magnitude_energy)) >= a.gr.mc ? 1 : 0;
    a.detection_rate = ae::detection_rate(picks.detected, a.sensor_counts, all);
    a.detection_rate_above_mc = ae::detection_rate(picks.detected, a.sensor_counts, large);
    a.detection_rate_kinetic = ae::detection_rate(by_energy.detected, a.sensor_counts, all);
    const char *match_rule = "STA/LTA pick at t matches the latest event with start <= t <= end + distance / (0.5 Vs) "
                             "+ STA window; -1: none";
    const auto write_picks = [&](const std::string &group, const SensorPicks &p, const char *record) {
        f.write_array(group + "sensor", p.sensor, "1");
        f.write_array(group + "time", p.time, "s");
        f.write_array(group + "event", p.event, "1");
        f.set_attribute(group + "event", "rule", match_rule);
        f.set_attribute(group + "time", "record", record);
    };
    write_picks(g + "picks/", picks,
                velocity ? "squared acceleration along the face normal (normal velocity differenced between samples)"
                         : "kinetic energy (this run recorded no normal velocity)");
    write_picks(g + "picks_kinetic_energy/", by_energy, "kinetic energy of the sensor particle");
    f.write_array("/events/ae/sensor_hits", hits, "1");
    std::vector<std::int64_t> counts(a.sensor_counts.begin(), a.sensor_counts.end());
    const std::string an = "/analysis/sensors/";
    f.write_array(an + "sensor_count", counts, "1");
    f.write_array(an + "detection_rate", a.detection_rate, "1");
    f.write_array(an + "detection_rate_above_mc", a.detection_rate_above_mc, "1");
    f.write_array(an + "detection_rate_kinetic_energy", a.detection_rate_kinetic, "1");
    f.set_attribute(an + "detection_rate", "rule",
                    "fraction of the AE events matched by a pick on at least one of the first k sensors");
    f.set_attribute(an + "detection_rate_kinetic_energy", "rule",
                    "the same with the picker on the sensors' kinetic energy");
    write_scalar(f, an + "matched_pick_fraction",
                 a.picks ? static_cast<double>(a.matched_picks) / static_cast<double>(a.picks) : std::nan(""), "1");
    write_scalar(f, an + "matched_pick_fraction_kinetic_energy",
                 a.picks_kinetic ? static_cast<double>(a.matched_picks_kinetic) / static_cast<double>(a.picks_kinetic)
                                 : std::nan(""),
                 "1");
    if (velocity && vp > 0.0) {
        // the specimen's initial bounding box (sphere surfaces included)
        const std::vector<double> x0 = f.read<double>("/particles/specimen/initial_position");
        const std::vector<double> r0 = f.read<double>("/particles/specimen/radius");
        Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
        for (std::size_t i = 0; i < r0.size() && 3 * i + 2 < x0.size(); ++i) {
            lo = {std::min(lo.x, x0[3 * i] - r0[i]), std::min(lo.y, x0[3 * i + 1] - r0[i]),
                  std::min(lo.z, x0[3 * i + 2] - r0[i])};
            hi = {std::max(hi.x, x0[3 * i] + r0[i]), std::max(hi.y, x0[3 * i + 1] + r0[i]),
                  std::max(hi.z, x0[3 * i + 2] + r0[i])};
        }
        locate_events(f, a, events, picks, xyz, vp, sample_dt, pk.sta * sample_dt, lo, hi);
    }
}

} // namespace aedem::analysis
