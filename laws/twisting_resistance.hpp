#pragma once
#include "core/inline.hpp"
// Twisting resistance of an unbonded contact: an elastic-plastic spring and a
// dashpot on the pair's relative spin about the contact normal (the twisting
// part of Jiang, Shen & Wang 2015; Yade's CohFrictMat twist with its limit
// etaTwist). A twisting moment on B, M = m n, is loaded by the relative spin
// (wB - wA) . n, kept along the normal as the pair turns (its magnitude
// carried, not projected), and capped at mu_t R_r Fn; the dashpot acts while
// the spring holds. Off unless twisting.coefficient > 0: a scene without it
// compiles none of it. Pure function: kinematics, the contact's stiffness and
// normal force and the history in, moment and new history out.
#include "laws/contact_addon.hpp"
#include "laws/rolling_resistance.hpp"

#include <array>
#include <cmath>
#include <string_view>
#include <vector>

namespace aedem {

// The twisting spring moment on B (N m), a vector along the contact normal.
inline constexpr std::array<HistoryColumn, 3> twisting_spring_columns{{{"mtx", "N m"}, {"mty", "N m"}, {"mtz", "N m"}}};

// mu_t (0: off), beta_t = k_t / (ks R_r^2), the dashpot's damping ratio.
struct TwistingMaterial {
    double coefficient = 0.0;
    double stiffness_ratio = 1.0;
    double damping_ratio = 0.0;
    bool active() const { return coefficient > 0.0; }
};

// A sphere's rotational inertia about an axis through its centre, 2/5 m r^2:
// the contact normal passes through both centres, so twisting turns each
// sphere about its own centre.
template <class T> AEDEM_INLINE T centre_inertia(T mass, T r) {
    return T(0.4) * mass * r * r;
}

template <class T> struct TwistingParams {
    T kt;  // twisting stiffness beta_t ks R_r^2 (N m / rad)
    T cap; // mu_t R_r: the moment limit per newton of normal force (m)
    T ct;  // dashpot 2 zeta_t sqrt(I_t kt) (N m s / rad), 0 for none

    // i_rel: the pair's relative twisting inertia 1 / (1/I_A + 1/I_B).
    AEDEM_INLINE static TwistingParams make(const TwistingMaterial &m, T ks, T r_roll, T i_rel) {
        TwistingParams p;
        p.kt = static_cast<T>(m.stiffness_ratio) * ks * r_roll * r_roll;
        p.cap = static_cast<T>(m.coefficient) * r_roll;
        p.ct = m.damping_ratio > 0.0 ? T(2) * static_cast<T>(m.damping_ratio) * std::sqrt(i_rel * p.kt) : T(0);
        return p;
    }
};

// S: the history's type (double in both precisions: the spring's change is added in double).
template <class T, class S>
AEDEM_INLINE AddOnResult<T, S> twisting_law(const PairKinematics<T> &k, const TwistingParams<T> &p, T fn,
                                            const Vec3<S> &history, T dt) {
    const T w_twist = dot(k.w_rel, k.normal);
    const Vec3<S> n{static_cast<S>(k.normal.x), static_cast<S>(k.normal.y), static_cast<S>(k.normal.z)};
    // the old moment's magnitude, signed by its side of the new normal
    const S held = std::sqrt(norm2(history));
    const S carried = dot(history, n) < S(0) ? -held : held;
    const S stuck = carried - static_cast<S>(p.kt * w_twist * dt);
    const T trial = static_cast<T>(stuck);
    const T cap = p.cap * fn;
    const T size = std::abs(trial);
    const bool at_limit = size > cap;
    const T spring = at_limit ? (trial < T(0) ? -cap : cap) : trial;
    AddOnResult<T, S> r;
    r.moment_on_b = k.normal * (spring - (at_limit ? T(0) : p.ct * w_twist));
    r.history = n * (at_limit ? static_cast<S>(spring) : stuck);
    r.strain_energy = p.kt > T(0) ? T(0.5) * spring * spring / p.kt : T(0);
    r.loss = (at_limit ? T(0) : p.ct * w_twist * w_twist * dt) +
             (at_limit && p.kt > T(0) ? cap * (size - cap) / p.kt : T(0));
    return r;
}

// The law as a contact add-on (laws/contact_addon.hpp).
struct TwistingResistance {
    static constexpr std::string_view name = "twisting";
    static constexpr AddOnLoss loss{"twisting_loss", "twisting resistance: its plastic limit and its dashpot"};
    static constexpr const std::array<HistoryColumn, 3> &columns = twisting_spring_columns;
    using Material = TwistingMaterial;

    static std::vector<KeyDef> keys() {
        return {
            keys::real("twisting.coefficient", "1", 0.0, 10.0, "0.0",
                       "mu_t: twisting moment limit mu_t R_r Fn of unbonded contacts and platen contacts (0: no "
                       "twisting resistance)"),
            keys::positive("twisting.stiffness_ratio", "1", 1e6, "1.0",
                           "twisting stiffness / (ks R_r^2), R_r = rA rB / (rA + rB)"),
            keys::real("twisting.damping_ratio", "1", 0.0, 10.0, "0.0",
                       "zeta of the twisting dashpot, 2 zeta sqrt(I_t k_t), I_t of the spheres about their centres"),
        };
    }
    static Material bind(const KeyValues &c) {
        return {c.real("twisting.coefficient"), c.real("twisting.stiffness_ratio"), c.real("twisting.damping_ratio")};
    }
    // The spring acts on the relative spin about the normal as a bond's twisting spring does.
    static AddOnStiffness stiffness(const Material &m, double ks, double r_roll) {
        return {m.stiffness_ratio * ks * r_roll * r_roll, 0.0};
    }
    template <class T, class S>
    AEDEM_INLINE static AddOnResult<T, S> pair(const Material &m, const PairKinematics<T> &k, const AddOnPair<T> &c,
                                               const Vec3<S> &history, T dt) {
        const T ia = centre_inertia(c.mass_a, c.ra), ib = centre_inertia(c.mass_b, c.rb);
        const TwistingParams<T> p = TwistingParams<T>::make(m, c.ks, rolling_radius(c.ra, c.rb), ia * ib / (ia + ib));
        return twisting_law(k, p, c.fn, history, dt);
    }
    // A sphere on a platen: R_r its radius, the inertia its own.
    static AddOnResult<double> wall(const Material &m, const PairKinematics<double> &k, const AddOnWall &c,
                                    const Vec3d &history, double dt) {
        const TwistingParams<double> p = TwistingParams<double>::make(m, c.ks, c.r, centre_inertia(c.mass, c.r));
        return twisting_law(k, p, c.fn, history, dt);
    }
};

} // namespace aedem
