#pragma once
// The stepping loop of a loading test. A kernel steps the scene; the loop
// drives the load protocol, keeps the energy ledger and the stability guard,
// runs the in-run recorders (virtual sensors, kinetic-energy magnitudes) and
// calls an observer on its triggers: samples, sensor rows, finished kinetic
// watches, snapshot strains, checkpoints. It knows no file format: the results
// file is one observer, a test's recorder another.
#include "kernels/kernel.hpp"
#include "sim/confinement.hpp"
#include "sim/energy_ledger.hpp"
#include "sim/kinetic_recorder.hpp"
#include "sim/loading_protocol.hpp"
#include "sim/measurements.hpp"
#include "sim/moment_recorder.hpp"
#include "sim/schedule.hpp"
#include "sim/sensors.hpp"
#include "sim/softening_recorder.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace aedem {

// A particle moving more than this fraction of its radius in one step means
// the integration has left its stability region (contacts would be skipped).
inline constexpr double max_step_over_radius = 0.05;

class LoadProtocol;
struct LoopState;
// A loading mode bound to a case and a frame (sim/protocols/load_protocol.hpp):
// its protocol, fresh, or taken up from a saved state.
using ProtocolMaker = std::function<std::unique_ptr<LoadProtocol>(const LoopState &)>;

struct LoopSettings {
    // Monotonic: the step to stop at. Cyclic or confined: an estimate for the
    // progress; the protocol ends the test, and 20 x this stops a runaway.
    std::int64_t total_steps = 0;
    Schedule samples = Schedule::steps(1000); // by steps (and the last step); the observer's sample()
    bool energy_budget = true;                // the kernel sums losses: keep the ledger's losses
    ProtocolMaker protocol;                   // the case's loading mode (empty: monotonic)
    // a confined (triaxial) test: a hydrostatic stage, then axial loading to the
    // confinement's final strain with the side walls servo-controlled (the frame's sides)
    std::optional<ConfinementSettings> confinement;
    Schedule snapshots;                         // at strains, or by steps; the observer's snapshot()
    SensorLayout sensors;                       // none: no sensor rows
    Schedule sensor_rows = Schedule::steps(10); // by steps
    std::optional<ae::KineticSettings> kinetic; // the kinetic-energy magnitude recorder, if asked for
    std::optional<ae::MomentSettings> moments;  // the dynamic moment-tensor recorder, if asked for
    bool softening = false;                     // the softening-onset recorder
    // Above 1: the step's thread count is chosen while the run goes, at most
    // this many (ThreadGovernor); otherwise the OpenMP setting is kept.
    int adapt_threads = 0;
    // A run in parts (a script's `run(until_...)`): the loop returns paused
    // after the first step at or past any of these, its state kept for the
    // next call, which goes on exactly as if it had not returned.
    std::int64_t pause_step = std::numeric_limits<std::int64_t>::max();
    double pause_strain = std::numeric_limits<double>::infinity();
    double pause_time = std::numeric_limits<double>::infinity();
};

class ThreadGovernor;

// What the loop carries across a checkpoint.
struct LoopState {
    EnergyLedger energy;
    KernelState protocol;            // the load protocol's state as named arrays (LoadProtocol::save)
    std::uint64_t next_snapshot = 0; // the snapshot schedule's next strain (index into its at_strains)
    KernelState recorder;            // the kinetic-energy watches and the moment-tensor sources
    // the thread choice, kept across the calls of a run in parts (not checkpointed: a resumed run starts afresh)
    std::shared_ptr<ThreadGovernor> governor;
};

class LoopObserver {
  public:
    virtual ~LoopObserver() = default;
    // Every sample (scene.breaks holds the breaks so far).
    virtual void sample(const Scene &, const Observables &) {}
    virtual void sensors(std::int64_t /*step*/, double /*time*/, const std::vector<double> & /*kinetic_energy*/,
                         const std::vector<double> & /*normal_velocity*/) {}
    // Watches of the kinetic-energy recorder that ended this step (often none).
    virtual void kinetic(const std::vector<ae::KineticResult> &) {}
    // Sources of the moment-tensor recorder that ended this step (often none).
    virtual void moments(const std::vector<ae::MomentResult> &) {}
    // Bonds that passed their strength this step (often none).
    virtual void softening(const std::vector<SofteningOnset> &) {}
    // The platen strain reached the next snapshot strain (contacts synced).
    virtual void snapshot(const Scene &, double /*strain*/) {}
    virtual void progress(std::int64_t /*step*/, double /*strain*/) {}
    // Asked after every step: a true answer writes a checkpoint and ends the run as interrupted.
    virtual bool stop_requested() { return false; }
    // Checkpoints: one before the first step of a fresh run, if any are
    // scheduled; then whenever due (asked after every step).
    virtual bool checkpoints_scheduled() const { return false; }
    virtual bool checkpoint_due(std::int64_t /*step*/) { return false; }
    virtual void checkpoint(const Scene &, const Kernel &, const LoopState &) {}
};

enum class LoopEnd { completed, instability, interrupted, paused };
struct LoopOutcome {
    LoopEnd end = LoopEnd::completed;
    std::string why;     // instability: the cause, with step, time and dt
    std::string threads; // with adapt_threads: how many steps ran on how many threads
};

// Runs the test from the scene's current step to its end (or to a stop).
// `state` is updated as the run goes (a resumed run passes the checkpoint's).
LoopOutcome run_loop(Scene &scene, Kernel &kernel, const LoadFrame &frame, const LoopSettings &settings,
                     double dt_critical, LoopState &state, LoopObserver &observer);

} // namespace aedem
