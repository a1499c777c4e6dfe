// Cell-grid contact detection against the O(N^2) oracle.
#include "core/cell_grid.hpp"
#include "core/particles.hpp"
#include "core/random.hpp"
#include "oracles/pair_oracle.hpp"

#include <doctest/doctest.h>

using namespace aedem;

TEST_CASE("cells: same pairs as brute force on random polydisperse packings") {
    for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
        Random rng(seed);
        ParticleStore p;
        const std::size_t n = 600;
        p.resize(n);
        const double spread = seed == 4 ? 10.0 : 2.0; // 1:10 polydispersity in the last one
        for (std::size_t i = 0; i < n; ++i) {
            p.x[i] = rng.uniform(0, 0.05);
            p.y[i] = rng.uniform(0, 0.05);
            p.z[i] = rng.uniform(0, seed == 3 ? 0.5 : 0.05); // elongated box
            p.radius[i] = 1e-3 * rng.uniform(1.0, spread);
        }
        if (seed == 2)
            p.x[0] = 1e3; // one particle far away
        for (double margin : {0.0, 5e-4}) {
            CellGrid grid;
            double r_max = 0;
            for (double r : p.radius)
                r_max = std::max(r_max, r);
            grid.build(p, 2 * r_max + margin);
            PairList cells, brute;
            grid.find_pairs(p, margin, cells);
            test::find_pairs_brute_force(p, margin, brute);
            CHECK(cells.i == brute.i);
            CHECK(cells.j == brute.j);
            CHECK(brute.size() > 0);
        }
    }
}
