#pragma once
// O(N^2) oracle for the neighbour searches: every pair (a < b) whose gap is
// below `margin`, in (a, b) order, as the cell grid and the Verlet list must find them.
#include "core/cell_grid.hpp"
#include "core/particles.hpp"

namespace aedem::test {

inline void find_pairs_brute_force(const ParticleStore &p, double margin, PairList &out) {
    out.clear();
    for (std::size_t a = 0; a < p.size(); ++a)
        for (std::size_t b = a + 1; b < p.size(); ++b) {
            const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a], dz = p.z[b] - p.z[a];
            const double reach = p.radius[a] + p.radius[b] + margin;
            if (dx * dx + dy * dy + dz * dz < reach * reach) {
                out.i.push_back(static_cast<std::uint32_t>(a));
                out.j.push_back(static_cast<std::uint32_t>(b));
            }
        }
}

} // namespace aedem::test
