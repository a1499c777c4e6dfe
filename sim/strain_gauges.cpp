#include "sim/strain_gauges.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aedem {

namespace {

double coordinate(const ParticleStore &p, std::size_t i, int a) {
    return a == 0 ? p.x[i] : a == 1 ? p.y[i] : p.z[i];
}

bool is_free(const ParticleStore &p, std::size_t i) {
    return p.motion[i] == static_cast<std::uint8_t>(Motion::free);
}

// Mean coordinate along `axis` of the low and the high layer of each gauge, by one pass over the particles.
std::array<std::array<double, 2>, 3> layer_means(const StrainGauges &g, const ParticleStore &p) {
    std::uint32_t max_id = 0;
    for (std::size_t k = 0; k < 3; ++k)
        for (const auto *layer : {&g.low[k], &g.high[k]})
            for (std::uint32_t id : *layer)
                max_id = std::max(max_id, id);
    // bit 2k: in gauge k's low layer, bit 2k + 1: in its high layer
    std::vector<std::uint8_t> member(static_cast<std::size_t>(max_id) + 1, 0);
    for (std::size_t k = 0; k < 3; ++k) {
        for (std::uint32_t id : g.low[k])
            member[id] |= static_cast<std::uint8_t>(1u << (2 * k));
        for (std::uint32_t id : g.high[k])
            member[id] |= static_cast<std::uint8_t>(2u << (2 * k));
    }
    std::array<std::array<double, 2>, 3> sum{}, count{};
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.id[i] > max_id)
            continue;
        const std::uint8_t m = member[p.id[i]];
        if (m == 0)
            continue;
        for (std::size_t k = 0; k < 3; ++k)
            for (std::size_t side = 0; side < 2; ++side)
                if (m & (1u << (2 * k + side))) {
                    sum[k][side] += coordinate(p, i, static_cast<int>(k));
                    count[k][side] += 1.0;
                }
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::array<std::array<double, 2>, 3> mean{};
    for (std::size_t k = 0; k < 3; ++k)
        for (std::size_t side = 0; side < 2; ++side)
            mean[k][side] = count[k][side] > 0 ? sum[k][side] / count[k][side] : nan;
    return mean;
}

} // namespace

StrainGauges place_strain_gauges(const ParticleStore &p, int axis) {
    StrainGauges g;
    g.axis = axis;
    double lo[3], hi[3], dsum = 0.0, n = 0.0;
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::numeric_limits<double>::infinity();
        hi[a] = -lo[a];
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!is_free(p, i))
            continue;
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], coordinate(p, i, a) - p.radius[i]);
            hi[a] = std::max(hi[a], coordinate(p, i, a) + p.radius[i]);
        }
        dsum += 2.0 * p.radius[i];
        n += 1.0;
    }
    if (n == 0.0)
        return g;
    const double d = dsum / n;
    const auto at = [&](int b, double f) { return lo[b] + f * (hi[b] - lo[b]); };
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!is_free(p, i))
            continue;
        for (int a = 0; a < 3; ++a) {
            // the central column along a: the middle half of the other two extents
            bool central = true;
            for (int b = 0; b < 3; ++b) {
                const double c = coordinate(p, i, b);
                if (b != a)
                    central = central && c >= at(b, 0.25) && c <= at(b, 0.75);
            }
            if (!central)
                continue;
            const std::size_t k = static_cast<std::size_t>(a);
            const double c = coordinate(p, i, a);
            if (std::abs(c - at(a, 0.25)) <= 0.5 * d)
                g.low[k].push_back(p.id[i]);
            if (std::abs(c - at(a, 0.75)) <= 0.5 * d)
                g.high[k].push_back(p.id[i]);
        }
    }
    const auto mean = layer_means(g, p);
    for (std::size_t k = 0; k < 3; ++k)
        g.length[k] = mean[k][1] - mean[k][0];
    return g;
}

std::array<double, 3> gauge_strains(const StrainGauges &g, const ParticleStore &p) {
    const auto mean = layer_means(g, p);
    std::array<double, 3> e{};
    for (std::size_t k = 0; k < 3; ++k)
        e[k] = (g.length[k] - (mean[k][1] - mean[k][0])) / g.length[k];
    return e;
}

} // namespace aedem
