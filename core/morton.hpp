#pragma once
// Space-filling-curve ordering (Morton / Z-order) of particles, so that
// particles close in space are close in memory. Reordering permutes
// every particle array and remaps every index the scene holds; permanent ids
// travel with the particles.
#include "core/scene.hpp"

#include <cstdint>
#include <vector>

namespace aedem {

// Interleaves the low 21 bits of three cell coordinates.
std::uint64_t morton_key(std::uint32_t cx, std::uint32_t cy, std::uint32_t cz);

// order[k] = current index of the particle that moves to index k.
std::vector<std::uint32_t> morton_order(const ParticleStore &p, double cell_size);

// Applies `order` to the particles and remaps bonds (then sorted by their
// lower endpoint), scene.contacts and platen contacts. Returns new_index[old].
std::vector<std::uint32_t> reorder_scene(Scene &scene, const std::vector<std::uint32_t> &order);

// Remaps a pair list to new indices, keeping i < j (a swapped pair's spring,
// which acts on j, changes sign) and the (i, j) sort order.
void remap_contacts(ContactStore &c, const std::vector<std::uint32_t> &new_index);

} // namespace aedem
