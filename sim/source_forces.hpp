#pragma once
// The elastic forces a region of particles exerts on the rest of the scene
// through its bonds and contacts, each at its contact point: what the dynamic
// moment tensor of an AE source sums (Hazzard & Young 2002). Dashpots are left
// out (they carry no stored force); bond and rolling couples are left out too
// (a couple has no symmetric first moment).
#include "core/scene.hpp"

#include <cstdint>
#include <vector>

namespace aedem::ae {

struct BoundaryForce {
    std::uint64_t pair = 0;   // BondedRest::key_of of the two particles' permanent ids
    std::uint8_t kind = 0;    // 0 bond, 1 contact (a pair may have both)
    std::uint32_t inside = 0; // particle index of the end inside the region
    Vec3d force{};            // on the outside particle (N)
    Vec3d point{};            // contact point (m)
    bool operator<(const BoundaryForce &o) const { return pair != o.pair ? pair < o.pair : kind < o.kind; }
};

// The force of one intact bond on particle j (its index bd.j[b]), its damage applied.
Vec3d bond_force_on_j(const Scene &s, std::size_t b);

// Every bond and touching contact with exactly one end flagged in `inside`
// (by particle index), in (pair, kind) order; of the bonds and contacts at the
// given indices only, when given. The contacts are `ct`'s: a kernel's
// (Kernel::contact_pairs) or the scene's after Kernel::sync_contacts.
void boundary_forces(const Scene &s, const ContactStore &ct, const std::vector<std::uint8_t> &inside,
                     std::vector<BoundaryForce> &out, const std::vector<std::uint32_t> *bonds = nullptr,
                     const std::vector<std::uint32_t> *contacts = nullptr);

} // namespace aedem::ae
