#include "kernels/reference/reference_kernel.hpp"

#include "laws/bond_law.hpp"
#include "laws/contact_addons.hpp"
#include "laws/contact_law.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace aedem::reference {

namespace {

double pair_mass(const ParticleStore &p, std::size_t a, std::size_t b) {
    return effective_mass(p.inv_mass[a], p.inv_mass[b], p.mass[a], p.mass[b]);
}

PairKinematics<double> kinematics(const ParticleStore &p, std::size_t a, std::size_t b) {
    return pair_kinematics(p.position(a), p.position(b), p.velocity(a), p.velocity(b), p.spin(a), p.spin(b),
                           p.radius[a], p.radius[b]);
}

void apply_pair(ParticleStore &p, std::size_t a, std::size_t b, const PairKinematics<double> &k,
                const Vec3d &force_on_b, const Vec3d &moment_on_b) {
    p.add_force(b, force_on_b);
    p.add_force(a, -force_on_b);
    p.add_torque(b, cross(k.lever_b, force_on_b) + moment_on_b);
    p.add_torque(a, cross(k.lever_a, -force_on_b) - moment_on_b);
}

} // namespace

bool ReferenceKernel::bonded(std::size_t a, std::size_t b) const {
    return std::binary_search(bonded_pairs_.begin(), bonded_pairs_.end(),
                              BondedRest::key_of(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b)));
}

void ReferenceKernel::start_step(Scene &s) {
    s.fit_contact_history();
    bonded_pairs_.clear();
    if (s.active_addons() == 0 && s.bonded_rest.face_key.empty()) // the laws that tell bonded pairs apart
        return;
    for (std::size_t b = 0; b < s.bonds.size(); ++b)
        bonded_pairs_.push_back(BondedRest::key_of(s.bonds.i[b], s.bonds.j[b]));
    std::sort(bonded_pairs_.begin(), bonded_pairs_.end());
}

void ReferenceKernel::detect_contacts(Scene &s) {
    const ParticleStore &p = s.particles;
    double r_max = 0.0;
    for (double r : p.radius)
        r_max = std::max(r_max, r);
    // pairs bonded at rest with a gap touch up to rest.max_gap further apart
    const double margin = s.bonded_rest.max_gap;
    grid_.build(p, 2.0 * r_max + margin);
    grid_.find_pairs(p, margin, pairs_);
    // Persisting contacts keep their spring.
    carry_springs(s.contacts, pairs_, p, s.bonded_rest, next_contacts_);
    std::swap(s.contacts, next_contacts_);
}

void ReferenceKernel::bond_forces(Scene &s) {
    ParticleStore &p = s.particles;
    BondStore &bd = s.bonds;
    bond_alive_.assign(bd.size(), 1);
    for (std::size_t b = 0; b < bd.size(); ++b) {
        const std::size_t a = bd.i[b], c = bd.j[b];
        const PairKinematics<double> k = kinematics(p, a, c);
        // the bond's dashpots are the contact's (model.md §4: they act on bonded pairs at all times)
        const ContactParams<double> damp =
            ContactParams<double>::pair(s.material, p.radius[a], p.radius[c], pair_mass(p, a, c), 0.0);
        const BondConstants<double> constants{
            bd.rest_distance[b],    bd.disk_radius[b],    bd.kn[b], bd.ks[b], bd.k_twist[b], bd.k_bend[b],
            bd.tensile_strength[b], bd.shear_strength[b], damp.cn,  damp.cs};
        const BondState<double> old{
            bd.fn[b], {bd.fsx[b], bd.fsy[b], bd.fsz[b]}, bd.mn[b], {bd.msx[b], bd.msy[b], bd.msz[b]}, bd.kappa[b]};
        const Vec3d d = p.position(c) - p.position(a);
        const double reach = s.bonded_rest.empty() ? p.radius[a] + p.radius[c] : bd.rest_distance[b];
        const BondResult<double> r = bond_law(k, constants, old, s.damage, s.dt, contact_touches(d.x, d.y, d.z, reach));
        bd.fn[b] = r.state.fn;
        bd.fsx[b] = r.state.fs.x;
        bd.fsy[b] = r.state.fs.y;
        bd.fsz[b] = r.state.fs.z;
        bd.mn[b] = r.state.mn;
        bd.msx[b] = r.state.ms.x;
        bd.msy[b] = r.state.ms.y;
        bd.msz[b] = r.state.ms.z;
        bd.kappa[b] = r.state.kappa;
        if (r.broken) {
            bond_alive_[b] = 0;
            const Vec3d centre = p.position(a) + k.lever_a;
            const Vec3d released = released_force_on_b(r.state, bd.kn[b], bd.ks[b], bd.k_twist[b], bd.k_bend[b],
                                                       r.energy_before, k.normal);
            s.breaks.append(BreakRecord{s.step, s.time, bd.id[b], p.id[a], p.id[c], centre.x, centre.y, centre.z,
                                        r.tensile ? BreakMode::tensile : BreakMode::shear, r.sigma, r.tau,
                                        r.energy_before, released, d});
            ++breaks_this_step_;
            continue;
        }
        s.totals.bond_strain_energy += r.energy;
        s.totals.damage_loss += r.damage_loss;
        s.totals.viscous_loss += r.dashpot_power * s.dt;
        apply_pair(p, a, c, k, r.force_on_b, r.moment_on_b);
    }
}

