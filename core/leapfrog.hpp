#pragma once
// Explicit central-difference (leapfrog) update, SPEC 2: velocities live at
// half steps, positions at whole steps. Fixed and driven particles have zero
// inverse mass and inertia, so the same branch-free update leaves their
// (zero or prescribed) velocities unchanged.
#include "core/particles.hpp"

namespace aedem {

struct LeapfrogResult {
    double kinetic_energy = 0.0;   // at the whole step, from the mean of the two half-step velocities
    double max_step_over_radius = 0.0; // largest |v| dt / r: the instability detector's input
    double external_work = 0.0;    // this step's work of gravity and of the agents driving particles (J)
    bool finite = true;
};

LeapfrogResult leapfrog_update(ParticleStore &p, const Vec3d &gravity, double dt);

} // namespace aedem
