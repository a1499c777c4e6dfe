#pragma once
// Structure-of-arrays contact list with the contact laws' history. Pairs are
// kept sorted by (i, j), i < j, so the history of persisting contacts is
// carried over by a linear merge when the list is rebuilt.
#include "core/aligned.hpp"
#include "laws/contact_addons.hpp"
#include "laws/contact_history.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace aedem {

// The history columns a store holds, in order: the shear spring, then the
// columns of the scene's optional laws (laws/contact_history.hpp).
using HistoryLayout = std::vector<HistoryColumn>;

inline HistoryLayout shear_only_layout() {
    return {shear_spring_columns.begin(), shear_spring_columns.end()};
}
// The layout of a scene's contacts: the shear spring's columns, then those of
// each active contact add-on.
inline HistoryLayout contact_layout(AddOnMask addons) {
    HistoryLayout l = shear_only_layout();
    each_addon([&](auto i) {
        if (addon_active(addons, i.value))
            l.insert(l.end(), ContactAddOn<i.value>::columns.begin(), ContactAddOn<i.value>::columns.end());
    });
    return l;
}

// The history columns shared by both stores: one array per declared column.
struct ContactHistory {
    HistoryLayout columns = shear_only_layout();
    std::vector<AlignedVector<double>> values = std::vector<AlignedVector<double>>(columns.size());

    std::size_t width() const { return columns.size(); }
    void set_layout(const HistoryLayout &layout, std::size_t rows) {
        columns = layout;
        values.assign(layout.size(), AlignedVector<double>(rows, 0.0));
    }
    // Takes `layout`: columns of the same name keep their values, new ones start at zero.
    void adopt(const HistoryLayout &layout, std::size_t rows) {
        std::vector<AlignedVector<double>> next(layout.size());
        for (std::size_t c = 0; c < layout.size(); ++c) {
            next[c].assign(rows, 0.0);
            for (std::size_t o = 0; o < columns.size(); ++o)
                if (columns[o].name == layout[c].name)
                    next[c] = std::move(values[o]);
        }
        columns = layout;
        values = std::move(next);
    }
    bool has_layout(const HistoryLayout &layout) const {
        if (layout.size() != width())
            return false;
        for (std::size_t c = 0; c < width(); ++c)
            if (columns[c].name != layout[c].name)
                return false;
        return true;
    }
    bool same_layout(const ContactHistory &o) const { return has_layout(o.columns); }
    // Row k's history, negated: the pair's ends were swapped.
    void flip(std::size_t k) {
        for (auto &v : values)
            v[k] = -v[k];
    }
    void clear_row(std::size_t k) {
        for (auto &v : values)
            v[k] = 0.0;
    }
    bool any(std::size_t k) const {
        for (const auto &v : values)
            if (v[k] != 0.0)
                return true;
        return false;
    }
    void push_row(const ContactHistory &from, std::size_t k) {
        for (std::size_t c = 0; c < values.size(); ++c)
            values[c].push_back(from.values[c][k]);
    }
    void push_zero() {
        for (auto &v : values)
            v.push_back(0.0);
    }
};

struct ContactStore {
    AlignedVector<std::uint32_t> i, j; // particle indices, i < j
    ContactHistory history;            // column 0-2: tangential spring force on j (N)
    // Centre distance below which the pair is compressed: rA + rB, or the
    // bonded distance of a pair bonded at rest (BondedRest).
    AlignedVector<double> reach;
    // 1: the faces of a bond between the pair, once it is broken, slide with
    // their own friction (BondedRest::face_key); 0 elsewhere. Like reach, a
    // constant of the pair, set again wherever reach is.
    AlignedVector<std::uint8_t> face;

    std::size_t size() const { return i.size(); }
    AlignedVector<double> &column(std::size_t c) { return history.values[c]; }
    const AlignedVector<double> &column(std::size_t c) const { return history.values[c]; }
    // Every array, in record order (MPI records, reorders).
    template <class F> void for_each_array(F &&f) {
        f(i);
        f(j);
        for (auto &v : history.values)
            f(v);
        f(reach);
        f(face);
    }
    void resize(std::size_t n) {
        for_each_array([n](auto &a) { a.resize(n); });
    }
    void clear() { resize(0); }
    // An empty store with o's history layout.
    static ContactStore like(const ContactStore &o) {
        ContactStore c;
        c.history.set_layout(o.history.columns, 0);
        return c;
    }
    // A pair with no history yet.
    void push(std::uint32_t a, std::uint32_t b, double r, std::uint8_t is_face = 0) {
        i.push_back(a);
        j.push_back(b);
        history.push_zero();
        reach.push_back(r);
        face.push_back(is_face);
    }
    // A pair carrying row k of `from`'s history (same layout).
    void push(std::uint32_t a, std::uint32_t b, const ContactHistory &from, std::size_t k, double r,
              std::uint8_t is_face = 0) {
        i.push_back(a);
        j.push_back(b);
        history.push_row(from, k);
        reach.push_back(r);
        face.push_back(is_face);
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
    // Sorted keys of the pairs bonded when the scene was built, kept only when
    // the faces of a broken bond have a friction of their own
    // (MaterialParams::residual_friction): a contact between such a pair that
    // no intact bond holds is a broken bond's faces. Independent of `key`.
    std::vector<std::uint64_t> face_key;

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
    std::uint8_t face(std::uint32_t id_a, std::uint32_t id_b) const {
        return !face_key.empty() && std::binary_search(face_key.begin(), face_key.end(), key_of(id_a, id_b)) ? 1 : 0;
    }
};

// Particle against a platen: one entry per touching particle and platen, its
// history as a pair's (the platen is A, the particle B).
struct WallContactStore {
    AlignedVector<std::uint32_t> particle;
    ContactHistory history; // column 0-2: tangential spring force on the particle (N)

    std::size_t size() const { return particle.size(); }
    AlignedVector<double> &column(std::size_t c) { return history.values[c]; }
    const AlignedVector<double> &column(std::size_t c) const { return history.values[c]; }
    template <class F> void for_each_array(F &&f) {
        f(particle);
        for (auto &v : history.values)
            f(v);
    }
    void clear() {
        for_each_array([](auto &a) { a.clear(); });
    }
    static WallContactStore like(const WallContactStore &o) {
        WallContactStore w;
        w.history.set_layout(o.history.columns, 0);
        return w;
    }
    void push(std::uint32_t p) {
        particle.push_back(p);
        history.push_zero();
    }
    void push(std::uint32_t p, const ContactHistory &from, std::size_t k) {
        particle.push_back(p);
        history.push_row(from, k);
    }
};

} // namespace aedem
