#pragma once
// Critical time step of the explicit integrator (model.md §2). Instead of a
// stiffest-spring/lightest-mass rule of thumb, the largest eigenfrequency of
// the linearised bonded-particle system (translations and rotations, bond and
// contact springs in parallel, bending and twisting springs, platens) is found
// by power iteration; leapfrog is stable for dt < 2/omega_max, reduced by the
// dashpots' damping ratio.
#include "core/scene.hpp"

namespace aedem {

struct TimestepEstimate {
    double dt_critical = 0.0;    // s
    double omega_max = 0.0;      // rad/s
    double damping_factor = 1.0; // sqrt(1 + zeta^2) - zeta
    std::size_t springs = 0;     // pairs entering the estimate
    int iterations = 0;
};

// `contact_gap_ratio`: pairs (and particle-platen gaps) closer than this times
// (rA + rB) count as contacts, since compression closes them at once. Bonded
// pairs carry bond and contact springs together.
TimestepEstimate estimate_critical_timestep(const Scene &scene, double contact_gap_ratio = 0.01);

} // namespace aedem
