// Every optimised kernel variant against the reference kernel, one test body
// (as OpenMM tests its platforms): forces, torques and bond state on a bonded polydisperse packing
// under load, short runs up to the first break, and every specialisation in
// both precisions through damage and breaks.
#include "core/morton.hpp"
#include "core/specimen_generator.hpp"
#include "core/verlet_list.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "oracles/break_log_compare.hpp"
#include "oracles/pair_oracle.hpp"
#include "scene_helpers.hpp"

#include <doctest/doctest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

using namespace aedem;

namespace {

// A bonded pack squeezed by platens, with random velocities and spins, so
// that bonds, contacts (overlaps), dashpots and friction are all active.
Scene loaded_pack(double diameter_sd = 0.1) {
    GeneratorSettings g;
    g.box = {0.04, 0.04, 0.04};
    g.count = 200;
    g.seed = 21;
    g.diameter_sd_ratio = diameter_sd;
    const GeneratedSpecimen spec = generate_specimen(g);
    Scene s = test::empty_scene(30e9, 0.5);
    Random rng(4);
    for (std::size_t i = 0; i < spec.x.size(); ++i)
        test::add_sphere(s, {spec.x[i], spec.y[i], spec.z[i]}, spec.radius[i] * 1.0002, Motion::free,
                         {rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)},
                         {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)});
    bond_pairs(s, spec.contacts, BondRecipe{}, rng); // radii grown 0.2 %: bonded pairs overlap too
    finish_bonds(s);
    s.platens = {Platen{"bottom", {0, 0, 0}, {0, 0, 1}, {0, 0, 0.0}, 0.3, {}, {}, 0.0},
                 Platen{"top", {0, 0, 0.04}, {0, 0, -1}, {0, 0, -0.1}, 0.3, {}, {}, 0.0}};
    s.dt = 5e-8;
    return s;
}

struct Snapshot {
    std::map<std::uint32_t, std::array<double, 12>> particles; // by id: x, v, f, t
    std::map<std::uint32_t, std::array<double, 5>> bonds;      // by bond id: fn, fs, kappa
};

Snapshot snapshot(const Scene &s) {
    Snapshot out;
    const ParticleStore &p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
        out.particles[p.id[i]] = {p.x[i],  p.y[i],  p.z[i],  p.vx[i], p.vy[i], p.vz[i],
                                  p.fx[i], p.fy[i], p.fz[i], p.tx[i], p.ty[i], p.tz[i]};
    for (std::size_t b = 0; b < s.bonds.size(); ++b)
        out.bonds[s.bonds.id[b]] = {s.bonds.fn[b], s.bonds.fsx[b], s.bonds.fsy[b], s.bonds.fsz[b], s.bonds.kappa[b]};
    return out;
}

// Largest difference relative to the largest magnitude of each quantity.
double worst_difference(const Snapshot &a, const Snapshot &b, int particle_fields = 12) {
    REQUIRE(a.particles.size() == b.particles.size());
    REQUIRE(a.bonds.size() == b.bonds.size());
    double worst = 0.0;
    for (int q = 0; q < particle_fields; q += 3) {
        double scale = 0.0, diff = 0.0;
        for (const auto &[id, va] : a.particles) {
            const auto &vb = b.particles.at(id);
            for (int c = q; c < q + 3; ++c) {
                scale = std::max(scale, std::abs(va[c]));
                diff = std::max(diff, std::abs(va[c] - vb[c]));
            }
        }
        worst = std::max(worst, diff / scale);
    }
    for (int q = 0; q < 5; ++q) {
        double scale = 0.0, diff = 0.0;
        for (const auto &[id, va] : a.bonds) {
            const auto &vb = b.bonds.at(id);
            scale = std::max(scale, std::abs(va[q]));
            diff = std::max(diff, std::abs(va[q] - vb[q]));
        }
        if (scale > 0)
            worst = std::max(worst, diff / scale);
    }
    return worst;
}

