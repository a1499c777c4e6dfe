#pragma once
#include "core/inline.hpp"
// Parallel bond with the elastic-damage law (model.md §4, paper Fig. 1b and
// eqs. 1-3; Potyondy & Cundall 2004). Pure function over one bond.
#include "laws/damage_law.hpp"
#include "laws/pair_kinematics.hpp"

namespace aedem {

template <class T> struct BondConstants {
    T rest_distance;                    // centre distance at bonding: the normal force is zero there
    T disk_radius;                      // R
    T kn, ks;                           // N/m
    T k_twist, k_bend;                  // N m / rad
    T tensile_strength, shear_strength; // Pa
    T cn, cs;                           // dashpot coefficients acting while the pair's contact does not touch
};

// Effective (undamaged) state plus the damage history.
template <class T> struct BondState {
    T fn;       // normal force, compression positive (N)
    Vec3<T> fs; // shear force on B (N)
    T mn;       // twisting moment on B about n (N m)
    Vec3<T> ms; // bending moment on B (N m)
    T kappa;    // running max of the loading ratio
};

// What an advanced state transmits, and the damage it does.
template <class T> struct BondTransmission {
    Vec3<T> force_on_b;  // transmitted + dashpot force on B (on A: the negative)
    Vec3<T> moment_on_b; // transmitted moment on B (on A: the negative), excluding lever torque
    T kappa;             // running max of the loading ratio after this step
    T keep;              // 1 - D after this step (0 once broken)
    T dashpot_power;     // W dissipated by the bond's dashpots this step (>= 0)
    bool broken;
    bool tensile; // break mode: sigma/sigma_c >= tau/tau_c
};

// What every step needs of a bond: its new effective state and what it
// transmits. The stresses and energies (bond_law below) are wanted on sampled
// steps, by the energy budget and at a break only, and hold most of the law's
// divisions, so a kernel may compute them apart, for the bonds that need them.
template <class T, class S = T> struct BondStep : BondTransmission<T> {
    BondState<S> state; // new effective state
};

// The whole law's results: the step's, with its stresses and energies.
// Damage dissipates energy_before - energy in a step (the damage grew at the
// new deformation); a break releases energy_before. The state is stored in S
// (double in both kernels' storage), the rest computed in T.
template <class T, class S = T> struct BondResult : BondStep<T, S> {
    T sigma, tau;    // effective max normal (tensile +) and shear stress (paper eqs. 1, 2)
    T damage;        // D after this step
    T energy;        // strain energy with the damaged stiffness (paper eq. 3)
    T energy_before; // same with the damage of the previous step (released on a break)
    T damage_loss;   // J dissipated by the growth of the damage this step (energy_before - energy; 0 on a break)
};

// The strain energy of the effective (undamaged) state: paper eq. 3 with
// A Mn^2/(J Ks) = Mn^2 / k_twist and A |Ms|^2/(I Kn) = |Ms|^2 / k_bend.
template <class T> AEDEM_INLINE T undamaged_bond_energy(const BondState<T> &s, T kn, T ks, T k_twist, T k_bend) {
    return T(0.5) * (s.fn * s.fn / kn + norm2(s.fs) / ks + s.mn * s.mn / k_twist + norm2(s.ms) / k_bend);
}

template <class T> AEDEM_INLINE T bond_energy(const BondConstants<T> &c, const BondState<T> &s, T damage) {
    return (T(1) - damage) * undamaged_bond_energy(s, c.kn, c.ks, c.k_twist, c.k_bend);
}

// sigma and tau (paper eqs. 1, 2) times pi R^3: sigma = -Fn/A + |Ms| R / I
// and tau = |Fs|/A + |Mn| R / J with A = pi R^2, I = pi R^4/4, J = pi R^4/2.
template <class T> struct StressNumerators { T tensile, shear; };
template <class T> AEDEM_INLINE StressNumerators<T> stress_numerators(const BondState<T> &s, T R) {
    return {T(4) * std::sqrt(norm2(s.ms)) - s.fn * R, std::sqrt(norm2(s.fs)) * R + T(2) * std::abs(s.mn)};
}
template <class T> AEDEM_INLINE T stress_denominator(T R) {
    return disk_area(R) * R;
}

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
// pair's motion (bond_advance, or its four parts), then what the advanced
// state transmits and does to the damage (bond_transmit). Both write into
// their caller's objects: a struct copied whole inside a loop keeps GCC from
// vectorising it.

// The normal force from the total change of centre distance: it cannot
// drift. `compression` is rest distance - centre distance; the
// mixed-precision kernel passes it formed from double positions (a
// difference of squares), since in single precision the difference of two
// nearly equal distances would keep only a few digits of the normal force.
template <class T, class S> AEDEM_INLINE S bond_normal_force(const BondConstants<T> &c, T compression) {
    return S(c.kn * compression);
}
template <class T, class S>
AEDEM_INLINE Vec3<S> bond_shear_force(const Vec3<T> &normal, const Vec3<T> &v_tangent, T mean_spin_normal,
                                      const BondConstants<T> &c, const Vec3<S> &old_fs, T dt) {
    return carry_tangential(old_fs, normal, mean_spin_normal * dt, v_tangent * (c.ks * dt));
}
template <class T, class S>
AEDEM_INLINE S bond_twisting_moment(const Vec3<T> &normal, const Vec3<T> &w_rel, const BondConstants<T> &c, S old_mn,
                                    T dt) {
    return old_mn - S(c.k_twist * dot(w_rel, normal) * dt);
}
template <class T, class S>
AEDEM_INLINE Vec3<S> bond_bending_moment(const Vec3<T> &normal, const Vec3<T> &w_rel, T mean_spin_normal,
                                         const BondConstants<T> &c, const Vec3<S> &old_ms, T dt) {
    const Vec3<T> w_bend = w_rel - normal * dot(w_rel, normal);
    return carry_tangential(old_ms, normal, mean_spin_normal * dt, w_bend * (c.k_bend * dt));
}

// The new effective state into `s` (kappa carried over; bond_transmit raises it).
template <class T, class S>
AEDEM_INLINE void bond_advance(BondState<S> &s, const PairKinematics<T> &k, const BondConstants<T> &c,
                               const BondState<S> &old, T dt, T compression) {
    s.fn = bond_normal_force<T, S>(c, compression);
    s.fs = bond_shear_force(k.normal, k.v_tangent, k.mean_spin_normal, c, old.fs, dt);
    s.mn = bond_twisting_moment(k.normal, k.w_rel, c, old.mn, dt);
    s.ms = bond_bending_moment(k.normal, k.w_rel, k.mean_spin_normal, c, old.ms, dt);
    s.kappa = old.kappa;
}

// The loading ratio, damage, break and transmitted force and moment of the
// advanced state `a` (its kappa the one before this step), into `r`.
// `contact_touching`: the pair's contact law acts this step (contact_touches
// on the same d^2 and reach as the contact loop), so the contact applies the
// dashpots, not the bond.
template <class T, class S>
AEDEM_INLINE void bond_transmit(BondTransmission<T> &r, const Vec3<T> &normal, T v_normal, const Vec3<T> &v_tangent,
                                const BondConstants<T> &c, const BondState<S> &a, const DamageLaw &law,
                                bool contact_touching) {
    // the rest of the law in T
    const T fn = T(a.fn), mn = T(a.mn);
    const Vec3<T> fs = vec_cast<T>(a.fs), ms = vec_cast<T>(a.ms);
    const BondState<T> st{fn, fs, mn, ms, T(0)};
    const T kappa_old = T(a.kappa);
    // the loading ratio max(sigma/sigma_c, tau/tau_c) with one division:
    // the two ratios compared across (the strengths are positive)
    const StressNumerators<T> num = stress_numerators(st, c.disk_radius);
    const bool tensile = num.tensile * c.shear_strength >= num.shear * c.tensile_strength;
    const T load = (tensile ? num.tensile : num.shear) /
                   (stress_denominator(c.disk_radius) * (tensile ? c.tensile_strength : c.shear_strength));
    const T kappa = kappa_old > load ? kappa_old : load;
    const bool broken = law.broken(kappa);
    // A broken bond transmits nothing; selects instead of an early return keep
    // the loop vectorisable.
    const T keep = broken ? T(0) : law.keep(kappa);
    // model.md §4: the dashpots act on a bonded pair at all times; while its
    // contact touches the contact law applies them, otherwise the bond does.
    const T dashpot = (!contact_touching && !broken) ? T(1) : T(0);
    // each member written once, none read back: GCC then keeps `r` in registers
    r.tensile = tensile;
    r.kappa = kappa;
    r.broken = broken;
    r.keep = keep;
    r.force_on_b = (normal * fn + fs) * keep - ((normal * v_normal) * c.cn + v_tangent * c.cs) * dashpot;
    r.moment_on_b = (normal * mn + ms) * keep;
    r.dashpot_power = (c.cn * v_normal * v_normal + c.cs * norm2(v_tangent)) * dashpot;
}

// Both stages for one bond, into `r`.
template <class T, class S>
AEDEM_INLINE void bond_step(BondStep<T, S> &r, const PairKinematics<T> &k, const BondConstants<T> &c,
                            const BondState<S> &old, const DamageLaw &law, T dt, T compression, bool contact_touching) {
    bond_advance(r.state, k, c, old, dt, compression);
    bond_transmit(r, k.normal, k.v_normal, k.v_tangent, c, r.state, law, contact_touching);
    r.state.kappa = S(r.kappa);
}

// The whole law: the step, then its stresses and energies.
template <class T, class S>
AEDEM_INLINE BondResult<T, S> bond_law(const PairKinematics<T> &k, const BondConstants<T> &c, const BondState<S> &old,
                                       const DamageLaw &law, T dt, T compression, bool contact_touching) {
    BondResult<T, S> r;
    bond_step(r, k, c, old, law, dt, compression, contact_touching);
    const BondStep<T, S> &step = r;
    const BondState<T> st{T(step.state.fn), vec_cast<T>(step.state.fs), T(step.state.mn), vec_cast<T>(step.state.ms),
                          T(0)};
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
Vec3<T> released_force_on_b(const BondState<T> &s, T kn, T ks, T k_twist, T k_bend, T energy_before,
                            const Vec3<T> &normal) {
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
