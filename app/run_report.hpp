#pragma once
// What a run prints of itself before it starts, and what follows a completed
// run: the AE analysis with its console summary, then the figures.
#include "app/figures.hpp"
#include "app/run_setup.hpp"

#include <string>

namespace aedem {

// The scene and its derived quantities, as `aedem run` and `aedem validate --print` show them.
void print_derived(const setup::Prepared &p);

// After the loop: a completed run's checkpoint removed, its analysis and
// figures; returns the exit code (`code` unless the figures were stopped).
int after_run(const setup::Prepared &p, const std::string &folder, int code, const ScriptHost &scripts);

} // namespace aedem
