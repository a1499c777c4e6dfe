#pragma once
// `aedem run` and `aedem validate`: case -> scene -> checks -> stepping loop
// -> results.h5. Returns the process exit code.
#include "app/figures.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace aedem {

enum ExitCode : int { exit_ok = 0, exit_bad_input = 1, exit_instability = 3, exit_interrupted = 4, exit_io_error = 5 };

struct RunOptions {
    std::string case_path;
    std::string out_dir;           // empty: out/<case name>
    int threads = 1;               // at most; the count is chosen while the run goes unless fixed
    bool fixed_threads = false;    // run every step on `threads` threads
    std::vector<std::string> sets; // key=value overrides
    bool force = false;            // accept a dt above the stable limit
    bool overwrite = false;        // replace an existing results.h5
    bool quiet_warnings = false;   // the plausibility warnings only in /parameters/warnings, not on stderr
    std::string argv;
    // The case as text (a script's dictionary), `case_path` naming it in
    // messages; the run writes it into its folder as case.toml and runs that.
    std::string case_text;
    // Installs the stop handlers for the process (the command line); a host
    // with its own (Python) scopes them around each call instead.
    bool own_signals = true;
    ScriptHost scripts; // the figures' Python and scripts (empty: app/figures.hpp's rules)
    // Under mpirun (app/mpi_launch.hpp): this process's rank and the count.
    int rank = 0, ranks = 1;
};

int run_case(const RunOptions &options);
// `aedem resume OUT`: continues the run whose checkpoint is OUT/checkpoint.h5
// (threads: 0 = as the run was started; fixed as for run).
int resume_run(const std::string &folder, int threads, bool fixed_threads = false);
struct AnalysisSettings;
// `aedem analyze`: a results.h5 (in place) or a laboratory catalogue CSV (into OUT/analysis.h5).
int analyze(const std::string &input, const std::string &out_dir, const AnalysisSettings &settings);
int validate_case(const RunOptions &options);
// `aedem plot OUT [--only NAME]`: the figures, with OUT's writer lock held.
int plot_run(const std::string &folder, const std::string &only);
// Prints the key table.
void print_keys();

} // namespace aedem