// tolerance: of the largest relative difference of every quantity (round-off
// for double pair arithmetic; single-precision round-off carried for `steps`
// steps for mixed precision)
void check_against_reference(const fast::Features &features, const fast::FastOptions &options, int threads, int steps,
                             double tolerance = 1e-9) {
    Scene ref = loaded_pack(), opt = loaded_pack();
    reference::ReferenceKernel rk;
    omp_set_num_threads(threads);
    fast::FastOptions threaded = options;
    threaded.pairs_per_thread = 0; // a small pack on every thread asked for
    std::unique_ptr<Kernel> fk = fast::make_fast_kernel(opt, features, threaded);
    double e_ref = 0.0, e_opt = 0.0;
    std::array<double, 3> loss_ref{}, loss_opt{}; // viscous, friction, damage
    const auto add_losses = [](std::array<double, 3> &l, const Scene &s) {
        l[0] += s.totals.viscous_loss;
        l[1] += s.totals.friction_loss;
        l[2] += s.totals.damage_loss;
    };
    for (int n = 0; n < steps; ++n) {
        rk.step(ref, true);
        fk->step(opt, true);
        e_ref = ref.totals.bond_strain_energy + ref.totals.contact_strain_energy;
        e_opt = opt.totals.bond_strain_energy + opt.totals.contact_strain_energy;
        add_losses(loss_ref, ref);
        add_losses(loss_opt, opt);
    }
    rk.compute_forces(ref, true);
    fk->compute_forces(opt, true);
    REQUIRE(ref.breaks.size() == 0);
    REQUIRE(opt.breaks.size() == 0);
    const double worst = worst_difference(snapshot(ref), snapshot(opt));
    fk->sync_contacts(opt);
    MESSAGE(fk->name() << " threads " << threads << " reorder " << options.reorder << ": worst relative difference "
                       << worst << " after " << steps << " steps; contacts " << ref.contacts.size() << " vs "
                       << opt.contacts.size() << "; energy " << e_ref << " vs " << e_opt);
    CHECK(ref.contacts.size() > 50); // the test exercises contacts
    CHECK(ref.contacts.size() == opt.contacts.size());
    CHECK(worst < tolerance);
    CHECK(std::abs(e_ref - e_opt) <= tolerance * e_ref);
    MESSAGE("losses (viscous, friction, damage) reference " << loss_ref[0] << ", " << loss_ref[1] << ", " << loss_ref[2]
                                                            << "; fast " << loss_opt[0] << ", " << loss_opt[1] << ", "
                                                            << loss_opt[2]);
    for (int q = 0; q < 3; ++q) {
        if (options.energy_budget) {
            CHECK(std::abs(loss_ref[q] - loss_opt[q]) <= tolerance * (loss_ref[0] + loss_ref[1] + loss_ref[2]));
        } else {
            CHECK(loss_opt[q] == 0.0); // no budget asked for: nothing summed
        }
    }
    if (features.damping)
        CHECK(loss_ref[0] > 0.0);
    if (features.friction)
        CHECK(loss_ref[1] > 0.0);
    omp_set_num_threads(1);
}

} // namespace

TEST_CASE("fast kernel = reference: full feature set, 1 and 2 threads, with and without Morton order") {
    const fast::Features all{true, true, true, true};
    for (int threads : {1, 2})
        for (bool reorder : {false, true}) {
            fast::FastOptions o{0.1, reorder};
            o.energy_budget = reorder; // with and without the energy budget's losses
            check_against_reference(all, o, threads, 400);
        }
}

TEST_CASE("fast kernel, mixed precision = reference within single-precision round-off") {
    // Stated tolerance 2e-5 of each quantity's largest magnitude after 400
    // steps (float epsilon 6e-8; measured 0.7e-6 to 1.0e-6 here).
    for (int threads : {1, 2}) {
        fast::FastOptions o;
        o.mixed_precision = true;
        o.energy_budget = threads == 2;
        check_against_reference({true, true, true, true}, o, threads, 400, 2e-5);
    }
    fast::FastOptions tiny_skin{0.002, true};
    tiny_skin.mixed_precision = true;
    check_against_reference({true, true, true, true}, tiny_skin, 1, 400, 2e-5);
    Scene s = loaded_pack();
    fast::FastOptions o;
    o.mixed_precision = true;
    CHECK(fast::make_fast_kernel(s, o)->name() == "fast[bonds,rotation,friction,damping]-mixed");
}

