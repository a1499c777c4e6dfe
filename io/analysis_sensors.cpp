#include "io/analysis_parts.hpp"

#include "ae/picking.hpp"
#include "io/analysis_location.hpp"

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

} // namespace

// The events, and the bonds' softening onsets when the run recorded them,
// located from the sensors' records: the P-wave speed of the calibration
// shots when there were any, else vp (from the measured modulus).
void locate_all(H5File &f, AnalysisSummary &a, const ae::EventCatalog &events, SensorRecords &records, double vp,
                const ae::PickerSettings &pk) {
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
    LocationRules rules;
    const double measured = active_source_speed(f, records.position, rules.picker);
    a.p_wave_speed_modulus = vp;
    a.p_wave_speed_measured = measured > 0.0;
    a.p_wave_speed = a.p_wave_speed_measured ? measured : vp;
    rules.speed = a.p_wave_speed;
    rules.lo = lo;
    rules.hi = hi;
    // only a source alone in time can be told apart at the sensors: no other starts within the longest travel
    // across the sensor array (plus the STA window) of it
    Vec3d slo{1e300, 1e300, 1e300}, shi{-1e300, -1e300, -1e300};
    for (const Vec3d &p : records.position) {
        slo = {std::min(slo.x, p.x), std::min(slo.y, p.y), std::min(slo.z, p.z)};
        shi = {std::max(shi.x, p.x), std::max(shi.y, p.y), std::max(shi.z, p.z)};
    }
    const double alone = norm(shi - slo) / rules.speed + pk.sta * records.sample_dt;
    const bool onsets = f.exists("/events/softening/time");
    const std::vector<double> onset_time = onsets ? f.read<double>("/events/softening/time") : std::vector<double>{};
    std::vector<double> starts = onset_time;
    std::vector<SourceWindow> windows;
    for (const ae::AeEvent &ev : events.events) {
        starts.push_back(ev.start_time);
        windows.push_back({ev.start_time, ev.end_time, {ev.x, ev.y, ev.z}});
    }
    std::sort(starts.begin(), starts.end());
    // an event's waves may leave before its first break (its bonds softened first): its origin from `alone`
    // before its start to a few samples after its end
    rules.origin_before = alone;
    rules.origin_after = 4.0 * records.sample_dt;
    const LocationOutcome ev = locate_sources(f, "/analysis/location/", windows, starts, alone, records, rules);
    a.isolated_events = ev.isolated;
    a.picked_events = ev.picked;
    a.located = ev.located;
    a.location_error_median = ev.error_median;
    a.location_error_p90 = ev.error_p90;
    write_scalar(f, "/analysis/location/p_wave_speed_modulus", vp, "m/s");
    f.set_attribute("/analysis/location/p_wave_speed", "source",
                    a.p_wave_speed_measured ? "the calibration shots (/analysis/active_source)"
                                            : "the measured modulus, Poisson ratio and bulk density (no shots)");
    if (!onsets)
        return;
    const std::vector<double> ox = f.read<double>("/events/softening/x"), oy = f.read<double>("/events/softening/y"),
                              oz = f.read<double>("/events/softening/z");
    std::vector<SourceWindow> onset_windows;
    for (std::size_t k = 0; k < onset_time.size() && k < ox.size(); ++k)
        onset_windows.push_back({onset_time[k], onset_time[k], {ox[k], oy[k], oz[k]}});
    // a bond sheds its force within some microseconds of passing its strength
    rules.origin_before = rules.origin_after = alone / 3.0;
    const LocationOutcome on =
        locate_sources(f, "/analysis/location_softening/", onset_windows, starts, alone, records, rules);
    a.onsets = onset_windows.size();
    a.onsets_isolated = on.isolated;
    a.onsets_picked = on.picked;
    a.onsets_located = on.located;
    a.onset_error_median = on.error_median;
    a.onset_error_p90 = on.error_p90;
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
        SensorRecords records{std::vector<double>(time.begin(), time.begin() + static_cast<std::ptrdiff_t>(nt)),
                              std::move(acceleration),
                              {},
                              {},
                              sample_dt};
        for (std::size_t s = 0; s < ns; ++s)
            records.position.push_back({xyz[3 * s], xyz[3 * s + 1], xyz[3 * s + 2]});
        if (f.exists(g + "normal")) {
            const std::vector<double> n = f.read<double>(g + "normal");
            for (std::size_t s = 0; s < ns && 3 * s + 2 < n.size(); ++s)
                records.normal.push_back({n[3 * s], n[3 * s + 1], n[3 * s + 2]});
        }
        locate_all(f, a, events, records, vp, pk);
    }
}

} // namespace aedem::analysis
