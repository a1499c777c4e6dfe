#pragma once
// The benchmarks' generated specimens: bonded spheres of the paper's 7 mm on a
// jittered simple cubic lattice (n^3 spheres, each bonded to its 6
// neighbours), agitated by random velocities and spins so that bonds and
// contacts are loaded, with the paper's material, damage law and time step.
// Built directly: the packing generator is not what is measured and would
// take minutes at 10^6 spheres.
#include "app/scene_builder.hpp"
#include "core/bond_factory.hpp"
#include "core/random.hpp"
#include "io/case_spec.hpp"

#include <utility>
#include <vector>

namespace aedem {

inline const Scene &paper_material() {
    static const Scene s = build_scene(CaseSpec::load(AEDEM_SOURCE_DIR "/cases/ji2013_uniaxial.toml")).scene;
    return s;
}

inline Scene lattice(int n) {
    const Scene &paper = paper_material();
    Scene s;
    s.material = paper.material;
    s.damage = paper.damage;
    s.dt = paper.dt;
    const double d = 7e-3, r = 0.5 * d;
    Random rng(99);
    const std::size_t count = static_cast<std::size_t>(n) * n * n;
    s.particles.resize(count);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                const std::size_t q = (static_cast<std::size_t>(i) * n + j) * n + k;
                s.particles.x[q] = d * i + 0.005 * d * rng.uniform(-1, 1);
                s.particles.y[q] = d * j + 0.005 * d * rng.uniform(-1, 1);
                s.particles.z[q] = d * k + 0.005 * d * rng.uniform(-1, 1);
                s.particles.set_sphere(q, r * (1.0 + 0.01 * rng.uniform(-1, 1)), 2500.0);
            }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    pairs.reserve(3 * count);
    const auto at = [n](int i, int j, int k) {
        return static_cast<std::uint32_t>((static_cast<std::size_t>(i) * n + j) * n + k);
    };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                if (i + 1 < n)
                    pairs.emplace_back(at(i, j, k), at(i + 1, j, k));
                if (j + 1 < n)
                    pairs.emplace_back(at(i, j, k), at(i, j + 1, k));
                if (k + 1 < n)
                    pairs.emplace_back(at(i, j, k), at(i, j, k + 1));
            }
    bond_pairs(s, pairs, BondRecipe{}, rng);
    finish_bonds(s);
    // thermal agitation (0.01 m/s, 10 rad/s): bonds and touching contacts loaded in every direction, while the
    // lattice stays put (a squeezed free lattice would spring apart and rebuild its lists every few steps)
    for (std::size_t q = 0; q < count; ++q) {
        s.particles.vx[q] = 0.01 * rng.uniform(-1, 1);
        s.particles.vy[q] = 0.01 * rng.uniform(-1, 1);
        s.particles.vz[q] = 0.01 * rng.uniform(-1, 1);
        s.particles.wx[q] = 10.0 * rng.uniform(-1, 1);
        s.particles.wy[q] = 10.0 * rng.uniform(-1, 1);
        s.particles.wz[q] = 10.0 * rng.uniform(-1, 1);
    }
    return s;
}

} // namespace aedem
