// Specimen generator: count, diameter bounds, overlaps, reproducibility.
#include "core/cell_grid.hpp"
#include "core/specimen_generator.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

using namespace aedem;

namespace {
GeneratorSettings small() {
    GeneratorSettings g;
    g.box = {0.05, 0.05, 0.05};
    g.count = 360;
    g.seed = 11;
    return g;
}
} // namespace

TEST_CASE("generator: count, diameter bounds, no overlaps, inside the box") {
    const GeneratorSettings g = small();
    const GeneratedSpecimen s = generate_specimen(g);
    REQUIRE(s.x.size() == 360);
    const double shrink = s.report.shrink_factor;
    CHECK(shrink > 0.98); // a 5.7-diameter box jams early: its walls loosen the packing
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        const double d = 2 * s.radius[i] / shrink;
        CHECK(d >= 0.8 * 7e-3 * (1 - 1e-12));
        CHECK(d <= 1.2 * 7e-3 * (1 + 1e-12));
        for (double c : {s.x[i], s.y[i], s.z[i]}) {
            CHECK(c - s.radius[i] >= 0.0);
            CHECK(c + s.radius[i] <= 0.05);
        }
    }
    CHECK(s.report.largest_overlap <= 1e-12);
    for (std::size_t a = 0; a < s.x.size(); ++a)
        for (std::size_t b = a + 1; b < s.x.size(); ++b) {
            const double d =
                std::sqrt(std::pow(s.x[a] - s.x[b], 2) + std::pow(s.y[a] - s.y[b], 2) + std::pow(s.z[a] - s.z[b], 2));
            REQUIRE(d >= (s.radius[a] + s.radius[b]) * (1 - 1e-12));
        }
    // the packing is dense: bonded contacts give a mechanically connected network
    CHECK(s.contacts.size() > 3 * s.x.size() / 2); // coordination > 3: near jamming at this count
    MESSAGE("solid fraction " << s.report.solid_fraction << ", contacts/particle "
                              << 2.0 * s.contacts.size() / s.x.size() << ", relaxed overlap "
                              << s.report.largest_overlap_relaxed << ", " << s.report.seconds << " s");
}

TEST_CASE("generator: the same seed gives the same specimen, another seed another") {
    GeneratorSettings g = small();
    const GeneratedSpecimen a = generate_specimen(g), b = generate_specimen(g);
    CHECK(a.x == b.x);
    CHECK(a.radius == b.radius);
    CHECK(a.contacts == b.contacts);
    g.seed = 12;
    const GeneratedSpecimen c = generate_specimen(g);
    CHECK(a.x != c.x);
}

TEST_CASE("generator: solid fraction target and impossible fractions") {
    GeneratorSettings g = small();
    g.solid_fraction = 0.55;
    const GeneratedSpecimen s = generate_specimen(g);
    CHECK(s.report.solid_fraction > 0.5);
    CHECK(s.report.solid_fraction < 0.56);
    g.solid_fraction = 0.0;
    g.count = 510; // 0.75 of the box volume
    CHECK_THROWS_AS(generate_specimen(g), std::invalid_argument);
}

TEST_CASE("generator: truncated normal diameters") {
    GeneratorSettings g;
    g.count = 20000;
    const std::vector<double> d = draw_diameters(g, 3);
    double mean = 0.0;
    for (double v : d)
        mean += v;
    mean /= d.size();
    CHECK(*std::min_element(d.begin(), d.end()) >= 0.8 * 7e-3);
    CHECK(*std::max_element(d.begin(), d.end()) <= 1.2 * 7e-3);
    CHECK(std::abs(mean - 7e-3) < 0.01 * 7e-3);
}

#include "core/bond_factory.hpp"
#include "core/fabric.hpp"

TEST_CASE("generator: the bonded network is isotropic (fabric eigenvalues near 1/3)") {
    GeneratorSettings g;
    g.count = 3262;
    g.seed = 2013;
    const GeneratedSpecimen spec = generate_specimen(g);
    Scene s;
    s.particles.resize(spec.x.size());
    for (std::size_t i = 0; i < spec.x.size(); ++i) {
        s.particles.x[i] = spec.x[i];
        s.particles.y[i] = spec.y[i];
        s.particles.z[i] = spec.z[i];
        s.particles.set_sphere(i, spec.radius[i], 2500.0);
    }
    Random rng(1);
    bond_pairs(s, spec.contacts, BondRecipe{}, rng);
    const auto e = bond_fabric_eigenvalues(s);
    MESSAGE("paper-size packing: " << s.bonds.size() << " bonds, fabric eigenvalues " << e[0] << " " << e[1] << " "
                                   << e[2] << ", " << spec.report.seconds << " s");
    CHECK(std::abs(e[0] + e[1] + e[2] - 1.0) < 1e-12);
    CHECK(e[0] > 0.30);
    CHECK(e[2] < 0.37);
}

