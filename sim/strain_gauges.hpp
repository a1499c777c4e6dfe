#pragma once
// Strain measured on the specimen itself, as a laboratory measures it with
// gauges at mid-height, away from the platens' end restraint: each gauge is
// a pair of particle layers whose mean separation is followed during the
// test. The axial gauge's layers lie at a quarter and three quarters of the
// height; each lateral gauge's layers are the surface particles of two
// opposite side faces in the middle half of the face's height and width,
// clear of the specimen's edges (whose corners deform unlike the rest).
// Particles are kept by id, so reordering does not matter.
#include "core/particles.hpp"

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
            if (low[static_cast<std::size_t>(k)].size() < min_layer || high[static_cast<std::size_t>(k)].size() < min_layer ||
                !(length[static_cast<std::size_t>(k)] > 0.0))
                return false;
        return true;
    }
    static constexpr std::size_t min_layer = 3;
};

// Gauges on the free particles' bounding box. The layers are one mean
// diameter thick: a lateral layer holds the particles whose surface lies
// within half a mean diameter of the side face; an axial layer the particles
// whose centres lie within half a mean diameter of its height. Too small a
// specimen gives gauges that are not valid().
StrainGauges place_strain_gauges(const ParticleStore &p, int axis = 2);

// Strain of each gauge now (compression positive, like the platen strain):
// (L0 - L) / L0, L the layers' mean separation.
std::array<double, 3> gauge_strains(const StrainGauges &g, const ParticleStore &p);

} // namespace aedem
