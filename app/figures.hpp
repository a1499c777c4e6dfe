#pragma once
// `aedem plot OUT`: the figures of a run, drawn by tools/plot.py with
// Debian's Python 3 (h5py, numpy, matplotlib) into OUT/figures/.
#include <string>
#include <vector>

namespace aedem {

// What the functions below return when a stop signal ended the script.
inline constexpr int script_stopped = -4;

// Runs the plotting script on `folder`; returns its exit status (127 when
// Python cannot be started). `only`: figure names, empty for all.
int plot_figures(const std::string &folder, const std::string &only = "");
// `aedem study STUDY.toml`: tools/study.py with this binary (error against run time).
int run_study(const std::string &study, const std::string &out_dir);
// A tool in the scripts folder that runs this binary: SCRIPT AEDEM ARGS... (its exit code).
int run_with_self(const std::string &script, const std::vector<std::string> &args);

} // namespace aedem