TEST_CASE("fabric: a chain along x is fully anisotropic") {
    Scene s;
    s.particles.resize(3);
    for (std::size_t i = 0; i < 3; ++i) {
        s.particles.x[i] = 0.002 * i;
        s.particles.set_sphere(i, 0.001, 2500.0);
    }
    Random rng(1);
    bond_pairs(s, {{0, 1}, {1, 2}}, BondRecipe{}, rng);
    const auto e = bond_fabric_eigenvalues(s);
    CHECK(std::abs(e[2] - 1.0) < 1e-12);
    CHECK(std::abs(e[0]) < 1e-12);
}

#include "core/random.hpp"

namespace {
// The fraction of uniform random points of the box inside the flattened cylinder, times the box's volume:
// a Monte Carlo volume, independent of the closed form.
double monte_carlo_volume(const SpecimenShape &shape, const Vec3d &box, std::uint64_t seed, int samples) {
    Random rng(seed);
    int inside = 0;
    Vec3d n;
    for (int k = 0; k < samples; ++k) {
        const Vec3d c{rng.uniform(0.0, box.x), rng.uniform(0.0, box.y), rng.uniform(0.0, box.z)};
        if (shape.outside(box, c, 0.0, n) <= 0.0)
            ++inside;
    }
    return static_cast<double>(inside) / samples * box.x * box.y * box.z;
}
} // namespace

TEST_CASE(
    "generator: cylinders and flattened discs: the volume's closed form, every sphere inside, the faces touched") {
    struct Case {
        SpecimenShape shape;
        Vec3d box;
    };
    // a core along z (50 x 100 mm) and a disc along y with flats at 0.985 D (loading arc 2 x 10 degrees)
    for (const Case &c :
         {Case{{SpecimenShape::Kind::cylinder, 2}, {0.05, 0.05, 0.1}},
          Case{{SpecimenShape::Kind::cylinder, 1}, {0.08, 0.04, 0.08 * std::cos(10.0 * std::numbers::pi / 180)}}}) {
        const double mc = monte_carlo_volume(c.shape, c.box, 3, 400000);
        CHECK(std::abs(c.shape.volume(c.box) / mc - 1.0) < 0.005);
        GeneratorSettings g;
        g.box = c.box;
        g.shape = c.shape;
        g.solid_fraction = 0.58;
        g.seed = 11;
        const GeneratedSpecimen s = generate_specimen(g);
        REQUIRE(s.x.size() > 100);
        const double big_r = 0.5 * c.shape.diameter(c.box);
        double reach_wall = 0.0, low = 1e9, high = -1e9;
        std::size_t on_flat = 0;
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            const Vec3d x{s.x[i], s.y[i], s.z[i]};
            const double r = s.radius[i];
            Vec3d n;
            CHECK(c.shape.outside(c.box, x, r, n) <= 1e-12 * big_r); // inside the curved wall
            for (int a = 0; a < 3; ++a) {
                const double v = a == 0 ? x.x : a == 1 ? x.y : x.z, lim = a == 0 ? c.box.x : a == 1 ? c.box.y : c.box.z;
                CHECK(v - r >= -1e-12);
                CHECK(v + r <= lim + 1e-12);
            }
            reach_wall = std::max(reach_wall, c.shape.outside(c.box, x, r, n) + big_r); // farthest reach from the axis
            low = std::min(low, x.z - r);
            high = std::max(high, x.z + r);
            if (c.shape.axis == 1 && x.z - r < 1e-3 * r)
                ++on_flat;
        }
        // packed against its walls: the outermost spheres touch the curved wall and the flat ends
        CHECK(reach_wall > (1.0 - 1e-3) * big_r);
        CHECK(low < 1e-3 * c.box.z);
        CHECK(high > (1.0 - 1e-3) * c.box.z);
        if (c.shape.axis == 1)
            CHECK(on_flat >= 4); // the flat carries several spheres, not one point
        CHECK(std::abs(s.report.solid_fraction - 0.58) < 0.02);
    }
}
