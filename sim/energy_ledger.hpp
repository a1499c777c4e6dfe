#pragma once
// The energy budget of a run (paper Fig. 7, model.md §6): what went in (initial
// kinetic and stored energy, platen work, gravity and driven particles),
// what is held (kinetic and stored), what was lost (dashpots, friction, damage
// growth, the strain energy of breaking bonds), and the residual, which
// measures how well the discrete dynamics conserve energy.
#include "core/scene.hpp"

#include <array>
#include <vector>

namespace aedem {

struct EnergyLedger {
    double initial = 0.0;                               // kinetic + stored energy at step 0 (J)
    double external = 0.0;                              // gravity and the agents driving particles (J)
    double viscous = 0.0, friction = 0.0, damage = 0.0; // cumulative losses (J)
    double broken = 0.0;                                // strain energy of the bonds at their break (J)
    std::array<double, addon_count> addons{};           // each contact add-on's loss (J, laws/contact_addons.hpp)

    double input(const Scene &s) const {
        double w = initial + external;
        for (const Platen &pl : s.platens)
            w += pl.work;
        return w;
    }
    static double held(const Scene &s, double kinetic) {
        return kinetic + s.totals.bond_strain_energy + s.totals.contact_strain_energy;
    }
    double lost() const {
        double l = viscous + friction + damage + broken;
        for (double a : addons)
            l += a;
        return l;
    }
    // Needs the stored energies of this step (a sampled step).
    double residual(const Scene &s, double kinetic) const { return input(s) - held(s, kinetic) - lost(); }
    // After every step when the kernel keeps the budget: this step's losses
    // and the energies of the breaks it logged (records [first_break, end)).
    void add_losses(const Scene &s, std::size_t first_break) {
        viscous += s.totals.viscous_loss;
        friction += s.totals.friction_loss;
        damage += s.totals.damage_loss;
        for (std::size_t a = 0; a < addon_count; ++a)
            addons[a] += s.totals.addon_loss[a];
        for (std::size_t k = first_break; k < s.breaks.size(); ++k)
            broken += s.breaks[k].energy;
    }

    // As a checkpoint keeps it: the six terms above, then one per add-on.
    static constexpr std::size_t fixed_terms = 6;
    std::vector<double> values() const {
        std::vector<double> v{initial, external, viscous, friction, damage, broken};
        v.insert(v.end(), addons.begin(), addons.end());
        return v;
    }
    // v: saved before an add-on existed lacks its term (0).
    static EnergyLedger from(const std::vector<double> &v) {
        EnergyLedger e{v.at(0), v.at(1), v.at(2), v.at(3), v.at(4), v.at(5), {}};
        for (std::size_t a = 0; a < addon_count && fixed_terms + a < v.size(); ++a)
            e.addons[a] = v[fixed_terms + a];
        return e;
    }
};

} // namespace aedem
