#include "io/ae_analysis.hpp"

#include "core/version.hpp"
#include "ae/location.hpp"
#include "ae/moment_tensor.hpp"
#include "ae/picking.hpp"

#include "sim/measurements.hpp"
#include "io/case_config.hpp"
#include "io/csv_reader.hpp"
#include "io/h5_writer.hpp"

#include "io/console.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>

namespace aedem {

namespace {

struct Series {
    std::vector<double> time, strain, stress, cycle, loading; // cycle/loading: empty unless recorded
    std::vector<double> gauge_axial, lateral, volumetric;     // empty unless the run had valid gauges
    // a confined test: the axial stress (stress holds the deviator), the side walls' stresses and the stage
    std::vector<double> axial, confining_x, confining_y, stage;
    double pressure = 0.0;
    bool tension = false; // direct tension: strain is the elongation, stress the tension
    double disc_diameter = 0.0, disc_thickness = 0.0, loaded_area = 0.0; // a Brazilian disc
};

// Events, magnitudes, G-R and Kaiser point from breaks (or catalogue events).
AnalysisSummary analyse(const ae::BreakCatalog &breaks, const Series &series, const AnalysisSettings &s,
                        ae::EventCatalog &events) {
    AnalysisSummary out;
    out.lc = s.lc;
    out.tc = s.tc;
    out.magnitude_energy = s.magnitude_energy;
    out.breaks = breaks.size();
    events = ae::cluster_breaks(breaks, ae::ClusteringParams{out.lc, out.tc});
    out.events = events.events.size();
    std::vector<double> magnitudes, start, energy;
    for (const ae::AeEvent &e : events.events) {
        magnitudes.push_back(ae::magnitude_from_energy(ae::magnitude_energy(e, s.magnitude_energy)));
        start.push_back(e.start_time);
        energy.push_back(e.energy);
    }
    out.gr = ae::gutenberg_richter(magnitudes, s.bin_width);
    out.b_series = ae::b_value_series(start, magnitudes, 200, 50, s.bin_width);
    out.kaiser = ae::kaiser_point(start, energy, series.time, series.strain, series.stress, s.onset_fraction);
    if (!series.cycle.empty()) out.felicity = ae::felicity_ratios(start, series.time, series.stress, series.cycle, series.loading);
    return out;
}

template <class T> std::vector<T> column(const std::vector<ae::AeEvent> &ev, T ae::AeEvent::*field) {
    std::vector<T> out;
    for (const ae::AeEvent &e : ev) out.push_back(e.*field);
    return out;
}

void write_scalar(H5File &f, const std::string &path, double v, const std::string &unit) {
    f.write_array(path, std::vector<double>{v}, unit);
}

void write_events(H5File &f, const AnalysisSummary &a, const ae::EventCatalog &events, const Series &series) {
    const auto &ev = events.events;
    const std::string e = "/events/ae/";
    f.write_array(e + "id", column(ev, &ae::AeEvent::id), "1");
    f.write_array(e + "start_time", column(ev, &ae::AeEvent::start_time), "s");
    f.write_array(e + "end_time", column(ev, &ae::AeEvent::end_time), "s");
    std::vector<double> strain;
    for (const ae::AeEvent &x : ev) strain.push_back(ae::interpolate(series.time, series.strain, x.start_time));
    f.write_array(e + "start_strain", strain, "1");
    f.write_array(e + "break_count", column(ev, &ae::AeEvent::break_count), "1");
    f.write_array(e + "particle_count", column(ev, &ae::AeEvent::particle_count), "1");
    f.write_array(e + "x", column(ev, &ae::AeEvent::x), "m");
    f.write_array(e + "y", column(ev, &ae::AeEvent::y), "m");
    f.write_array(e + "z", column(ev, &ae::AeEvent::z), "m");
    f.write_array(e + "energy", column(ev, &ae::AeEvent::energy), "J");
    f.write_array(e + "energy_max", column(ev, &ae::AeEvent::energy_max), "J");
    f.write_array(e + "tensile", column(ev, &ae::AeEvent::tensile), "1");
    f.write_array(e + "shear", column(ev, &ae::AeEvent::shear), "1");
    std::vector<double> magnitude;
    for (const ae::AeEvent &x : ev) magnitude.push_back(ae::magnitude_from_energy(ae::magnitude_energy(x, a.magnitude_energy)));
    f.write_array(e + "magnitude", magnitude, "1");
    f.set_attribute(e + "magnitude", "definition", ae::magnitude_energy_definition(a.magnitude_energy));
    f.set_attribute(e + "magnitude", "energy",
                    a.magnitude_energy == ae::MagnitudeEnergy::largest_break ? "energy_max" : "energy");
    f.write_array(e + "break_event", events.event_of_break, "1");
    f.set_attribute(e + "break_event", "meaning", "event id of each row of /events/breaks");
    f.write_array(e + "growth/event", events.growth.event, "1");
    f.write_array(e + "growth/time", events.growth.time, "s");
    f.write_array(e + "growth/particles", events.growth.particles, "1");
    f.write_array(e + "growth/breaks", events.growth.breaks, "1");
    f.set_attribute(e + "growth/time", "meaning", "time since the event's first break (paper Fig. 4)");
    write_scalar(f, e + "length_window", a.lc, "m");
    write_scalar(f, e + "time_window", a.tc, "s");
    write_scalar(f, "/analysis/specimen/elastic_modulus", a.modulus, "Pa");
    write_scalar(f, "/analysis/specimen/shear_wave_speed", a.shear_wave_speed, "m/s");
    if (a.catalogue) return;
    const std::string sp = "/analysis/specimen/";
    write_scalar(f, sp + "poisson_ratio", a.gauges.poisson_ratio, "1");
    f.set_attribute(sp + "poisson_ratio", "meaning",
                    "-d(lateral strain) / d(axial strain) of the interior gauges over the linear stage; NaN without gauges");
    write_scalar(f, sp + "gauge_modulus", a.gauges.modulus, "Pa");
    f.set_attribute(sp + "gauge_modulus", "meaning", "d(stress) / d(axial gauge strain) over the linear stage");
    write_scalar(f, sp + "dilatancy_onset_strain", a.gauges.dilatancy_strain, "1");
    write_scalar(f, sp + "dilatancy_onset_stress", a.gauges.dilatancy_stress, "Pa");
    f.set_attribute(sp + "dilatancy_onset_strain", "meaning",
                    "platen strain where the volumetric strain stops growing before the peak; NaN if it grows to the peak");
    write_scalar(f, sp + "poisson_ratio_for_wave_speeds", a.poisson_used, "1");
    if (a.brazilian) {
        write_scalar(f, "/analysis/brazilian/tensile_strength", a.brazilian_strength, "Pa");
        write_scalar(f, "/analysis/brazilian/peak_force", a.brazilian_force, "N");
        write_scalar(f, "/analysis/brazilian/peak_strain", a.brazilian_strain, "1");
        f.set_attribute("/analysis/brazilian/tensile_strength", "meaning", "2 F / (pi D t), F the largest mean platen force");
    }
    if (a.tension) {
        write_scalar(f, "/analysis/tension/tensile_strength", a.tensile_strength, "Pa");
        write_scalar(f, "/analysis/tension/peak_strain", a.tensile_peak_strain, "1");
        f.set_attribute("/analysis/tension/tensile_strength", "meaning",
                        "direct tension: the largest mean grip force over the cross-section");
    }
    if (a.confinement.present) {
        const AnalysisSummary::Confinement &c = a.confinement;
        const std::string g = "/analysis/confinement/";
        write_scalar(f, g + "pressure", c.pressure, "Pa");
        write_scalar(f, g + "hydrostatic_end_time", c.hydrostatic_end_time, "s");
        write_scalar(f, g + "peak_axial_stress", c.peak_axial_stress, "Pa");
        write_scalar(f, g + "peak_deviator_stress", c.peak_deviator, "Pa");
        write_scalar(f, g + "peak_strain", c.peak_strain, "1");
        write_scalar(f, g + "confining_stress_at_peak", c.confining_at_peak, "Pa");
        write_scalar(f, g + "wall_deviation_p95", c.deviation_p95, "1");
        write_scalar(f, g + "wall_deviation_max", c.deviation_max, "1");
        f.set_attribute(g + "wall_deviation_p95", "meaning",
                        "|side wall stress - pressure| / pressure over the axial stage up to the peak, both side pairs: 95th percentile");
        f.set_attribute("/analysis/specimen/elastic_modulus", "stress", "the deviator sigma1 - sigma3");
    }
    f.set_attribute(sp + "poisson_ratio_for_wave_speeds", "source", a.poisson_source);
}

// One G-R fit under `gr` ("/analysis/gutenberg_richter/" or its kinetic twin);
// `definition` names the magnitudes it fitted.
void write_gutenberg_richter(H5File &f, const ae::GutenbergRichter &g, const std::string &gr, const std::string &definition) {
    f.write_array(gr + "magnitude", g.magnitude, "1");
    f.write_array(gr + "count", g.count, "1");
    f.write_array(gr + "cumulative_count", g.cumulative, "1");
    write_scalar(f, gr + "bin_width", g.bin_width, "1");
    write_scalar(f, gr + "mc_max_curvature", g.mc_max_curvature, "1");
    write_scalar(f, gr + "mc", g.mc, "1");
    write_scalar(f, gr + "mc_goodness_of_fit", g.mc_goodness_of_fit, "1");
    write_scalar(f, gr + "goodness_of_fit", g.goodness_of_fit, "%");
    write_scalar(f, gr + "goodness_of_fit_valid", g.goodness_of_fit_valid ? 1.0 : 0.0, "1");
    write_scalar(f, gr + "events_above_mc", static_cast<double>(g.events_above_mc), "1");
    write_scalar(f, gr + "b_mle", g.b_mle, "1");
    write_scalar(f, gr + "a_mle", g.a_mle, "1");
    write_scalar(f, gr + "b_mle_shi_bolt_sigma", g.b_shi_bolt, "1");
    write_scalar(f, gr + "b_mle_bootstrap_low", g.b_bootstrap_low, "1");
    write_scalar(f, gr + "b_mle_bootstrap_high", g.b_bootstrap_high, "1");
    write_scalar(f, gr + "b_lsq", g.b_lsq, "1");
    write_scalar(f, gr + "a_lsq", g.a_lsq, "1");
    write_scalar(f, gr + "b_lsq_from", g.lsq_from, "1");
    write_scalar(f, gr + "b_lsq_to", g.lsq_to, "1");
    write_scalar(f, gr + "valid", g.valid ? 1.0 : 0.0, "1");
    f.set_attribute(gr + "valid", "rule",
                    g.valid ? "at least 10 events above Mc"
                            : fmt::format("{} events above Mc: below the 10 a b value needs (NaN where not computable at all)",
                                          g.events_above_mc));
    f.set_attribute(gr + "b_lsq", "rule", "least squares of log10 N(>=M) over bins from the fullest bin up to the last with N >= 2");
    f.set_attribute(gr + "b_mle", "rule", "Aki-Utsu with binning correction over M >= mc = maximum curvature (1-2-1 smoothed) + 0.2");
    f.set_attribute(gr + "magnitude", "definition", definition);
}

// Cumulative AE number and energy, and the AE energy rate, on the sample
// times of the observables (paper Figs. 5 and 7).
void write_ae_series(H5File &f, const std::vector<ae::AeEvent> &ev, const Series &series) {
    std::vector<double> count(series.time.size(), 0.0), energy(series.time.size(), 0.0), rate(series.time.size(), 0.0);
    std::vector<std::pair<double, double>> starts;
    for (const ae::AeEvent &x : ev) starts.emplace_back(x.start_time, x.energy);
    std::sort(starts.begin(), starts.end());
    std::size_t q = 0;
    double c = 0.0, en = 0.0;
    for (std::size_t k = 0; k < series.time.size(); ++k) {
        while (q < starts.size() && starts[q].first <= series.time[k]) { c += 1.0; en += starts[q].second; ++q; }
        count[k] = c;
        energy[k] = en;
        if (k > 0 && series.time[k] > series.time[k - 1])
            rate[k] = (energy[k] - energy[k - 1]) / (series.time[k] - series.time[k - 1]);
    }
    const std::string ts = "/analysis/ae_series/";
    f.write_array(ts + "time", series.time, "s");
    f.write_array(ts + "strain", series.strain, "1");
    f.write_array(ts + "cumulative_count", count, "1");
    f.write_array(ts + "cumulative_energy", energy, "J");
    f.write_array(ts + "energy_rate", rate, "J/s");
    f.set_attribute(ts + "energy_rate", "meaning", "AE energy of the events starting in each sample interval / its length");
}

void write_felicity(H5File &f, const std::vector<ae::FelicityRatio> &felicity) {
    if (felicity.empty()) return;
    const std::string fr = "/analysis/felicity/";
    std::vector<std::int64_t> cyc, count;
    std::vector<double> t0, prev, onset, ratio;
    for (const ae::FelicityRatio &x : felicity) {
        cyc.push_back(x.cycle);
        count.push_back(x.events_on_leg);
        t0.push_back(x.reload_time);
        prev.push_back(x.previous_max_stress);
        onset.push_back(x.onset_stress);
        ratio.push_back(x.ratio);
    }
    f.write_array(fr + "cycle", cyc, "1");
    f.write_array(fr + "reload_time", t0, "s");
    f.write_array(fr + "previous_max_stress", prev, "Pa");
    f.write_array(fr + "onset_stress", onset, "Pa");
    f.write_array(fr + "ratio", ratio, "1");
    f.write_array(fr + "events_on_leg", count, "1");
    f.set_attribute(fr + "ratio", "rule", "stress at the 3rd AE event of the reload leg / largest stress before the leg; NaN: AE did not resume");
}

void write_b_series(H5File &f, const ae::BValueSeries &bt, const Series &series) {
    const std::string bs = "/analysis/b_value_series/";
    std::vector<double> bt_strain;
    for (double t : bt.time) bt_strain.push_back(ae::interpolate(series.time, series.strain, t));
    f.write_array(bs + "time", bt.time, "s");
    f.write_array(bs + "strain", bt_strain, "1");
    f.write_array(bs + "b", bt.b, "1");
    f.write_array(bs + "sigma", bt.sigma, "1");
    f.write_array(bs + "mc", bt.mc, "1");
    f.write_array(bs + "events_above_mc", bt.events_above_mc, "1");
    f.set_attribute(bs + "b", "rule", "Aki-Utsu b over windows of 200 consecutive events advanced by 50, Mc per window");
}

void write_kaiser(H5File &f, const ae::KaiserPoint &k) {
    const std::string kp = "/analysis/kaiser/";
    write_scalar(f, kp + "fraction", k.fraction, "1");
    write_scalar(f, kp + "strain_by_count", k.strain_by_count, "1");
    write_scalar(f, kp + "stress_by_count", k.stress_by_count, "Pa");
    write_scalar(f, kp + "strain_by_energy", k.strain_by_energy, "1");
    write_scalar(f, kp + "stress_by_energy", k.stress_by_energy, "Pa");
    write_scalar(f, kp + "time_by_count", k.time_by_count, "s");
    write_scalar(f, kp + "time_by_energy", k.time_by_energy, "s");
    write_scalar(f, kp + "valid", k.valid ? 1.0 : 0.0, "1");
    f.set_attribute(kp + "valid", "rule", "at least one AE event (else every onset value is NaN)");
    f.set_attribute(kp + "strain_by_count", "rule", "first event start at which the cumulative AE count reaches `fraction` of the total");
    f.set_attribute(kp + "strain_by_energy", "rule", "first event start at which the cumulative AE energy reaches `fraction` of the total");
}

void write_analysis(H5File &f, const AnalysisSummary &a, const ae::EventCatalog &events, const Series &series) {
    f.remove("/events/ae");
    f.remove("/analysis");
    write_events(f, a, events, series);
    write_gutenberg_richter(f, a.gr, "/analysis/gutenberg_richter/", "strain-energy magnitudes: /events/ae/magnitude (paper eq. 5)");
    write_ae_series(f, events.events, series);
    write_felicity(f, a.felicity);
    write_b_series(f, a.b_series, series);
    write_kaiser(f, a.kaiser);
}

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
    const std::size_t before = 8 * static_cast<std::size_t>(std::max(pk.sta, 1)), after = static_cast<std::size_t>(std::max(pk.sta, 1));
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
        const std::vector<std::int64_t> m = ae::match_picks(times, xyz[3 * s], xyz[3 * s + 1], xyz[3 * s + 2], windows, rule);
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
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const double pos = q * static_cast<double>(v.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(pos);
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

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
    for (const ae::AeEvent &ev : events.events) starts.push_back(ev.start_time);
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
        if (!isolated(events.events[e])) continue;
        ++a.isolated_events;
        std::vector<ae::Arrival> arrivals;
        for (std::size_t s = 0; s < ns; ++s)
            if (std::isfinite(first[e][s])) arrivals.push_back({{xyz[3 * s], xyz[3 * s + 1], xyz[3 * s + 2]}, first[e][s]});
        if (arrivals.size() < 4) continue;
        ae::SourceLocation l = ae::locate(arrivals, ae::LocationSettings{vp});
        // a pick of another wave (a neighbouring event's, a reflection) spoils the fit: while the
        // residuals exceed two sample intervals and five arrivals or more remain, the worst one goes
        while (arrivals.size() > 4 && l.rms > 2.0 * sample_dt) {
            std::size_t worst = 0;
            double largest = -1.0;
            for (std::size_t q = 0; q < arrivals.size(); ++q) {
                const double r = std::abs(arrivals[q].time - l.origin_time - norm(l.x - arrivals[q].sensor) / vp);
                if (r > largest) { largest = r; worst = q; }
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
        if (in) error_inside.push_back(error.back());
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
    f.set_attribute(g + "inside", "rule", "1: the source lies inside the specimen's initial bounding box (the only ones "
                    "counted as located; error_median and error_p90 are over these)");
    write_scalar(f, g + "located_inside", static_cast<double>(a.located), "1");
    write_scalar(f, g + "p_wave_speed", vp, "m/s");
    write_scalar(f, g + "isolated_events", static_cast<double>(a.isolated_events), "1");
    write_scalar(f, g + "isolation_window", alone, "s");
    f.set_attribute(g + "isolated_events", "rule", "events with no other event starting within isolation_window (the "
                    "longest travel across the sensor array at the P-wave speed plus the STA window) of their start and end; "
                    "only these are located");
    write_scalar(f, g + "error_median", a.location_error_median, "m");
    write_scalar(f, g + "error_p90", a.location_error_p90, "m");
    f.set_attribute(g + "error", "meaning", "distance from the located source to the centroid of the event's breaks");
    f.set_attribute(g + "x", "rule",
                    "Geiger's method (damped Gauss-Newton on x, y, z and the origin time) on the first acceleration pick "
                    "(AIC onset) of each sensor matched to the event, events with 4 sensors or more; while the rms residual "
                    "exceeds two sample intervals and 5 arrivals or more remain, the worst arrival is dropped; P-wave speed "
                    "from the measured modulus, the Poisson ratio (/analysis/specimen/poisson_ratio_for_wave_speeds) and the bulk density");
}

// Picks on every sensor, matched to the events (paper Fig. 9), the detection
// rate against the number of sensors (the first k of the spread-out list),
// and the events located from the picks.
void analyse_sensors(H5File &f, AnalysisSummary &a, const ae::EventCatalog &events, double vp) {
    const std::string g = "/sensors/";
    f.remove(g + "picks");
    f.remove(g + "picks_kinetic_energy");
    if (!f.exists(g + "kinetic_energy/value")) return;
    const std::vector<std::uint32_t> ids = f.read<std::uint32_t>(g + "particle");
    const std::vector<double> xyz = f.read<double>(g + "position");
    const std::vector<double> time = f.read<double>(g + "kinetic_energy/time");
    const std::vector<double> ke = f.read<double>(g + "kinetic_energy/value");
    const bool velocity = f.exists(g + "normal_velocity/value");
    const std::vector<double> vn = velocity ? f.read<double>(g + "normal_velocity/value") : std::vector<double>{};
    const std::size_t ns = ids.size();
    std::size_t nt = std::min(time.size(), ns ? ke.size() / ns : 0);
    if (velocity) nt = std::min(nt, vn.size() / std::max<std::size_t>(ns, 1));
    if (ns == 0 || nt < 2 || xyz.size() != 3 * ns) return;
    ae::PickerSettings pk;
    pk.sta = static_cast<int>(f.read_integer(g + "picker/sta_samples"));
    pk.lta = static_cast<int>(f.read_integer(g + "picker/lta_samples"));
    pk.trigger = f.read_scalar(g + "picker/trigger_ratio");
    pk.detrigger = f.read_scalar(g + "picker/detrigger_ratio");
    const double sample_dt = (time[nt - 1] - time[0]) / static_cast<double>(nt - 1);
    // slowest accepted wave: half the shear-wave speed (the speed behind the default Tc)
    const ae::MatchRule rule{a.shear_wave_speed > 0.0 ? 0.5 * a.shear_wave_speed : 1e300, pk.sta * sample_dt};
    std::vector<ae::EventWindow> windows;
    for (const ae::AeEvent &e : events.events) windows.push_back({e.start_time, e.end_time, e.x, e.y, e.z});
    const std::size_t ne = windows.size();
    std::vector<std::vector<double>> energy_records(ns, std::vector<double>(nt)), acceleration, squared;
    for (std::size_t s = 0; s < ns; ++s)
        for (std::size_t t = 0; t < nt; ++t) energy_records[s][t] = ke[t * ns + s];
    for (std::size_t s = 0; s < ns && velocity; ++s) {
        acceleration.push_back(normal_acceleration(vn, time, ns, s, nt));
        squared.push_back(acceleration.back());
        for (double &v : squared.back()) v *= v;
    }
    const SensorPicks by_energy = pick_and_match(energy_records, nullptr, time, xyz, windows, pk, rule);
    const SensorPicks picks = velocity ? pick_and_match(squared, &acceleration, time, xyz, windows, pk, rule) : by_energy;
    std::vector<std::int64_t> hits(ne, 0);
    for (std::size_t s = 0; s < ns; ++s)
        for (std::size_t e = 0; e < ne; ++e) hits[e] += picks.detected[s][e];
    a.sensors = ns;
    a.picks = picks.time.size();
    a.matched_picks = picks.matched;
    a.picks_kinetic = by_energy.time.size();
    a.matched_picks_kinetic = by_energy.matched;
    for (std::size_t k = 1; k < ns; k = k < 5 ? k + 1 : 2 * k) a.sensor_counts.push_back(k);
    a.sensor_counts.push_back(ns);
    std::vector<std::uint8_t> all(ne, 1), large(ne, 0);
    for (std::size_t e = 0; e < ne; ++e)
        large[e] = ae::magnitude_from_energy(ae::magnitude_energy(events.events[e], a.magnitude_energy)) >= a.gr.mc ? 1 : 0;
    a.detection_rate = ae::detection_rate(picks.detected, a.sensor_counts, all);
    a.detection_rate_above_mc = ae::detection_rate(picks.detected, a.sensor_counts, large);
    a.detection_rate_kinetic = ae::detection_rate(by_energy.detected, a.sensor_counts, all);
    const char *match_rule =
        "STA/LTA pick at t matches the latest event with start <= t <= end + distance / (0.5 Vs) + STA window; -1: none";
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
    f.set_attribute(an + "detection_rate", "rule", "fraction of the AE events matched by a pick on at least one of the first k sensors");
    f.set_attribute(an + "detection_rate_kinetic_energy", "rule", "the same with the picker on the sensors' kinetic energy");
    write_scalar(f, an + "matched_pick_fraction", a.picks ? static_cast<double>(a.matched_picks) / static_cast<double>(a.picks) : std::nan(""), "1");
    write_scalar(f, an + "matched_pick_fraction_kinetic_energy",
                 a.picks_kinetic ? static_cast<double>(a.matched_picks_kinetic) / static_cast<double>(a.picks_kinetic) : std::nan(""), "1");
    if (velocity && vp > 0.0) {
        // the specimen's initial bounding box (sphere surfaces included)
        const std::vector<double> x0 = f.read<double>("/particles/specimen/initial_position");
        const std::vector<double> r0 = f.read<double>("/particles/specimen/radius");
        Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
        for (std::size_t i = 0; i < r0.size() && 3 * i + 2 < x0.size(); ++i) {
            lo = {std::min(lo.x, x0[3 * i] - r0[i]), std::min(lo.y, x0[3 * i + 1] - r0[i]), std::min(lo.z, x0[3 * i + 2] - r0[i])};
            hi = {std::max(hi.x, x0[3 * i] + r0[i]), std::max(hi.y, x0[3 * i + 1] + r0[i]), std::max(hi.z, x0[3 * i + 2] + r0[i])};
        }
        locate_events(f, a, events, picks, xyz, vp, sample_dt, pk.sta * sample_dt, lo, hi);
    }
}

// Moment tensors: per event the sum of its breaks' force-dipole tensors,
// decomposed (ae/moment_tensor.hpp); Mw and its own Gutenberg-Richter fit.
void analyse_moment_tensors(H5File &f, AnalysisSummary &a, const ae::BreakCatalog &b, const ae::EventCatalog &events,
                            double bin_width) {
    if (b.fx.size() != b.size()) return;
    const std::size_t ne = events.events.size();
    std::vector<ae::MomentTensor> tensor(ne, ae::MomentTensor{});
    for (std::size_t k = 0; k < b.size(); ++k) {
        const std::int64_t e = events.event_of_break[k];
        if (e < 0) continue;
        ae::accumulate(tensor[static_cast<std::size_t>(e)],
                       ae::break_moment_tensor({b.fx[k], b.fy[k], b.fz[k]}, {b.dx[k], b.dy[k], b.dz[k]}));
    }
    std::vector<double> flat, m0, mw, iso, clvd, dc, t_axis, b_axis, p_axis, eigen, finite;
    std::vector<std::uint8_t> type;
    a.source_types = {};
    for (const ae::MomentTensor &m : tensor) {
        const ae::SourceDecomposition d = ae::decompose(m);
        flat.insert(flat.end(), m.begin(), m.end());
        m0.push_back(d.m0);
        mw.push_back(d.mw);
        iso.push_back(d.iso);
        clvd.push_back(d.clvd);
        dc.push_back(d.dc);
        t_axis.insert(t_axis.end(), {d.t_axis.x, d.t_axis.y, d.t_axis.z});
        b_axis.insert(b_axis.end(), {d.b_axis.x, d.b_axis.y, d.b_axis.z});
        p_axis.insert(p_axis.end(), {d.p_axis.x, d.p_axis.y, d.p_axis.z});
        eigen.insert(eigen.end(), d.eigenvalue.begin(), d.eigenvalue.end());
        type.push_back(static_cast<std::uint8_t>(d.type));
        if (std::isfinite(d.mw) && std::isfinite(d.dc)) {
            finite.push_back(d.mw);
            ++a.source_types[static_cast<std::size_t>(d.type)];
        }
    }
    const std::string e = "/events/ae/";
    f.write_array(e + "moment_tensor", flat, "N m", 6);
    f.set_attribute(e + "moment_tensor", "components", "xx, yy, zz, xy, xz, yz");
    f.set_attribute(e + "moment_tensor", "rule",
                    "sum over the event's breaks of -sym(F (x) d): F the force the bond exerted on j just before it broke, "
                    "d = x_j - x_i (the force dipole the break removes, applied at the sphere centres; bond moments and the "
                    "redistribution of the neighbouring forces are not part of it)");
    f.write_array(e + "m0", m0, "N m");
    f.set_attribute(e + "m0", "rule", "|M_ISO| + |M_CLVD| + M_DC (Vavrycuk 2015)");
    f.write_array(e + "mw", mw, "1");
    f.set_attribute(e + "mw", "rule", "Hanks & Kanamori: 2/3 (log10 M0 - 9.1), M0 in N m");
    f.write_array(e + "iso", iso, "%");
    f.write_array(e + "clvd", clvd, "%");
    f.write_array(e + "dc", dc, "%");
    f.set_attribute(e + "iso", "rule", "Vavrycuk (2015): 100 M_ISO / M0, signed (opening positive); |iso| + |clvd| + dc = 100");
    f.write_array(e + "eigenvalues", eigen, "N m", 3);
    f.set_attribute(e + "eigenvalues", "order", "descending");
    f.write_array(e + "t_axis", t_axis, "1", 3);
    f.write_array(e + "b_axis", b_axis, "1", 3);
    f.write_array(e + "p_axis", p_axis, "1", 3);
    f.set_attribute(e + "t_axis", "meaning", "unit eigenvector of the largest eigenvalue (tension axis), largest component positive");
    f.write_array(e + "source_type", type, "1");
    f.set_attribute(e + "source_type", "legend", ae::source_type_legend());
    f.set_attribute(e + "source_type", "rule", "Ohtsu (1991): dc >= 60 % shear, dc <= 40 % tensile (closing when iso < 0), mixed between");
    a.moment_tensors = true;
    a.gr_mw = ae::gutenberg_richter(finite, bin_width);
    a.mw_min = finite.empty() ? std::nan("") : *std::min_element(finite.begin(), finite.end());
    a.mw_max = finite.empty() ? std::nan("") : *std::max_element(finite.begin(), finite.end());
    write_gutenberg_richter(f, a.gr_mw, "/analysis/gutenberg_richter_mw/", "moment magnitudes: /events/ae/mw (Hanks & Kanamori)");
    const std::string st = "/analysis/source_types/";
    std::vector<std::int64_t> counts(a.source_types.begin(), a.source_types.end());
    f.write_array(st + "count", counts, "1");
    f.set_attribute(st + "count", "legend", ae::source_type_legend());
}

// Kinetic-energy magnitudes: an event's kinetic energy is the largest rise
// recorded after any of its breaks.
void analyse_kinetic(H5File &f, AnalysisSummary &a, const ae::EventCatalog &events, double bin_width) {
    if (!f.exists("/events/breaks_kinetic/energy")) return;
    const std::vector<std::int64_t> row = f.read<std::int64_t>("/events/breaks_kinetic/break");
    const std::vector<double> energy = f.read<double>("/events/breaks_kinetic/energy");
    std::vector<double> ek(events.events.size(), 0.0);
    for (std::size_t q = 0; q < std::min(row.size(), energy.size()); ++q) {
        if (row[q] < 0 || static_cast<std::size_t>(row[q]) >= events.event_of_break.size()) continue;
        const std::int64_t e = events.event_of_break[static_cast<std::size_t>(row[q])];
        ek[static_cast<std::size_t>(e)] = std::max(ek[static_cast<std::size_t>(e)], energy[q]);
    }
    std::vector<double> magnitude, positive;
    for (double e : ek) {
        magnitude.push_back(e > 0.0 ? ae::magnitude_from_energy(e) : std::nan(""));
        if (e > 0.0) positive.push_back(magnitude.back());
    }
    f.write_array("/events/ae/kinetic_energy", ek, "J");
    f.write_array("/events/ae/magnitude_kinetic", magnitude, "1");
    f.set_attribute("/events/ae/magnitude_kinetic", "definition",
                    "eq. 5 with E = the event's kinetic energy (Hazzard & Young 2000: the largest rise of the kinetic energy "
                    "of the particles around any of its breaks, /events/breaks_kinetic); NaN where the energy did not rise");
    a.kinetic = true;
    a.gr_kinetic = ae::gutenberg_richter(positive, bin_width);
    write_gutenberg_richter(f, a.gr_kinetic, "/analysis/gutenberg_richter_kinetic/",
                            "kinetic-energy magnitudes: /events/ae/magnitude_kinetic (Hazzard & Young)");
}

// The event catalogue as CSV, for spreadsheets and other codes.
void write_event_csv(const std::string &path, const ae::EventCatalog &events, const Series &series,
                     ae::MagnitudeEnergy magnitude_energy) {
    std::ofstream out(path);
    out << "id,start_time_s,end_time_s,start_strain,break_count,particle_count,x_m,y_m,z_m,energy_J,energy_max_J,"
           "tensile,shear,magnitude\n";
    for (const ae::AeEvent &e : events.events)
        out << fmt::format("{},{:.9g},{:.9g},{:.9g},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{:.6f}\n", e.id,
                           e.start_time, e.end_time, ae::interpolate(series.time, series.strain, e.start_time),
                           e.break_count, e.particle_count, e.x, e.y, e.z, e.energy, e.energy_max, e.tensile, e.shear,
                           ae::magnitude_from_energy(ae::magnitude_energy(e, magnitude_energy)));
    if (!out) throw H5Error(fmt::format("{}: could not be written", path));
}

} // namespace

static void stop_if_asked(const AnalysisSettings &s, const std::string &path, const char *where) {
    if (s.cancel && s.cancel->load())
        throw AnalysisInterrupted(fmt::format("{}: the AE analysis was stopped {}; the run's data are intact, redo it with: "
                                              "aedem analyze {}", path, where, path));
}

namespace {

// The run data the analysis needs, read and checked.
struct RunData {
    ae::BreakCatalog b;
    Series series;
    double density = 0.0, solid = 1.0, mean_diameter = 0.0;
};

RunData read_run_data(const H5File &f) {
    RunData d;
    ae::BreakCatalog &b = d.b;
    Series &series = d.series;
    const std::string br = "/events/breaks/";
    b.time = f.read<double>(br + "time");
    b.x = f.read<double>(br + "x");
    b.y = f.read<double>(br + "y");
    b.z = f.read<double>(br + "z");
    b.energy = f.read<double>(br + "energy");
    b.mode = f.read<std::uint8_t>(br + "mode");
    b.i = f.read<std::uint32_t>(br + "i");
    b.j = f.read<std::uint32_t>(br + "j");
    if (f.exists(br + "force_x")) {
        b.fx = f.read<double>(br + "force_x");
        b.fy = f.read<double>(br + "force_y");
        b.fz = f.read<double>(br + "force_z");
        b.dx = f.read<double>(br + "branch_x");
        b.dy = f.read<double>(br + "branch_y");
        b.dz = f.read<double>(br + "branch_z");
        for (const auto &[name, n] : {std::pair<const char *, std::size_t>{"force_x", b.fx.size()}, {"force_y", b.fy.size()},
                                      {"force_z", b.fz.size()}, {"branch_x", b.dx.size()}, {"branch_y", b.dy.size()},
                                      {"branch_z", b.dz.size()}})
            if (n != b.time.size())
                throw H5Error(fmt::format("{}{} holds {} rows, {}time {}: the break columns must be equally long", br, name,
                                          n, br, b.time.size()));
    }
    for (const auto &[name, n] : {std::pair<const char *, std::size_t>{"x", b.x.size()}, {"y", b.y.size()}, {"z", b.z.size()},
                                  {"energy", b.energy.size()}, {"mode", b.mode.size()}, {"i", b.i.size()}, {"j", b.j.size()}})
        if (n != b.time.size())
            throw H5Error(fmt::format("{}{} holds {} rows, {}time {}: the break columns must be equally long", br, name, n,
                                      br, b.time.size()));
    for (std::size_t k = 0; k < b.time.size(); ++k)
        if (!std::isfinite(b.time[k]) || !std::isfinite(b.energy[k]) || !(b.energy[k] >= 0.0) || !std::isfinite(b.x[k]) ||
            !std::isfinite(b.y[k]) || !std::isfinite(b.z[k]))
            throw H5Error(fmt::format("{}: row {} is not finite (or its energy is negative)", br, k));
    series.time = f.read<double>("/observables/strain/time");
    series.strain = f.read<double>("/observables/strain/value");
    const std::vector<double> top = f.read<double>("/observables/stress_top/value");
    const std::vector<double> bottom = f.read<double>("/observables/stress_bottom/value");
    series.stress.resize(top.size());
    for (std::size_t k = 0; k < top.size(); ++k) series.stress[k] = 0.5 * (top[k] + bottom[k]);
    if (f.exists("/observables/cycle/value")) {
        series.cycle = f.read<double>("/observables/cycle/value");
        series.loading = f.read<double>("/observables/loading/value");
    }
    if (f.exists("/observables/gauge_axial_strain/value")) {
        series.gauge_axial = f.read<double>("/observables/gauge_axial_strain/value");
        const std::vector<double> lx = f.read<double>("/observables/lateral_strain_x/value");
        const std::vector<double> ly = f.read<double>("/observables/lateral_strain_y/value");
        series.volumetric = f.read<double>("/observables/volumetric_strain/value");
        series.lateral.resize(std::min(lx.size(), ly.size()));
        for (std::size_t k = 0; k < series.lateral.size(); ++k) series.lateral[k] = 0.5 * (lx[k] + ly[k]);
    }
    if (f.exists("/parameters/derived/disc_diameter")) {
        series.disc_diameter = f.read_scalar("/parameters/derived/disc_diameter");
        series.disc_thickness = f.read_scalar("/parameters/derived/disc_thickness");
        series.loaded_area = f.read_scalar("/parameters/derived/loaded_area");
    }
    series.tension = f.exists("/parameters/derived/direct_tension") && f.read_scalar("/parameters/derived/direct_tension") != 0.0;
    if (f.exists("/observables/confining_stress_x/value")) {
        series.confining_x = f.read<double>("/observables/confining_stress_x/value");
        series.confining_y = f.read<double>("/observables/confining_stress_y/value");
        series.stage = f.read<double>("/observables/stage/value");
        if (!f.exists("/parameters/derived/confining_pressure"))
            throw H5Error("/observables/confining_stress_x exists but /parameters/derived/confining_pressure does not");
        series.pressure = f.read_scalar("/parameters/derived/confining_pressure");
    }
    std::size_t n = std::min({series.time.size(), series.strain.size(), series.stress.size()});
    if (!series.cycle.empty()) n = std::min({n, series.cycle.size(), series.loading.size()});
    if (!series.gauge_axial.empty()) n = std::min({n, series.gauge_axial.size(), series.lateral.size(), series.volumetric.size()});
    if (!series.confining_x.empty()) n = std::min({n, series.confining_x.size(), series.confining_y.size(), series.stage.size()});
    for (std::vector<double> *v : {&series.time, &series.strain, &series.stress, &series.cycle, &series.loading,
                                   &series.gauge_axial, &series.lateral, &series.volumetric, &series.confining_x,
                                   &series.confining_y, &series.stage})
        if (!v->empty()) v->resize(n);
    if (!series.confining_x.empty()) {
        // the deviator: what a triaxial test's curves, modulus and onset are read on
        series.axial = series.stress;
        for (std::size_t k = 0; k < n; ++k) series.stress[k] -= 0.5 * (series.confining_x[k] + series.confining_y[k]);
    }

    // sphere density from the stored specimen (mass / volume of the first sphere)
    const std::vector<double> masses = f.read<double>("/particles/specimen/mass"), radii = f.read<double>("/particles/specimen/radius");
    if (masses.empty() || radii.empty()) throw H5Error("/particles/specimen/mass and radius must hold the specimen's spheres");
    const double mass0 = masses[0], r0 = radii[0];
    if (!(mass0 > 0.0) || !(r0 > 0.0) || !std::isfinite(mass0) || !std::isfinite(r0))
        throw H5Error(fmt::format("/particles/specimen: the first sphere's mass {} kg and radius {} m must be finite and > 0",
                                  mass0, r0));
    d.density = mass0 / (4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0);
    d.solid = f.exists("/parameters/derived/solid_fraction") ? f.read_scalar("/parameters/derived/solid_fraction") : 1.0;
    d.mean_diameter = f.read_scalar("/parameters/derived/mean_diameter");
    return d;
}

} // namespace

namespace {

AnalysisSummary::Confinement confinement_summary(const Series &series) {
    AnalysisSummary::Confinement c;
    if (series.confining_x.empty() || series.stress.empty()) return c;
    c.present = true;
    c.pressure = series.pressure;
    const std::size_t n = series.stress.size();
    std::size_t start = 0;
    while (start < n && series.stage[start] < 0.5) ++start;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (start == n) { // the hydrostatic stage never ended
        c.hydrostatic_end_time = c.peak_axial_stress = c.peak_deviator = c.peak_strain = c.confining_at_peak = nan;
        c.deviation_p95 = c.deviation_max = nan;
        return c;
    }
    c.hydrostatic_end_time = series.time[start];
    std::size_t peak = start;
    for (std::size_t k = start; k < n; ++k)
        if (series.stress[k] > series.stress[peak]) peak = k;
    c.peak_deviator = series.stress[peak];
    c.peak_axial_stress = series.axial[peak];
    c.peak_strain = series.strain[peak];
    c.confining_at_peak = 0.5 * (series.confining_x[peak] + series.confining_y[peak]);
    std::vector<double> dev;
    for (std::size_t k = start; k <= peak; ++k)
        for (double v : {series.confining_x[k], series.confining_y[k]}) dev.push_back(std::abs(v - c.pressure) / c.pressure);
    std::sort(dev.begin(), dev.end());
    c.deviation_max = dev.back();
    c.deviation_p95 = dev[static_cast<std::size_t>(std::floor(0.95 * static_cast<double>(dev.size() - 1)))];
    return c;
}

} // namespace

AnalysisSummary analyze_results_file(const std::string &path, const AnalysisSettings &settings) {
    stop_if_asked(settings, path, "before it began");
    // What is read is checked: a damaged or truncated file is bad input (exit 1) naming the dataset, not an
    // output error and never a read past the end of a column.
    const auto damaged = [&](const H5Error &e) {
        return CaseError(fmt::format("{}: damaged or incomplete results file: {}", path, e.what()));
    };
    std::optional<H5File> opened;
    RunData d;
    try {
        opened.emplace(H5File::open_existing(path));
        d = read_run_data(*opened);
    } catch (const H5Error &e) {
        throw damaged(e);
    }
    H5File &f = *opened;
    const ae::BreakCatalog &b = d.b;
    const Series &series = d.series;
    // A kill during the analysis leaves it half written: the attribute says
    // so, and `aedem analyze` redoes it from the intact run data.
    f.set_attribute("/", "analysis", "running (interrupted if it stays so: rerun aedem analyze)");
    f.flush();
    AnalysisSettings s = settings;
    const double modulus = elastic_modulus(series.strain, series.stress);
    const double density = d.density, solid = d.solid;
    const GaugeReadings gauges =
        read_gauges(series.strain, series.stress, series.gauge_axial, series.lateral, series.volumetric, series.tension);
    std::string poisson_source = "given";
    if (!std::isfinite(s.poisson)) {
        const bool measured = gauges.poisson_ratio > 0.0 && gauges.poisson_ratio < 0.5;
        s.poisson = measured ? gauges.poisson_ratio : assumed_poisson_ratio;
        poisson_source = measured ? "measured" : "assumed";
    }
    // model.md §6: Vs = sqrt(G / rho_bulk), G from the measured modulus and the Poisson ratio.
    const double vs = modulus > 0.0 ? std::sqrt(modulus / (2.0 * (1.0 + s.poisson)) / (density * solid)) : 0.0;
    if (s.lc <= 0.0) s.lc = d.mean_diameter;
    if (s.tc <= 0.0) s.tc = vs > 0.0 ? s.lc / (0.5 * vs) : 0.0;
    ae::EventCatalog events;
    stop_if_asked(s, path, "after reading the break log");
    AnalysisSummary a = analyse(b, series, s, events);
    a.modulus = modulus;
    a.shear_wave_speed = vs;
    a.gauges = gauges;
    a.confinement = confinement_summary(series);
    a.tension = series.tension;
    if (!series.stress.empty() && (series.disc_diameter > 0.0 || a.tension)) {
        const std::size_t k = static_cast<std::size_t>(std::max_element(series.stress.begin(), series.stress.end()) - series.stress.begin());
        if (a.tension) {
            a.tensile_strength = series.stress[k];
            a.tensile_peak_strain = series.strain[k];
        } else {
            a.brazilian = true;
            a.brazilian_force = series.stress[k] * series.loaded_area;
            a.brazilian_strength = 2.0 * a.brazilian_force / (std::numbers::pi * series.disc_diameter * series.disc_thickness);
            a.brazilian_strain = series.strain[k];
        }
    }
    a.poisson_used = s.poisson;
    a.poisson_source = poisson_source;
    stop_if_asked(s, path, "after the event clustering");
    write_analysis(f, a, events, series);
    stop_if_asked(s, path, "after writing the events");
    analyse_moment_tensors(f, a, b, events, s.bin_width);
    stop_if_asked(s, path, "after the moment tensors");
    // model.md §6: the P-wave speed of an isotropic solid from E, nu and the bulk density
    const double vp = modulus > 0.0 ? std::sqrt(modulus * (1.0 - s.poisson) / ((1.0 + s.poisson) * (1.0 - 2.0 * s.poisson)) /
                                                (density * solid))
                                    : 0.0;
    analyse_sensors(f, a, events, vp);
    stop_if_asked(s, path, "after the sensors");
    analyse_kinetic(f, a, events, s.bin_width);
    stop_if_asked(s, path, "after the kinetic magnitudes");
    f.set_attribute("/", "analysis", "complete");
    f.flush();
    write_event_csv((std::filesystem::path(path).parent_path() / "ae_events.csv").string(), events, series, a.magnitude_energy);
    return a;
}

AnalysisSummary analyze_catalogue(const std::string &csv, const std::string &out_dir, const AnalysisSettings &settings) {
    const CsvTable t = read_csv(csv, {"time", "x", "y", "z"}, {"energy", "magnitude", "strain", "stress"}, ExtraColumns::keep);
    const int ce = t.column("energy"), cm = t.column("magnitude"), cs = t.column("strain"), cst = t.column("stress");
    if (ce < 0 && cm < 0)
        throw CsvError(fmt::format("{}:1: give a column 'energy' (J) or 'magnitude' (or both: the magnitude is used)", csv));
    ae::BreakCatalog b;
    Series series;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    double difference = 0.0;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        b.time.push_back(t.number(r, t.column("time")));
        b.x.push_back(t.number(r, t.column("x")));
        b.y.push_back(t.number(r, t.column("y")));
        b.z.push_back(t.number(r, t.column("z")));
        // eq. 5 inverted for a catalogue of magnitudes: E = 10^(1.5 M + 4.8)
        const double e = cm >= 0 ? std::pow(10.0, 1.5 * t.number(r, cm) + 4.8) : t.number(r, ce);
        if (!(e > 0.0) || !std::isfinite(e))
            throw CsvError(cm < 0 ? fmt::format("{}: energy must be finite and > 0", t.where(r, ce))
                                  : fmt::format("{}: magnitude {} gives the energy 10^(1.5 M + 4.8) = {} J, outside the "
                                                "range of a double", t.where(r, cm), t.number(r, cm), e));
        if (cm >= 0 && ce >= 0) { // both: the energy column cross-checks the magnitudes
            const double given = t.number(r, ce);
            if (!(given > 0.0)) throw CsvError(fmt::format("{}: energy must be finite and > 0", t.where(r, ce)));
            difference = std::max(difference, std::abs(ae::magnitude_from_energy(given) - t.number(r, cm)));
        }
        if (r > 0 && b.time[r] < b.time[r - 1])
            throw CsvError(fmt::format("{}: times must not decrease", t.where(r, t.column("time"))));
        b.energy.push_back(e);
        series.time.push_back(b.time.back());
        // a catalogue without strain or stress has none: NaN, never a 0 that reads like a value
        series.strain.push_back(cs >= 0 ? t.number(r, cs) : nan);
        series.stress.push_back(cst >= 0 ? t.number(r, cst) : nan);
    }
    // A laboratory catalogue lists events already: cluster only when asked.
    AnalysisSettings s = settings;
    ae::EventCatalog events;
    AnalysisSummary a = analyse(b, series, s, events);
    a.catalogue = true;
    a.catalogue_strain = cs >= 0;
    a.catalogue_stress = cst >= 0;
    a.magnitude_source = cm >= 0 ? "magnitude" : "energy";
    a.energy_magnitude_difference = cm >= 0 && ce >= 0 ? difference : nan;
    a.extra_columns = t.extra;
    a.modulus = a.shear_wave_speed = nan;
    namespace fs = std::filesystem;
    if (!fs::is_directory(out_dir)) throw CaseError(fmt::format("--out {}: the folder does not exist", out_dir));
    const std::string target = (fs::path(out_dir) / "analysis.h5").string();
    if (fs::exists(target) && !settings.overwrite)
        throw CaseError(fmt::format("{}: exists; pass --overwrite to replace it (or --out another folder)", target));
    H5File f(target);
    f.write_text("/parameters/catalogue", csv);
    f.write_text("/parameters/version", version_string);
    f.write_text("/parameters/magnitude_source", a.magnitude_source);
    write_analysis(f, a, events, series);
    if (cm >= 0 && ce >= 0) {
        write_scalar(f, "/catalogue/energy_magnitude_difference", difference, "1");
        f.set_attribute("/catalogue/energy_magnitude_difference", "rule",
                        "largest |2/3 (log10 energy - 4.8) - magnitude| over the rows: how far the energy column is from "
                        "the magnitudes used");
    }
    for (std::size_t k = 0; k < t.extra.size(); ++k) {
        const std::string &name = t.extra[k];
        std::vector<std::string> cells;
        const int c = t.column(name);
        for (const auto &row : t.rows) cells.push_back(row[static_cast<std::size_t>(c)]);
        // an HDF5 name of its own: what is not a letter, digit, '_', '-' or '.' becomes '_', and a
        // name taken already (or a leading '.') gets the column's number
        std::string safe;
        for (char ch : name) safe += std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.' ? ch : '_';
        if (safe.empty() || safe[0] == '.' || f.exists("/catalogue/" + safe)) safe = fmt::format("column_{}_{}", c + 1, safe);
        f.write_text_list("/catalogue/" + safe, cells);
        f.set_attribute("/catalogue/" + safe, "meaning", "a column of the catalogue aedem does not read, kept as given (text)");
        f.set_attribute("/catalogue/" + safe, "column", name);
    }
    return a;
}

void print_summary(const AnalysisSummary &a) {
    if (!a.catalogue) {
        if (a.confinement.present) {
            const AnalysisSummary::Confinement &c = a.confinement;
            if (std::isfinite(c.hydrostatic_end_time))
                say("confinement     {:.4g} MPa: hydrostatic stage to t = {:.4g} s; side walls within {:.2f} % of it "
                    "(95 % of the samples), {:.2f} % at most, up to the peak\n",
                    c.pressure / 1e6, c.hydrostatic_end_time, 100.0 * c.deviation_p95, 100.0 * c.deviation_max);
            else
                say("confinement     {:.4g} MPa: the hydrostatic stage did not end (no wall held the pressure long enough)\n",
                    c.pressure / 1e6);
            if (std::isfinite(c.peak_deviator))
                say("peak            sigma1 {:.4g} MPa at strain {:.5f} (deviator {:.4g} MPa, sigma3 {:.4g} MPa)\n",
                    c.peak_axial_stress / 1e6, c.peak_strain, c.peak_deviator / 1e6, c.confining_at_peak / 1e6);
        }
        if (a.brazilian)
            say("Brazilian       tensile strength {:.4g} MPa = 2 F / (pi D t), F = {:.4g} kN at platen strain {:.5f}\n",
                a.brazilian_strength / 1e6, a.brazilian_force / 1e3, a.brazilian_strain);
        if (a.tension)
            say("tension         tensile strength {:.4g} MPa at elongation {:.5f} (direct, the grips' mean force)\n",
                a.tensile_strength / 1e6, a.tensile_peak_strain);
        const GaugeReadings &g = a.gauges;
        if (std::isfinite(g.poisson_ratio))
            say("gauges          Poisson ratio {:.3f}, modulus {:.4g} GPa (interior gauges; the {} give {:.4g} GPa)\n",
                g.poisson_ratio, g.modulus / 1e9, a.tension ? "grips" : "platens", a.modulus / 1e9);
        if (std::isfinite(g.dilatancy_strain))
            say("dilatancy       from strain {:.5f} at {:.4g} MPa (the volumetric strain's reversal)\n", g.dilatancy_strain,
                g.dilatancy_stress / 1e6);
        else if (std::isfinite(g.poisson_ratio) && !a.tension)
            say("dilatancy       none before the peak (the volumetric strain grows to it)\n");
        say("AE events       {} from {} breaks (Lc = {:.4g} m, Tc = {:.4g} s; Vs = {:.0f} m/s from E = {:.4g} GPa, "
            "nu = {:.3f} {})\n",
            a.events, a.breaks, a.lc, a.tc, a.shear_wave_speed, a.modulus / 1e9, a.poisson_used, a.poisson_source);
    } else {
        if (a.lc > 0.0 || a.tc > 0.0)
            say("AE events       {} from {} catalogue rows, clustered with Lc = {:.4g} m, Tc = {:.4g} s\n", a.events,
                a.breaks, a.lc, a.tc);
        else
            say("AE events       {} catalogue rows, each one event (--lc and --tc cluster them)\n", a.events);
        say("magnitudes      from the '{}' column{}\n", a.magnitude_source,
            std::isfinite(a.energy_magnitude_difference)
                ? fmt::format("; the 'energy' column's eq. 5 magnitudes differ by {:.3g} at most", a.energy_magnitude_difference)
                : std::string());
        if (!a.extra_columns.empty()) {
            std::string names;
            for (const std::string &c : a.extra_columns) names += (names.empty() ? "" : ", ") + c;
            say("other columns   kept as given under /catalogue/ in analysis.h5: {}\n", names);
        }
    }
    const ae::GutenbergRichter &g = a.gr;
    if (!g.valid) {
        say("b value         not computable: {} events, {} above Mc (a b value needs 10; analysis.h5 holds NaN or the "
            "few-event values with valid = 0)\n", a.events, g.events_above_mc);
    } else {
        say("b value         least squares {:.3f} over M {:.2f} to {:.2f}; MLE {:.3f} +- {:.3f} (Shi-Bolt), "
                   "bootstrap 95 % [{:.3f}, {:.3f}], Mc {:.2f} ({} events above; {}){}; magnitudes "
                   "from {}\n",
                   g.b_lsq, g.lsq_from, g.lsq_to, g.b_mle, g.b_shi_bolt, g.b_bootstrap_low, g.b_bootstrap_high, g.mc,
                   g.events_above_mc,
                   g.goodness_of_fit_valid ? fmt::format("goodness-of-fit Mc {:.2f}, {:.0f} %", g.mc_goodness_of_fit, g.goodness_of_fit)
                                           : std::string("goodness-of-fit Mc: too few events"),
                   g.valid ? "" : " (fewer than 10 events above Mc)",
                   a.catalogue ? fmt::format("the catalogue's '{}' column", a.magnitude_source)
                   : a.magnitude_energy == ae::MagnitudeEnergy::largest_break ? std::string("each event's largest break energy")
                                                                              : std::string("each event's summed energy"));
    }
    const ae::KaiserPoint &k = a.kaiser;
    if (!k.valid)
        say("AE onset        none: no AE events\n");
    else if (!a.catalogue || (a.catalogue_strain && a.catalogue_stress))
        say("AE onset        strain {:.5f} ({:.3g} MPa) by count, {:.5f} ({:.3g} MPa) by energy ({:.0f} % rule)\n",
            k.strain_by_count, k.stress_by_count / 1e6, k.strain_by_energy, k.stress_by_energy / 1e6, 100.0 * k.fraction);
    else if (a.catalogue_strain)
        say("AE onset        strain {:.5f} by count, {:.5f} by energy ({:.0f} % rule; no stress column)\n",
            k.strain_by_count, k.strain_by_energy, 100.0 * k.fraction);
    else
        say("AE onset        time {:.6g} s by count, {:.6g} s by energy ({:.0f} % rule; no strain column)\n",
            k.time_by_count, k.time_by_energy, 100.0 * k.fraction);
    if (a.kinetic) {
        const ae::GutenbergRichter &q = a.gr_kinetic;
        say("b (kinetic M)   least squares {:.3f}; MLE {:.3f} +- {:.3f} (Shi-Bolt), Mc {:.2f} ({} events above) "
                   "with Hazzard & Young kinetic-energy magnitudes\n", q.b_lsq, q.b_mle, q.b_shi_bolt, q.mc, q.events_above_mc);
    }
    if (a.sensors > 0) {
        std::string rates;
        for (std::size_t q = 0; q < a.sensor_counts.size(); ++q)
            rates += fmt::format("{}{}: {:.0f} % ({:.0f} %)", q ? ", " : "", a.sensor_counts[q], 100.0 * a.detection_rate[q],
                                 100.0 * a.detection_rate_above_mc[q]);
        std::string before;
        for (std::size_t q = 0; q < a.sensor_counts.size(); ++q)
            before += fmt::format("{}{}: {:.0f} %", q ? ", " : "", a.sensor_counts[q], 100.0 * a.detection_rate_kinetic[q]);
        say("sensors         {} sensors, {} picks ({} matched); events detected by the first k sensors "
                   "(events above Mc): {}\n", a.sensors, a.picks, a.matched_picks, rates);
        say("                picking on kinetic energy instead: {} picks ({} matched); detected: {}\n", a.picks_kinetic,
            a.matched_picks_kinetic, before);
        if (a.p_wave_speed > 0.0)
            say("location        {} of {} events alone in time located inside the specimen (4 sensors or more, Vp = "
                "{:.0f} m/s); error to the breaks' centroid: median {:.3g} mm, 90 % {:.3g} mm\n", a.located,
                a.isolated_events, a.p_wave_speed, 1e3 * a.location_error_median, 1e3 * a.location_error_p90);
    }
    if (a.moment_tensors && a.events > 0) {
        const auto &t = a.source_types;
        const double n = static_cast<double>(t[0] + t[1] + t[2] + t[3]);
        const auto pct = [&](std::size_t c) { return n > 0 ? 100.0 * static_cast<double>(t[c]) / n : std::nan(""); };
        say("moment tensors  Mw {:.2f} to {:.2f}; b(Mw) MLE {:.3f} +- {:.3f}, Mc {:.2f} ({} events above); source types "
            "(Ohtsu): tensile {:.0f} %, shear {:.0f} %, mixed {:.0f} %, closing {:.0f} %\n", a.mw_min, a.mw_max,
            a.gr_mw.b_mle, a.gr_mw.b_shi_bolt, a.gr_mw.mc, a.gr_mw.events_above_mc, pct(0), pct(1), pct(2), pct(3));
    }
    for (const ae::FelicityRatio &x : a.felicity)
        say("reload {}        previous max {:.4g} MPa, AE resumes at {:.4g} MPa: Felicity ratio {:.3f} ({} events on the leg)\n",
                   x.cycle, x.previous_max_stress / 1e6, x.onset_stress / 1e6, x.ratio, x.events_on_leg);
}

} // namespace aedem
