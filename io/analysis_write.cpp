#include "io/analysis_parts.hpp"

#include "ae/pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace aedem::analysis {

// The AE pipeline (ae/pipeline.hpp) on breaks (or catalogue events), into the summary.
AnalysisSummary analyse(const ae::BreakCatalog &breaks, const Series &series, const AnalysisSettings &s,
                        ae::EventCatalog &events) {
    AnalysisSummary out;
    out.lc = s.lc;
    out.tc = s.tc;
    out.magnitude_energy = s.magnitude_energy;
    out.breaks = breaks.size();
    const ae::PipelineSettings settings{s.lc, s.tc, s.magnitude_energy, s.bin_width, s.onset_fraction};
    ae::PipelineResult r = ae::run_pipeline(
        breaks, ae::LoadingSeries{series.time, series.strain, series.stress, series.cycle, series.loading}, settings);
    events = std::move(r.events);
    out.events = events.events.size();
    out.gr = r.gr;
    out.b_series = r.b_series;
    out.kaiser = r.kaiser;
    out.felicity = std::move(r.felicity);
    return out;
}

void write_scalar(H5File &f, const std::string &path, double v, const std::string &unit) {
    f.write_array(path, std::vector<double>{v}, unit);
}

// The peak and whether the specimen failed there, beside every strength read at it.
void write_peak(H5File &f, const AnalysisSummary &a) {
    const std::string sp = "/analysis/specimen/";
    const double reached = a.peak.reached ? 1.0 : 0.0;
    write_scalar(f, sp + "peak_stress", a.peak.stress, "Pa");
    write_scalar(f, sp + "peak_strain", a.peak.strain, "1");
    write_scalar(f, sp + "peak_drop", a.peak.drop, "1");
    write_scalar(f, sp + "peak_reached", reached, "1");
    f.set_attribute(sp + "peak_stress", "meaning",
                    a.tension ? "the largest tension of the grips"
                              : "the largest platen stress (the deviator if confined)");
    f.set_attribute(sp + "peak_drop", "meaning", "(peak - lowest stress after it) / peak");
    f.set_attribute(
        sp + "peak_reached", "rule",
        fmt::format("1: the specimen failed: the peak lies before the last {:g} % of the run's time and the "
                    "stress fell by at least {:g} % of it afterwards; 0: not reached, the peak values and "
                    "every strength read at them are the largest sampled so far (lower bounds)",
                    100.0 * peak_tail_fraction, 100.0 * peak_drop_fraction));
    std::vector<std::string> read_at_peak{"/analysis/kaiser/"}; // the onset's 1 % counts the events so far
    if (a.brazilian)
        read_at_peak.push_back("/analysis/brazilian/");
    if (a.tension)
        read_at_peak.push_back("/analysis/tension/");
    if (a.confinement.present)
        read_at_peak.push_back("/analysis/confinement/");
    for (const std::string &g : read_at_peak) {
        write_scalar(f, g + "specimen_failed", reached, "1");
        f.set_attribute(g + "specimen_failed", "rule", "as " + sp + "peak_reached");
    }
}

