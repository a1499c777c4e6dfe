#include "core/cell_grid.hpp"

#include "core/particles.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace aedem {

void CellGrid::build(const ParticleStore &p, double range) {
    const std::size_t n = p.size();
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    if (n > 0) {
        lo[0] = hi[0] = p.x[0];
        lo[1] = hi[1] = p.y[0];
        lo[2] = hi[2] = p.z[0];
    }
    for (std::size_t i = 0; i < n; ++i) {
        lo[0] = std::min(lo[0], p.x[i]);
        hi[0] = std::max(hi[0], p.x[i]);
        lo[1] = std::min(lo[1], p.y[i]);
        hi[1] = std::max(hi[1], p.y[i]);
        lo[2] = std::min(lo[2], p.z[i]);
        hi[2] = std::max(hi[2], p.z[i]);
    }
    // Cap the cell count at ~2 per particle: a particle that flew far away
    // must not make the grid explode; wider cells stay correct, just slower.
    const double max_cells = std::max<double>(8.0, 2.0 * static_cast<double>(n));
    cell_ = std::max(range, 1e-300);
    for (;;) {
        double cells = 1.0;
        for (int d = 0; d < 3; ++d)
            cells *= std::floor((hi[d] - lo[d]) / cell_) + 1.0;
        if (cells <= max_cells)
            break;
        cell_ *= 1.25;
    }
    nx_ = static_cast<int>(std::floor((hi[0] - lo[0]) / cell_)) + 1;
    ny_ = static_cast<int>(std::floor((hi[1] - lo[1]) / cell_)) + 1;
    nz_ = static_cast<int>(std::floor((hi[2] - lo[2]) / cell_)) + 1;
    std::copy(lo, lo + 3, lo_);

    const std::size_t cells = static_cast<std::size_t>(nx_) * ny_ * nz_;
    cell_start_.assign(cells + 1, 0);
    std::vector<std::uint32_t> cell_index(n);
    for (std::size_t i = 0; i < n; ++i) {
        cell_index[i] = static_cast<std::uint32_t>(cell_of(p.x[i], p.y[i], p.z[i]));
        ++cell_start_[cell_index[i] + 1];
    }
    std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
    cell_items_.resize(n);
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
        cell_items_[fill[cell_index[i]]++] = static_cast<std::uint32_t>(i);
}

int CellGrid::cell_coord(double v, double lo, int n) const {
    const int c = static_cast<int>(std::floor((v - lo) / cell_));
    return std::clamp(c, 0, n - 1);
}

std::size_t CellGrid::cell_of(double x, double y, double z) const {
    const int cx = cell_coord(x, lo_[0], nx_), cy = cell_coord(y, lo_[1], ny_), cz = cell_coord(z, lo_[2], nz_);
    return (static_cast<std::size_t>(cz) * ny_ + cy) * nx_ + cx;
}

void CellGrid::find_pairs(const ParticleStore &p, double margin, PairList &out) const {
    out.clear();
    const std::size_t n = p.size();
    std::vector<std::uint32_t> found;
    for (std::size_t a = 0; a < n; ++a) {
        found.clear();
        const int cx = cell_coord(p.x[a], lo_[0], nx_), cy = cell_coord(p.y[a], lo_[1], ny_),
                  cz = cell_coord(p.z[a], lo_[2], nz_);
        for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, nz_ - 1); ++z)
            for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y)
                for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, nx_ - 1); ++x) {
                    const std::size_t c = (static_cast<std::size_t>(z) * ny_ + y) * nx_ + x;
                    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
                        const std::uint32_t b = cell_items_[k];
                        if (b <= a)
                            continue;
                        const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a], dz = p.z[b] - p.z[a];
                        const double reach = p.radius[a] + p.radius[b] + margin;
                        if (dx * dx + dy * dy + dz * dz < reach * reach)
                            found.push_back(b);
                    }
                }
        std::sort(found.begin(), found.end());
        for (std::uint32_t b : found) {
            out.i.push_back(static_cast<std::uint32_t>(a));
            out.j.push_back(b);
        }
    }
}

void carry_springs(const ContactStore &old, const PairList &pairs, const ParticleStore &p, const BondedRest &rest,
                   ContactStore &out) {
    if (!out.history.same_layout(old.history))
        out.history.set_layout(old.history.columns, 0);
    out.clear();
    std::size_t o = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const std::uint32_t a = pairs.i[k], b = pairs.j[k];
        const double reach = rest.reach(p.id[a], p.id[b], p.radius[a] + p.radius[b]);
        const std::uint8_t face = rest.face(p.id[a], p.id[b]);
        while (o < old.size() && (old.i[o] < a || (old.i[o] == a && old.j[o] < b)))
            ++o;
        if (o < old.size() && old.i[o] == a && old.j[o] == b)
            out.push(a, b, old.history, o, reach, face);
        else
            out.push(a, b, reach, face);
    }
}

void set_reach(ContactStore &c, const ParticleStore &p, const BondedRest &rest) {
    c.reach.resize(c.size());
    c.face.resize(c.size());
    for (std::size_t k = 0; k < c.size(); ++k) {
        c.reach[k] = rest.reach(p.id[c.i[k]], p.id[c.j[k]], p.radius[c.i[k]] + p.radius[c.j[k]]);
        c.face[k] = rest.face(p.id[c.i[k]], p.id[c.j[k]]);
    }
}

} // namespace aedem