TEST_CASE("fast kernel = reference: the Verlet list survives rebuilds (tiny skin)") {
    fast::FastOptions tiny_skin{0.002, true};
    tiny_skin.energy_budget = true;
    check_against_reference({true, true, true, true}, tiny_skin, 2, 400);
}

TEST_CASE("fast kernel: features are picked from the scene") {
    Scene s = loaded_pack();
    fast::Features f = fast::scene_features(s);
    CHECK(f.bonds);
    CHECK(f.rotation);
    CHECK(f.friction);
    CHECK(f.damping);
    s.bonds.resize(0);
    s.material.friction = 0.0;
    for (Platen &pl : s.platens)
        pl.friction = 0.0;
    s.material.damping_ratio = 0.0;
    f = fast::scene_features(s);
    CHECK(!f.bonds);
    CHECK(!f.rotation);
    CHECK(!f.friction);
    CHECK(!f.damping);
    CHECK(fast::make_fast_kernel(s)->name() == "fast[]");
}

TEST_CASE("fast kernel = reference: a frictionless, undamped, unbonded granular scene (no rotation)") {
    Scene ref = loaded_pack(), opt = loaded_pack();
    for (Scene *s : {&ref, &opt}) {
        s->bonds.resize(0);
        s->material.friction = 0.0;
        s->material.damping_ratio = 0.0;
        for (Platen &pl : s->platens)
            pl.friction = 0.0;
        s->breaks.reserve(0);
        for (std::size_t i = 0; i < s->particles.size(); ++i)
            s->particles.wx[i] = s->particles.wy[i] = s->particles.wz[i] = 0.0;
    }
    reference::ReferenceKernel rk;
    std::unique_ptr<Kernel> fk = fast::make_fast_kernel(opt);
    for (int n = 0; n < 400; ++n) {
        rk.step(ref, true);
        fk->step(opt, true);
    }
    // positions, velocities, forces; the reference's torques are round-off (lever parallel to force)
    const double worst = worst_difference(snapshot(ref), snapshot(opt), 9);
    MESSAGE(fk->name() << ": worst relative difference " << worst);
    CHECK(worst < 1e-9);
}

TEST_CASE("Verlet list: every touching pair is a candidate, as brute force finds them") {
    Scene s = loaded_pack(0.3);
    VerletList v(0.05 * 7e-3);
    v.build(s.particles, s.bonded_rest);
    PairList brute;
    test::find_pairs_brute_force(s.particles, 0.05 * 7e-3, brute);
    CHECK(v.pairs().i == AlignedVector<std::uint32_t>(brute.i.begin(), brute.i.end()));
    CHECK(v.pairs().j == AlignedVector<std::uint32_t>(brute.j.begin(), brute.j.end()));
    CHECK(!v.needs_rebuild(s.particles));
    s.particles.x[3] += 0.6 * v.skin();
    CHECK(v.needs_rebuild(s.particles));
}

TEST_CASE("Morton order: keys interleave bits, reordering keeps every particle and bond") {
    CHECK(morton_key(1, 0, 0) == 1);
    CHECK(morton_key(0, 1, 0) == 2);
    CHECK(morton_key(0, 0, 1) == 4);
    CHECK(morton_key(3, 3, 3) == 63);
    Scene s = loaded_pack();
    const Snapshot before = snapshot(s);
    const std::size_t bonds = s.bonds.size();
    std::vector<std::pair<std::uint32_t, std::uint32_t>> ends_before;
    for (std::size_t b = 0; b < bonds; ++b)
        ends_before.emplace_back(s.particles.id[s.bonds.i[b]], s.particles.id[s.bonds.j[b]]);
    std::map<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> by_bond;
    for (std::size_t b = 0; b < bonds; ++b)
        by_bond[s.bonds.id[b]] = ends_before[b];
    reorder_scene(s, morton_order(s.particles, 0.01));
    CHECK(worst_difference(before, snapshot(s)) == 0.0);
    for (std::size_t b = 0; b < bonds; ++b)
        CHECK(by_bond.at(s.bonds.id[b]) == std::make_pair(s.particles.id[s.bonds.i[b]], s.particles.id[s.bonds.j[b]]));
}