void write_events(H5File &f, const AnalysisSummary &a, const ae::EventCatalog &events, const Series &series) {
    const auto &ev = events.events;
    const std::string e = "/events/ae/";
    f.write_array(e + "id", column(ev, &ae::AeEvent::id), "1");
    f.write_array(e + "start_time", column(ev, &ae::AeEvent::start_time), "s");
    f.write_array(e + "end_time", column(ev, &ae::AeEvent::end_time), "s");
    std::vector<double> strain;
    for (const ae::AeEvent &x : ev)
        strain.push_back(ae::interpolate(series.time, series.strain, x.start_time));
    f.write_array(e + "start_strain", strain, "1");
    f.write_array(e + "break_count", column(ev, &ae::AeEvent::break_count), "1");
    f.write_array(e + "particle_count", column(ev, &ae::AeEvent::particle_count), "1");
    f.write_array(e + "x", column(ev, &ae::AeEvent::x), "m");
    f.write_array(e + "y", column(ev, &ae::AeEvent::y), "m");
    f.write_array(e + "z", column(ev, &ae::AeEvent::z), "m");
    std::vector<double> energy = column(ev, &ae::AeEvent::energy), energy_max = column(ev, &ae::AeEvent::energy_max);
    for (std::size_t k = 0; k < energy.size(); ++k) {
        energy[k] *= a.energy_scale;
        energy_max[k] *= a.energy_scale;
    }
    f.write_array(e + "energy", energy, a.energy_unit);
    f.write_array(e + "energy_max", energy_max, a.energy_unit);
    if (a.energy_unit != "J")
        for (const char *name : {"energy", "energy_max"})
            f.set_attribute(e + name, "relative", a.energy_meaning);
    f.write_array(e + "tensile", column(ev, &ae::AeEvent::tensile), "1");
    f.write_array(e + "shear", column(ev, &ae::AeEvent::shear), "1");
    std::vector<double> magnitude;
    for (const ae::AeEvent &x : ev)
        magnitude.push_back(ae::magnitude_from_energy(ae::magnitude_energy(x, a.magnitude_energy)));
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
    if (a.catalogue)
        return;
    const std::string sp = "/analysis/specimen/";
    write_scalar(f, sp + "poisson_ratio", a.gauges.poisson_ratio, "1");
    f.set_attribute(
        sp + "poisson_ratio", "meaning",
        "-d(lateral strain) / d(axial strain) of the interior gauges over the linear stage; NaN without gauges");
    write_scalar(f, sp + "gauge_modulus", a.gauges.modulus, "Pa");
    f.set_attribute(sp + "gauge_modulus", "meaning", "d(stress) / d(axial gauge strain) over the linear stage");
    write_scalar(f, sp + "dilatancy_onset_strain", a.gauges.dilatancy_strain, "1");
    write_scalar(f, sp + "dilatancy_onset_stress", a.gauges.dilatancy_stress, "Pa");
    f.set_attribute(
        sp + "dilatancy_onset_strain", "meaning",
        "platen strain where the volumetric strain stops growing before the peak; NaN if it grows to the peak");
    write_scalar(f, sp + "poisson_ratio_for_wave_speeds", a.poisson_used, "1");
    write_peak(f, a);
    if (a.brazilian) {
        write_scalar(f, "/analysis/brazilian/tensile_strength", a.brazilian_strength, "Pa");
        write_scalar(f, "/analysis/brazilian/peak_force", a.brazilian_force, "N");
        write_scalar(f, "/analysis/brazilian/peak_strain", a.brazilian_strain, "1");
        f.set_attribute("/analysis/brazilian/tensile_strength", "meaning",
                        "2 F / (pi D t), F the largest mean platen force");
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
                        "|side wall stress - pressure| / pressure over the axial stage up to the peak, both side "
                        "pairs: 95th percentile");
        f.set_attribute("/analysis/specimen/elastic_modulus", "stress", "the deviator sigma1 - sigma3");
    }
    f.set_attribute(sp + "poisson_ratio_for_wave_speeds", "source", a.poisson_source);
}

// One G-R fit under `gr` ("/analysis/gutenberg_richter/" or its kinetic twin);
// `definition` names the magnitudes it fitted.
void write_gutenberg_richter(H5File &f, const ae::GutenbergRichter &g, const std::string &gr,
                             const std::string &definition) {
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
    f.set_attribute(
        gr + "valid", "rule",
        g.valid ? "at least 10 events above Mc"
                : fmt::format("{} events above Mc: below the 10 a b value needs (NaN where not computable at all)",
                              g.events_above_mc));
    f.set_attribute(gr + "b_lsq", "rule",
                    "least squares of log10 N(>=M) over bins from mc (maximum curvature + 0.2, the MLE's) up to "
                    "the last with N >= 10, three bins at least (else NaN)");
    f.set_attribute(gr + "b_mle", "rule",
                    "Aki-Utsu with binning correction over M >= mc = maximum curvature (1-2-1 smoothed) + 0.2");
    f.set_attribute(gr + "magnitude", "definition", definition);
}

