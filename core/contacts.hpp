#pragma once
// Structure-of-arrays contact list with tangential spring history. Pairs are
// kept sorted by (i, j), i < j, so the history of persisting contacts is
// carried over by a linear merge when the list is rebuilt.
#include "core/aligned.hpp"

#include <cstdint>

namespace aedem {

struct ContactStore {
    AlignedVector<std::uint32_t> i, j;   // particle indices, i < j
    AlignedVector<double> fsx, fsy, fsz; // tangential spring force on j (N)

    std::size_t size() const { return i.size(); }
    void clear() { i.clear(); j.clear(); fsx.clear(); fsy.clear(); fsz.clear(); }
    void push(std::uint32_t a, std::uint32_t b, double sx, double sy, double sz) {
        i.push_back(a); j.push_back(b); fsx.push_back(sx); fsy.push_back(sy); fsz.push_back(sz);
    }
};

// Particle against a platen: one entry per touching particle and platen.
struct WallContactStore {
    AlignedVector<std::uint32_t> particle;
    AlignedVector<double> fsx, fsy, fsz; // tangential spring force on the particle (N)

    std::size_t size() const { return particle.size(); }
    void clear() { particle.clear(); fsx.clear(); fsy.clear(); fsz.clear(); }
    void push(std::uint32_t p, double sx, double sy, double sz) {
        particle.push_back(p); fsx.push_back(sx); fsy.push_back(sy); fsz.push_back(sz);
    }
};

} // namespace aedem
