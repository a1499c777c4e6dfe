#pragma once
// The sampled series of results.h5 (/observables/<name>/{step, time, value}),
// named once: the results file writes every column of this table that its
// content holds, and the analysis reads them through it, so a name or a unit
// is stated in one place (docs/output.md lists them for users).
#include "sim/measurements.hpp"

#include <array>
#include <iterator>
#include <string>
#include <string_view>

namespace aedem {

struct ObservableColumn {
    // When a run writes the column: always, with the energy budget, with the specimen's gauges, in a confined test.
    enum class When { always, budget, gauges, confined };
    std::string_view name;
    std::string_view unit;
    double (*read)(const Observables &);
    When when;
    std::string group() const { return "/observables/" + std::string(name); }
    std::string value() const { return group() + "/value"; }
    std::string time() const { return group() + "/time"; }
};

namespace observable {
using W = ObservableColumn::When;
template <double Observables::*F> double member(const Observables &o) {
    return o.*F;
}
template <std::size_t I> double addon_loss_of(const Observables &o) {
    return o.addon_loss[I];
}
inline constexpr ObservableColumn strain{"strain", "1", &member<&Observables::strain>, W::always};
inline constexpr ObservableColumn stress_top{"stress_top", "Pa", &member<&Observables::stress_top>, W::always};
inline constexpr ObservableColumn stress_bottom{"stress_bottom", "Pa", &member<&Observables::stress_bottom>, W::always};
inline constexpr ObservableColumn bonds_broken{"bonds_broken", "1", &member<&Observables::bonds_broken>, W::always};
inline constexpr ObservableColumn bond_strain_energy{"bond_strain_energy", "J",
                                                     &member<&Observables::bond_strain_energy>, W::always};
inline constexpr ObservableColumn contact_strain_energy{"contact_strain_energy", "J",
                                                        &member<&Observables::contact_strain_energy>, W::always};
inline constexpr ObservableColumn kinetic_energy{"kinetic_energy", "J", &member<&Observables::kinetic_energy>,
                                                 W::always};
inline constexpr ObservableColumn platen_work{"platen_work", "J", &member<&Observables::platen_work>, W::always};
inline constexpr ObservableColumn bond_count{"bond_count", "1", &member<&Observables::bond_count>, W::always};
inline constexpr ObservableColumn contact_count{"contact_count", "1", &member<&Observables::contact_count>, W::always};
inline constexpr ObservableColumn cycle{"cycle", "1", &member<&Observables::cycle>, W::always};
inline constexpr ObservableColumn loading{"loading", "1", &member<&Observables::loading>, W::always};
inline constexpr ObservableColumn viscous_loss{"viscous_loss", "J", &member<&Observables::viscous_loss>, W::budget};
inline constexpr ObservableColumn friction_loss{"friction_loss", "J", &member<&Observables::friction_loss>, W::budget};
inline constexpr ObservableColumn damage_loss{"damage_loss", "J", &member<&Observables::damage_loss>, W::budget};
inline constexpr ObservableColumn broken_bond_energy{"broken_bond_energy", "J",
                                                     &member<&Observables::broken_bond_energy>, W::budget};
inline constexpr ObservableColumn energy_residual{"energy_residual", "J", &member<&Observables::energy_residual>,
                                                  W::budget};
// each contact add-on's loss, named by the add-on (laws/contact_addons.hpp)
template <std::size_t I>
inline constexpr ObservableColumn addon_loss{ContactAddOn<I>::loss.name, "J", &addon_loss_of<I>, W::budget};
inline constexpr ObservableColumn gauge_axial_strain{"gauge_axial_strain", "1",
                                                     &member<&Observables::gauge_axial_strain>, W::gauges};
inline constexpr ObservableColumn lateral_strain_x{"lateral_strain_x", "1", &member<&Observables::lateral_strain_x>,
                                                   W::gauges};
inline constexpr ObservableColumn lateral_strain_y{"lateral_strain_y", "1", &member<&Observables::lateral_strain_y>,
                                                   W::gauges};
inline constexpr ObservableColumn volumetric_strain{"volumetric_strain", "1", &member<&Observables::volumetric_strain>,
                                                    W::gauges};
inline constexpr ObservableColumn confining_stress_x{"confining_stress_x", "Pa",
                                                     &member<&Observables::confining_stress_x>, W::confined};
inline constexpr ObservableColumn confining_stress_y{"confining_stress_y", "Pa",
                                                     &member<&Observables::confining_stress_y>, W::confined};
inline constexpr ObservableColumn stage{"stage", "1", &member<&Observables::stage>, W::confined};
} // namespace observable

namespace detail {
inline constexpr const ObservableColumn *columns_before_addons[] = {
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
};
inline constexpr const ObservableColumn *columns_after_addons[] = {
    &observable::gauge_axial_strain,
    &observable::lateral_strain_x,
    &observable::lateral_strain_y,
    &observable::volumetric_strain,
    &observable::confining_stress_x,
    &observable::confining_stress_y,
    &observable::stage,
};
constexpr auto all_observable_columns() {
    constexpr std::size_t before = std::size(columns_before_addons), after = std::size(columns_after_addons);
    std::array<const ObservableColumn *, before + addon_count + after> out{};
    std::size_t k = 0;
    for (const ObservableColumn *c : columns_before_addons)
        out[k++] = c;
    each_addon([&](auto i) { out[k++] = &observable::addon_loss<i.value>; });
    for (const ObservableColumn *c : columns_after_addons)
        out[k++] = c;
    return out;
}
} // namespace detail

// Every column, in the order a results file creates them (the add-ons' losses after the energy residual).
inline constexpr auto observable_columns = detail::all_observable_columns();

} // namespace aedem
