#pragma once
// Which holder of a pair computes it when particles are split between
// holders (MPI ranks, each with ghost copies of its neighbours'
// particles): the one that owns the pair's particle with the lower id. Each
// pair is then computed exactly once whatever the split, and its history (a
// bond's state, a contact's spring) lives there.
#include <cstddef>
#include <cstdint>

namespace aedem {

// Local indices a and b of a store whose first `owned` particles are owned
// (the rest ghosts).
inline bool computes_pair(std::size_t a, std::size_t b, const std::uint32_t *id, std::size_t owned) {
    return (id[a] < id[b] ? a : b) < owned;
}

} // namespace aedem
