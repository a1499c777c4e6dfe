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
    double damping_loss = 0.0;     // this step's work taken by local damping (J)
    bool finite = true;
};

LeapfrogResult leapfrog_update(ParticleStore &p, const Vec3d &gravity, double dt, double local_damping = 0.0);

// Local (non-viscous) damping, the PFC and Yade form: each component of the
// unbalanced force (gravity included) and torque is scaled by
// 1 - alpha sign(F v), v the velocity of the previous half step, so it is
// weakened while it speeds the particle up and strengthened while it slows it
// down. The factor is 1 exactly for alpha = 0: no cost in the result.
inline double local_damping_factor(double alpha, double force, double velocity) {
    const double fv = force * velocity;
    return 1.0 - alpha * static_cast<double>((fv > 0.0) - (fv < 0.0));
}

// The update of one particle, shared by every kernel. Accumulates twice the
// kinetic energy, the largest |v| dt / r (NaN-propagating), the external work
// and the work taken by local damping. Without rotation (no torques in the
// scene) spins are left as they are.
template <bool Rotation>
inline void leapfrog_particle(ParticleStore &p, std::size_t i, const Vec3d &gravity, double dt, double alpha,
                              double &ke2, double &worst, double &work, double &damped) {
    const double im = p.inv_mass[i], ii = p.inv_inertia[i];
    const double g = im > 0.0 ? 1.0 : 0.0;
    const double vx0 = p.vx[i], vy0 = p.vy[i], vz0 = p.vz[i];
    const double wx0 = p.wx[i], wy0 = p.wy[i], wz0 = p.wz[i];
    // accelerations before damping; the factors act on a free particle's whole force
    const double ax = p.fx[i] * im + g * gravity.x, ay = p.fy[i] * im + g * gravity.y, az = p.fz[i] * im + g * gravity.z;
    const double cx = local_damping_factor(alpha, ax, vx0), cy = local_damping_factor(alpha, ay, vy0),
                 cz = local_damping_factor(alpha, az, vz0);
    p.vx[i] += ax * cx * dt;
    p.vy[i] += ay * cy * dt;
    p.vz[i] += az * cz * dt;
    double bx = 0.0, by = 0.0, bz = 0.0, kx = 1.0, ky = 1.0, kz = 1.0; // angular accelerations and factors
    if constexpr (Rotation) {
        bx = p.tx[i] * ii, by = p.ty[i] * ii, bz = p.tz[i] * ii;
        kx = local_damping_factor(alpha, bx, wx0), ky = local_damping_factor(alpha, by, wy0),
        kz = local_damping_factor(alpha, bz, wz0);
        p.wx[i] += bx * kx * dt;
        p.wy[i] += by * ky * dt;
        p.wz[i] += bz * kz * dt;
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
    // the damping force is (c - 1) m a per component; its negative work is the loss
    const double inertia_free = g * inertia;
    damped += g * p.mass[i] * ((1.0 - cx) * ax * mvx + (1.0 - cy) * ay * mvy + (1.0 - cz) * az * mvz) * dt +
              inertia_free * ((1.0 - kx) * bx * mwx + (1.0 - ky) * by * mwy + (1.0 - kz) * bz * mwz) * dt;
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    const double ratio = std::sqrt(v2) * dt / p.radius[i];
    if (!(ratio <= worst)) worst = ratio; // also takes NaN
}

} // namespace aedem
