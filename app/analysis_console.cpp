#include "app/analysis_console.hpp"

#include "io/console.hpp"

#include <fmt/format.h>

#include <cmath>

namespace aedem {

namespace {

// Whether the specimen failed at its peak, for the lines that read a strength there.
std::string failure(const PeakReading &p) {
    if (p.reached)
        return fmt::format("failed: the stress fell {:.0f} % after it", 100.0 * p.drop);
    return fmt::format(
        "NOT REACHED: the largest stress sampled so far, a lower bound ({})",
        p.drop < peak_drop_fraction
            ? fmt::format("the stress fell {:.1f} % after it, not {:g} %", 100.0 * p.drop, 100.0 * peak_drop_fraction)
            : fmt::format("in the run's last {:g} %", 100.0 * peak_tail_fraction));
}

// A run's specimen: the rock test's strength, the gauges, the events.
void print_specimen(const AnalysisSummary &a) {
    if (a.confinement.present) {
        const AnalysisSummary::Confinement &c = a.confinement;
        if (std::isfinite(c.hydrostatic_end_time))
            say("confinement     {:.4g} MPa: hydrostatic stage to t = {:.4g} s; side walls within {:.2f} % of it "
                "(95 % of the samples), {:.2f} % at most, up to the peak\n",
                c.pressure / 1e6, c.hydrostatic_end_time, 100.0 * c.deviation_p95, 100.0 * c.deviation_max);
        else
            say("confinement     {:.4g} MPa: the hydrostatic stage did not end (no wall held the pressure long "
                "enough)\n",
                c.pressure / 1e6);
        if (std::isfinite(c.peak_deviator))
            say("peak            sigma1 {:.4g} MPa at strain {:.5f} (deviator {:.4g} MPa, sigma3 {:.4g} MPa; {})\n",
                c.peak_axial_stress / 1e6, c.peak_strain, c.peak_deviator / 1e6, c.confining_at_peak / 1e6,
                failure(a.peak));
    } else if (a.brazilian)
        say("Brazilian       tensile strength {:.4g} MPa = 2 F / (pi D t), F = {:.4g} kN at platen strain {:.5f} "
            "({})\n",
            a.brazilian_strength / 1e6, a.brazilian_force / 1e3, a.brazilian_strain, failure(a.peak));
    else if (a.tension)
        say("tension         tensile strength {:.4g} MPa at elongation {:.5f} (direct, the grips' mean force; {})\n",
            a.tensile_strength / 1e6, a.tensile_peak_strain, failure(a.peak));
    else if (std::isfinite(a.peak.stress))
        say("peak            {:.4g} MPa at strain {:.5f} ({})\n", a.peak.stress / 1e6, a.peak.strain, failure(a.peak));
    const GaugeReadings &g = a.gauges;
    if (std::isfinite(g.poisson_ratio))
        say("gauges          Poisson ratio {:.3f}, modulus {:.4g} GPa (interior gauges; the {} give {:.4g} GPa)\n",
            g.poisson_ratio, g.modulus / 1e9, a.tension ? "grips" : "platens", a.modulus / 1e9);
    if (std::isfinite(g.dilatancy_strain))
        say("dilatancy       from strain {:.5f} at {:.4g} MPa (the volumetric strain's reversal)\n", g.dilatancy_strain,
            g.dilatancy_stress / 1e6);
    else if (std::isfinite(g.poisson_ratio) && !a.tension)
        say("dilatancy       none before the peak (the volumetric strain grows to it)\n");
    if (std::isfinite(a.modulus))
        say("AE events       {} from {} breaks (Lc = {:.4g} m, Tc = {:.4g} s; Vs = {:.0f} m/s from E = {:.4g} GPa, "
            "nu = {:.3f} {})\n",
            a.events, a.breaks, a.lc, a.tc, a.shear_wave_speed, a.modulus / 1e9, a.poisson_used, a.poisson_source);
    else
        say("AE events       {} from {} breaks (Lc = {:.4g} m, Tc = {:.4g} s); E, Vs and the wave speeds not "
            "measurable: the stress has no linear stage (stored as NaN; --tc gives Tc)\n",
            a.events, a.breaks, a.lc, a.tc);
}

// A catalogue: its events and which columns gave the magnitudes.
void print_catalogue(const AnalysisSummary &a) {
    if (a.lc > 0.0 || a.tc > 0.0)
        say("AE events       {} from {} catalogue rows, clustered with Lc = {:.4g} m, Tc = {:.4g} s\n", a.events,
            a.breaks, a.lc, a.tc);
    else
        say("AE events       {} catalogue rows, each one event (--lc and --tc cluster them)\n", a.events);
    say("magnitudes      from the '{}' column ({}){}{}\n", a.magnitude_source, a.magnitude_rule,
        a.energy_unit == "J" ? std::string() : fmt::format("; the events' energies are {}", a.energy_meaning),
        std::isfinite(a.energy_magnitude_difference)
            ? fmt::format("; the 'energy' column's eq. 5 magnitudes differ by {:.3g} at most",
                          a.energy_magnitude_difference)
            : std::string());
    if (!a.extra_columns.empty()) {
        std::string names;
        for (const std::string &c : a.extra_columns)
            names += (names.empty() ? "" : ", ") + c;
        say("other columns   kept as given under /catalogue/ in analysis.h5: {}\n", names);
    }
}

// The sensors, moment tensors and Felicity ratios, where the analysis has them.
void print_recorders(const AnalysisSummary &a) {
    if (a.sensors > 0) {
        std::string rates;
        for (std::size_t q = 0; q < a.sensor_counts.size(); ++q)
            rates += fmt::format("{}{}: {:.0f} % ({:.0f} %)", q ? ", " : "", a.sensor_counts[q],
                                 100.0 * a.detection_rate[q], 100.0 * a.detection_rate_above_mc[q]);
        std::string before;
        for (std::size_t q = 0; q < a.sensor_counts.size(); ++q)
            before +=
                fmt::format("{}{}: {:.0f} %", q ? ", " : "", a.sensor_counts[q], 100.0 * a.detection_rate_kinetic[q]);
        say("sensors         {} sensors, {} picks ({} matched); events detected by the first k sensors "
            "(events above Mc): {}\n",
            a.sensors, a.picks, a.matched_picks, rates);
        say("                picking on kinetic energy instead: {} picks ({} matched); detected: {}\n", a.picks_kinetic,
            a.matched_picks_kinetic, before);
        if (a.p_wave_speed > 0.0) {
            say("location        Vp = {:.0f} m/s {} (from the static modulus: {:.0f} m/s); {} of {} events alone in "
                "time "
                "located inside the specimen from 6 picks or more ({} picked on 6 sensors); error to the breaks' "
                "centroid: median {:.3g} mm, 90 % {:.3g} mm\n",
                a.p_wave_speed, a.p_wave_speed_measured ? "by the calibration shots" : "from the static modulus",
                a.p_wave_speed_modulus, a.located, a.isolated_events, a.picked_events, 1e3 * a.location_error_median,
                1e3 * a.location_error_p90);
            if (a.onsets > 0)
                say("                softening onsets (the bonds passing their strength: {} of them): {} of {} alone "
                    "in time located ({} picked on 6 sensors); error median {:.3g} mm, 90 % {:.3g} mm\n",
                    a.onsets, a.onsets_located, a.onsets_isolated, a.onsets_picked, 1e3 * a.onset_error_median,
                    1e3 * a.onset_error_p90);
        }
    }
    if (a.moment_tensors && a.events > 0) {
        const auto shares = [](const std::array<std::size_t, 4> &t) {
            const double n = static_cast<double>(t[0] + t[1] + t[2] + t[3]);
            std::array<double, 4> p{};
            for (std::size_t c = 0; c < 4; ++c)
                p[c] = n > 0 ? 100.0 * static_cast<double>(t[c]) / n : std::nan("");
            return p;
        };
        const std::array<double, 4> d = shares(a.source_types), st = shares(a.source_types_static);
        say("moment tensors  {}: Mw {:.2f} to {:.2f}; b(Mw) MLE {:.3f} +- {:.3f}, Mc {:.2f} ({} events above); "
            "source types (Ohtsu): tensile {:.0f} %, shear {:.0f} %, mixed {:.0f} %, closing {:.0f} %\n",
            a.dynamic_moments ? "dynamic" : "static", a.mw_min, a.mw_max, a.gr_mw.b_mle, a.gr_mw.b_shi_bolt, a.gr_mw.mc,
            a.gr_mw.events_above_mc, d[0], d[1], d[2], d[3]);
        if (a.dynamic_moments)
            say("                static (released bond forces): tensile {:.0f} %, shear {:.0f} %, mixed {:.0f} %, "
                "closing {:.0f} %\n",
                st[0], st[1], st[2], st[3]);
    }
    for (const ae::FelicityRatio &x : a.felicity)
        say("reload {}        previous max {:.4g} MPa, AE resumes at {:.4g} MPa: Felicity ratio {:.3f} ({} events on "
            "the leg)\n",
            x.cycle, x.previous_max_stress / 1e6, x.onset_stress / 1e6, x.ratio, x.events_on_leg);
}

} // namespace

void print_summary(const AnalysisSummary &a) {
    if (!a.catalogue)
        print_specimen(a);
    else
        print_catalogue(a);
    const ae::GutenbergRichter &g = a.gr;
    if (!g.valid) {
        say("b value         not computable: {} events, {} above Mc (a b value needs 10; analysis.h5 holds NaN or the "
            "few-event values with valid = 0)\n",
            a.events, g.events_above_mc);
    } else {
        say("b value         least squares {:.3f} over M {:.2f} to {:.2f}; MLE {:.3f} +- {:.3f} (Shi-Bolt), "
            "bootstrap 95 % [{:.3f}, {:.3f}], Mc {:.2f} ({} events above; {}){}; magnitudes "
            "from {}\n",
            g.b_lsq, g.lsq_from, g.lsq_to, g.b_mle, g.b_shi_bolt, g.b_bootstrap_low, g.b_bootstrap_high, g.mc,
            g.events_above_mc,
            g.goodness_of_fit_valid
                ? fmt::format("goodness-of-fit Mc {:.2f}, {:.0f} %", g.mc_goodness_of_fit, g.goodness_of_fit)
                : std::string("goodness-of-fit Mc: too few events"),
            g.valid ? "" : " (fewer than 10 events above Mc)",
            a.catalogue ? fmt::format("the catalogue's '{}' column", a.magnitude_source)
            : a.magnitude_energy == ae::MagnitudeEnergy::largest_break
                ? std::string("each event's largest break energy")
                : std::string("each event's summed energy"));
    }
    const ae::KaiserPoint &k = a.kaiser;
    if (!k.valid)
        say("AE onset        none: no AE events\n");
    else if (!a.catalogue)
        say("AE onset        strain {:.5f} ({:.3g} MPa) by count, {:.5f} ({:.3g} MPa) by energy ({:.0f} % rule{})\n",
            k.strain_by_count, k.stress_by_count / 1e6, k.strain_by_energy, k.stress_by_energy / 1e6,
            100.0 * k.fraction,
            a.peak.reached ? "" : "; the specimen did not fail: a share of the events so far, not of its failure");
    else if (a.catalogue_strain && a.catalogue_stress)
        say("AE onset        strain {:.5f} ({:.3g} MPa) by count, {:.5f} ({:.3g} MPa) by energy ({:.0f} % rule)\n",
            k.strain_by_count, k.stress_by_count / 1e6, k.strain_by_energy, k.stress_by_energy / 1e6,
            100.0 * k.fraction);
    else if (a.catalogue_strain)
        say("AE onset        strain {:.5f} by count, {:.5f} by energy ({:.0f} % rule; no stress column)\n",
            k.strain_by_count, k.strain_by_energy, 100.0 * k.fraction);
    else
        say("AE onset        time {:.6g} s by count, {:.6g} s by energy ({:.0f} % rule; no strain column)\n",
            k.time_by_count, k.time_by_energy, 100.0 * k.fraction);
    if (a.kinetic) {
        const ae::GutenbergRichter &q = a.gr_kinetic;
        say("b (kinetic M)   least squares {:.3f}; MLE {:.3f} +- {:.3f} (Shi-Bolt), Mc {:.2f} ({} events above) "
            "with Hazzard & Young kinetic-energy magnitudes\n",
            q.b_lsq, q.b_mle, q.b_shi_bolt, q.mc, q.events_above_mc);
    }
    if (a.readings.size() > 1) {
        std::string line;
        for (const AnalysisSummary::Reading &r : a.readings)
            line += fmt::format("{}{}: {:.2f} / {:.2f}", line.empty() ? "" : "; ", r.name, r.gr.b_lsq, r.gr.b_mle);
        say("b by reading    least squares / MLE: {} (the same rules for each; docs/ae.md)\n", line);
    }
    print_recorders(a);
}

} // namespace aedem
