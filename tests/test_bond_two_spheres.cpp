// Two bonded spheres against the closed forms of model.md §4.
#include "kernels/reference/reference_kernel.hpp"
#include "scene_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

using namespace aedem;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double r = 3.5e-3, E0 = 30e9;
const double R = r, A = pi * R * R, I = pi * R * R * R * R / 4, J = pi * R * R * R * R / 2;
const double L = 2 * r, Kn = E0 * A / L, Ks = 0.4 * Kn;

double rel(double a, double b) {
    return std::abs(a - b) / std::abs(b);
}

// Independent statement of paper Fig. 2 (not DamageLaw): alpha 2, beta 0.2, eps_r 1.2.
double g_paper(double kappa) {
    if (kappa <= 1.0)
        return kappa;
    if (kappa <= 1.2)
        return 1.0 - 0.8 * (kappa - 1.0) / 0.2;
    return 0.2;
}

// The one tensile break of a bond of stiffness kn and disk area `area` pulled
// at `speed`: tensile mode, sigma just past alpha sigma_c (within two steps'
// stress increments), and the released energy of paper eq. 3 with
// D = 1 - beta / kappa: (1 - D) Fn^2 / (2 Kn).
void check_tensile_break(const Scene &s, double sigma_c, double kn, double area, double speed) {
    REQUIRE(s.breaks.size() == 1);
    const BreakRecord &b = s.breaks[0];
    CHECK(b.mode == BreakMode::tensile);
    const double step_sigma = kn * speed * s.dt / area;
    CHECK(b.sigma > 2.0 * sigma_c);
    CHECK(b.sigma < 2.0 * sigma_c + 2 * step_sigma);
    CHECK(s.bonds.size() == 0);
    const double fn = b.sigma * area;
    CHECK(rel(b.energy, 0.2 / (b.sigma / sigma_c) * fn * fn / (2 * kn)) < 1e-3);
}

} // namespace

TEST_CASE("bond: constants are the model.md §4 closed forms") {
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::driven);
    CHECK(rel(s.bonds.kn[0], Kn) < 1e-12);
    CHECK(rel(s.bonds.kn[0], pi * 2 * r * E0 / 4) < 1e-12); // equals pi Dp E0 / 4 for equal spheres
    CHECK(rel(s.bonds.ks[0], Ks) < 1e-12);
    CHECK(rel(s.bonds.k_twist[0], Ks * J / A) < 1e-12);
    CHECK(rel(s.bonds.k_bend[0], Kn * I / A) < 1e-12);
}

TEST_CASE("bond: normal stiffness under pull") {
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::driven);
    s.dt = 1e-8;
    s.particles.vx[1] = 1e-3; // pull B away
    reference::ReferenceKernel k;
    for (int n = 0; n < 10; ++n)
        k.step(s);
    k.compute_forces(s);
    const double u = s.particles.x[1] - 2 * r;
    CHECK(rel(s.particles.fx[1], -Kn * u) < 1e-9);
    CHECK(rel(s.particles.fx[0], Kn * u) < 1e-9);
}

TEST_CASE("bond: shear stiffness") {
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::driven);
    s.dt = 1e-8;
    s.particles.vy[1] = 1e-4;
    reference::ReferenceKernel k;
    for (int n = 0; n < 10; ++n)
        k.step(s);
    k.compute_forces(s); // the spring has seen 11 increments of v dt; B has moved 10
    const double u = 11 * 1e-4 * 1e-8;
    CHECK(rel(-s.bonds.fsy[0], Ks * u) < 1e-9);
    CHECK(rel(-s.particles.fy[1], Ks * u) < 1e-9);
}

TEST_CASE("bond: twisting stiffness") {
    Scene s = test::two_bonded_spheres(r, Motion::driven, Motion::driven);
    s.dt = 1e-8;
    s.particles.wx[1] = 0.5;
    s.particles.wx[0] = -0.5; // relative twist rate 1 rad/s about n
    reference::ReferenceKernel k;
    for (int n = 0; n < 10; ++n)
        k.step(s);
    const double theta = 10 * 1.0 * 1e-8;
    CHECK(rel(-s.bonds.mn[0], Ks * J / A * theta) < 1e-9);
    CHECK(rel(-s.particles.tx[1], Ks * J / A * theta) < 1e-9);
}

