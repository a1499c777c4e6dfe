#include "sim/softening_recorder.hpp"

#include <algorithm>

namespace aedem {

SofteningRecorder::SofteningRecorder(const BondStore &b) {
    std::uint32_t largest = 0;
    for (std::size_t k = 0; k < b.size(); ++k)
        largest = std::max(largest, b.id[k]);
    seen_.assign(b.size() ? static_cast<std::size_t>(largest) + 1 : 0, 0);
    for (std::size_t k = 0; k < b.size(); ++k)
        seen_[b.id[k]] = b.kappa[k] > 1.0 ? 1 : 0;
}

const std::vector<SofteningOnset> &SofteningRecorder::scan(const Scene &s) {
    found_.clear();
    const BondStore &b = s.bonds;
    const ParticleStore &p = s.particles;
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (!(b.kappa[k] > 1.0))
            continue;
        const std::uint32_t id = b.id[k];
        if (id >= seen_.size())
            seen_.resize(static_cast<std::size_t>(id) + 1, 0);
        if (seen_[id])
            continue;
        seen_[id] = 1;
        const std::size_t i = b.i[k], j = b.j[k];
        found_.push_back({s.step, s.time, id, p.id[i], p.id[j], 0.5 * (p.position(i) + p.position(j))});
    }
    // the kernel's bond order changes with its reorders: rows by bond id within a step, whatever the order
    std::sort(found_.begin(), found_.end(),
              [](const SofteningOnset &a, const SofteningOnset &c) { return a.bond < c.bond; });
    return found_;
}

} // namespace aedem
