#pragma once
#include "core/inline.hpp"
// Rolling resistance of an unbonded contact: the elastic-plastic spring-dashpot
// model (Iwashita & Oda 1998; Ai, Chen, Rotter & Ooi 2011, "type C"; PFC's
// rolling-resistance linear model). A rolling spring moment on B is loaded by
// the pair's relative rolling rotation, carried into the contact plane like
// the shear spring, and capped at mu_r R_r Fn; a dashpot acts while the
// spring holds. Pure function: kinematics, the contact's normal force and the
// history in, moment and new history out.
#include "laws/contact_addon.hpp"

#include <array>
#include <string_view>
#include <vector>

namespace aedem {

// The rolling spring moment on B (N m), three columns after the shear spring's.
inline constexpr std::array<HistoryColumn, 3> rolling_spring_columns{{{"mrx", "N m"}, {"mry", "N m"}, {"mrz", "N m"}}};

// The case's rolling parameters (model.md): the coefficient mu_r (0: no
// rolling resistance, the law is not compiled into the kernel), the ratio
// beta_r of k_r to ks R_r^2 and the damping ratio of the rolling dashpot.
struct RollingMaterial {
    double coefficient = 0.0;
    double stiffness_ratio = 1.0;
    double damping_ratio = 0.0;
    bool active() const { return coefficient > 0.0; }
};

// Rolling radius of a pair, R_r = rA rB / (rA + rB); a sphere on a plane: r.
template <class T> AEDEM_INLINE T rolling_radius(T ra, T rb) {
    return ra * rb / (ra + rb);
}

// A sphere's rotational inertia about a point of its surface, 7/5 m r^2: the
// inertia the relative rolling of a pair works against (Ai et al. 2011).
template <class T> AEDEM_INLINE T contact_point_inertia(T mass, T r) {
    return T(1.4) * mass * r * r;
}

// k_r = beta_r ks R_r^2 (N m / rad): the law's and the critical step's rolling stiffness.
template <class T> AEDEM_INLINE T rolling_stiffness(const RollingMaterial &m, T ks, T r_roll) {
    return static_cast<T>(m.stiffness_ratio) * ks * r_roll * r_roll;
}

// The inertia a pair's relative rolling works against, 1 / (1/I_A + 1/I_B) with each sphere's about its contact point.
template <class T> AEDEM_INLINE T relative_rolling_inertia(T mass_a, T ra, T mass_b, T rb) {
    const T ia = contact_point_inertia(mass_a, ra), ib = contact_point_inertia(mass_b, rb);
    return ia * ib / (ia + ib);
}

template <class T> struct RollingParams {
    T kr;  // rolling stiffness beta_r ks R_r^2 (N m / rad)
    T cap; // mu_r R_r: the moment limit per newton of normal force (m)
    T cr;  // dashpot 2 zeta_r sqrt(I_r kr) (N m s / rad), 0 for none

    // ks: the contact's tangential stiffness; i_rel: the pair's relative
    // rolling inertia 1 / (1/I_A + 1/I_B) about the contact point.
    AEDEM_INLINE static RollingParams make(const RollingMaterial &m, T ks, T r_roll, T i_rel) {
        RollingParams p;
        p.kr = rolling_stiffness(m, ks, r_roll);
        p.cap = static_cast<T>(m.coefficient) * r_roll;
        p.cr = m.damping_ratio > 0.0 ? T(2) * static_cast<T>(m.damping_ratio) * std::sqrt(i_rel * p.kr) : T(0);
        return p;
    }
};

template <class T, class S = T> struct RollingResult {
    Vec3<T> moment_on_b; // on A: the negative
    Vec3<S> spring;      // new rolling spring moment (history)
    T strain_energy;     // 1/2 |M_spring|^2 / kr
    T viscous_power;     // W in the rolling dashpot (>= 0)
    T plastic_loss;      // J dissipated at the moment limit this step (>= 0)
    bool at_limit;
};

// fn: the contact's normal force this step (>= 0). The relative rolling
// rotation is the tangential part of wB - wA; its rigid spin about n turns the
// spring as it turns the shear spring.
template <class T, class S>
AEDEM_INLINE RollingResult<T, S> rolling_law(const PairKinematics<T> &k, const RollingParams<T> &p, T fn,
                                             const Vec3<S> &history, T dt) {
    RollingResult<T, S> r;
    const Vec3<T> w_roll = k.w_rel - k.normal * dot(k.w_rel, k.normal);
    const Vec3<S> stuck = carry_tangential(history, k.normal, k.mean_spin_normal * dt, w_roll * (p.kr * dt));
    Vec3<T> spring = vec_cast<T>(stuck);
    const T cap = p.cap * fn;
    const T m2 = norm2(spring);
    r.at_limit = m2 > cap * cap;
    const T scale = m2 > T(0) ? cap / std::sqrt(m2) : T(0);
    spring *= r.at_limit ? scale : T(1);
    r.moment_on_b = spring - w_roll * (r.at_limit ? T(0) : p.cr);
    r.spring = {r.at_limit ? static_cast<S>(spring.x) : stuck.x, r.at_limit ? static_cast<S>(spring.y) : stuck.y,
                r.at_limit ? static_cast<S>(spring.z) : stuck.z};
    r.strain_energy = p.kr > T(0) ? T(0.5) * norm2(spring) / p.kr : T(0);
    r.viscous_power = r.at_limit ? T(0) : p.cr * norm2(w_roll);
    r.plastic_loss = r.at_limit && p.kr > T(0) ? cap * (std::sqrt(m2) - cap) / p.kr : T(0);
    return r;
}

// The law as a contact add-on (laws/contact_addon.hpp).
struct RollingResistance {
    static constexpr std::string_view name = "rolling";
    static constexpr AddOnLoss loss{"rolling_loss", "rolling resistance: its plastic limit and its dashpot"};
    static constexpr const std::array<HistoryColumn, 3> &columns = rolling_spring_columns;
    using Material = RollingMaterial;

