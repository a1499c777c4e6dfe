// The specimen's strain gauges: the Poisson ratio of a bonded face-centred
// cubic lattice loaded along a cube axis against its closed form, and the
// gauges' layers and strains on a hand-placed block.
#include "core/bond_factory.hpp"
#include "core/critical_timestep.hpp"
#include "core/random.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "scene_helpers.hpp"
#include "sim/simulation.hpp"
#include "sim/strain_gauges.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace aedem;

namespace {

struct Samples final : LoopObserver {
    std::vector<double> strain, stress, axial, lateral, volumetric;
    void sample(const Scene &, const Observables &o) override {
        strain.push_back(o.strain);
        stress.push_back(o.stress_top);
        axial.push_back(o.gauge_axial_strain);
        lateral.push_back(0.5 * (o.lateral_strain_x + o.lateral_strain_y));
        volumetric.push_back(o.volumetric_strain);
    }
};

// between frictionless platens, or held by rigid end layers (the grips: the
// bottom fixed, the top driven) which pull or push
enum class Load { compression, tension, grip_compression };

// Bonded FCC lattice of `cells` cubic cells a side (every lattice point of the
// closed cube), neighbours bonded across a gap of 5e-4 of their diameter so
// that no contact ever touches: the bonds' springs alone carry the load.
// Loaded along z between frictionless platens, or pulled by its end layers
// (bottom fixed, top driven), slowly, with local damping.
Samples load_fcc(int cells, double ks_over_kn, Load load = Load::compression) {
    const double r = 1e-3, a = 2.0 * std::sqrt(2.0) * r * (1.0 + 5e-4), h = 0.5 * a;
    Scene s = test::empty_scene(30e9, 0.5);
    s.material.ks_over_kn = ks_over_kn;
    s.material.friction = 0.0;
    s.local_damping = 0.7;
    for (int i = 0; i <= 2 * cells; ++i)
        for (int j = 0; j <= 2 * cells; ++j)
            for (int k = 0; k <= 2 * cells; ++k)
                if ((i + j + k) % 2 == 0)
                    test::add_sphere(s, {i * h, j * h, k * h}, r);
    Random rng(1);
    BondRecipe recipe;
    recipe.radius_ratio = 0.7;
    bond_touching_pairs(s, 1e-3, recipe, rng);
    finish_bonds(s);
    const double top = 2 * cells * h + r;
    const double height = top + r, speed = 0.01;
    LoadFrame frame{1, 0, height, height * height, {}, {-1, -1, -1, -1}};
    if (load == Load::compression) {
        s.platens = {Platen{"bottom", {0, 0, -r}, {0, 0, 1}, {0, 0, 0}, 0.0, {}, {}, 0.0},
                     Platen{"top", {0, 0, top}, {0, 0, -1}, {0, 0, -speed}, 0.0, {}, {}, 0.0}};
    } else {
        ParticleStore &p = s.particles;
        for (std::size_t i = 0; i < p.size(); ++i) { // the end layers of lattice sites
            if (p.z[i] > 0.5 * h && p.z[i] < top - r - 0.5 * h)
                continue;
            p.motion[i] = static_cast<std::uint8_t>(p.z[i] < 0.5 * h ? Motion::fixed : Motion::driven);
            p.vz[i] = p.z[i] < 0.5 * h ? 0.0 : load == Load::tension ? speed : -speed;
            p.refresh_inverse(i);
        }
        frame.top = frame.bottom = -1;
        frame.tension = true;
        frame.grip_velocity = load == Load::tension ? speed : -speed; // negative: the grips push
    }
    frame.gauges = place_strain_gauges(s.particles);
    REQUIRE(frame.gauges.valid());
    s.dt = 0.2 * estimate_critical_timestep(s).dt_critical;
    std::unique_ptr<Kernel> kernel = fast::make_fast_kernel(s, fast::FastOptions{});
    LoopSettings settings;
    settings.total_steps = static_cast<std::int64_t>(2e-4 * height / speed / s.dt); // to a strain of 2e-4
    settings.samples = Schedule::steps(settings.total_steps / 40);
    LoopState state;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
        state.energy.initial += s.particles.kinetic_energy(i); // the grip's
    Samples out;
    const LoopOutcome end = run_loop(s, *kernel, frame, settings, 1.0, state, out);
    INFO(end.why);
    REQUIRE(end.end == LoopEnd::completed);
    REQUIRE(s.breaks.size() == 0);
    REQUIRE(s.contacts.size() == 0);
    return out;
}

} // namespace