void ReferenceKernel::contact_forces(Scene &s) {
    ParticleStore &p = s.particles;
    ContactStore &ct = s.contacts;
    const AddOnMask mask = s.active_addons(); // the contact add-ons act on pairs no intact bond holds
    for (std::size_t n = 0; n < ct.size(); ++n) {
        const std::size_t a = ct.i[n], b = ct.j[n];
        const Vec3d d = p.position(b) - p.position(a);
        if (!contact_touches(d.x, d.y, d.z, ct.reach[n])) { // found within the search margin but apart
            ct.history.clear_row(n);
            continue;
        }
        const PairKinematics<double> k =
            contact_kinematics(p.position(a), p.position(b), p.velocity(a), p.velocity(b), p.spin(a), p.spin(b),
                               p.radius[a], p.radius[b], ct.reach[n]);
        // a broken bond's faces: a pair the scene keeps as faces that no intact bond holds
        const bool broken_face = ct.face[n] != 0 && !bonded(a, b);
        const double mu = broken_face ? s.material.residual_friction : s.material.friction;
        const ContactParams<double> cp =
            ContactParams<double>::pair(s.material, p.radius[a], p.radius[b], pair_mass(p, a, b), mu);
        double *fs[3] = {&ct.column(0)[n], &ct.column(1)[n], &ct.column(2)[n]};
        const ContactResult<double> r = contact_law(k, cp, Vec3d{*fs[0], *fs[1], *fs[2]}, s.dt);
        *fs[0] = r.shear_spring.x;
        *fs[1] = r.shear_spring.y;
        *fs[2] = r.shear_spring.z;
        s.totals.contact_strain_energy += r.strain_energy;
        s.totals.viscous_loss += r.viscous_power * s.dt;
        s.totals.friction_loss += r.friction_loss;
        // the add-ons in the list's order
        const bool unbonded = mask != 0 && !bonded(a, b);
        p.add_force(b, r.force_on_b);
        p.add_force(a, -r.force_on_b);
        Vec3d ta = cross(k.lever_a, -r.force_on_b), tb = cross(k.lever_b, r.force_on_b);
        each_addon([&](auto i) {
            if (!unbonded || !addon_active(mask, i.value))
                return;
            const std::size_t c = addon_column(mask, i.value);
            double *h[3] = {&ct.column(c)[n], &ct.column(c + 1)[n], &ct.column(c + 2)[n]};
            const AddOnPair<double> pair{cp.ks, r.normal_force, p.radius[a], p.radius[b], p.mass[a], p.mass[b]};
            const AddOnResult<double> o =
                ContactAddOn<i.value>::pair(std::get<i.value>(s.addons), k, pair, Vec3d{*h[0], *h[1], *h[2]}, s.dt);
            *h[0] = o.history.x;
            *h[1] = o.history.y;
            *h[2] = o.history.z;
            ta -= o.moment_on_b;
            tb += o.moment_on_b;
            s.totals.contact_strain_energy += o.strain_energy;
            s.totals.addon_loss[i.value] += o.loss;
        });
        p.add_torque(b, tb);
        p.add_torque(a, ta);
    }
}

