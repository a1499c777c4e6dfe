#include "io/ae_analysis.hpp"

#include "core/measurements.hpp"
#include "io/case_config.hpp"
#include "io/csv_reader.hpp"
#include "io/h5_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace aedem {

namespace {

struct Series {
    std::vector<double> time, strain, stress, cycle, loading; // cycle/loading: empty unless recorded
};

// Events, magnitudes, G-R and Kaiser point from breaks (or catalogue events).
AnalysisSummary analyse(const ae::BreakCatalog &breaks, const Series &series, const AnalysisSettings &s,
                        ae::EventCatalog &events) {
    AnalysisSummary out;
    out.lc = s.lc;
    out.tc = s.tc;
    out.breaks = breaks.size();
    events = ae::cluster_breaks(breaks, ae::ClusteringParams{out.lc, out.tc});
    out.events = events.events.size();
    std::vector<double> magnitudes, start, energy;
    for (const ae::AeEvent &e : events.events) {
        magnitudes.push_back(ae::magnitude_from_energy(e.energy));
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
    for (const ae::AeEvent &x : ev) magnitude.push_back(ae::magnitude_from_energy(x.energy));
    f.write_array(e + "magnitude", magnitude, "1");
    f.set_attribute(e + "magnitude", "definition",
                    "paper eq. 5, M = 2/3 (log10 E - 4.8), E = the event's summed released bond strain energy in J");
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
}

void write_gutenberg_richter(H5File &f, const ae::GutenbergRichter &g) {
    const std::string gr = "/analysis/gutenberg_richter/";
    f.write_array(gr + "magnitude", g.magnitude, "1");
    f.write_array(gr + "count", g.count, "1");
    f.write_array(gr + "cumulative_count", g.cumulative, "1");
    write_scalar(f, gr + "bin_width", g.bin_width, "1");
    write_scalar(f, gr + "mc_max_curvature", g.mc_max_curvature, "1");
    write_scalar(f, gr + "mc", g.mc, "1");
    write_scalar(f, gr + "mc_goodness_of_fit", g.mc_goodness_of_fit, "1");
    write_scalar(f, gr + "goodness_of_fit", g.goodness_of_fit, "%");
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
    f.set_attribute(gr + "b_lsq", "rule", "least squares of log10 N(>=M) over bins from the fullest bin up to the last with N >= 2");
    f.set_attribute(gr + "b_mle", "rule", "Aki-Utsu with binning correction over M >= mc = maximum curvature + 0.2");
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
    f.set_attribute(fr + "ratio", "rule", "stress at the 3rd AE event of the reload leg / largest stress before the leg; 0: AE did not resume");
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
    f.set_attribute(kp + "strain_by_count", "rule", "first event start at which the cumulative AE count reaches `fraction` of the total");
    f.set_attribute(kp + "strain_by_energy", "rule", "first event start at which the cumulative AE energy reaches `fraction` of the total");
}

void write_analysis(H5File &f, const AnalysisSummary &a, const ae::EventCatalog &events, const Series &series) {
    f.remove("/events/ae");
    f.remove("/analysis");
    write_events(f, a, events, series);
    write_gutenberg_richter(f, a.gr);
    write_ae_series(f, events.events, series);
    write_felicity(f, a.felicity);
    write_b_series(f, a.b_series, series);
    write_kaiser(f, a.kaiser);
}

} // namespace

AnalysisSummary analyze_results_file(const std::string &path, const AnalysisSettings &settings) {
    H5File f = H5File::open_existing(path);
    ae::BreakCatalog b;
    const std::string br = "/events/breaks/";
    b.time = f.read<double>(br + "time");
    b.x = f.read<double>(br + "x");
    b.y = f.read<double>(br + "y");
    b.z = f.read<double>(br + "z");
    b.energy = f.read<double>(br + "energy");
    b.mode = f.read<std::uint8_t>(br + "mode");
    b.i = f.read<std::uint32_t>(br + "i");
    b.j = f.read<std::uint32_t>(br + "j");
    Series series;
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
    std::size_t n = std::min({series.time.size(), series.strain.size(), series.stress.size()});
    if (!series.cycle.empty()) n = std::min({n, series.cycle.size(), series.loading.size()});
    series.time.resize(n);
    series.strain.resize(n);
    series.stress.resize(n);
    if (!series.cycle.empty()) {
        series.cycle.resize(n);
        series.loading.resize(n);
    }

    AnalysisSettings s = settings;
    const double modulus = elastic_modulus(series.strain, series.stress);
    // sphere density from the stored specimen (mass / volume of the first sphere)
    const double mass0 = f.read<double>("/particles/specimen/mass").at(0), r0 = f.read<double>("/particles/specimen/radius").at(0);
    const double density = mass0 / (4.0 / 3.0 * 3.14159265358979323846 * r0 * r0 * r0);
    const double solid = f.exists("/parameters/derived/solid_fraction") ? f.read_scalar("/parameters/derived/solid_fraction") : 1.0;
    // SPEC 6: Vs = sqrt(G / rho_bulk), G from the measured modulus and an assumed Poisson ratio.
    const double vs = modulus > 0.0 ? std::sqrt(modulus / (2.0 * (1.0 + s.poisson)) / (density * solid)) : 0.0;
    if (s.lc <= 0.0) s.lc = f.read_scalar("/parameters/derived/mean_diameter");
    if (s.tc <= 0.0) s.tc = vs > 0.0 ? s.lc / (0.5 * vs) : 0.0;
    ae::EventCatalog events;
    AnalysisSummary a = analyse(b, series, s, events);
    a.modulus = modulus;
    a.shear_wave_speed = vs;
    write_analysis(f, a, events, series);
    f.flush();
    return a;
}

AnalysisSummary analyze_catalogue(const std::string &csv, const std::string &out_dir, const AnalysisSettings &settings) {
    const CsvTable t = read_csv(csv, {"time", "x", "y", "z"}, {"energy", "magnitude", "strain", "stress"});
    const int ce = t.column("energy"), cm = t.column("magnitude"), cs = t.column("strain"), cst = t.column("stress");
    if ((ce < 0) == (cm < 0))
        throw CsvError(fmt::format("{}:1: give exactly one of the columns 'energy' and 'magnitude'", csv));
    ae::BreakCatalog b;
    Series series;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        b.time.push_back(t.number(r, t.column("time")));
        b.x.push_back(t.number(r, t.column("x")));
        b.y.push_back(t.number(r, t.column("y")));
        b.z.push_back(t.number(r, t.column("z")));
        // eq. 5 inverted for a catalogue of magnitudes: E = 10^(1.5 M + 4.8)
        const double e = ce >= 0 ? t.number(r, ce) : std::pow(10.0, 1.5 * t.number(r, cm) + 4.8);
        if (!(e > 0.0)) throw CsvError(fmt::format("{}: energy must be > 0", t.where(r, ce >= 0 ? ce : cm)));
        if (r > 0 && b.time[r] < b.time[r - 1])
            throw CsvError(fmt::format("{}: times must not decrease", t.where(r, t.column("time"))));
        b.energy.push_back(e);
        series.time.push_back(b.time.back());
        series.strain.push_back(cs >= 0 ? t.number(r, cs) : 0.0);
        series.stress.push_back(cst >= 0 ? t.number(r, cst) : 0.0);
    }
    // A laboratory catalogue lists events already: cluster only when asked.
    AnalysisSettings s = settings;
    ae::EventCatalog events;
    AnalysisSummary a = analyse(b, series, s, events);
    namespace fs = std::filesystem;
    if (!fs::is_directory(out_dir)) throw CaseError(fmt::format("--out {}: the folder does not exist", out_dir));
    H5File f((fs::path(out_dir) / "analysis.h5").string());
    f.write_text("/parameters/catalogue", csv);
    write_analysis(f, a, events, series);
    return a;
}

