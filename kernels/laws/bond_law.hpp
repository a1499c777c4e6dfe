#pragma once
#include "core/inline.hpp"
// Parallel bond with the elastic-damage law (model.md §4, paper Fig. 1b and
// eqs. 1-3; Potyondy & Cundall 2004). Pure function over one bond.
#include "kernels/laws/damage_law.hpp"
#include "kernels/laws/pair_kinematics.hpp"

namespace aedem {

template <class T> struct BondConstants {
    T rest_distance;  // centre distance at bonding: the normal force is zero there
    T disk_radius;    // R
    T kn, ks;         // N/m
    T k_twist, k_bend;// N m / rad
    T tensile_strength, shear_strength; // Pa
    T cn, cs;         // dashpot coefficients acting while the pair's contact does not touch
};

// Effective (undamaged) state plus the damage history.
template <class T> struct BondState {
    T fn;          // normal force, compression positive (N)
    Vec3<T> fs;    // shear force on B (N)
    T mn;          // twisting moment on B about n (N m)
    Vec3<T> ms;    // bending moment on B (N m)
    T kappa;       // running max of the loading ratio
};

// What every step needs of a bond: its new effective state and what it
// transmits. The stresses and energies (bond_law below) are wanted on sampled
// steps, by the energy budget and at a break only, and hold most of the law's
// divisions, so a kernel may compute them apart, for the bonds that need them.
template <class T, class S = T> struct BondStep {
    BondState<S> state;  // new effective state
    Vec3<T> force_on_b;  // transmitted + dashpot force on B (on A: the negative)
    Vec3<T> moment_on_b; // transmitted moment on B (on A: the negative), excluding lever torque
    T keep;              // 1 - D after this step (0 once broken)
    T dashpot_power;     // W dissipated by the bond's dashpots this step (>= 0)
    bool broken;
    bool tensile;        // break mode: sigma/sigma_c >= tau/tau_c
};

// The whole law's results: the step's, with its stresses and energies.
// Damage dissipates energy_before - energy in a step (the damage grew at the
// new deformation); a break releases energy_before. The state is stored in S
// (double in both kernels' storage), the rest computed in T.
template <class T, class S = T> struct BondResult : BondStep<T, S> {
    T sigma, tau;        // effective max normal (tensile +) and shear stress (paper eqs. 1, 2)
    T damage;            // D after this step
    T energy;            // strain energy with the damaged stiffness (paper eq. 3)
    T energy_before;     // same with the damage of the previous step (released on a break)
    T damage_loss;       // J dissipated by the growth of the damage this step (energy_before - energy; 0 on a break)
};

// The strain energy of the effective (undamaged) state: paper eq. 3 with
// A Mn^2/(J Ks) = Mn^2 / k_twist and A |Ms|^2/(I Kn) = |Ms|^2 / k_bend.
template <class T>
AEDEM_INLINE T undamaged_bond_energy(const BondState<T> &s, T kn, T ks, T k_twist, T k_bend) {
    return T(0.5) * (s.fn * s.fn / kn + norm2(s.fs) / ks + s.mn * s.mn / k_twist + norm2(s.ms) / k_bend);
}

template <class T> AEDEM_INLINE T bond_energy(const BondConstants<T> &c, const BondState<T> &s, T damage) {
    return (T(1) - damage) * undamaged_bond_energy(s, c.kn, c.ks, c.k_twist, c.k_bend);
}

// sigma and tau (paper eqs. 1, 2) times pi R^3: sigma = -Fn/A + |Ms| R / I
// and tau = |Fs|/A + |Mn| R / J with A = pi R^2, I = pi R^4/4, J = pi R^4/2.
template <class T> struct StressNumerators {
    T tensile, shear;
};
template <class T> AEDEM_INLINE StressNumerators<T> stress_numerators(const BondState<T> &s, T R) {
    return {T(4) * std::sqrt(norm2(s.ms)) - s.fn * R, std::sqrt(norm2(s.fs)) * R + T(2) * std::abs(s.mn)};
}
template <class T> AEDEM_INLINE T stress_denominator(T R) { return disk_area(R) * R; }

template <class T> struct BondStress {
    T sigma, tau; // effective max normal (tensile +) and shear stress (Pa)
};
template <class T> AEDEM_INLINE BondStress<T> bond_stress(const BondState<T> &s, T R) {
    const StressNumerators<T> num = stress_numerators(s, R);
    const T d = stress_denominator(R);
    return {num.tensile / d, num.shear / d};
}

// A step of the law is two stages, which a kernel may run as separate loops
// (each keeps fewer values alive than the whole): the state advanced by the
// pair's motion, then what the advanced state transmits and does to the damage.

// The new effective state (kappa carried over; bond_transmit raises it), in
// two halves: the forces, then the moments.
// `compression` is rest distance - centre distance; the mixed-precision
// kernel passes it formed from double positions (a difference of squares),
// since in single precision the difference of two nearly equal distances
// would keep only a few digits of the normal force.
template <class T, class S> struct BondForces {
    S fn;
    Vec3<S> fs;
};
template <class T, class S>
AEDEM_INLINE BondForces<T, S> bond_advance_forces(const Vec3<T> &normal, const Vec3<T> &v_tangent, T mean_spin_normal,
                                                  const BondConstants<T> &c, const Vec3<S> &old_fs, T dt, T compression) {
    // Normal force from the total change of centre distance: it cannot drift.
    return {S(c.kn * compression), carry_tangential(old_fs, normal, mean_spin_normal * dt, v_tangent * (c.ks * dt))};
}
template <class T, class S> struct BondMoments {
    S mn;
    Vec3<S> ms;
};
template <class T, class S>
AEDEM_INLINE BondMoments<T, S> bond_advance_moments(const Vec3<T> &normal, const Vec3<T> &w_rel, T mean_spin_normal,
                                                    const BondConstants<T> &c, S old_mn, const Vec3<S> &old_ms, T dt) {
    const T w_twist = dot(w_rel, normal);
    const Vec3<T> w_bend = w_rel - normal * w_twist;
    return {old_mn - S(c.k_twist * w_twist * dt),
            carry_tangential(old_ms, normal, mean_spin_normal * dt, w_bend * (c.k_bend * dt))};
}
template <class T, class S>
AEDEM_INLINE BondState<S> bond_advance(const Vec3<T> &normal, const Vec3<T> &v_tangent, const Vec3<T> &w_rel,
                                       T mean_spin_normal, const BondConstants<T> &c, const BondState<S> &old, T dt,
                                       T compression) {
    const BondForces<T, S> f = bond_advance_forces(normal, v_tangent, mean_spin_normal, c, old.fs, dt, compression);
    const BondMoments<T, S> m = bond_advance_moments(normal, w_rel, mean_spin_normal, c, old.mn, old.ms, dt);
    return {f.fn, f.fs, m.mn, m.ms, old.kappa};
}

// The loading ratio, damage, break and transmitted force and moment of the
// advanced state `advanced` (its kappa the one before this step).
// `contact_touching`: the pair's contact law acts this step (contact_touches
// on the same d^2 and reach as the contact loop), so the contact applies the
// dashpots, not the bond.
template <class T, class S>
AEDEM_INLINE BondStep<T, S> bond_transmit(const Vec3<T> &normal, T v_normal, const Vec3<T> &v_tangent,
                                          const BondConstants<T> &c, const BondState<S> &advanced, const DamageLaw &law,
                                          bool contact_touching) {
    BondStep<T, S> r;
    r.state = advanced;
    // the rest of the law in T
    const BondState<T> st{T(advanced.fn), vec_cast<T>(advanced.fs), T(advanced.mn), vec_cast<T>(advanced.ms), T(0)};
    const T kappa_old = T(advanced.kappa);
    // the loading ratio max(sigma/sigma_c, tau/tau_c) with one division:
    // the two ratios compared across (the strengths are positive)
    const StressNumerators<T> num = stress_numerators(st, c.disk_radius);
    r.tensile = num.tensile * c.shear_strength >= num.shear * c.tensile_strength;
    const T load = (r.tensile ? num.tensile : num.shear) /
                   (stress_denominator(c.disk_radius) * (r.tensile ? c.tensile_strength : c.shear_strength));
    const T kappa = kappa_old > load ? kappa_old : load;
    r.state.kappa = S(kappa);
    r.broken = law.broken(kappa);
    // A broken bond transmits nothing; selects instead of an early return keep
    // the loop vectorisable.
    r.keep = r.broken ? T(0) : law.keep(kappa);
    r.force_on_b = (normal * st.fn + st.fs) * r.keep;
    r.moment_on_b = (normal * st.mn + st.ms) * r.keep;
    // model.md §4: the dashpots act on a bonded pair at all times; while its
    // contact touches the contact law applies them, otherwise the bond does.
    const T dashpot = (!contact_touching && !r.broken) ? T(1) : T(0);
    r.force_on_b -= ((normal * v_normal) * c.cn + v_tangent * c.cs) * dashpot;
    r.dashpot_power = (c.cn * v_normal * v_normal + c.cs * norm2(v_tangent)) * dashpot;
    return r;
}

// Both stages for one bond.
template <class T, class S>
AEDEM_INLINE BondStep<T, S> bond_step(const PairKinematics<T> &k, const BondConstants<T> &c,
                                      const BondState<S> &old, const DamageLaw &law, T dt, T compression,
                                      bool contact_touching) {
    const BondState<S> advanced = bond_advance(k.normal, k.v_tangent, k.w_rel, k.mean_spin_normal, c, old, dt, compression);
    return bond_transmit(k.normal, k.v_normal, k.v_tangent, c, advanced, law, contact_touching);
}

// The whole law: the step, then its stresses and energies.
template <class T, class S>
AEDEM_INLINE BondResult<T, S> bond_law(const PairKinematics<T> &k, const BondConstants<T> &c,
                                       const BondState<S> &old, const DamageLaw &law, T dt, T compression,
                                       bool contact_touching) {
    BondResult<T, S> r;
    BondStep<T, S> &step = r;
    step = bond_step(k, c, old, law, dt, compression, contact_touching);
    const BondState<T> st{T(step.state.fn), vec_cast<T>(step.state.fs), T(step.state.mn), vec_cast<T>(step.state.ms), T(0)};
    const BondStress<T> stress = bond_stress(st, c.disk_radius);
    r.sigma = stress.sigma;
    r.tau = stress.tau;
    r.damage = T(1) - step.keep;
    // One undamaged energy for the three energies below (its four divisions
    // are the costliest arithmetic here).
    const T undamaged = bond_energy(c, st, T(0));
    const T damage_before = law.damage(T(old.kappa));
    r.energy_before = (T(1) - damage_before) * undamaged;
    r.energy = step.keep * undamaged;
    r.damage_loss = r.broken ? T(0) : (r.damage - damage_before) * undamaged;
    return r;
}

// The force a bond exerted on B just before it broke: its effective state at
// the break scaled by the previous step's damage, found from the released
// energy (energy_before = (1 - D_before) * the undamaged energy of `s`), so
// the kernels need not keep the old damage. Dashpots are not part of it: a
// break releases the stored elastic force only.
template <class T>
Vec3<T> released_force_on_b(const BondState<T> &s, T kn, T ks, T k_twist, T k_bend, T energy_before, const Vec3<T> &normal) {
    const T undamaged = undamaged_bond_energy(s, kn, ks, k_twist, k_bend);
    const T keep = undamaged > T(0) ? energy_before / undamaged : T(0);
    return (normal * s.fn + s.fs) * keep;
}

// Both kernels' double law: the compression from the distance itself.
template <class T>
AEDEM_INLINE BondResult<T> bond_law(const PairKinematics<T> &k, const BondConstants<T> &c, const BondState<T> &old,
                                    const DamageLaw &law, T dt, bool contact_touching) {
    return bond_law(k, c, old, law, dt, c.rest_distance - k.distance, contact_touching);
}

} // namespace aedem