TEST_CASE("strain gauges: the Poisson ratio of a bonded FCC lattice along a cube axis is (kn - ks) / (3 kn + ks)") {
    // Every particle of a Bravais lattice sits at a centre of symmetry, so a
    // homogeneous strain is in equilibrium: sigma = (1/V) sum f (x) l with
    // f = kn (n.e n) l + ks (e l - (n.e n) l) over the twelve neighbours gives
    // sigma_xx = (kn - ks)(2 e_xx + e_yy + e_zz) + 4 ks e_xx (over a), and
    // sigma_xx = sigma_yy = 0 the ratio above (1/3 without shear springs, 0
    // with ks = kn). The gauges lie inside, clear of the edges and faces
    // whose own deformation a finite block adds (within 2 % at five cells).
    for (const double ratio : {0.1, 0.4}) {
        const Samples out = load_fcc(5, ratio);
        const GaugeReadings g = read_gauges(out.strain, out.stress, out.axial, out.lateral, out.volumetric);
        const double expected = (1.0 - ratio) / (3.0 + ratio);
        INFO("ks/kn = " << ratio << ": measured " << g.poisson_ratio << ", closed form " << expected);
        CHECK(std::abs(g.poisson_ratio - expected) < 0.02 * expected);
        CHECK(std::isnan(g.dilatancy_strain)); // an elastic lattice only compacts
        // the volumetric strain is the three gauges' sum, compaction positive: (1 - 2 nu) e_axial
        const double v = (1.0 - 2.0 * expected) * out.axial.back();
        CHECK(std::abs(out.volumetric.back() - v) < 0.05 * v);
    }
}

TEST_CASE("direct tension: a bonded FCC lattice pulled by its grips deforms as when pushed by them") {
    // linear springs and no contact touching: tension is compression reversed, for the same rigid end
    // layers (which hold the ends' width, so nu is below the free lattice's (kn - ks) / (3 kn + ks))
    const double ratio = 0.4;
    const Samples pulled = load_fcc(5, ratio, Load::tension), pushed = load_fcc(5, ratio, Load::grip_compression);
    const GaugeReadings t =
        read_gauges(pulled.strain, pulled.stress, pulled.axial, pulled.lateral, pulled.volumetric, true);
    // the grips' strain and stress are elongation and tension: pushing makes both negative
    std::vector<double> shortening, compression;
    for (double e : pushed.strain)
        shortening.push_back(-e);
    for (double v : pushed.stress)
        compression.push_back(-v);
    const GaugeReadings c = read_gauges(shortening, compression, pushed.axial, pushed.lateral, pushed.volumetric);
    INFO("pulled: nu " << t.poisson_ratio << ", E " << t.modulus << "; pushed: nu " << c.poisson_ratio << ", E "
                       << c.modulus);
    REQUIRE(pulled.strain.back() > 0.0);
    CHECK(pulled.stress.back() > 0.0);  // a tension
    CHECK(pulled.axial.back() < 0.0);   // an elongation, compression positive
    CHECK(pulled.lateral.back() > 0.0); // a contraction
    CHECK(std::abs(t.poisson_ratio / c.poisson_ratio - 1.0) < 0.01);
    CHECK(std::abs(t.modulus / c.modulus - 1.0) < 0.01);
    // the grips' secant: tension over elongation as compression over shortening
    const double secant_t = pulled.stress.back() / pulled.strain.back(),
                 secant_c = pushed.stress.back() / pushed.strain.back();
    CHECK(std::abs(secant_t / secant_c - 1.0) < 0.01);
    const double free_lattice = (1.0 - ratio) / (3.0 + ratio);
    CHECK(t.poisson_ratio < free_lattice);
}

TEST_CASE("strain gauges: layers at a quarter and three quarters of each extent, inside the central region") {
    // a block of spheres 5 x 5 across and 7 high (centres at odd mm): along
    // x the layers are the columns x = 3 and 7 mm within y, z of the middle
    // half; a move of the x = 7 mm layer by u gives -u / L0
    Scene s = test::empty_scene();
    const double r = 1e-3;
    test::add_block(s, 5, 5, 7, r);
    // a fixed sphere is no part of the specimen's gauges
    test::add_sphere(s, {0.05, 0.05, 0.05}, r, Motion::fixed);
    const StrainGauges g = place_strain_gauges(s.particles);
    REQUIRE(g.valid());
    // x: y in [2.5, 7.5] mm (3, 5, 7), z in [3.5, 10.5] mm (5, 7, 9)
    CHECK(g.low[0].size() == 9);
    CHECK(g.high[0].size() == 9);
    CHECK(std::abs(g.length[0] - 4e-3) < 1e-15);
    // z: x, y in [2.5, 7.5] mm, the rows at z = 3 and 11 mm (within r of 3.5 and 10.5 mm)
    CHECK(g.low[2].size() == 9);
    CHECK(g.high[2].size() == 9);
    CHECK(std::abs(g.length[2] - 8e-3) < 1e-15);
    const double u = 1e-5;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
        if (s.particles.x[i] > 5e-3 && s.particles.x[i] < 0.02)
            s.particles.x[i] += u;
    // reorder: the gauges follow ids
    for (auto *a : {&s.particles.x, &s.particles.y, &s.particles.z, &s.particles.radius})
        std::reverse(a->begin(), a->end());
    std::reverse(s.particles.id.begin(), s.particles.id.end());
    std::reverse(s.particles.motion.begin(), s.particles.motion.end());
    const std::array<double, 3> e = gauge_strains(g, s.particles);
    CHECK(std::abs(e[0] + u / 4e-3) < 1e-9 * u / 4e-3);
    CHECK(std::abs(e[1]) < 1e-12);
    CHECK(std::abs(e[2]) < 1e-12);
}