TEST_CASE("fast kernel, deterministic mode: = reference, and 1, 2 and 3 threads bitwise identical") {
    fast::FastOptions options;
    options.deterministic = true;
    options.chunks = 8;
    options.pairs_per_thread = 0;
    check_against_reference({true, true, true, true}, options, 2, 200);
    std::vector<Snapshot> runs;
    for (int threads : {1, 2, 3}) {
        Scene s = loaded_pack();
        omp_set_num_threads(threads);
        std::unique_ptr<Kernel> k = fast::make_fast_kernel(s, fast::Features{true, true, true, true}, options);
        for (int n = 0; n < 300; ++n)
            k->step(s, n % 50 == 0);
        runs.push_back(snapshot(s));
    }
    omp_set_num_threads(1);
    CHECK(worst_difference(runs[0], runs[1]) == 0.0);
    CHECK(worst_difference(runs[0], runs[2]) == 0.0);
}

TEST_CASE("fast kernel: a run whose thread count changes between steps is bitwise the run on fixed threads") {
    // The thread governor lowers and raises the count while a run goes; the
    // chunks are fixed when the kernel is made, so nothing may change. With
    // a small pack also on one thread by size (the default rule).
    for (std::size_t per : {std::size_t{0}, std::size_t{4096}}) {
        fast::FastOptions o;
        o.pairs_per_thread = per;
        omp_set_num_threads(2);
        Scene fixed = loaded_pack(), varied = loaded_pack();
        std::unique_ptr<Kernel> kf = fast::make_fast_kernel(fixed, fast::Features{true, true, true, true}, o);
        std::unique_ptr<Kernel> kv = fast::make_fast_kernel(varied, fast::Features{true, true, true, true}, o);
        for (int n = 0; n < 300; ++n) {
            omp_set_num_threads(2);
            kf->step(fixed, n % 50 == 0);
            omp_set_num_threads(n % 7 < 3 ? 1 : 2);
            kv->step(varied, n % 50 == 0);
        }
        omp_set_num_threads(1);
        CHECK(worst_difference(snapshot(fixed), snapshot(varied)) == 0.0);
        CHECK(fixed.breaks.size() == varied.breaks.size());
    }
}

