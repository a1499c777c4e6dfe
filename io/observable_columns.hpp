#pragma once
// The sampled series of results.h5 (/observables/<name>/{step, time, value}),
// named once: the results file writes every column of this table that its
// content holds, and the analysis reads them through it, so a name or a unit
// is stated in one place (docs/output.md lists them for users).
#include "sim/measurements.hpp"

#include <string>
#include <string_view>

namespace aedem {

struct ObservableColumn {
    // When a run writes the column: always, with the energy budget, with the specimen's gauges, in a confined test.
    enum class When { always, budget, gauges, confined };
    std::string_view name;
    std::string_view unit;
    double Observables::*field;
    When when;
    std::string group() const { return "/observables/" + std::string(name); }
    std::string value() const { return group() + "/value"; }
    std::string time() const { return group() + "/time"; }
};

namespace observable {
using W = ObservableColumn::When;
inline constexpr ObservableColumn strain{"strain", "1", &Observables::strain, W::always};
inline constexpr ObservableColumn stress_top{"stress_top", "Pa", &Observables::stress_top, W::always};
inline constexpr ObservableColumn stress_bottom{"stress_bottom", "Pa", &Observables::stress_bottom, W::always};
inline constexpr ObservableColumn bonds_broken{"bonds_broken", "1", &Observables::bonds_broken, W::always};
inline constexpr ObservableColumn bond_strain_energy{"bond_strain_energy", "J", &Observables::bond_strain_energy,
                                                     W::always};
inline constexpr ObservableColumn contact_strain_energy{"contact_strain_energy", "J",
                                                        &Observables::contact_strain_energy, W::always};
inline constexpr ObservableColumn kinetic_energy{"kinetic_energy", "J", &Observables::kinetic_energy, W::always};
inline constexpr ObservableColumn platen_work{"platen_work", "J", &Observables::platen_work, W::always};
inline constexpr ObservableColumn bond_count{"bond_count", "1", &Observables::bond_count, W::always};
inline constexpr ObservableColumn contact_count{"contact_count", "1", &Observables::contact_count, W::always};
inline constexpr ObservableColumn cycle{"cycle", "1", &Observables::cycle, W::always};
inline constexpr ObservableColumn loading{"loading", "1", &Observables::loading, W::always};
inline constexpr ObservableColumn viscous_loss{"viscous_loss", "J", &Observables::viscous_loss, W::budget};
inline constexpr ObservableColumn friction_loss{"friction_loss", "J", &Observables::friction_loss, W::budget};
inline constexpr ObservableColumn damage_loss{"damage_loss", "J", &Observables::damage_loss, W::budget};
inline constexpr ObservableColumn broken_bond_energy{"broken_bond_energy", "J", &Observables::broken_bond_energy,
                                                     W::budget};
inline constexpr ObservableColumn energy_residual{"energy_residual", "J", &Observables::energy_residual, W::budget};
inline constexpr ObservableColumn rolling_loss{"rolling_loss", "J", &Observables::rolling_loss, W::budget};
inline constexpr ObservableColumn gauge_axial_strain{"gauge_axial_strain", "1", &Observables::gauge_axial_strain,
                                                     W::gauges};
inline constexpr ObservableColumn lateral_strain_x{"lateral_strain_x", "1", &Observables::lateral_strain_x, W::gauges};
inline constexpr ObservableColumn lateral_strain_y{"lateral_strain_y", "1", &Observables::lateral_strain_y, W::gauges};
inline constexpr ObservableColumn volumetric_strain{"volumetric_strain", "1", &Observables::volumetric_strain,
                                                    W::gauges};
inline constexpr ObservableColumn confining_stress_x{"confining_stress_x", "Pa", &Observables::confining_stress_x,
                                                     W::confined};
inline constexpr ObservableColumn confining_stress_y{"confining_stress_y", "Pa", &Observables::confining_stress_y,
                                                     W::confined};
inline constexpr ObservableColumn stage{"stage", "1", &Observables::stage, W::confined};
} // namespace observable

// Every column, in the order a results file creates them.
inline constexpr const ObservableColumn *observable_columns[] = {
    &observable::strain,
    &observable::stress_top,
    &observable::stress_bottom,
    &observable::bonds_broken,
    &observable::bond_strain_energy,
    &observable::contact_strain_energy,
    &observable::kinetic_energy,
    &observable::platen_work,
    &observable::bond_count,
    &observable::contact_count,
    &observable::cycle,
    &observable::loading,
    &observable::viscous_loss,
    &observable::friction_loss,
    &observable::damage_loss,
    &observable::broken_bond_energy,
    &observable::energy_residual,
    &observable::rolling_loss,
    &observable::gauge_axial_strain,
    &observable::lateral_strain_x,
    &observable::lateral_strain_y,
    &observable::volumetric_strain,
    &observable::confining_stress_x,
    &observable::confining_stress_y,
    &observable::stage,
};

} // namespace aedem