void print_summary(const AnalysisSummary &a) {
    fmt::print("AE events       {} from {} breaks (Lc = {:.4g} m, Tc = {:.4g} s; Vs = {:.0f} m/s from E = {:.4g} GPa)\n",
               a.events, a.breaks, a.lc, a.tc, a.shear_wave_speed, a.modulus / 1e9);
    const ae::GutenbergRichter &g = a.gr;
    fmt::print("b value         least squares {:.3f} over M {:.2f} to {:.2f}; MLE {:.3f} +- {:.3f} (Shi-Bolt), "
               "bootstrap 95 % [{:.3f}, {:.3f}], Mc {:.2f} ({} events above; goodness-of-fit Mc {:.2f}, {:.0f} %){}\n",
               g.b_lsq, g.lsq_from, g.lsq_to, g.b_mle, g.b_shi_bolt, g.b_bootstrap_low, g.b_bootstrap_high, g.mc,
               g.events_above_mc, g.mc_goodness_of_fit, g.goodness_of_fit, g.valid ? "" : " (fewer than 10 events above Mc)");
    const ae::KaiserPoint &k = a.kaiser;
    fmt::print("AE onset        strain {:.5f} ({:.3g} MPa) by count, {:.5f} ({:.3g} MPa) by energy ({:.0f} % rule)\n",
               k.strain_by_count, k.stress_by_count / 1e6, k.strain_by_energy, k.stress_by_energy / 1e6,
               100.0 * k.fraction);
    for (const ae::FelicityRatio &x : a.felicity)
        fmt::print("reload {}        previous max {:.4g} MPa, AE resumes at {:.4g} MPa: Felicity ratio {:.3f} ({} events on the leg)\n",
                   x.cycle, x.previous_max_stress / 1e6, x.onset_stress / 1e6, x.ratio, x.events_on_leg);
}

} // namespace aedem