namespace {

// Every specialisation the fast kernel can pick: bonds, friction and damping
// on or off, and rotation on or off where neither bonds nor friction need it.
std::vector<fast::Features> every_specialisation() {
    std::vector<fast::Features> out;
    for (bool bonds : {false, true})
        for (bool friction : {false, true})
            for (bool damping : {false, true}) {
                if (!bonds && !friction)
                    out.push_back({bonds, false, friction, damping});
                out.push_back({bonds, true, friction, damping});
                if (friction) // each set of contact add-ons: compiled with rotation and the shear spring
                    for (AddOnMask m = 1; m < (AddOnMask{1} << addon_count); ++m)
                        out.push_back({bonds, true, true, damping, m});
            }
    return out;
}

// A pack of unequal spheres (diameter sd 0.15 of the mean), bond disks of
// lambda = 0.7 and weak bonds (N(5 MPa, 1.5 MPa)), squeezed and shaken so that
// bonds damage and break within a few hundred steps; the scene has only what
// the specialisation handles (and, with friction, the series stiffness readings).
Scene breaking_pack(const fast::Features &f) {
    GeneratorSettings g;
    g.box = {0.04, 0.04, 0.04};
    g.count = 200;
    g.seed = 33;
    g.diameter_sd_ratio = 0.15;
    const GeneratedSpecimen spec = generate_specimen(g);
    Scene s = test::empty_scene(30e9, 0.5);
    // both stiffness readings: series where the scene has friction, pair elsewhere
    const StiffnessReading reading = f.friction ? StiffnessReading::series : StiffnessReading::pair;
    s.material.contact_reading = s.material.bond_reading = reading;
    // bonded contacts at rest where the scene has bonds and friction, with the radii shrunk so the bonded
    // pairs have gaps (the widened neighbour search); elsewhere grown, so bonded pairs overlap
    const bool at_rest = f.bonds && f.friction;
    // local damping where the scene rotates: forces and torques
    s.local_damping = f.rotation ? 0.3 : 0.0;
    Random rng(8);
    for (std::size_t i = 0; i < spec.x.size(); ++i) {
        const Vec3d spin =
            f.rotation ? Vec3d{rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50)} : Vec3d{};
        // a specimen at rest has no overlaps pushing bonded pairs apart: faster motion breaks its bonds instead
        const double v = at_rest ? 2.0 : 0.05;
        test::add_sphere(s, {spec.x[i], spec.y[i], spec.z[i]}, spec.radius[i] * (at_rest ? 0.9998 : 1.0002),
                         Motion::free, {rng.uniform(-v, v), rng.uniform(-v, v), rng.uniform(-v, v)}, spin);
    }
    if (f.bonds) {
        BondRecipe weak;
        weak.radius_ratio = 0.7;
        weak.tensile_mean = 5e6;
        weak.tensile_sd = 1.5e6;
        weak.shear_mean = 5e6;
        weak.shear_sd = 1.5e6;
        bond_pairs(s, spec.contacts, weak, rng);
    }
    finish_bonds(s);
    if (at_rest) {
        rest_contacts_at_bonds(s);
        REQUIRE(s.bonded_rest.max_gap > 0.0);
    }
    const double mu_platen = f.friction ? 0.3 : 0.0;
    s.material.friction = f.friction ? 0.5 : 0.0;
    // with bonds and friction, the broken bonds' faces slide with a friction of their own
    if (f.bonds && f.friction) {
        s.material.residual_friction = 0.8;
        keep_bonded_faces(s);
    }
    if (!f.damping)
        s.material.damping_ratio = 0.0;
    // A limit low enough that spinning spheres reach it, and a dashpot where the scene damps. The dashpot
    // switches off at the limit (the law's discontinuity, as sliding's for the shear dashpot): where single
    // precision decides the limit otherwise than double, the moment jumps by cr |w|. With this pack's spins
    // (50 rad/s) a ratio of 0.4 made that jump 9e-4 of the largest torque, 0.1 keeps it within the mixed tolerance.
    if (addon_active(f.addons, addon_index<RollingResistance>))
        s.addon<RollingResistance>() = RollingMaterial{0.05, 1.5, f.damping ? 0.1 : 0.0};
    // the twisting limit reached by the same spins, its dashpot kept small for the same reason
    if (addon_active(f.addons, addon_index<TwistingResistance>))
        s.addon<TwistingResistance>() = TwistingMaterial{0.05, 0.7, f.damping ? 0.1 : 0.0};
    s.platens = {Platen{"bottom", {0, 0, 0}, {0, 0, 1}, {0, 0, 0.0}, mu_platen, {}, {}, 0.0},
                 Platen{"top", {0, 0, 0.04}, {0, 0, -1}, {0, 0, -0.5}, mu_platen, {}, {}, 0.0}};
    s.dt = 5e-8;
    return s;
}

} // namespace

