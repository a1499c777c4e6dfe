#include "core/morton.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace aedem {

namespace {

std::uint64_t spread_bits(std::uint32_t v) {
    std::uint64_t x = v & 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
}

template <class V> void permute(V &a, const std::vector<std::uint32_t> &order) {
    V out(a.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        out[k] = a[order[k]];
    a.swap(out);
}

} // namespace

std::uint64_t morton_key(std::uint32_t cx, std::uint32_t cy, std::uint32_t cz) {
    return spread_bits(cx) | spread_bits(cy) << 1 | spread_bits(cz) << 2;
}

std::vector<std::uint32_t> morton_order(const ParticleStore &p, double cell) {
    const std::size_t n = p.size();
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    if (n == 0)
        return order;
    double lo[3] = {p.x[0], p.y[0], p.z[0]};
    for (std::size_t i = 0; i < n; ++i) {
        lo[0] = std::min(lo[0], p.x[i]);
        lo[1] = std::min(lo[1], p.y[i]);
        lo[2] = std::min(lo[2], p.z[i]);
    }
    const auto coord = [&](double v, double l) {
        const double c = std::floor((v - l) / cell);
        return static_cast<std::uint32_t>(std::clamp(c, 0.0, 2097151.0));
    };
    std::vector<std::uint64_t> key(n);
    for (std::size_t i = 0; i < n; ++i)
        key[i] = morton_key(coord(p.x[i], lo[0]), coord(p.y[i], lo[1]), coord(p.z[i], lo[2]));
    // ties (same cell) keep id order, so the result does not depend on the current order
    std::sort(order.begin(), order.end(),
              [&](std::uint32_t a, std::uint32_t b) { return key[a] != key[b] ? key[a] < key[b] : p.id[a] < p.id[b]; });
    return order;
}

void remap_contacts(ContactStore &c, const std::vector<std::uint32_t> &new_index) {
    const std::size_t m = c.size();
    for (std::size_t k = 0; k < m; ++k) {
        std::uint32_t a = new_index[c.i[k]], b = new_index[c.j[k]];
        if (a > b) {
            std::swap(a, b);
            c.history.flip(k);
        }
        c.i[k] = a;
        c.j[k] = b;
    }
    std::vector<std::uint32_t> order(m);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(),
              [&](std::uint32_t x, std::uint32_t y) { return c.i[x] != c.i[y] ? c.i[x] < c.i[y] : c.j[x] < c.j[y]; });
    c.for_each_array([&](auto &a) { permute(a, order); });
}

std::vector<std::uint32_t> reorder_scene(Scene &s, const std::vector<std::uint32_t> &order) {
    ParticleStore &p = s.particles;
    const std::size_t n = p.size();
    std::vector<std::uint32_t> new_index(n);
    for (std::size_t k = 0; k < n; ++k)
        new_index[order[k]] = static_cast<std::uint32_t>(k);
    p.for_each_real_array([&](auto &a) { permute(a, order); });
    permute(p.motion, order);
    permute(p.id, order);

    BondStore &b = s.bonds;
    for (std::size_t k = 0; k < b.size(); ++k) {
        b.i[k] = new_index[b.i[k]];
        b.j[k] = new_index[b.j[k]];
    }
    std::vector<std::uint32_t> bond_order(b.size());
    std::iota(bond_order.begin(), bond_order.end(), 0u);
    std::sort(bond_order.begin(), bond_order.end(), [&](std::uint32_t x, std::uint32_t y) {
        const std::uint32_t lx = std::min(b.i[x], b.j[x]), ly = std::min(b.i[y], b.j[y]);
        return lx != ly ? lx < ly : b.id[x] < b.id[y];
    });
    b.for_each_array([&](auto &a) { permute(a, bond_order); });

    remap_contacts(s.contacts, new_index);
    for (Platen &pl : s.platens) {
        WallContactStore &w = pl.contacts;
        for (auto &q : w.particle)
            q = new_index[q];
        std::vector<std::uint32_t> o(w.size());
        std::iota(o.begin(), o.end(), 0u);
        std::sort(o.begin(), o.end(), [&](std::uint32_t x, std::uint32_t y) { return w.particle[x] < w.particle[y]; });
        w.for_each_array([&](auto &a) { permute(a, o); });
    }
    return new_index;
}

} // namespace aedem
