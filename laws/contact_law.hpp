#pragma once
#include "core/inline.hpp"
// Linear spring-dashpot contact with Mohr-Coulomb friction (model.md §3, paper
// Fig. 1a). Pure function: kinematics and history in, force and new history out.
#include "laws/material.hpp"
#include "laws/pair_kinematics.hpp"

namespace aedem {

// model.md §3 effective mass of a pair. A fixed or driven particle (inverse mass
// 0) counts as infinitely heavy; a pair of them falls back to the plain
// reduced mass, so their dashpot still has a coefficient.
template <class T> AEDEM_INLINE T effective_mass(T inv_mass_a, T inv_mass_b, T mass_a, T mass_b) {
    const T inv = inv_mass_a + inv_mass_b;
    return inv > T(0) ? T(1) / inv : mass_a * mass_b / (mass_a + mass_b);
}

template <class T> struct ContactParams {
    T kn;       // normal stiffness (N/m)
    T ks;       // tangential stiffness (N/m)
    T cn;       // normal dashpot (N s/m), 0 for none
    T cs;       // tangential dashpot (N s/m)
    T friction; // Coulomb coefficient mu

    // The one place a contact's parameters come from the material: the
    // stiffness in double from the radii, the rest in T; dashpots
    // cn = 2 zeta sqrt(m_eff kn), cs = 2 zeta sqrt(m_eff ks) from the pair's
    // effective mass unless the scene has none (model.md §3).
    template <bool Dashpots = true>
    AEDEM_INLINE static ContactParams from_normal_stiffness(const MaterialParams &m, double kn, T m_eff, T friction) {
        ContactParams p;
        p.kn = static_cast<T>(kn);
        p.ks = static_cast<T>(m.ks_over_kn) * p.kn;
        p.cn = p.cs = T(0);
        if constexpr (Dashpots) {
            p.cn = T(2) * static_cast<T>(m.damping_ratio) * std::sqrt(m_eff * p.kn);
            p.cs = T(2) * static_cast<T>(m.damping_ratio) * std::sqrt(m_eff * p.ks);
        }
        p.friction = friction;
        return p;
    }
    // Two spheres of radii ra and rb.
    template <bool Dashpots = true>
    AEDEM_INLINE static ContactParams pair(const MaterialParams &m, double ra, double rb, T m_eff, T friction) {
        return from_normal_stiffness<Dashpots>(m, contact_normal_stiffness(m, ra, rb), m_eff, friction);
    }
    // A sphere of radius r and mass `mass` on a rigid platen.
    template <bool Dashpots = true>
    AEDEM_INLINE static ContactParams wall(const MaterialParams &m, double r, T mass, T friction) {
        return from_normal_stiffness<Dashpots>(m, wall_normal_stiffness(m, r), mass, friction);
    }
};

// The spring history is stored in S (double), the rest computed in T.
template <class T, class S = T> struct ContactResult {
    Vec3<T> force_on_b;   // total contact force on B (on A: the negative)
    Vec3<S> shear_spring; // new tangential spring history
    T normal_force;       // >= 0, compression
    T strain_energy;      // 1/2 kn overlap^2 + 1/2 |Fs|^2 / ks
    // The energy budget's sinks (kernels read them only when a case asks for
    // the budget; otherwise the inlined arithmetic is dead code):
    T viscous_power; // W dissipated by the dashpots (>= 0)
    T friction_loss; // J dissipated by Coulomb slip this step (>= 0)
    bool sliding;
};

// Normal force is compression only: spring plus dashpot, clamped at zero, so
// the dashpot never pulls the spheres together. The tangential spring is
// carried into the new contact plane, loaded by the tangential slip and capped
// at mu Fn; while sliding the tangential dashpot is off (as in PFC).
template <class T, class S>
AEDEM_INLINE ContactResult<T, S> contact_law(const PairKinematics<T> &k, const ContactParams<T> &p,
                                             const Vec3<S> &shear_history, T dt) {
    ContactResult<T, S> r;
    const T fn_trial = p.kn * k.overlap - p.cn * k.v_normal;
    const T fn = fn_trial < T(0) ? T(0) : fn_trial;
    r.normal_force = fn;

    const Vec3<S> stuck = carry_tangential(shear_history, k.normal, k.mean_spin_normal * dt, k.v_tangent * (p.ks * dt));
    Vec3<T> spring = vec_cast<T>(stuck);
    const T cap = p.friction * fn;
    const T s2 = norm2(spring);
    r.sliding = s2 > cap * cap;
    // Selects, not branches: this loop body is vectorised.
    const T slip_scale = s2 > T(0) ? cap / std::sqrt(s2) : T(0);
    spring *= r.sliding ? slip_scale : T(1);
    const Vec3<T> tangential = spring - k.v_tangent * (r.sliding ? T(0) : p.cs);
    // sticking, the history keeps its accumulation in S; sliding, the cap sets it
    // (component by component: a select of whole vectors keeps `stuck` in memory and the loop scalar)
    r.shear_spring = {r.sliding ? static_cast<S>(spring.x) : stuck.x, r.sliding ? static_cast<S>(spring.y) : stuck.y,
                      r.sliding ? static_cast<S>(spring.z) : stuck.z};
    r.force_on_b = k.normal * fn + tangential;
    r.strain_energy = T(0.5) * p.kn * k.overlap * k.overlap + (p.ks > T(0) ? T(0.5) * norm2(spring) / p.ks : T(0));
    // The normal dashpot dissipates (kn overlap - fn) v_n: cn v_n^2 while the
    // force is not clamped, the spring's whole power when it is.
    r.viscous_power = (p.kn * k.overlap - fn) * k.v_normal + (r.sliding ? T(0) : p.cs * norm2(k.v_tangent));
    // Friction work: the cap times the slip, (|trial| - cap) / ks. Exact for
    // steady sliding; zero without friction, where no tangential force acts.
    r.friction_loss = r.sliding && p.ks > T(0) ? cap * (std::sqrt(s2) - cap) / p.ks : T(0);
    return r;
}

// The same law with mu = 0, where the tangential spring is capped at zero:
// only the clamped normal spring-dashpot remains. Scenes without friction use
// it and skip the tangential arithmetic altogether.
template <class T, class S = T>
AEDEM_INLINE ContactResult<T, S> frictionless_contact_law(const PairKinematics<T> &k, const ContactParams<T> &p) {
    ContactResult<T, S> r;
    const T fn_trial = p.kn * k.overlap - p.cn * k.v_normal;
    const T fn = fn_trial < T(0) ? T(0) : fn_trial;
    r.normal_force = fn;
    r.shear_spring = Vec3<S>{};
    r.sliding = true;
    r.force_on_b = k.normal * fn;
    r.strain_energy = T(0.5) * p.kn * k.overlap * k.overlap;
    r.viscous_power = (p.kn * k.overlap - fn) * k.v_normal;
    r.friction_loss = T(0);
    return r;
}

} // namespace aedem