    static std::vector<KeyDef> keys() {
        return {
            keys::real("rolling.coefficient", "1", 0.0, 10.0, "0.0",
                       "mu_r: rolling moment limit mu_r R_r Fn of unbonded contacts and platen contacts (0: no "
                       "rolling resistance)"),
            keys::positive("rolling.stiffness_ratio", "1", 1e6, "1.0",
                           "rolling stiffness / (ks R_r^2), R_r = rA rB / (rA + rB)"),
            keys::real("rolling.damping_ratio", "1", 0.0, 10.0, "0.0",
                       "zeta of the rolling dashpot, 2 zeta sqrt(I_r k_r)"),
        };
    }
    static Material bind(const KeyValues &c) {
        return {c.real("rolling.coefficient"), c.real("rolling.stiffness_ratio"), c.real("rolling.damping_ratio")};
    }
    // The spring acts on the relative rolling rotation as a bond's bending spring does.
    static AddOnStiffness stiffness(const Material &m, double ks, double r_roll) {
        return {0.0, rolling_stiffness(m, ks, r_roll)};
    }
    template <class T, class S>
    AEDEM_INLINE static AddOnResult<T, S> pair(const Material &m, const PairKinematics<T> &k, const AddOnPair<T> &c,
                                               const Vec3<S> &history, T dt) {
        const RollingParams<T> p = RollingParams<T>::make(m, c.ks, rolling_radius(c.ra, c.rb),
                                                          relative_rolling_inertia(c.mass_a, c.ra, c.mass_b, c.rb));
        const RollingResult<T, S> r = rolling_law(k, p, c.fn, history, dt);
        return {r.moment_on_b, r.spring, r.strain_energy, r.plastic_loss + r.viscous_power * dt};
    }
    // A sphere on a platen: rolling radius r, inertia the sphere's about its contact point.
    static AddOnResult<double> wall(const Material &m, const PairKinematics<double> &k, const AddOnWall &c,
                                    const Vec3d &history, double dt) {
        const RollingParams<double> p = RollingParams<double>::make(m, c.ks, c.r, contact_point_inertia(c.mass, c.r));
        const RollingResult<double> r = rolling_law(k, p, c.fn, history, dt);
        return {r.moment_on_b, r.spring, r.strain_energy, r.plastic_loss + r.viscous_power * dt};
    }
};

} // namespace aedem
