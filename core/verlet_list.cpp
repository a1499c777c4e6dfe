#include "core/verlet_list.hpp"

#include <algorithm>
#include <cmath>

namespace aedem {

double VerletList::max_displacement(const ParticleStore &p) const {
    if (!built_ || x0_.size() != p.size())
        return 1e300;
    const std::size_t n = p.size();
    double worst = 0.0;
#pragma omp simd reduction(max : worst)
    for (std::size_t i = 0; i < n; ++i) {
        const double dx = p.x[i] - x0_[i], dy = p.y[i] - y0_[i], dz = p.z[i] - z0_[i];
        const double d2 = dx * dx + dy * dy + dz * dz;
        worst = worst > d2 ? worst : d2;
    }
    return std::sqrt(worst);
}

bool VerletList::needs_rebuild(const ParticleStore &p) const {
    // `!(a <= b)` also rebuilds on NaN.
    return !(max_displacement(p) <= 0.5 * skin_);
}

void VerletList::build(const ParticleStore &p, const BondedRest &rest) {
    double r_max = 0.0;
    for (double r : p.radius)
        r_max = std::max(r_max, r);
    const double margin = skin_ + rest.max_gap;
    grid_.build(p, 2.0 * r_max + margin);
    grid_.find_pairs(p, margin, found_);
    carry_springs(pairs_, found_, p, rest, next_);
    std::swap(pairs_, next_);
    x0_ = p.x;
    y0_ = p.y;
    z0_ = p.z;
    built_ = true;
    ++builds_;
}

} // namespace aedem