TEST_CASE("bond: bending stiffness") {
    Scene s = test::two_bonded_spheres(r, Motion::driven, Motion::driven);
    s.dt = 1e-8;
    // Opposite spins about z bend the bond without sliding its contact point.
    s.particles.wz[1] = 0.5;
    s.particles.wz[0] = -0.5;
    reference::ReferenceKernel k;
    for (int n = 0; n < 10; ++n)
        k.step(s);
    const double theta = 10 * 1.0 * 1e-8;
    CHECK(rel(-s.bonds.msz[0], Kn * I / A * theta) < 1e-9);
    CHECK(std::abs(s.bonds.fsy[0]) < 1e-9 * Kn * I / A * theta / r);
    CHECK(rel(-s.particles.tz[1], Kn * I / A * theta) < 1e-9);
}

TEST_CASE("bond: breaks in tension at the drawn strength, tensile mode, g(kappa) point by point") {
    const double sigma_c = 87.5e6, tau_c = 123e6;
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::driven, sigma_c, tau_c);
    s.dt = 1e-8;
    const double speed = 1e-2; // 1e-10 m per step against ~1e-7 m to eps_0: slow
    s.particles.vx[1] = speed;
    reference::ReferenceKernel k;
    int checked = 0;
    double worst = 0.0;
    for (int n = 0; n < 2000000 && s.breaks.size() == 0; ++n) {
        k.step(s);
        if (s.breaks.size() != 0)
            break;
        const double transmitted = -s.particles.fx[1] / A; // tensile stress the bond carries
        worst = std::max(worst, std::abs(transmitted / sigma_c - g_paper(s.bonds.kappa[0])));
        ++checked;
    }
    MESSAGE("tension: g(kappa) checked at " << checked << " steps, worst |error| " << worst);
    CHECK(checked > 1000);
    CHECK(worst < 1e-9);
    check_tensile_break(s, sigma_c, Kn, A, speed);
}

TEST_CASE("bond: breaks in shear at the drawn strength, shear mode, g(kappa) point by point") {
    const double sigma_c = 140e6, tau_c = 61e6;
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::driven, sigma_c, tau_c);
    s.dt = 1e-8;
    const double speed = 1e-2;
    s.particles.vy[1] = speed;
    reference::ReferenceKernel k;
    int checked = 0;
    double worst = 0.0;
    for (int n = 0; n < 4000000 && s.breaks.size() == 0; ++n) {
        const Vec3d before = s.particles.position(1) - s.particles.position(0);
        k.step(s);
        if (s.breaks.size() != 0)
            break;
        const Vec3d normal = before * (1.0 / norm(before));
        const Vec3d f = {s.particles.fx[1], s.particles.fy[1], s.particles.fz[1]};
        const Vec3d tangential = f - normal * dot(f, normal);
        worst = std::max(worst, std::abs(norm(tangential) / A / tau_c - g_paper(s.bonds.kappa[0])));
        ++checked;
    }
    MESSAGE("shear: g(kappa) checked at " << checked << " steps, worst |error| " << worst);
    CHECK(checked > 1000);
    CHECK(worst < 1e-9);
    REQUIRE(s.breaks.size() == 1);
    CHECK(s.breaks[0].mode == BreakMode::shear);
    CHECK(s.breaks[0].tau > 2.0 * tau_c);
    CHECK(s.breaks[0].tau < 2.0 * tau_c * (1 + 1e-4));
}

namespace {

// Unequal spheres and lambda != 1: the readings that coincide for equal
// spheres (R = lambda min r, L = rA + rB, Kn = E0 A / L against pi Dp E0 / 4)
// come apart here.
constexpr double ra = 3.0e-3, rb = 4.5e-3, lambda = 0.7;
const double R2 = lambda * ra, A2 = pi * R2 * R2, I2 = pi * R2 * R2 * R2 * R2 / 4, J2 = 2 * I2;
const double L2 = ra + rb, Kn2 = E0 * A2 / L2, Ks2 = 0.4 * Kn2;

Scene unequal_pair(Motion a, Motion b, double sigma_c = 100e6, double tau_c = 100e6) {
    return test::bonded_pair(ra, rb, lambda, {1, 0, 0}, a, b, sigma_c, tau_c);
}

} // namespace

