#pragma once
// Explicit central-difference (leapfrog) update, model.md §2: velocities live at
// half steps, positions at whole steps. Fixed and driven particles have zero
// inverse mass and inertia, so the same branch-free update leaves their
// (zero or prescribed) velocities unchanged.
#include "core/particles.hpp"

#include <cmath>

namespace aedem {

struct LeapfrogResult {
    double kinetic_energy = 0.0;   // at the whole step, from the mean of the two half-step velocities
    double max_step_over_radius = 0.0; // largest |v| dt / r: the instability detector's input
    double external_work = 0.0;    // this step's work of gravity and of the agents driving particles (J)
    bool finite = true;
};

LeapfrogResult leapfrog_update(ParticleStore &p, const Vec3d &gravity, double dt);

// The update of one particle, shared by every kernel. Accumulates twice the
// kinetic energy, the largest |v| dt / r (NaN-propagating) and the external work.
// Without rotation (no torques in the scene) spins are left as they are.
template <bool Rotation>
inline void leapfrog_particle(ParticleStore &p, std::size_t i, const Vec3d &gravity, double dt, double &ke2,
                              double &worst, double &work) {
    const double im = p.inv_mass[i], ii = p.inv_inertia[i];
    const double g = im > 0.0 ? 1.0 : 0.0;
    const double vx0 = p.vx[i], vy0 = p.vy[i], vz0 = p.vz[i];
    const double wx0 = p.wx[i], wy0 = p.wy[i], wz0 = p.wz[i];
    p.vx[i] += (p.fx[i] * im + g * gravity.x) * dt;
    p.vy[i] += (p.fy[i] * im + g * gravity.y) * dt;
    p.vz[i] += (p.fz[i] * im + g * gravity.z) * dt;
    if constexpr (Rotation) {
        p.wx[i] += p.tx[i] * ii * dt;
        p.wy[i] += p.ty[i] * ii * dt;
        p.wz[i] += p.tz[i] * ii * dt;
    }
    p.x[i] += p.vx[i] * dt;
    p.y[i] += p.vy[i] * dt;
    p.z[i] += p.vz[i] * dt;
    const double mvx = 0.5 * (vx0 + p.vx[i]), mvy = 0.5 * (vy0 + p.vy[i]), mvz = 0.5 * (vz0 + p.vz[i]);
    const double mwx = 0.5 * (wx0 + p.wx[i]), mwy = 0.5 * (wy0 + p.wy[i]), mwz = 0.5 * (wz0 + p.wz[i]);
    const double inertia = 0.4 * p.mass[i] * p.radius[i] * p.radius[i];
    ke2 += p.mass[i] * (mvx * mvx + mvy * mvy + mvz * mvz) + inertia * (mwx * mwx + mwy * mwy + mwz * mwz);
    // Energy put in from outside: gravity on free particles; whatever holds a
    // driven particle on its path does work against the contact forces.
    if (p.motion[i] == static_cast<std::uint8_t>(Motion::driven))
        work -= (p.fx[i] * mvx + p.fy[i] * mvy + p.fz[i] * mvz + p.tx[i] * mwx + p.ty[i] * mwy + p.tz[i] * mwz) * dt;
    work += g * p.mass[i] * (gravity.x * mvx + gravity.y * mvy + gravity.z * mvz) * dt;
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    const double ratio = std::sqrt(v2) * dt / p.radius[i];
    if (!(ratio <= worst)) worst = ratio; // also takes NaN
}

} // namespace aedem
