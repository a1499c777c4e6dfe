// A bonded pair at rest: with bonds.contact_rest = bonded_distance the contact
// is compressed from the bonded distance d0, so bond and contact springs
// engage together from a stress-free start; with radii it engages only once
// the gap d0 - (rA + rB) has closed. Unequal spheres, lambda 0.7, series
// contact reading: every stiffness differs, so a wrong reach or a wrong
// spring shows.
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "scene_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>

using namespace aedem;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double ra = 3.0e-3, rb = 4.5e-3, lambda = 0.7, E0 = 30e9;
constexpr double gap = 8e-6; // 0.11 % of rA + rB, as the packing leaves them
const double d0 = ra + rb + gap;
const double R = lambda * ra, kn_bond = E0 * pi * R * R / (ra + rb);
const double kn_contact = pi * E0 / 2.0 * ra * rb / (ra + rb); // series reading, by hand

Scene gapped_pair(bool at_rest, double tensile = 100e6) {
    Scene s = test::empty_scene(E0, 1.0); // restitution 1: no dashpots
    s.material.contact_reading = StiffnessReading::series;
    test::add_sphere(s, {0, 0, 0}, ra, Motion::fixed);
    test::add_sphere(s, {d0, 0, 0}, rb, Motion::driven);
    BondRecipe recipe;
    recipe.radius_ratio = lambda;
    add_bond(s, 0, 1, recipe, tensile, 100e6);
    finish_bonds(s);
    if (at_rest)
        rest_contacts_at_bonds(s);
    s.dt = 1e-8;
    return s;
}

using MakeKernel = std::function<std::unique_ptr<Kernel>(Scene &)>;

std::unique_ptr<Kernel> reference_kernel(Scene &) {
    return std::make_unique<reference::ReferenceKernel>();
}
std::unique_ptr<Kernel> fast_double(Scene &s) {
    return fast::make_fast_kernel(s);
}
std::unique_ptr<Kernel> fast_mixed(Scene &s) {
    fast::FastOptions o;
    o.mixed_precision = true;
    return fast::make_fast_kernel(s, o);
}

// The force on B with B compressed by u from d0.
double force_at(Scene &s, Kernel &k, double u) {
    s.particles.x[1] = d0 - u;
    k.compute_forces(s, true);
    return s.particles.fx[1];
}

} // namespace

TEST_CASE("bonded pair at rest: bond and contact engage together from d0; radii: the contact waits for the gap") {
    struct Variant {
        const char *name;
        MakeKernel make;
        double tolerance;
    };
    const Variant variants[] = {
        {"reference", reference_kernel, 1e-9}, {"fast double", fast_double, 1e-9}, {"fast mixed", fast_mixed, 2e-4}};
    for (const Variant &v : variants) {
        for (bool at_rest : {true, false}) {
            CAPTURE(v.name);
            CAPTURE(at_rest);
            Scene s = gapped_pair(at_rest);
            std::unique_ptr<Kernel> k = v.make(s);
            // stress-free at d0 in both readings (the contact is apart or at its rest)
            CHECK(std::abs(force_at(s, *k, 0.0)) < 1e-6 * kn_bond * gap);
            for (double u : {0.25 * gap, 0.5 * gap, 2.0 * gap, 3.0 * gap}) {
                CAPTURE(u);
                const double contact = at_rest ? kn_contact * u : kn_contact * std::max(0.0, u - gap);
                const double expected = kn_bond * u + contact;
                CHECK(std::abs(force_at(s, *k, u) - expected) <= v.tolerance * expected);
            }
            // the contact's stored energy is 1/2 kc u^2 from d0 (or from the touch)
            const double u = 2.0 * gap;
            force_at(s, *k, u);
            const double overlap = at_rest ? u : u - gap;
            CHECK(std::abs(s.totals.contact_strain_energy - 0.5 * kn_contact * overlap * overlap) <=
                  10 * v.tolerance * 0.5 * kn_contact * overlap * overlap);
        }
    }
}

TEST_CASE("bonded pair at rest: after the break the faces still close at d0") {
    for (const MakeKernel &make : {MakeKernel(reference_kernel), MakeKernel(fast_double)}) {
        Scene s = gapped_pair(true, 1e3); // weak: breaks on the first pull
        std::unique_ptr<Kernel> k = make(s);
        s.particles.x[1] = d0 + 1e-8;
        k->compute_forces(s, false);
        REQUIRE(s.breaks.size() == 1);
        REQUIRE(s.bonds.size() == 0);
        // apart beyond d0: no force; compressed by u from d0: the contact alone
        CHECK(force_at(s, *k, -1e-8) == 0.0);
        const double u = 0.5 * gap; // still short of touching by the radii
        CHECK(std::abs(force_at(s, *k, u) - kn_contact * u) < 1e-9 * kn_contact * u);
    }
}