void ReferenceKernel::platen_forces(Scene &s) {
    ParticleStore &p = s.particles;
    const AddOnMask mask = s.active_addons();
    for (Platen &pl : s.platens) {
        const Vec3d origin = s.platen_position(pl);
        WallContactStore &next = next_wall_contacts_;
        if (!next.history.same_layout(pl.contacts.history))
            next = WallContactStore::like(pl.contacts);
        next.clear();
        std::size_t o = 0;
        pl.force_on_particles = Vec3d{};
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double gap = dot(p.position(i) - origin, pl.normal);
            if (gap >= p.radius[i])
                continue;
            while (o < pl.contacts.size() && pl.contacts.particle[o] < i)
                ++o;
            Vec3d history{};
            const bool had = o < pl.contacts.size() && pl.contacts.particle[o] == i;
            if (had)
                history = {pl.contacts.column(0)[o], pl.contacts.column(1)[o], pl.contacts.column(2)[o]};
            const PairKinematics<double> k =
                wall_kinematics(pl.normal, gap, pl.velocity, p.velocity(i), p.spin(i), p.radius[i]);
            const ContactParams<double> cp =
                ContactParams<double>::wall(s.material, p.radius[i], p.mass[i], pl.friction);
            const ContactResult<double> r = contact_law(k, cp, history, s.dt);
            next.push(static_cast<std::uint32_t>(i));
            next.column(0).back() = r.shear_spring.x;
            next.column(1).back() = r.shear_spring.y;
            next.column(2).back() = r.shear_spring.z;
            s.totals.contact_strain_energy += r.strain_energy;
            s.totals.viscous_loss += r.viscous_power * s.dt;
            s.totals.friction_loss += r.friction_loss;
            p.add_force(i, r.force_on_b);
            Vec3d torque = cross(k.lever_b, r.force_on_b);
            each_addon([&](auto a) {
                if (!addon_active(mask, a.value))
                    return;
                const std::size_t c = addon_column(mask, a.value);
                Vec3d h{};
                if (had)
                    h = {pl.contacts.column(c)[o], pl.contacts.column(c + 1)[o], pl.contacts.column(c + 2)[o]};
                const AddOnResult<double> add = ContactAddOn<a.value>::wall(
                    std::get<a.value>(s.addons), k, {cp.ks, r.normal_force, p.radius[i], p.mass[i]}, h, s.dt);
                next.column(c).back() = add.history.x;
                next.column(c + 1).back() = add.history.y;
                next.column(c + 2).back() = add.history.z;
                torque += add.moment_on_b;
                s.totals.contact_strain_energy += add.strain_energy;
                s.totals.addon_loss[a.value] += add.loss;
            });
            p.add_torque(i, torque);
            pl.force_on_particles += r.force_on_b;
        }
        std::swap(pl.contacts, next);
        pl.work += dot(pl.force_on_particles, pl.velocity) * s.dt;
    }
}

void ReferenceKernel::compute_forces(Scene &s, bool) {
    ParticleStore &p = s.particles;
    for (auto *a : {&p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz})
        std::fill(a->begin(), a->end(), 0.0);
    s.totals = StepTotals{};
    breaks_this_step_ = 0;
    start_step(s);
    detect_contacts(s);
    bond_forces(s);
    contact_forces(s);
    platen_forces(s);
    s.totals.breaks_this_step = breaks_this_step_;
    // a bond breaks once: it leaves the store with its break record (as in the fast kernel)
    remove_broken_bonds(s);
}

void ReferenceKernel::remove_broken_bonds(Scene &s) {
    if (breaks_this_step_ == 0)
        return;
    s.bonds.compact(bond_alive_);
}

StepReport ReferenceKernel::step(Scene &s, bool) {
    StepReport report;
    compute_forces(s);
    report.breaks = breaks_this_step_;
    report.motion = leapfrog_update(s.particles, s.gravity, s.dt, s.local_damping);
    s.totals.viscous_loss += report.motion.damping_loss;
    s.advance_clock();
    return report;
}

PhaseTimes ReferenceKernel::profile_step(Scene &s) {
    using clock = std::chrono::steady_clock;
    const auto seconds = [](clock::time_point a, clock::time_point b) {
        return std::chrono::duration<double>(b - a).count();
    };
    PhaseTimes t;
    ParticleStore &p = s.particles;
    const auto t0 = clock::now();
    for (auto *a : {&p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz})
        std::fill(a->begin(), a->end(), 0.0);
    s.totals = StepTotals{};
    breaks_this_step_ = 0;
    start_step(s);
    const auto t1 = clock::now();
    detect_contacts(s);
    const auto t2 = clock::now();
    bond_forces(s);
    const auto t3 = clock::now();
    contact_forces(s);
    const auto t4 = clock::now();
    platen_forces(s);
    s.totals.breaks_this_step = breaks_this_step_;
    const auto t5 = clock::now();
    s.totals.viscous_loss += leapfrog_update(s.particles, s.gravity, s.dt, s.local_damping).damping_loss;
    const auto t6 = clock::now();
    remove_broken_bonds(s);
    s.advance_clock();
    const auto t7 = clock::now();
    t.zero = seconds(t0, t1);
    t.rebuild = seconds(t1, t2);
    t.bonds = seconds(t2, t3);
    t.contacts = seconds(t3, t4);
    t.platens = seconds(t4, t5);
    t.integrate = seconds(t5, t6);
    t.topology = seconds(t6, t7);
    t.total = seconds(t0, t7);
    return t;
}

} // namespace aedem::reference
