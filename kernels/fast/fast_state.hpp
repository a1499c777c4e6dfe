#pragma once
// The fast kernel's saved state (checkpoints) and the sync of springs into the scene (a part of
// fast_kernel_members.hpp, which includes every part into the two precisions' translation units).
#include "kernels/fast/fast_kernel_helpers.hpp"

namespace aedem::fast {

template <class Real, bool B, bool R, class C, bool D> KernelState FastKernel<Real, B, R, C, D>::save_state() const {
    KernelState k;
    const VerletList::State v = verlet_.state();
    k.indices["features"] = feature_record(Features{B, R, C::friction, D, C::addons});
    k.indices["pair_precision_bits"] = {8 * sizeof(Real)};
    k.indices["verlet_built"] = {v.built};
    k.indices["verlet_i"].assign(v.pairs.i.begin(), v.pairs.i.end());
    k.indices["verlet_j"].assign(v.pairs.j.begin(), v.pairs.j.end());
    for (std::size_t c = 0; c < v.pairs.history.width(); ++c)
        k.reals["verlet_" + std::string(v.pairs.history.columns[c].name)].assign(v.pairs.column(c).begin(),
                                                                                 v.pairs.column(c).end());
    k.reals["verlet_x0"].assign(v.x0.begin(), v.x0.end());
    k.reals["verlet_y0"].assign(v.y0.begin(), v.y0.end());
    k.reals["verlet_z0"].assign(v.z0.begin(), v.z0.end());
    for (std::size_t q = 0; q < platens_.size(); ++q) {
        const PlatenCandidates &pc = platens_[q];
        const std::string g = "platen" + std::to_string(q) + "_";
        k.indices[g + "particle"].assign(pc.particle.begin(), pc.particle.end());
        for (std::size_t c = 0; c < pc.history.width(); ++c)
            k.reals[g + std::string(pc.history.columns[c].name)].assign(pc.column(c).begin(), pc.column(c).end());
        k.reals[g + "origin"] = {pc.origin_at_build.x, pc.origin_at_build.y, pc.origin_at_build.z};
    }
    return k;
}

namespace {

template <class T>
const std::vector<T> &field(const std::map<std::string, std::vector<T>> &m, const std::string &name,
                            std::size_t size = 0, bool sized = false) {
    const auto it = m.find(name);
    if (it == m.end())
        throw std::invalid_argument("kernel state: " + name + " is missing");
    if (sized && it->second.size() != size)
        throw std::invalid_argument("kernel state: " + name + " has the wrong length");
    return it->second;
}

} // namespace

template <class Real, bool B, bool R, class C, bool D>
void FastKernel<Real, B, R, C, D>::restore_state(const Scene &s, const KernelState &k) {
    const std::size_t particles = s.particles.size();
    const std::vector<std::uint32_t> features = feature_record(Features{B, R, C::friction, D, C::addons});
    const std::optional<Features> saved = features_from_record(field(k.indices, "features"));
    if (!saved || feature_record(*saved) != features)
        throw std::invalid_argument("kernel state: saved by a kernel specialised for other scene features");
    // states saved before the mixed-precision kernel existed are double
    const auto bits = k.indices.find("pair_precision_bits");
    const std::uint32_t saved_bits = bits == k.indices.end() || bits->second.empty() ? 64 : bits->second[0];
    if (saved_bits != 8 * sizeof(Real))
        throw std::invalid_argument("kernel state: saved with " + std::to_string(saved_bits) +
                                    "-bit pair arithmetic, resumed with " + std::to_string(8 * sizeof(Real)) +
                                    " (integration.precision differs)");
    VerletList::State v;
    v.built = field(k.indices, "verlet_built", 1, true)[0] != 0;
    const auto &vi = field(k.indices, "verlet_i");
    const std::size_t n = vi.size();
    v.pairs.i.assign(vi.begin(), vi.end());
    const auto &vj = field(k.indices, "verlet_j", n, true);
    v.pairs.j.assign(vj.begin(), vj.end());
    for (std::size_t c = 0; c < n; ++c)
        if (!(vi[c] < vj[c] && vj[c] < particles))
            throw std::invalid_argument("kernel state: a candidate pair is out of range");
    const auto copy = [](const std::vector<double> &from, AlignedVector<double> &to) {
        to.assign(from.begin(), from.end());
    };
    v.pairs.history.set_layout(verlet_.pairs().history.columns, 0);
    for (std::size_t c = 0; c < v.pairs.history.width(); ++c)
        copy(field(k.reals, "verlet_" + std::string(v.pairs.history.columns[c].name), n, true), v.pairs.column(c));
    set_reach(v.pairs, s.particles, s.bonded_rest); // a constant of the case, not saved
    const std::size_t np = field(k.reals, "verlet_x0").size();
    copy(field(k.reals, "verlet_x0"), v.x0);
    copy(field(k.reals, "verlet_y0", np, true), v.y0);
    copy(field(k.reals, "verlet_z0", np, true), v.z0);
    verlet_.restore(v);
    candidates_changed();
    for (std::size_t q = 0; q < platens_.size(); ++q) {
        PlatenCandidates &pc = platens_[q];
        const std::string g = "platen" + std::to_string(q) + "_";
        const auto &part = field(k.indices, g + "particle");
        const std::size_t m = part.size();
        pc.particle.assign(part.begin(), part.end());
        for (std::uint32_t i : part)
            if (i >= particles)
                throw std::invalid_argument("kernel state: a platen candidate is out of range");
        for (std::size_t c = 0; c < pc.history.width(); ++c)
            copy(field(k.reals, g + std::string(pc.history.columns[c].name), m, true), pc.column(c));
        const auto &o = field(k.reals, g + "origin", 3, true);
        pc.origin_at_build = {o[0], o[1], o[2]};
    }
}

template <class Real, bool B, bool R, class C, bool D> void FastKernel<Real, B, R, C, D>::sync_contacts(Scene &s) {
    const ParticleStore &p = s.particles;
    const ContactStore &cp = verlet_.pairs();
    s.contacts = ContactStore::like(cp);
    for (std::size_t c = 0; c < cp.size(); ++c) {
        const std::size_t a = cp.i[c], b = cp.j[c];
        const Vec3d d = p.position(b) - p.position(a);
        if (contact_touches(d.x, d.y, d.z, cp.reach[c])) // the test the contact loop applies
            s.contacts.push(cp.i[c], cp.j[c], cp.history, c, cp.reach[c], cp.face[c]);
    }
    for (std::size_t k = 0; k < s.platens.size(); ++k) {
        Platen &pl = s.platens[k];
        const PlatenCandidates &pc = platens_[k];
        const Vec3d origin = s.platen_position(pl);
        pl.contacts = WallContactStore::like(pc);
        for (std::size_t q = 0; q < pc.particle.size(); ++q) {
            const std::size_t i = pc.particle[q];
            if (dot(p.position(i) - origin, pl.normal) < p.radius[i])
                pl.contacts.push(pc.particle[q], pc.history, q);
        }
    }
}

} // namespace aedem::fast
