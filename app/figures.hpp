#pragma once
// `aedem plot OUT`: the figures of a run, drawn by tools/plot.py (Python 3
// with h5py, numpy, matplotlib) into OUT/figures/.
//
// Which scripts: `tools` if given (the Python module names its own), else
// those installed beside this binary (PREFIX/bin/aedem ->
// PREFIX/share/aedem/tools), else the source tree's. Which Python: `python`
// if given (the module: the interpreter it runs in), else $AEDEM_PYTHON, else
// the one aedem was configured with, else python3 on PATH.
#include <string>
#include <vector>

namespace aedem {

// What the functions below return when a stop signal ended the script.
inline constexpr int script_stopped = -4;

// Runs the plotting script on `folder`; returns its exit status (127 when
// Python cannot be started). `only`: figure names, empty for all.
struct ScriptHost {
    std::string python, tools; // empty: the rules above
};
int plot_figures(const std::string &folder, const std::string &only = "", const ScriptHost &host = {});
// The rules above, resolved (for messages and the module).
std::string scripts_folder(const ScriptHost &host = {});
std::string python_interpreter(const ScriptHost &host = {});
// `aedem study STUDY.toml`: tools/study.py with this binary (error against run time).
int run_study(const std::string &study, const std::string &out_dir);
// A tool in the scripts folder that runs this binary: SCRIPT AEDEM ARGS... (its exit code).
int run_with_self(const std::string &script, const std::vector<std::string> &args);

} // namespace aedem
