#pragma once
// What exists in a simulation: particles, bonds, contacts, platens, the laws'
// parameters and the running counters. Built by io/ from a case file; stepped
// by a kernel. No file formats here.
#include "core/bonds.hpp"
#include "core/break_log.hpp"
#include "core/contacts.hpp"
#include "core/inline.hpp"
#include "core/particles.hpp"
#include "laws/damage_law.hpp"
#include "laws/material.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace aedem {

// A rigid plane with a prescribed velocity. Particles touch it from the side
// its normal points to.
struct Platen {
    std::string name;
    Vec3d point;    // a point on the plane at time 0 (m)
    Vec3d normal;   // unit normal pointing into the specimen
    Vec3d velocity; // prescribed (m/s); a loading protocol may change it between steps
    double friction = 0.0;
    WallContactStore contacts;
    // per-step results
    Vec3d force_on_particles; // sum of contact forces the platen exerts (N)
    double work = 0.0;        // work done by the platen on the particles (J)
    Vec3d travel{};           // displacement since time 0 (m), advanced by every step
};

// Running totals of one step, filled by the kernel. The stored energies are
// summed on the steps that ask for them; the losses of this step (J) on every
// step when the kernel keeps the energy budget (the reference kernel always does).
struct StepTotals {
    double bond_strain_energy = 0.0;
    double contact_strain_energy = 0.0;
    double viscous_loss = 0.0;  // contact and bond dashpots, platen contacts included, and local damping
    double friction_loss = 0.0; // Coulomb slip
    double damage_loss = 0.0;   // bonds whose damage grew (not the energy of breaking bonds: the break log has it)
    std::array<double, addon_count> addon_loss{}; // each contact add-on's (laws/contact_addons.hpp)
    std::size_t breaks_this_step = 0;
};

struct Scene {
    ParticleStore particles;
    BondStore bonds;
    ContactStore contacts;
    BondedRest bonded_rest; // empty unless the case measures bonded contacts from their bonded distance
    std::vector<Platen> platens;
    MaterialParams material;
    DamageLaw damage;
    AddOnMaterials addons; // the contact add-ons' parameters; an active one's columns are in every contact store
    Vec3d gravity{0, 0, 0};
    double local_damping = 0.0; // alpha of the integrator's local damping (core/leapfrog.hpp), 0 for none
    double dt = 0.0;
    std::int64_t step = 0;
    double time = 0.0;
    BreakLog breaks;
    StepTotals totals;

    // Add-on A's parameters (e.g. scene.addon<RollingResistance>()).
    template <class A> typename A::Material &addon() { return std::get<typename A::Material>(addons); }
    template <class A> const typename A::Material &addon() const { return std::get<typename A::Material>(addons); }
    AddOnMask active_addons() const { return aedem::active_addons(addons); }

    // The contacts' history columns made to match the scene's laws (an active
    // add-on adds its columns); cheap when they already do. Both kernels
    // call it before they step.
    void fit_contact_history() {
        const HistoryLayout layout = contact_layout(active_addons());
        if (!contacts.history.has_layout(layout))
            contacts.history.adopt(layout, contacts.size());
        for (Platen &p : platens)
            if (!p.contacts.history.has_layout(layout))
                p.contacts.history.adopt(layout, p.contacts.size());
    }
    // Where the platen is now (the velocity may have changed during the run).
    Vec3d platen_position(const Platen &p) const { return p.point + p.travel; }
    // Called once per step, after the integrator: the platens move and the clock advances.
    void advance_clock() {
        for (Platen &p : platens)
            p.travel += p.velocity * dt;
        ++step;
        time = static_cast<double>(step) * dt;
    }
};

} // namespace aedem