// Tolerances: double 1e-9 (round-off); mixed 2e-5 (single-precision round-off over 300 steps, as stated for
// the mixed kernel). Returns the number of specialisations held to the reference.
static int check_every_specialisation(bool mixed) {
    int specialisations = 0;
    for (const fast::Features &f : every_specialisation()) {
        {
            Scene ref = breaking_pack(f), opt = breaking_pack(f);
            // Local damping switches each force component by 2 alpha where the velocity changes sign, so
            // single-precision round-off in a velocity crossing zero becomes a force jump: the mixed kernel is
            // held to the reference without it (its closed form is tests/test_local_damping.cpp).
            if (mixed)
                ref.local_damping = opt.local_damping = 0.0;
            fast::FastOptions o;
            o.mixed_precision = mixed;
            o.energy_budget = true;
            o.pairs_per_thread = 0;
            omp_set_num_threads(2);
            std::unique_ptr<Kernel> fk = fast::make_fast_kernel(opt, f, o);
            reference::ReferenceKernel rk;
            std::size_t damaged = 0; // most bonds in softening at one time (intact, 1 < kappa <= alpha)
            std::array<double, addon_count> addon_ref{}, addon_opt{};
            for (int n = 0; n < 300; ++n) {
                rk.step(ref, n % 25 == 0);
                fk->step(opt, n % 25 == 0);
                for (std::size_t a = 0; a < addon_count; ++a) {
                    addon_ref[a] += ref.totals.addon_loss[a];
                    addon_opt[a] += opt.totals.addon_loss[a];
                }
                std::size_t now = 0;
                for (std::size_t b = 0; b < ref.bonds.size(); ++b)
                    now += ref.bonds.kappa[b] > 1.0 ? 1 : 0;
                damaged = std::max(damaged, now);
            }
            rk.compute_forces(ref, true);
            fk->compute_forces(opt, true);
            omp_set_num_threads(1);
            const double tolerance = mixed ? 2e-5 : 1e-9;
            INFO(fk->name());
            // the variant is the one asked for, and the scene exercises what it has
            CHECK(fk->name().find(f.bonds ? "bonds" : "[") != std::string::npos);
            each_addon([&](auto i) {
                const std::string name(ContactAddOn<i.value>::name);
                const double lr = addon_ref[i.value], lo = addon_opt[i.value];
                CHECK((fk->name().find(name + ",") != std::string::npos) == addon_active(f.addons, i.value));
                if (addon_active(f.addons, i.value)) {
                    MESSAGE(fk->name() << ": " << name << " loss " << lr << " vs " << lo);
                    CHECK(lr > 0.0); // the limit was reached
                    CHECK(std::abs(lr - lo) <= tolerance * lr);
                } else {
                    CHECK(lr == 0.0);
                    CHECK(lo == 0.0);
                }
            });
            if (f.bonds) {
                CHECK(ref.breaks.size() >= 20);
                CHECK(ref.bonds.size() > 0); // not everything broke: the survivors' states are compared too
                CHECK(damaged > 0);          // bonds went through the softening branch
            }
            test::check_same_breaks(ref.breaks, opt.breaks, tolerance);
            // torques only where the kernel integrates rotation (elsewhere the reference's are round-off)
            const double worst =
                worst_difference(snapshot(ref), snapshot(opt), f.rotation && (f.bonds || f.friction) ? 12 : 9);
            MESSAGE(fk->name() << ": " << ref.breaks.size() << " breaks, up to " << damaged
                               << " bonds softening at once, worst relative difference " << worst);
            CHECK(worst < tolerance);
            CHECK(std::abs(ref.totals.bond_strain_energy + ref.totals.contact_strain_energy -
                           opt.totals.bond_strain_energy - opt.totals.contact_strain_energy) <=
                  tolerance * (ref.totals.bond_strain_energy + ref.totals.contact_strain_energy));
            ++specialisations;
        }
    }
    return specialisations;
}

// The kernels there are, counted apart from every_specialisation: per damping choice, unbonded frictionless with
// and without rotation, bonded frictionless, and with friction each of the 2^n sets of add-ons, bonded or not.
constexpr int specialisation_count = 2 * (3 + 2 * (1 << addon_count));

// Two test cases, so that the sanitizer stage can run the double one alone (the mixed one instantiates the same
// code in float; .ci/sanitize says so).
TEST_CASE("fast kernel = reference through damage and breaks: every specialisation, double, 2 threads") {
    CHECK(check_every_specialisation(false) == specialisation_count);
}

TEST_CASE("fast kernel = reference through damage and breaks: every specialisation, mixed precision, 2 threads") {
    CHECK(check_every_specialisation(true) == specialisation_count);
}

