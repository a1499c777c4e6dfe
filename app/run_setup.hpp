#pragma once
// A case made ready to run: bound, its scene built, its time step decided
// and checked, and what its loop, outputs and metadata take from it. Shared
// by a fresh run, a resumed one and a follower rank under mpirun.
#include "app/run_driver.hpp"
#include "app/scene_builder.hpp"
#include "core/critical_timestep.hpp"
#include "io/case_spec.hpp"
#include "io/results_file.hpp"
#include "sim/simulation.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace aedem::setup {

struct Prepared {
    CaseSpec spec;
    BuiltScene built; // its critical step: built.estimate
    double dt_limit = 0.0;
    std::vector<std::string> warnings; // app/plausibility.hpp: printed at the start, stored in /parameters/warnings
};
// The warnings on stderr (unless quiet).
void print_warnings(const Prepared &p, bool quiet);

// The case bound and checked, its scene built, dt decided (integration.dt_ratio
// times the critical step when given) and its stable limit.
Prepared prepare(const RunOptions &o);
// --out, or out/<case name>; made if missing.
std::string output_folder(const RunOptions &o, const CaseSpec &spec);
void check_writable(const std::string &folder);
// The test the case runs, as results.h5 names it (/parameters/test_kind).
std::string test_kind(const Prepared &p);
// What results.h5 stores of the run: the case, its text, version, seed and the derived quantities.
RunMetadata metadata(const Prepared &p, const RunOptions &o);
// The kinetic energy of the scene as built (the energy ledger's start).
double rest_energy(const ParticleStore &p);
// More threads than cores wait on each other at every barrier of every step.
void warn_oversubscribed(int threads);
std::string checkpoint_path(const std::string &folder);
// A checkpoint's size before one is written: the particles', bonds' and contacts' state in doubles.
std::uint64_t checkpoint_estimate(const Scene &s);
// The kinetic-magnitude recorder's radius and window (see the case keys).
ae::KineticSettings kinetic_settings(const Prepared &p);
LoopSettings loop_settings(const Prepared &p, const OutputContent &content);
OutputContent output_content(const CaseSpec &spec, const Scene &scene, const LoadFrame &frame);

} // namespace aedem::setup