TEST_CASE("bonded rest table: keyed by particle ids, so it survives reordering; max gap widens the search") {
    Scene s = gapped_pair(true);
    REQUIRE(s.bonded_rest.key.size() == 1);
    CHECK(std::abs(s.bonded_rest.max_gap - gap) < 1e-15);
    CHECK(s.bonded_rest.reach(1, 0, 1.0) == d0);  // either order
    CHECK(s.bonded_rest.reach(0, 2, 1.0) == 1.0); // not bonded: the radii sum given
    // a pair bonded while overlapping rests below rA + rB, and adds no search margin
    Scene o = test::empty_scene();
    test::add_sphere(o, {0, 0, 0}, ra);
    test::add_sphere(o, {ra + rb - gap, 0, 0}, rb);
    add_bond(o, 0, 1, BondRecipe{}, 100e6, 100e6);
    rest_contacts_at_bonds(o);
    CHECK(o.bonded_rest.max_gap == 0.0);
    CHECK(std::abs(o.bonded_rest.reach(0, 1, ra + rb) - (ra + rb - gap)) < 1e-15);
}

TEST_CASE("bonded pair at rest with dashpots: the contact applies them once it touches, the bond before, never both") {
    for (const MakeKernel &make : {MakeKernel(reference_kernel), MakeKernel(fast_double)}) {
        Scene s = gapped_pair(true);
        s.material.damping_ratio = damping_ratio_no_tension(0.5);
        const double v = -0.01; // B approaches A
        s.particles.vx[1] = v;
        const double ma = s.particles.mass[0], mb = s.particles.mass[1];
        const double m_eff = ma * mb / (ma + mb); // both held: the plain reduced mass
        const double zeta = s.material.damping_ratio;
        const double cn = 2 * zeta * std::sqrt(m_eff * kn_contact);
        std::unique_ptr<Kernel> k = make(s);
        // apart by a hair beyond d0: the bond alone, spring (stretched) and dashpot
        const double u_apart = -0.25 * gap;
        CHECK(std::abs(force_at(s, *k, u_apart) - (kn_bond * u_apart + cn * -v)) <= 1e-9 * cn * -v);
        // compressed, short of rA + rB: contact and bond springs, one dashpot (the contact's)
        const double u = 0.5 * gap;
        CHECK(std::abs(force_at(s, *k, u) - ((kn_bond + kn_contact) * u + cn * -v)) <=
              1e-9 * (kn_bond + kn_contact) * u);
    }
}

TEST_CASE("residual friction: a broken bond's faces slide at mu_face Fn, a pair never bonded at mu Fn") {
    constexpr double mu = 0.3, mu_face = 0.7, u = 1e-6, v = 1.0;
    for (const MakeKernel &make : {MakeKernel(reference_kernel), MakeKernel(fast_double), MakeKernel(fast_mixed)}) {
        Scene s = test::empty_scene(E0, 1.0); // restitution 1: no dashpots, Fn = kn u
        s.material.contact_reading = StiffnessReading::series;
        s.material.friction = mu;
        s.material.residual_friction = mu_face;
        // two pairs of unequal spheres compressed by u, B driven across the normal at v; the first bonded
        // by a weak bond that the shear breaks at once, the second never bonded
        for (double x0 : {0.0, 0.05}) {
            test::add_sphere(s, {x0, 0, 0}, ra, Motion::fixed);
            test::add_sphere(s, {x0 + ra + rb - u, 0, 0}, rb, Motion::driven, {0, v, 0});
        }
        BondRecipe recipe;
        recipe.radius_ratio = lambda;
        add_bond(s, 0, 1, recipe, 1e3, 1e3);
        finish_bonds(s);
        keep_bonded_faces(s);
        REQUIRE(s.bonded_rest.face_key.size() == 1);
        s.dt = 1e-8;
        std::unique_ptr<Kernel> k = make(s);
        INFO(k->name());
        // ks v dt a call: about 300 calls to reach 0.7 Fn; the compressed B is pushed along +x
        for (int n = 0; n < 1000; ++n)
            k->compute_forces(s, false);
        REQUIRE(s.bonds.size() == 0);
        const double fn = kn_contact * u;
        const double tolerance = k->name().find("mixed") != std::string::npos ? 1e-5 : 1e-9;
        CHECK(std::abs(s.particles.fx[1] - fn) <= tolerance * fn);
        CHECK(std::abs(s.particles.fx[3] - fn) <= tolerance * fn);
        CHECK(std::abs(std::abs(s.particles.fy[1]) - mu_face * fn) <= tolerance * fn);
        CHECK(std::abs(std::abs(s.particles.fy[3]) - mu * fn) <= tolerance * fn);
    }
}