TEST_CASE("fast kernel = reference: a frictional contact that parts and touches again starts from a zero spring, also "
          "after a restore") {
    // B (1.3 mm), pressed onto a fixed A (2 mm), slides and spins on it; mid-contact, with its
    // tangential spring loaded, B is lifted clear for ten steps (still a
    // Verlet candidate) and put back. Its second contact must start from a
    // zero spring, as the reference (contacts found afresh) has it, in the
    // kernel that stepped through the parting and in one restored from a
    // state saved during the first contact.
    const double ra = 2e-3, rb = 1.3e-3, reach = ra + rb, lift = 2e-6;
    const auto make = [&] {
        Scene s = test::empty_scene(30e9, 0.5);
        test::add_sphere(s, {0, 0, 0}, ra, Motion::fixed);
        test::add_sphere(s, {reach - 1e-7, 0, 0}, rb, Motion::free, {0.0, 0.05, 0.02}, {0, 20, 40});
        s.gravity = {-2e5, 0, 0}; // presses B onto A (about 5 N)
        s.dt = 2e-8;
        return s;
    };
    Scene ref = make(), opt = make(), restored;
    reference::ReferenceKernel rk;
    omp_set_num_threads(1);
    const fast::Features features{false, true, true, true};
    std::unique_ptr<Kernel> fk = fast::make_fast_kernel(opt, features, fast::FastOptions{});
    std::unique_ptr<Kernel> rfk;
    const auto b_of = [](const Scene &s) { return s.particles.id[0] == 1 ? std::size_t{0} : std::size_t{1}; };
    const auto move_b = [&](Scene &s, double along_normal) {
        ParticleStore &p = s.particles;
        const std::size_t b = b_of(s), a = 1 - b;
        const Vec3d d = p.position(b) - p.position(a);
        const Vec3d x = p.position(b) + d * (along_normal / norm(d));
        p.x[b] = x.x;
        p.y[b] = x.y;
        p.z[b] = x.z;
    };
    const auto touching = [&](const Scene &s) {
        const std::size_t b = b_of(s), a = 1 - b;
        return norm(s.particles.position(b) - s.particles.position(a)) < reach;
    };
    const auto force_of_b = [&](const Scene &s) {
        const std::size_t b = b_of(s);
        return std::array<double, 6>{s.particles.fx[b], s.particles.fy[b], s.particles.fz[b],
                                     s.particles.tx[b], s.particles.ty[b], s.particles.tz[b]};
    };
    int contacts = 0, steps_apart = 0;
    bool was_touching = false;
    double spring_at_lift = 0.0, largest_force = 0.0, worst = 0.0, worst_restored = 0.0;
    for (int n = 0; n < 100; ++n) {
        std::vector<Scene *> scenes{&ref, &opt};
        if (rfk)
            scenes.push_back(&restored);
        if (n == 50) {
            REQUIRE(ref.contacts.size() == 1);
            spring_at_lift =
                norm(Vec3d{ref.contacts.column(0)[0], ref.contacts.column(1)[0], ref.contacts.column(2)[0]});
            for (Scene *s : scenes)
                move_b(*s, lift);
        }
        if (n == 60)
            for (Scene *s : scenes)
                move_b(*s, -lift);
        rk.step(ref, false);
        fk->step(opt, false);
        if (rfk)
            rfk->step(restored, false);
        const bool now = touching(ref);
        REQUIRE(now == touching(opt));
        if (now && !was_touching)
            ++contacts;
        steps_apart += now ? 0 : 1;
        was_touching = now;
        if (n == 30) { // mid-contact: a loaded spring goes into the saved state
            restored = opt;
            rfk = fast::make_fast_kernel(restored, features, fast::FastOptions{});
            rfk->restore_state(restored, fk->save_state());
        }
        const auto fr = force_of_b(ref), fo = force_of_b(opt);
        const auto fq = rfk ? force_of_b(restored) : fr;
        for (int c = 0; c < 6; ++c) {
            largest_force = std::max(largest_force, std::abs(fr[c]));
            worst = std::max(worst, std::abs(fr[c] - fo[c]));
            worst_restored = std::max(worst_restored, std::abs(fr[c] - fq[c]));
        }
    }
    MESSAGE("contacts " << contacts << ", steps apart " << steps_apart << ", spring at the lift " << spring_at_lift
                        << " N, largest force " << largest_force << " N, worst difference " << worst
                        << " N, restored kernel " << worst_restored << " N");
    REQUIRE(contacts == 2);
    CHECK(steps_apart == 10);
    CHECK(touching(ref));                         // the second contact lasted to the end
    CHECK(spring_at_lift > 0.01 * largest_force); // the spring this test is about is there
    CHECK(worst <= 1e-9 * largest_force);
    CHECK(worst_restored <= 1e-9 * largest_force);
}
