// aedem command line: run, resume, status, validate, keys, analyze, plot, study, ensemble, calibrate.
#include "app/figures.hpp"
#include "app/mpi_launch.hpp"
#include "app/run_driver.hpp"
#include "app/run_status.hpp"
#include "app/stop_signal.hpp"
#include "core/version.hpp"
#include "io/ae_analysis.hpp"

#include <CLI/CLI.hpp>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fmt/format.h>
#include <map>
#include <omp.h>

namespace {

// `aedem analyze INPUT [--out] [--lc] [--tc] ...` into `input`, `out` and `analysis`.
CLI::App *add_analyze_command(CLI::App &app, std::string &input, std::string &out, aedem::AnalysisSettings &analysis) {
    CLI::App *analyze = app.add_subcommand(
        "analyze", "AE events, magnitudes, b values, Kaiser point of a results.h5 or a lab catalogue CSV");
    analyze
        ->add_option("input", input,
                     "OUT/results.h5, or a catalogue (.csv or .txt in any case: time, x, y, z and energy, magnitude or "
                     "amplitude; units in the headers, docs/ae.md)")
        ->required();
    analyze->add_option("--out", out, "folder for analysis.h5 (catalogues)");
    // nan passes CLI11's range checks (every comparison with it is false)
    const CLI::Validator finite(
        [](std::string &text) {
            try {
                std::size_t used = 0;
                const double v = std::stod(text, &used);
                if (used == text.size() && std::isfinite(v))
                    return std::string();
            } catch (const std::exception &) {
            }
            return "must be a finite number, got '" + text + "'";
        },
        "FINITE");
    analyze->add_option("--lc", analysis.lc, "length window Lc (m); default: mean diameter (catalogue: no clustering)")
        ->check(finite & CLI::NonNegativeNumber);
    analyze->add_option("--tc", analysis.tc, "time window Tc (s); default: Lc / (0.5 Vs)")
        ->check(finite & CLI::NonNegativeNumber);
    analyze->add_option("--onset-fraction", analysis.onset_fraction, "AE onset rule fraction")
        ->check(finite & CLI::Range(1e-9, 1.0));
    analyze->add_flag("--overwrite", analysis.overwrite, "replace an existing OUT/analysis.h5 (catalogues)");
    analyze
        ->add_option("--magnitude-energy", analysis.magnitude_energy,
                     "eq. 5's energy: largest_break (the paper's dE_Kmax, default) or event_sum")
        ->transform(CLI::CheckedTransformer(std::map<std::string, aedem::ae::MagnitudeEnergy>{
            {"largest_break", aedem::ae::MagnitudeEnergy::largest_break},
            {"event_sum", aedem::ae::MagnitudeEnergy::event_sum}}));
    analyze
        ->add_option("--magnitude-from", analysis.magnitude_source,
                     "a catalogue's magnitudes: magnitude, energy (eq. 5), amplitude (M = A_dB / 20); default: the "
                     "first of these columns the catalogue has")
        ->transform(CLI::CheckedTransformer(
            std::map<std::string, aedem::MagnitudeSource>{{"magnitude", aedem::MagnitudeSource::magnitude},
                                                          {"energy", aedem::MagnitudeSource::energy},
                                                          {"amplitude", aedem::MagnitudeSource::amplitude}}));
    return analyze;
}

int run_command(int argc, char **argv, const aedem::Ranks &ranks);

} // namespace

int main(int argc, char **argv) {
    // HDF5's exit handler closes files still open and crashes on one whose
    // flush failed (a full disk); aedem closes its files itself.
    H5dont_atexit();
    aedem::Ranks ranks;
    try {
        ranks = aedem::start_ranks(argc, argv);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "aedem: %s\n", e.what());
        return aedem::exit_bad_input;
    }
    // rank 0 speaks for the run: the others would print the same lines again
    if (ranks.rank > 0) {
        if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr))
            return aedem::exit_io_error;
    }
    const int code = run_command(argc, argv, ranks);
    aedem::end_ranks();
    return code;
}