// Cumulative AE number and energy, and the AE energy rate, on the sample
// times of the observables (paper Figs. 5 and 7).
void write_ae_series(H5File &f, const AnalysisSummary &a, const std::vector<ae::AeEvent> &ev, const Series &series) {
    std::vector<double> count(series.time.size(), 0.0), energy(series.time.size(), 0.0), rate(series.time.size(), 0.0);
    std::vector<std::pair<double, double>> starts;
    for (const ae::AeEvent &x : ev)
        starts.emplace_back(x.start_time, x.energy);
    std::sort(starts.begin(), starts.end());
    std::size_t q = 0;
    double c = 0.0, en = 0.0;
    for (std::size_t k = 0; k < series.time.size(); ++k) {
        while (q < starts.size() && starts[q].first <= series.time[k]) {
            c += 1.0;
            en += a.energy_scale * starts[q].second;
            ++q;
        }
        count[k] = c;
        energy[k] = en;
        if (k > 0 && series.time[k] > series.time[k - 1])
            rate[k] = (energy[k] - energy[k - 1]) / (series.time[k] - series.time[k - 1]);
    }
    const std::string ts = "/analysis/ae_series/";
    f.write_array(ts + "time", series.time, "s");
    f.write_array(ts + "strain", series.strain, "1");
    f.write_array(ts + "cumulative_count", count, "1");
    f.write_array(ts + "cumulative_energy", energy, a.energy_unit);
    f.write_array(ts + "energy_rate", rate, a.energy_unit == "J" ? "J/s" : a.energy_unit + "/s");
    if (a.energy_unit != "J")
        f.set_attribute(ts + "cumulative_energy", "relative", a.energy_meaning);
    f.set_attribute(ts + "energy_rate", "meaning",
                    "AE energy of the events starting in each sample interval / its length");
}

void write_felicity(H5File &f, const std::vector<ae::FelicityRatio> &felicity) {
    if (felicity.empty())
        return;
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
    f.set_attribute(
        fr + "ratio", "rule",
        "stress at the 3rd AE event of the reload leg / largest stress before the leg; NaN: AE did not resume");
}

void write_b_series(H5File &f, const ae::BValueSeries &bt, const Series &series) {
    const std::string bs = "/analysis/b_value_series/";
    std::vector<double> bt_strain;
    for (double t : bt.time)
        bt_strain.push_back(ae::interpolate(series.time, series.strain, t));
    f.write_array(bs + "time", bt.time, "s");
    f.write_array(bs + "strain", bt_strain, "1");
    f.write_array(bs + "b", bt.b, "1");
    f.write_array(bs + "sigma", bt.sigma, "1");
    f.write_array(bs + "mc", bt.mc, "1");
    f.write_array(bs + "events_above_mc", bt.events_above_mc, "1");
    f.set_attribute(bs + "b", "rule",
                    "Aki-Utsu b over windows of 200 consecutive events advanced by 50, Mc per window");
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
    f.set_attribute(kp + "strain_by_count", "rule",
                    "first event start at which the cumulative AE count reaches `fraction` of the total");
    f.set_attribute(kp + "strain_by_energy", "rule",
                    "first event start at which the cumulative AE energy reaches `fraction` of the total");
}

void write_analysis(H5File &f, const AnalysisSummary &a, const ae::EventCatalog &events, const Series &series) {
    f.remove("/events/ae");
    f.remove("/analysis");
    write_events(f, a, events, series);
    write_gutenberg_richter(f, a.gr, "/analysis/gutenberg_richter/",
                            "strain-energy magnitudes: /events/ae/magnitude (paper eq. 5)");
    write_ae_series(f, a, events.events, series);
    write_felicity(f, a.felicity);
    write_b_series(f, a.b_series, series);
    write_kaiser(f, a.kaiser);
}

} // namespace aedem::analysis
