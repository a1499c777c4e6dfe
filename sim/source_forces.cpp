#include "sim/source_forces.hpp"

#include "laws/contact_law.hpp"

#include <algorithm>

namespace aedem::ae {

Vec3d bond_force_on_j(const Scene &s, std::size_t b) {
    const ParticleStore &p = s.particles;
    const BondStore &bd = s.bonds;
    const Vec3d d = p.position(bd.j[b]) - p.position(bd.i[b]);
    const Vec3d n = d * (1.0 / norm(d));
    // fn is compression positive: it pushes j away from i, along n
    return (n * bd.fn[b] + Vec3d{bd.fsx[b], bd.fsy[b], bd.fsz[b]}) * s.damage.keep(bd.kappa[b]);
}

namespace {

void add(std::vector<BoundaryForce> &out, const ParticleStore &p, const std::vector<std::uint8_t> &inside,
         std::size_t a, std::size_t b, std::uint8_t kind, const Vec3d &force_on_b, const Vec3d &point) {
    if (inside[a] == inside[b])
        return;
    const std::uint64_t pair = BondedRest::key_of(p.id[a], p.id[b]);
    if (inside[a])
        out.push_back({pair, kind, static_cast<std::uint32_t>(a), force_on_b, point});
    else
        out.push_back({pair, kind, static_cast<std::uint32_t>(b), -force_on_b, point});
}

} // namespace

void boundary_forces(const Scene &s, const ContactStore &ct, const std::vector<std::uint8_t> &inside,
                     std::vector<BoundaryForce> &out, const std::vector<std::uint32_t> *bonds,
                     const std::vector<std::uint32_t> *contacts) {
    out.clear();
    const ParticleStore &p = s.particles;
    const BondStore &bd = s.bonds;
    const std::size_t nb = bonds ? bonds->size() : bd.size();
    for (std::size_t q = 0; q < nb; ++q) {
        const std::size_t b = bonds ? (*bonds)[q] : q;
        const std::size_t i = bd.i[b], j = bd.j[b];
        if (inside[i] == inside[j])
            continue;
        const Vec3d d = p.position(j) - p.position(i);
        // the bond's centre: on the axis, where the contact point of touching spheres is
        const Vec3d point = p.position(i) + d * (p.radius[i] / (p.radius[i] + p.radius[j]));
        add(out, p, inside, i, j, 0, bond_force_on_j(s, b), point);
    }
    const std::size_t nc = contacts ? contacts->size() : ct.size();
    for (std::size_t q = 0; q < nc; ++q) {
        const std::size_t n = contacts ? (*contacts)[q] : q;
        const std::size_t a = ct.i[n], b = ct.j[n];
        if (inside[a] == inside[b])
            continue;
        const Vec3d d = p.position(b) - p.position(a);
        if (!contact_touches(d.x, d.y, d.z, ct.reach[n]))
            continue;
        const PairKinematics<double> k =
            contact_kinematics(p.position(a), p.position(b), p.velocity(a), p.velocity(b), p.spin(a), p.spin(b),
                               p.radius[a], p.radius[b], ct.reach[n]);
        const double kn = contact_normal_stiffness(s.material, p.radius[a], p.radius[b]);
        const Vec3d spring{ct.column(0)[n], ct.column(1)[n], ct.column(2)[n]};
        const Vec3d force = k.normal * std::max(kn * k.overlap, 0.0) + spring;
        add(out, p, inside, a, b, 1, force, p.position(a) + k.lever_a);
    }
    std::sort(out.begin(), out.end());
}

} // namespace aedem::ae