TEST_CASE("bond, unequal spheres and lambda 0.7: constants are the closed forms, not the equal-sphere shortcut") {
    const Scene s = unequal_pair(Motion::fixed, Motion::driven);
    CHECK(rel(s.bonds.disk_radius[0], R2) < 1e-12);
    CHECK(rel(s.bonds.kn[0], Kn2) < 1e-12);
    CHECK(rel(s.bonds.kn[0], pi * (ra + rb) * E0 / 4) > 0.5); // the shortcut is far off here
    CHECK(rel(s.bonds.ks[0], Ks2) < 1e-12);
    CHECK(rel(s.bonds.k_twist[0], Ks2 * J2 / A2) < 1e-12);
    CHECK(rel(s.bonds.k_bend[0], Kn2 * I2 / A2) < 1e-12);
    CHECK(rel(s.bonds.rest_distance[0], ra + rb) < 1e-12);
}

TEST_CASE("bond, unequal spheres and lambda 0.7: pull and twist follow Kn and Ks J / A") {
    Scene s = unequal_pair(Motion::fixed, Motion::driven);
    s.particles.vx[1] = 1e-3;
    s.particles.wx[1] = 1.0; // twist about the bond axis
    reference::ReferenceKernel k;
    for (int n = 0; n < 10; ++n)
        k.step(s);
    k.compute_forces(s);
    const double u = s.particles.x[1] - (ra + rb);
    CHECK(rel(s.particles.fx[1], -Kn2 * u) < 1e-9);
    const double theta = 11 * 1.0 * 1e-8; // the last force evaluation adds an 11th increment
    CHECK(rel(-s.bonds.mn[0], Ks2 * J2 / A2 * theta) < 1e-9);
}

TEST_CASE("bond, unequal spheres and lambda 0.7: breaks in tension at alpha sigma_c over the disk area") {
    const double sigma_c = 64e6;
    Scene s = unequal_pair(Motion::fixed, Motion::driven, sigma_c, 200e6);
    const double speed = 1e-2;
    s.particles.vx[1] = speed;
    reference::ReferenceKernel k;
    for (int n = 0; n < 2000000 && s.breaks.size() == 0; ++n)
        k.step(s);
    check_tensile_break(s, sigma_c, Kn2, A2, speed);
    // the break lies midway across the gap u = Fn / Kn that the pull opened beyond A's surface
    const double u = s.breaks[0].sigma * A2 / Kn2;
    CHECK(std::abs(s.breaks[0].x - (ra + 0.5 * u)) < 1e-6 * ra);
}

TEST_CASE("bond stiffness reading series, unequal spheres and lambda 0.7: Kn = E0 A / (DA + DB)") {
    Scene s = test::empty_scene();
    s.material.bond_reading = StiffnessReading::series;
    test::add_sphere(s, {0, 0, 0}, ra, Motion::fixed);
    test::add_sphere(s, {ra + rb, 0, 0}, rb, Motion::driven);
    BondRecipe recipe;
    recipe.radius_ratio = lambda;
    add_bond(s, 0, 1, recipe, 100e6, 100e6);
    finish_bonds(s);
    const double kn_series = E0 * A2 / (2 * ra + 2 * rb);
    CHECK(rel(s.bonds.kn[0], kn_series) < 1e-12);
    CHECK(rel(s.bonds.kn[0], 0.5 * Kn2) < 1e-12); // half the pair reading, whatever the radii
    CHECK(rel(s.bonds.k_bend[0], kn_series * I2 / A2) < 1e-12);
    s.dt = 1e-8;
    s.particles.vx[1] = 1e-3;
    reference::ReferenceKernel k;
    for (int n = 0; n < 10; ++n)
        k.step(s);
    k.compute_forces(s);
    CHECK(rel(s.particles.fx[1], -kn_series * (s.particles.x[1] - (ra + rb))) < 1e-9);
}
