#pragma once
#include "core/inline.hpp"
// Elastic-damage law of the parallel bond (model.md §4, paper Fig. 2).
// kappa is the running maximum of the loading ratio k = max(sigma/sigma_c,
// tau/tau_c); g(kappa) is the normalised stress the bond still carries.

namespace aedem {

struct DamageLaw {
    double alpha = 2.0;       // breaking strain ratio eps_b / eps_0
    double beta = 0.2;        // residual strength ratio sigma_r / sigma_0
    double eps_r_ratio = 1.2; // eps_r / eps_0, end of the softening branch

    // Normalised stress-strain curve; valid for kappa <= alpha. Written with
    // selects rather than branches so that it vectorises inside bond loops.
    // The slope is a constant of the law: inside a bond loop its division is
    // hoisted out of the loop.
    template <class T> AEDEM_INLINE T g(T kappa) const {
        const T softening = T(1) - (kappa - T(1)) * (T(1 - beta) / T(eps_r_ratio - 1));
        const T residual_or_softening = kappa <= T(eps_r_ratio) ? softening : T(beta);
        return kappa <= T(1) ? kappa : residual_or_softening;
    }
    // 1 - D = g(kappa)/kappa: the share of its effective force the bond transmits.
    template <class T> AEDEM_INLINE T keep(T kappa) const { return kappa <= T(1) ? T(1) : g(kappa) / kappa; }
    template <class T> AEDEM_INLINE T damage(T kappa) const { return T(1) - keep(kappa); }
    template <class T> AEDEM_INLINE bool broken(T kappa) const { return kappa > T(alpha); }
};

} // namespace aedem
