#pragma once
// Strain measured inside the specimen, away from the platens' end restraint
// and from the free surfaces: a gauge along each axis is a pair of particle
// layers, one mean diameter thick, at a quarter and three quarters of the
// specimen's extent along that axis, within the middle half of the other two
// extents (a central measurement region, clear of the surface layer whose
// lower coordination makes it deform unlike the bulk). The layers' mean
// separation is followed during the test; particles are kept by id, so
// reordering does not matter.
#include "core/particles.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace aedem {

struct StrainGauges {
    int axis = 2; // the loading axis; gauges 0, 1, 2 measure along x, y, z
    // particle ids of the low and high layer of the gauge along each axis
    std::array<std::vector<std::uint32_t>, 3> low, high;
    std::array<double, 3> length{}; // the layers' mean separation when placed (m)
    bool valid() const {
        for (int k = 0; k < 3; ++k)
            if (low[static_cast<std::size_t>(k)].size() < min_layer ||
                high[static_cast<std::size_t>(k)].size() < min_layer || !(length[static_cast<std::size_t>(k)] > 0.0))
                return false;
        return true;
    }
    static constexpr std::size_t min_layer = 3;
};

// Gauges on the free particles' bounding box: a layer holds the particles
// whose centres lie within half a mean diameter of its plane. Too small a
// specimen gives gauges that are not valid().
StrainGauges place_strain_gauges(const ParticleStore &p, int axis = 2);

// Strain of each gauge now (compression positive, like the platen strain):
// (L0 - L) / L0, L the layers' mean separation.
std::array<double, 3> gauge_strains(const StrainGauges &g, const ParticleStore &p);

// The two lateral gauges' strains of `e` (gauge_strains) in axis order: loading along z, x then y.
inline std::array<double, 2> lateral_strains(const StrainGauges &g, const std::array<double, 3> &e) {
    const std::size_t a = static_cast<std::size_t>(g.axis), u = (a + 1) % 3, v = (a + 2) % 3;
    return {e[std::min(u, v)], e[std::max(u, v)]};
}

} // namespace aedem
