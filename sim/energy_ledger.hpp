#pragma once
// The energy budget of a run (paper Fig. 7, model.md §6): what went in (initial
// kinetic and stored energy, platen work, gravity and driven particles),
// what is held (kinetic and stored), what was lost (dashpots, friction, damage
// growth, the strain energy of breaking bonds), and the residual, which
// measures how well the discrete dynamics conserve energy.
#include "core/scene.hpp"

#include <array>

namespace aedem {

struct EnergyLedger {
    double initial = 0.0;                               // kinetic + stored energy at step 0 (J)
    double external = 0.0;                              // gravity and the agents driving particles (J)
    double viscous = 0.0, friction = 0.0, damage = 0.0; // cumulative losses (J)
    double broken = 0.0;                                // strain energy of the bonds at their break (J)
    double rolling = 0.0;                               // rolling resistance's plastic limit and dashpot (J)

    double input(const Scene &s) const {
        double w = initial + external;
        for (const Platen &pl : s.platens)
            w += pl.work;
        return w;
    }
    static double held(const Scene &s, double kinetic) {
        return kinetic + s.totals.bond_strain_energy + s.totals.contact_strain_energy;
    }
    double lost() const { return viscous + friction + damage + broken + rolling; }
    // Needs the stored energies of this step (a sampled step).
    double residual(const Scene &s, double kinetic) const { return input(s) - held(s, kinetic) - lost(); }
    // After every step when the kernel keeps the budget: this step's losses
    // and the energies of the breaks it logged (records [first_break, end)).
    void add_losses(const Scene &s, std::size_t first_break) {
        viscous += s.totals.viscous_loss;
        friction += s.totals.friction_loss;
        damage += s.totals.damage_loss;
        rolling += s.totals.rolling_loss;
        for (std::size_t k = first_break; k < s.breaks.size(); ++k)
            broken += s.breaks[k].energy;
    }

    std::array<double, 7> values() const { return {initial, external, viscous, friction, damage, broken, rolling}; }
    static EnergyLedger from(const std::array<double, 7> &v) { return {v[0], v[1], v[2], v[3], v[4], v[5], v[6]}; }
};

} // namespace aedem
