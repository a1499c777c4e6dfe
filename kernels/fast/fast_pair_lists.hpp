#pragma once
// The fast kernel's pair lists: bonded contacts, candidates, breaks applied, Verlet rebuilds (a part of
// fast_kernel_members.hpp, which includes every part into the two precisions' translation units).
#include "kernels/fast/fast_kernel_helpers.hpp"

namespace aedem::fast {

template <class Real, bool B, bool R, class C, bool D>
void FastKernel<Real, B, R, C, D>::set_bond_contacts(const Scene &s) {
    const ParticleStore &p = s.particles;
    const BondStore &bd = s.bonds;
    bond_ckn_.resize(bd.size());
    bond_cn_.resize(bd.size());
    bond_cs_.resize(bd.size());
    for (std::size_t b = 0; b < bd.size(); ++b) {
        const std::size_t a = bd.i[b], c = bd.j[b];
        // in Real from the same fields as the contact loop's
        const ContactParams<Real> cpar = ContactParams<Real>::template pair<D>(
            s.material, p.radius[a], p.radius[c],
            effective_mass(static_cast<Real>(p.inv_mass[a]), static_cast<Real>(p.inv_mass[c]),
                           static_cast<Real>(p.mass[a]), static_cast<Real>(p.mass[c])),
            Real(0));
        bond_ckn_[b] = cpar.kn;
        bond_cn_[b] = cpar.cn;
        bond_cs_[b] = cpar.cs;
    }
}

template <class Real, bool B, bool R, class C, bool D>
void FastKernel<Real, B, R, C, D>::map_bonded_candidates(const Scene &s) {
    const ContactStore &cp = verlet_.pairs();
    const std::size_t nc = cp.size(), nb = s.bonds.size();
    std::vector<std::pair<std::uint64_t, std::uint32_t>> by_pair(nc);
    for (std::size_t c = 0; c < nc; ++c)
        by_pair[c] = {BondedRest::key_of(cp.i[c], cp.j[c]), static_cast<std::uint32_t>(c)};
    std::sort(by_pair.begin(), by_pair.end());
    std::vector<std::uint8_t> held(nc, 0);
    bond_candidate_.assign(nb, no_candidate);
    for (std::size_t b = 0; b < nb; ++b) {
        const std::uint64_t k = BondedRest::key_of(s.bonds.i[b], s.bonds.j[b]);
        const auto it = std::lower_bound(by_pair.begin(), by_pair.end(), std::pair<std::uint64_t, std::uint32_t>{k, 0});
        if (it == by_pair.end() || it->first != k)
            continue;
        if (held[it->second])
            throw std::logic_error("fast kernel: two bonds join particles " + std::to_string(s.bonds.i[b]) + " and " +
                                   std::to_string(s.bonds.j[b]));
        held[it->second] = 1;
        bond_candidate_[b] = it->second;
    }
    free_.clear();
    free_.reserve(nc); // broken bonds add theirs without allocating
    for (std::size_t c = 0; c < nc; ++c)
        if (!held[c])
            free_.push_back(static_cast<std::uint32_t>(c));
    bonds_mapped_ = true;
}

template <class Real, bool B, bool R, class C, bool D>
std::size_t FastKernel<Real, B, R, C, D>::finish_breaks(Scene &s) {
    const std::size_t fresh = s.breaks.size() - log_mark_;
    s.totals.breaks_this_step = fresh;
    if (fresh == 0)
        return 0;
    s.breaks.sort_since(log_mark_);
    // The broken bonds, then removed by swapping in the last bond.
    removed_.clear();
    for_each_set_flag(bbroken_.data(), 0, s.bonds.size(),
                      [this](std::size_t b) { removed_.push_back(static_cast<std::uint32_t>(b)); });
    std::reverse(removed_.begin(), removed_.end());
    s.bonds.swap_remove(removed_);
    if constexpr (B) {
        std::size_t n = bond_ckn_.size();
        for (const std::size_t b : removed_) { // as swap_remove moves the bonds
            // the broken bond's contact joins the contact loop's, spring and all
            const std::uint32_t c = bond_candidate_[b];
            if (c != no_candidate)
                free_.insert(std::upper_bound(free_.begin(), free_.end(), c), c);
            --n;
            bond_ckn_[b] = bond_ckn_[n];
            bond_cn_[b] = bond_cn_[n];
            bond_cs_[b] = bond_cs_[n];
            bond_candidate_[b] = bond_candidate_[n];
        }
        bond_ckn_.resize(n);
        bond_cn_.resize(n);
        bond_cs_.resize(n);
        bond_candidate_.resize(n);
    }
    return fresh;
}

template <class Real, bool B, bool R, class C, bool D> void FastKernel<Real, B, R, C, D>::maybe_rebuild(Scene &s) {
    ParticleStore &p = s.particles;
    double travel = 0.0;
    for (std::size_t k = 0; k < s.platens.size(); ++k)
        travel = std::max(travel, norm(s.platen_position(s.platens[k]) - platens_[k].origin_at_build));
    if (verlet_.max_displacement(p) + travel <= 0.5 * verlet_.skin())
        return;
    if (options_.reorder && p.size() > 1) {
        double r_max = 0.0;
        for (double r : p.radius)
            r_max = std::max(r_max, r);
        const std::vector<std::uint32_t> new_index = reorder_scene(s, morton_order(p, 2.0 * r_max));
        if constexpr (B)
            set_bond_contacts(s);
        remap_contacts(verlet_.pairs(), new_index);
        for (PlatenCandidates &pc : platens_)
            for (auto &q : pc.particle)
                q = new_index[q];
        forces_.clear();
    }
    verlet_.build(p, s.bonded_rest);
    drop_pairs_of_others(p);
    candidates_changed();
    const double skin = verlet_.skin();
    for (std::size_t k = 0; k < s.platens.size(); ++k) {
        const Platen &pl = s.platens[k];
        PlatenCandidates &old = platens_[k];
        // carry each candidate's spring by particle
        std::vector<std::size_t> slot(p.size(), static_cast<std::size_t>(-1));
        for (std::size_t q = 0; q < old.particle.size(); ++q)
            slot[old.particle[q]] = q;
        PlatenCandidates next;
        static_cast<WallContactStore &>(next) = WallContactStore::like(old);
        next.origin_at_build = s.platen_position(pl);
        for (std::size_t i = 0, owned = owned_count(p); i < owned; ++i) {
            const double gap = dot(p.position(i) - next.origin_at_build, pl.normal) - p.radius[i];
            if (gap >= skin)
                continue;
            const std::size_t q = slot[i];
            if (q == static_cast<std::size_t>(-1))
                next.push(static_cast<std::uint32_t>(i));
            else
                next.push(static_cast<std::uint32_t>(i), old.history, q);
        }
        platens_[k] = std::move(next);
    }
}

template <class Real, bool B, bool R, class C, bool D>
void FastKernel<Real, B, R, C, D>::drop_pairs_of_others(const ParticleStore &p) {
    if (options_.owned == FastOptions::every)
        return;
    ContactStore &cp = verlet_.pairs();
    const std::size_t owned = owned_count(p);
    std::size_t out = 0;
    for (std::size_t c = 0; c < cp.size(); ++c) {
        if (!computes_pair(cp.i[c], cp.j[c], p.id.data(), owned))
            continue;
        if (out != c)
            cp.for_each_array([c, out](auto &a) { a[out] = a[c]; });
        ++out;
    }
    cp.resize(out);
}

} // namespace aedem::fast
