#pragma once
// What the run driver steps. One virtual call per step; everything inside a
// kernel's step is a plain loop chosen at construction.
#include "core/leapfrog.hpp"
#include "core/scene.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace aedem {

// A kernel's own state that a bitwise continuation needs (neighbour lists and
// their springs), as named arrays a checkpoint stores as they are.
struct KernelState {
    std::map<std::string, std::vector<double>> reals;
    std::map<std::string, std::vector<std::uint32_t>> indices;
};

struct StepReport {
    LeapfrogResult motion;
    std::size_t breaks = 0;
};

// Wall time of the parts of one step (s), for the per-kernel benchmarks. In
// the fast kernel the parallel parts are thread 0's: `wait` is its time at the
// barrier for the other threads (load imbalance and their late start).
struct PhaseTimes {
    double rebuild = 0.0;  // fast: displacement check, Verlet build, Morton reorder; reference: contact detection
    double zero = 0.0;     // fast: packing the particle fields the pair loops read; reference: clearing the forces
    double bonds = 0.0;    // bond law, scatter and break logging
    double contacts = 0.0; // contact law and scatter
    double platens = 0.0;
    double wait = 0.0;
    double integrate = 0.0; // gathering the force buffers and the leapfrog update
    double topology = 0.0;  // ordering the step's break records, removing broken bonds, the clock
    double total = 0.0;
};

class Kernel {
  public:
    virtual ~Kernel() = default;
    // Forces, torques and bond state at the current positions; logs the breaks
    // and removes the broken bonds (each bond breaks once). With `energy`,
    // fills scene.totals' energies.
    virtual void compute_forces(Scene &scene, bool energy) = 0;
    // One full step: forces, leapfrog, topology update, clock.
    virtual StepReport step(Scene &scene, bool energy) = 0;
    // The same step (without energy sums), timed part by part.
    virtual PhaseTimes profile_step(Scene &scene) = 0;
    // Writes the kernel's contact state into scene.contacts and each platen's
    // contacts (canonical form: touching pairs only), for output and checks.
    virtual void sync_contacts(Scene &scene) = 0;
    // The kernel's contact candidates as they are after the last step, their
    // springs current: touching or not (contact_touches tells), in the kernel's
    // order. For recorders that read a few contacts often, without the copy
    // sync_contacts makes. The scene's own contacts where the kernel keeps none.
    virtual const ContactStore &contact_pairs(const Scene &scene) const { return scene.contacts; }
    virtual std::string name() const = 0;
    // Checkpoints: what the kernel keeps between steps besides the scene, and
    // putting it back into a kernel made for the restored scene.
    virtual KernelState save_state() const { return {}; }
    // Called on every rank of a distributed run before a checkpoint's
    // save_state (collective there: the ranks' states go to the one that
    // writes). A kernel whose save_state reads its own lists needs nothing.
    virtual void capture_state() {}
    virtual void restore_state(const Scene &, const KernelState &) {}
};

} // namespace aedem
