#pragma once
// The fast kernel's platen loop (a part of fast_kernel_members.hpp, which
// includes every part into the two precisions' translation units).
#include "kernels/fast/fast_kernel_helpers.hpp"

namespace aedem::fast {

template <class Real, bool B, bool R, class C, bool D>
template <bool Energy, bool Budget>
void FastKernel<Real, B, R, C, D>::platen_loop(Scene &s, std::size_t pk, typename Forces::View f, int piece, int pieces,
                                               double &energy, Losses &losses, Vec3d &total) {
    ParticleStore &p = s.particles;
    const Platen &pl = s.platens[pk];
    PlatenCandidates &pc = platens_[pk];
    const Vec3d origin = s.platen_position(pl);
    const MaterialParams m = s.material;
    double *fsx = pc.column(0).data(), *fsy = pc.column(1).data(), *fsz = pc.column(2).data();
    // the active add-ons' history columns, after the shear spring's: slot k's are 3k .. 3k + 2
    constexpr std::size_t addon_columns = 3 * C::addon_slots;
    double *hcol[addon_columns ? addon_columns : 1] = {};
    for (std::size_t h = 0; h < addon_columns; ++h)
        hcol[h] = pc.column(shear_spring_columns.size() + h).data();
    std::size_t q0, q1;
    chunk(pc.particle.size(), piece, pieces, q0, q1);
    for (std::size_t q = q0; q < q1; ++q) {
        const std::size_t i = pc.particle[q];
        const double gap = dot(p.position(i) - origin, pl.normal);
        if (gap >= p.radius[i]) {
            fsx[q] = fsy[q] = fsz[q] = 0.0;
            for (std::size_t h = 0; h < addon_columns; ++h)
                hcol[h][q] = 0.0;
            continue;
        }
        const PairKinematics<double> k =
            wall_kinematics(pl.normal, gap, pl.velocity, p.velocity(i), spin_of<R>(p, i), p.radius[i]);
        const ContactParams<double> cpar =
            ContactParams<double>::template wall<D>(m, p.radius[i], p.mass[i], pl.friction);
        ContactResult<double> r;
        if constexpr (C::friction) {
            r = contact_law(k, cpar, Vec3d{fsx[q], fsy[q], fsz[q]}, s.dt);
            fsx[q] = r.shear_spring.x;
            fsy[q] = r.shear_spring.y;
            fsz[q] = r.shear_spring.z;
        } else {
            r = frictionless_contact_law(k, cpar);
        }
        f.add_force(i, r.force_on_b.x, r.force_on_b.y, r.force_on_b.z);
        if constexpr (R) {
            Vec3d t = cross(k.lever_b, r.force_on_b);
            each_addon([&](auto a) {
                constexpr std::size_t I = a.value, J = C::template slot<I>; // the add-on, its slot
                if constexpr (C::template has<I>) {
                    double *h[3] = {hcol[3 * J], hcol[3 * J + 1], hcol[3 * J + 2]};
                    const AddOnResult<double> o = ContactAddOn<I>::wall(
                        std::get<I>(s.addons), k, {cpar.ks, r.normal_force, p.radius[i], p.mass[i]},
                        Vec3d{h[0][q], h[1][q], h[2][q]}, s.dt);
                    h[0][q] = o.history.x;
                    h[1][q] = o.history.y;
                    h[2][q] = o.history.z;
                    t += o.moment_on_b;
                    if constexpr (Energy)
                        energy += o.strain_energy;
                    if constexpr (Budget)
                        losses.addon[I] += o.loss;
                }
            });
            f.add_torque(i, t.x, t.y, t.z);
        }
        total += r.force_on_b;
        if constexpr (Energy)
            energy += r.strain_energy;
        if constexpr (Budget) {
            losses.viscous += r.viscous_power * s.dt;
            losses.friction += r.friction_loss;
        }
    }
}

} // namespace aedem::fast
