#include "app/run_report.hpp"

#include "app/analysis_console.hpp"
#include "app/case_run.hpp"
#include "app/run_status.hpp"
#include "app/stop_signal.hpp"
#include "io/ae_analysis.hpp"
#include "io/console.hpp"

#include <filesystem>

namespace aedem {

void print_derived(const setup::Prepared &p) {
    const BuiltScene &b = p.built;
    say("case            {}\n", p.spec.config().path());
    if (p.spec.config().sets_nothing())
        say("note            {} sets no key: every value is its default, which is the paper's case "
            "(Ji & Di 2013; `aedem keys` lists them)\n",
            p.spec.config().path());
    say("particles       {}\n", b.scene.particles.size());
    say("bonds           {}\n", b.scene.bonds.size());
    say("mean diameter   {:.6g} m\n", b.mean_diameter);
    say("coordination    {:.3f} bonds per particle\n", b.mean_coordination);
    say("bond fabric     eigenvalues {:.4f} {:.4f} {:.4f} (isotropic: 1/3 each)\n", b.fabric[0], b.fabric[1],
        b.fabric[2]);
    if (b.generated) {
        const GeneratorReport &g = b.generator;
        say("packing         solid fraction {:.4f}, porosity {:.4f}, {} sweeps, {:.2f} s\n", g.solid_fraction,
            g.porosity, g.sweeps, g.seconds);
        say("overlaps        largest {:.3g} m after the final shrink (relaxed: {:.3g} of the mean diameter, shrink "
            "factor {:.8f})\n",
            g.largest_overlap, g.largest_overlap_relaxed, g.shrink_factor);
    }
    if (b.frame.tension)
        say("grips           {} fixed at the bottom, {} pulled up at {:.4g} m/s at the top\n", b.touching_bottom,
            b.touching_top, b.frame.grip_velocity);
    else if (b.confined)
        say("on the walls    {} bottom, {} top, {} {} {} {} at the sides (within the bond gap); confined at {:.4g} "
            "MPa\n",
            b.touching_bottom, b.touching_top, b.touching_sides[0], b.touching_sides[1], b.touching_sides[2],
            b.touching_sides[3], b.confinement.pressure / 1e6);
    else if (!b.scene.platens.empty())
        say("on platens      {} bottom, {} top (within the bond gap)\n", b.touching_bottom, b.touching_top);
    say("damping ratio   {:.6f}\n", b.scene.material.damping_ratio);
    say("critical dt     {:.4g} s (omega_max {:.4g} rad/s, damping factor {:.4f}, {} springs)\n",
        b.estimate.dt_critical, b.estimate.omega_max, b.estimate.damping_factor, b.estimate.springs);
    say("dt              {:.4g} s (limit {:.4g} s = dt_safety x critical; dt / critical = {:.3f})\n", b.scene.dt,
        p.dt_limit, b.scene.dt / b.estimate.dt_critical);
    say("end             t = {:.6g} s, {} steps\n", b.end_time, b.steps_to_end);
}

int after_run(const setup::Prepared &p, const std::string &folder, int code, const ScriptHost &scripts) {
    if (code != exit_ok)
        return code;
    // A finished run has nothing to resume: a stale checkpoint would only mislead.
    std::filesystem::remove(setup::checkpoint_path(folder));
    const std::string path = folder + "/results.h5";
    if (p.spec.output.ae_analysis) {
        AnalysisSettings settings = analysis_settings(p.spec);
        settings.cancel = &stop_flag();
        const AnalysisSummary a = analyze_results_file(path, settings);
        record_events(folder, a.events);
        print_summary(a);
    }
    if (!p.spec.output.figures)
        return code;
    if (stop_requested()) {
        say_to(stderr, "aedem: stopped before the figures; results.h5 is complete (draw them with: aedem plot {})\n",
               folder);
        return exit_interrupted;
    }
    const int figures = plot_figures(folder, "", scripts);
    if (figures == script_stopped) {
        say_to(stderr, "aedem: the figures were stopped; results.h5 is complete (draw them with: aedem plot {})\n",
               folder);
        return exit_interrupted;
    }
    // A run whose figures failed still has its results: say so, keep exit 0.
    if (figures != 0)
        say_to(stderr,
               "aedem: warning: the figures could not be drawn; results.h5 is complete (retry: aedem plot {})\n",
               folder);
    return code;
}

} // namespace aedem
