#pragma once
// The optimised kernel: Verlet list with a skin, Morton reordering at each
// rebuild, bonds and contact candidates in blocks of 64 pairs (the particle
// records transposed into field arrays, the law loop vectorised, the results
// scattered while they are in L1), one OpenMP parallel region per step,
// per-chunk force buffers reduced inside the integrator loop (no write races
// by construction, sums independent of the thread count), lock-free break
// logging from inside the region and topology changes after it. The per-pair
// laws are the reference kernel's.
//
// The step is specialised at compile time on the pair arithmetic's precision
// (double, or mixed: see FastOptions) and on what the scene has (bonds,
// rotation, friction, the contact add-ons, damping) and whether this step must sum energies; the
// combination is chosen once when the kernel is made. The energy budget's
// losses (dashpots, friction, damage) are summed on every step only when the
// kernel is made with `energy_budget`; without it they cost nothing.
#include "kernels/kernel.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace aedem::fast {

struct Features {
    bool bonds = true;
    bool rotation = true; // torques and spins: needed by bonds and by friction
    bool friction = true; // tangential springs of contacts and platens
    bool damping = true;  // dashpots
    // the active contact add-ons of unbonded contacts (laws/contact_addons.hpp: bit I is add-on I); they
    // exert moments and keep their contacts' shear spring, so they need rotation and friction
    AddOnMask addons = 0;
};

// The features as a checkpoint records them: bonds, rotation, friction,
// damping, then one value per add-on; a record made before an add-on existed
// lacks its value (off).
std::vector<std::uint32_t> feature_record(const Features &f);
// std::nullopt: not a record of features (fewer than 4 values, or more than the add-ons known).
std::optional<Features> features_from_record(const std::vector<std::uint32_t> &record);

struct FastOptions {
    double skin_ratio = 0.1; // Verlet skin / mean particle diameter
    bool reorder = true;     // Morton reordering at each Verlet rebuild
    // The work is cut into chunks, each with its own force buffer and partial
    // sums, combined in chunk order; threads take consecutive chunks. By
    // default there is one chunk per thread the kernel was made with
    // (omp_get_max_threads() then), so a run whose thread count is lowered
    // later (a loaded machine) keeps its results bit for bit. Deterministic:
    // a fixed number of chunks, so results are bitwise identical for any
    // thread count the kernel is made with.
    bool deterministic = false;
    int chunks = 8;
    bool energy_budget = false; // sum the losses of every step into scene.totals
    // Mixed precision: the per-pair arithmetic of the bond and contact loops in
    // single precision (twice the SIMD lanes, half the bytes per pair result);
    // positions, velocities, forces and the accumulated pair state (shear
    // springs, moments, kappa) stay double, the separation and overlap are
    // formed from double positions, and each step's change of a spring or
    // moment is added in double. Platens and integration stay double.
    bool mixed_precision = false;
    // A step uses one thread per this many pairs (bonds + contact candidates),
    // at least one, at most the OpenMP setting: in a small scene the barriers
    // cost more than another thread saves. The chunks stay as they are, so the
    // results do not change. 0: every thread always (tests of the threading).
    std::size_t pairs_per_thread = 4096;
    // Under a domain decomposition (mpi/): the scene's first `owned`
    // particles are this rank's, the rest ghosts (copies of its neighbours'
    // particles, refreshed from outside every step). The kernel then computes
    // only the pairs whose lower-id particle is owned (core/pair_owner.hpp),
    // lets only owned particles touch platens, and never reorders (the ghosts
    // stay after the owned ones). `every`: no ghosts.
    static constexpr std::size_t every = static_cast<std::size_t>(-1);
    std::size_t owned = every;
    // The Verlet skin in metres; 0: skin_ratio x the scene's mean diameter.
    // Ranks set it from the whole specimen, so all of them rebuild alike.
    double skin = 0.0;
};

// What a scene needs (a frictionless, unbonded, non-spinning scene needs neither
// rotation nor tangential springs).
Features scene_features(const Scene &scene);

std::unique_ptr<Kernel> make_fast_kernel(Scene &scene, const FastOptions &options = {});
// With the feature set forced (benchmarks and tests).
std::unique_ptr<Kernel> make_fast_kernel(Scene &scene, const Features &features, const FastOptions &options);

} // namespace aedem::fast
