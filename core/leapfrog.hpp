#pragma once
// Explicit central-difference (leapfrog) update, model.md §2: velocities live at
// half steps, positions at whole steps. Fixed and driven particles have zero
// inverse mass and inertia, so the same branch-free update leaves their
// (zero or prescribed) velocities unchanged.
#include "core/inline.hpp"
#include "core/particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aedem {

struct LeapfrogResult {
    double kinetic_energy = 0.0;       // at the whole step, from the mean of the two half-step velocities
    double max_step_over_radius = 0.0; // largest |v| dt / r: the instability detector's input
    double external_work = 0.0;        // this step's work of gravity and of the agents driving particles (J)
    double damping_loss = 0.0;         // this step's work taken by local damping (J)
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

// The arrays the update reads and writes, as raw pointers: stores through
// them cannot move the vectors' data, so a loop over particles vectorises.
struct LeapfrogArrays {
    double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
    const double *fx, *fy, *fz, *tx, *ty, *tz, *radius, *mass, *inv_mass, *inv_inertia;
    const std::uint8_t *motion;
    explicit LeapfrogArrays(ParticleStore &p)
        : x(p.x.data()), y(p.y.data()), z(p.z.data()), vx(p.vx.data()), vy(p.vy.data()), vz(p.vz.data()),
          wx(p.wx.data()), wy(p.wy.data()), wz(p.wz.data()), fx(p.fx.data()), fy(p.fy.data()), fz(p.fz.data()),
          tx(p.tx.data()), ty(p.ty.data()), tz(p.tz.data()), radius(p.radius.data()), mass(p.mass.data()),
          inv_mass(p.inv_mass.data()), inv_inertia(p.inv_inertia.data()), motion(p.motion.data()) {}
};

// 1 for a driven particle (held on its path by an agent), else 0. Kept out
// of leapfrog_particle: GCC 12 does not vectorise a byte compare turned
// into a double beside double arithmetic.
AEDEM_INLINE double held_on_path(const LeapfrogArrays &p, std::size_t i) {
    return p.motion[i] == static_cast<std::uint8_t>(Motion::driven) ? 1.0 : 0.0;
}

// What one particle's update adds to the step's sums.
struct LeapfrogTerms {
    double ke2;    // twice its kinetic energy
    double work;   // external work on it
    double damped; // work taken by local damping
    double ratio;  // |v| dt / r
};

// The update of one particle, shared by every kernel. Without rotation (no
// torques in the scene) spins are left as they are. Selects, not branches:
// the fast kernel's loop over particles is vectorised.
template <bool Rotation>
AEDEM_INLINE LeapfrogTerms leapfrog_particle(const LeapfrogArrays &p, std::size_t i, const Vec3d &gravity, double dt,
                                             double alpha, double held) {
    const double im = p.inv_mass[i], ii = p.inv_inertia[i];
    const double g = im > 0.0 ? 1.0 : 0.0;
    const double vx0 = p.vx[i], vy0 = p.vy[i], vz0 = p.vz[i];
    const double wx0 = p.wx[i], wy0 = p.wy[i], wz0 = p.wz[i];
    // accelerations before damping; the factors act on a free particle's whole force
    const double ax = p.fx[i] * im + g * gravity.x, ay = p.fy[i] * im + g * gravity.y,
                 az = p.fz[i] * im + g * gravity.z;
    const double cx = local_damping_factor(alpha, ax, vx0), cy = local_damping_factor(alpha, ay, vy0),
                 cz = local_damping_factor(alpha, az, vz0);
    const double vx1 = vx0 + ax * cx * dt, vy1 = vy0 + ay * cy * dt, vz1 = vz0 + az * cz * dt;
    p.vx[i] = vx1;
    p.vy[i] = vy1;
    p.vz[i] = vz1;
    double bx = 0.0, by = 0.0, bz = 0.0, kx = 1.0, ky = 1.0, kz = 1.0; // angular accelerations and factors
    double wx1 = wx0, wy1 = wy0, wz1 = wz0;
    if constexpr (Rotation) {
        bx = p.tx[i] * ii, by = p.ty[i] * ii, bz = p.tz[i] * ii;
        kx = local_damping_factor(alpha, bx, wx0), ky = local_damping_factor(alpha, by, wy0),
        kz = local_damping_factor(alpha, bz, wz0);
        wx1 = wx0 + bx * kx * dt;
        wy1 = wy0 + by * ky * dt;
        wz1 = wz0 + bz * kz * dt;
        p.wx[i] = wx1;
        p.wy[i] = wy1;
        p.wz[i] = wz1;
    }
    p.x[i] += vx1 * dt;
    p.y[i] += vy1 * dt;
    p.z[i] += vz1 * dt;
    const double m = p.mass[i], r = p.radius[i];
    const double mvx = 0.5 * (vx0 + vx1), mvy = 0.5 * (vy0 + vy1), mvz = 0.5 * (vz0 + vz1);
    const double mwx = 0.5 * (wx0 + wx1), mwy = 0.5 * (wy0 + wy1), mwz = 0.5 * (wz0 + wz1);
    const double inertia = 0.4 * m * r * r;
    LeapfrogTerms t;
    t.ke2 = m * (mvx * mvx + mvy * mvy + mvz * mvz) + inertia * (mwx * mwx + mwy * mwy + mwz * mwz);
    // Energy put in from outside: gravity on free particles; whatever holds a
    // driven particle (held = 1) on its path does work against the contact forces.
    t.work =
        g * m * (gravity.x * mvx + gravity.y * mvy + gravity.z * mvz) * dt -
        held * (p.fx[i] * mvx + p.fy[i] * mvy + p.fz[i] * mvz + p.tx[i] * mwx + p.ty[i] * mwy + p.tz[i] * mwz) * dt;
    // the damping force is (c - 1) m a per component; its negative work is the loss
    const double inertia_free = g * inertia;
    t.damped = g * m * ((1.0 - cx) * ax * mvx + (1.0 - cy) * ay * mvy + (1.0 - cz) * az * mvz) * dt +
               inertia_free * ((1.0 - kx) * bx * mwx + (1.0 - ky) * by * mwy + (1.0 - kz) * bz * mwz) * dt;
    t.ratio = std::sqrt(vx1 * vx1 + vy1 * vy1 + vz1 * vz1) * dt / r;
    return t;
}

// Sums of a range of particles' updates.
struct LeapfrogSums {
    double ke2 = 0.0, work = 0.0, damped = 0.0;
    double worst = 0.0; // largest |v| dt / r; NaN if any is NaN
};

// Eight running sums, one per lane, added in a fixed order: vectorisable and
// deterministic for a given range.
struct LaneSums {
    double lane[8] = {};
    AEDEM_INLINE void add(const double *a, std::size_t n) {
        std::size_t q = 0;
        for (; q + 8 <= n; q += 8)
            for (std::size_t j = 0; j < 8; ++j)
                lane[j] += a[q + j];
        for (std::size_t j = 0; q < n; ++q, ++j)
            lane[j] += a[q];
    }
    double total() const {
        double t = 0.0;
        for (double v : lane)
            t += v;
        return t;
    }
};

// Particles [i0, i1), vectorised: in blocks whose per-particle terms go to
// small arrays, summed lane by lane (reassociated, unlike leapfrog_update's
// sums, but deterministically for a given range). `GCC ivdep` rather than
// `omp simd reduction`: GCC 12 gives up on the latter here (its per-lane
// copies of the terms get "no vectype").
template <bool Rotation>
inline void leapfrog_range(ParticleStore &store, std::size_t i0, std::size_t i1, const Vec3d &gravity, double dt,
                           double alpha, LeapfrogSums &sums) {
    const LeapfrogArrays p(store);
    // a local copy: read through the reference, a store in the loop might
    // change it, and GCC then carries it from one particle to the next (no vectors)
    const Vec3d grav = gravity;
    constexpr std::size_t block = 64;
    alignas(64) double held[block], ke2[block], work[block], damped[block], ratio[block];
    LaneSums ke2_sum, work_sum, damped_sum;
    double worst = 0.0;
    int nan = 0;
    for (std::size_t s0 = i0; s0 < i1; s0 += block) {
        const std::size_t n = std::min(block, i1 - s0);
        for (std::size_t q = 0; q < n; ++q)
            held[q] = held_on_path(p, s0 + q);
#if !defined(__clang__) // (clang has no ivdep and warns; its vectoriser decides alone)
#pragma GCC ivdep
#endif
        for (std::size_t q = 0; q < n; ++q) {
            const LeapfrogTerms t = leapfrog_particle<Rotation>(p, s0 + q, grav, dt, alpha, held[q]);
            ke2[q] = t.ke2;
            work[q] = t.work;
            damped[q] = t.damped;
            ratio[q] = t.ratio;
        }
        ke2_sum.add(ke2, n);
        work_sum.add(work, n);
        damped_sum.add(damped, n);
        for (std::size_t q = 0; q < n; ++q) {
            worst = ratio[q] > worst ? ratio[q] : worst;
            nan += ratio[q] == ratio[q] ? 0 : 1;
        }
    }
    sums.ke2 += ke2_sum.total();
    sums.work += work_sum.total();
    sums.damped += damped_sum.total();
    const double w = nan > 0 ? std::numeric_limits<double>::quiet_NaN() : worst;
    if (!(w <= sums.worst))
        sums.worst = w; // also takes NaN
}

} // namespace aedem
