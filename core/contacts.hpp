#pragma once
// Structure-of-arrays contact list with tangential spring history. Pairs are
// kept sorted by (i, j), i < j, so the history of persisting contacts is
// carried over by a linear merge when the list is rebuilt.
#include "core/aligned.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace aedem {

struct ContactStore {
    AlignedVector<std::uint32_t> i, j;   // particle indices, i < j
    AlignedVector<double> fsx, fsy, fsz; // tangential spring force on j (N)
    // Centre distance below which the pair is compressed: rA + rB, or the
    // bonded distance of a pair bonded at rest (BondedRest).
    AlignedVector<double> reach;

    std::size_t size() const { return i.size(); }
    template <class F> void for_each_array(F &&f) {
        f(i);
        f(j);
        f(fsx);
        f(fsy);
        f(fsz);
        f(reach);
    }
    void resize(std::size_t n) {
        for_each_array([n](auto &a) { a.resize(n); });
    }
    void clear() { resize(0); }
    void push(std::uint32_t a, std::uint32_t b, double sx, double sy, double sz, double r) {
        i.push_back(a);
        j.push_back(b);
        fsx.push_back(sx);
        fsy.push_back(sy);
        fsz.push_back(sz);
        reach.push_back(r);
    }
};

// Pairs whose contact spring is compressed from the centre distance at which
// they were bonded, not from rA + rB: the specimen starts stress-free with
// bond and contact springs engaged together (one elastic law from strain 0,
// as Yade's JCFpm measures its spring from the initial distance). A constant
// of the scene, kept for the whole run, so the faces of a broken bond close
// where they were bonded. Keyed by particle ids, which survive reordering.
struct BondedRest {
    std::vector<std::uint64_t> key; // sorted: (smaller id << 32) | larger id
    std::vector<double> distance;   // bonded centre distance (m)
    double max_gap = 0.0;           // largest distance - (rA + rB), >= 0: widens the neighbour search

    static std::uint64_t key_of(std::uint32_t id_a, std::uint32_t id_b) {
        const std::uint64_t lo = std::min(id_a, id_b), hi = std::max(id_a, id_b);
        return (lo << 32) | hi;
    }
    bool empty() const { return key.empty(); }
    // The pair's reach: its bonded distance if it has one, else `radii_sum`.
    double reach(std::uint32_t id_a, std::uint32_t id_b, double radii_sum) const {
        if (key.empty())
            return radii_sum;
        const std::uint64_t k = key_of(id_a, id_b);
        const auto it = std::lower_bound(key.begin(), key.end(), k);
        return it != key.end() && *it == k ? distance[static_cast<std::size_t>(it - key.begin())] : radii_sum;
    }
};

// Particle against a platen: one entry per touching particle and platen.
struct WallContactStore {
    AlignedVector<std::uint32_t> particle;
    AlignedVector<double> fsx, fsy, fsz; // tangential spring force on the particle (N)

    std::size_t size() const { return particle.size(); }
    void clear() {
        particle.clear();
        fsx.clear();
        fsy.clear();
        fsz.clear();
    }
    void push(std::uint32_t p, double sx, double sy, double sz) {
        particle.push_back(p);
        fsx.push_back(sx);
        fsy.push_back(sy);
        fsz.push_back(sz);
    }
};

} // namespace aedem