namespace {

int run_command(int argc, char **argv, const aedem::Ranks &ranks) {
    CLI::App app{"aedem: discrete element simulation of acoustic emission in rock fracture"};
    app.set_version_flag("--version", aedem::version_string);
    app.require_subcommand(1);
    aedem::RunOptions options;
    for (int i = 0; i < argc; ++i)
        options.argv += (i ? " " : "") + std::string(argv[i]);

    auto add_common = [&](CLI::App *cmd) {
        cmd->add_option("case", options.case_path, "case file (TOML)")->required();
        cmd->add_option("--set", options.sets, "override a case key: --set section.key=value")->take_all();
        cmd->add_flag("--quiet-warnings", options.quiet_warnings,
                      "do not print the warnings about implausible values (results.h5 keeps them)");
    };
    CLI::App *run = app.add_subcommand("run", "run a case; writes OUT/results.h5");
    add_common(run);
    run->add_option("--out", options.out_dir, "output folder (default out/<case name>)");
    options.rank = ranks.rank;
    options.ranks = ranks.size;
    // the cores shared by the ranks on this machine
    options.threads = std::max(1, omp_get_num_procs() / std::max(1, ranks.local_size));
    run->add_option("--threads", options.threads,
                    "OpenMP threads at most (default: every core this process may use); fewer are used while they "
                    "step faster, as on a busy machine")
        ->check(CLI::Range(1, 4096));
    run->add_flag("--fixed-threads", options.fixed_threads,
                  "run every step on --threads threads, however busy the machine");
    run->add_flag("--force", options.force, "run even if dt is above the stable limit");
    run->add_flag("--overwrite", options.overwrite, "replace an existing results.h5");
    CLI::App *resume = app.add_subcommand("resume", "continue an interrupted run from OUT/checkpoint.h5");
    std::string resume_dir;
    int resume_threads = 0;
    resume->add_option("out", resume_dir, "the run's output folder")->required();
    resume->add_option("--threads", resume_threads, "OpenMP threads at most (default: as the run was started)")
        ->check(CLI::Range(1, 4096));
    bool resume_fixed = false;
    resume->add_flag("--fixed-threads", resume_fixed, "run every step on --threads threads");
    CLI::App *status = app.add_subcommand("status", "how a run is doing: live, completed, interrupted or killed");
    std::string status_dir;
    bool status_json = false;
    status->add_option("out", status_dir, "the run's output folder")->required();
    status->add_flag("--json", status_json, "one JSON object instead of the report");
    CLI::App *plot = app.add_subcommand("plot", "draw the run's figures into OUT/figures/ (Python 3, matplotlib)");
    std::string plot_dir, plot_only;
    plot->add_option("out", plot_dir, "the run's output folder")->required();
    plot->add_option("--only", plot_only,
                     "one figure: fig4 fig5 fig6 fig7 fig8 fig9 b_series energy moment_tensors location (a catalogue: "
                     "fig8 b_series ae_series)");
    CLI::App *study = app.add_subcommand("study", "run a study's variants: error against run time (table and plot)");
    std::string study_file, study_out;
    study->add_option("study", study_file, "study file (TOML), e.g. cases/studies/ji2013_accuracy.toml")->required();
    study->add_option("--out", study_out, "output folder (default out/study_<name>)");
    // Both forward their arguments to the scripts, which print their usage when called without.
    CLI::App *ensemble = app.add_subcommand(
        "ensemble",
        "run a case over N seeds: every figure with mean, sd and 95 % interval (CASE --seeds N [--set ...])");
    ensemble->prefix_command();
    CLI::App *calibrate = app.add_subcommand(
        "calibrate", "search open keys for stated targets (CASE --vary KEY=LO:HI --target FIELD=VALUE ...)");
    calibrate->prefix_command();
    CLI::App *validate = app.add_subcommand("validate", "check a case and print what it derives");
    add_common(validate);
    app.add_subcommand("keys", "list every case key with type, unit and default");
    std::string analyze_input, analyze_out;
    aedem::AnalysisSettings analysis;
    add_analyze_command(app, analyze_input, analyze_out, analysis);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError &e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : aedem::exit_bad_input;
    }
    if (ranks.size > 1 && !app.got_subcommand("run") && !app.got_subcommand("resume")) {
        std::fprintf(stderr,
                     "aedem: under mpirun only `run` and `resume` are split over ranks; run `%s` without mpirun\n",
                     app.get_subcommands().front()->get_name().c_str());
        return aedem::exit_bad_input;
    }
    if (app.got_subcommand("keys")) {
        aedem::print_keys();
        return 0;
    }
    // until a command installs its stop handlers: a closed stdout fails writes instead of killing
    std::signal(SIGPIPE, SIG_IGN);
    if (!app.got_subcommand("run") && !app.got_subcommand("resume") && !app.got_subcommand("validate") &&
        !app.got_subcommand("status"))
        aedem::install_stop_handlers();
    const auto script = [](int code) { return code == aedem::script_stopped ? int(aedem::exit_interrupted) : code; };
    if (app.got_subcommand("status")) {
        try {
            return aedem::print_status(status_dir, status_json);
        } catch (const std::exception &e) {
            std::fprintf(stderr, "aedem: %s\n", e.what());
            return aedem::exit_bad_input;
        }
    }
    if (app.got_subcommand("plot"))
        return aedem::plot_run(plot_dir, plot_only);
    if (app.got_subcommand("study")) {
        const int code = aedem::run_study(study_file, study_out);
        return code == 0                       ? 0
               : code == aedem::script_stopped ? int(aedem::exit_interrupted)
                                               : int(aedem::exit_bad_input);
    }
    if (app.got_subcommand("ensemble"))
        return script(aedem::run_with_self("ensemble.py", ensemble->remaining()));
    if (app.got_subcommand("calibrate"))
        return script(aedem::run_with_self("calibrate.py", calibrate->remaining()));
    if (app.got_subcommand("resume"))
        return aedem::resume_run(resume_dir, resume_threads, resume_fixed);
    if (app.got_subcommand("validate"))
        return aedem::validate_case(options);
    if (app.got_subcommand("analyze"))
        return aedem::analyze(analyze_input, analyze_out, analysis);
    return aedem::run_case(options);
}

} // namespace
