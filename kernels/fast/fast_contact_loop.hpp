#pragma once
// The fast kernel's contact loop over the unbonded candidates (a part of fast_kernel_members.hpp, which
// includes every part into the two precisions' translation units).
#include "kernels/fast/fast_kernel_helpers.hpp"

namespace aedem::fast {

template <class Real, bool B, bool R, class C, bool D>
template <bool Energy, bool Budget>
void FastKernel<Real, B, R, C, D>::contact_loop(Scene &s, typename Forces::View f, std::size_t c0, std::size_t c1,
                                                double &energy, Losses &losses,
                                                ContactBlock<Real, C::addon_slots> &blk) {
    ContactStore &cp = verlet_.pairs();
    const MaterialParams m = s.material;
    const double dt = s.dt;
    // With bonds, [c0, c1) indexes the candidates no intact bond holds
    // (`free_`): the bonded pairs' contacts are computed in the bond loop.
    // Without, it is the candidates themselves.
    // Per block of candidates, three passes: a distance test compacts the
    // touching candidates (most are apart: their springs are cleared) with
    // their particle indices and springs; the law runs vectorised over the
    // compacted block (raw pointers + GCC ivdep, as in the bond loop: one
    // indirection per load; a candidate index loaded from the list and then
    // used to gather or scatter keeps GCC 12 from vectorising the
    // single-precision loop at all); a scalar pass writes the springs back and
    // scatters the forces.
    const std::uint32_t *ci = cp.i.data(), *cj = cp.j.data(), *fr = free_.data();
    const double *pos = pos_.data(), *mot = mot_.data();
    double *fsx = cp.column(0).data(), *fsy = cp.column(1).data(), *fsz = cp.column(2).data();
    // the active contact add-ons' history columns, after the shear spring's: slot k's are 3k .. 3k + 2
    constexpr std::size_t addon_columns = 3 * C::addon_slots;
    double *hcol[addon_columns ? addon_columns : 1] = {};
    for (std::size_t h = 0; h < addon_columns; ++h)
        hcol[h] = cp.column(shear_spring_columns.size() + h).data();
    const AddOnMaterials addons = s.addons;
    // g(h) for each history column h of the active add-ons
    const auto each_addon_column = [&](auto &&g) AEDEM_INLINE_LAMBDA {
        for (std::size_t h = 0; h < addon_columns; ++h)
            g(h);
    };
    // the faces of broken bonds slide with their own friction where the scene keeps them apart
    const std::uint8_t *face = cp.face.data();
    const bool faces = C::friction && !s.bonded_rest.face_key.empty();
    const Real mu = static_cast<Real>(m.friction), mu_face = static_cast<Real>(m.residual_friction);
    // a scene without bonds has no bonded rest distances: its reach is rA + rB
    const double *creach = cp.reach.data();
    // indexed by the slot t of a touching candidate in the block
    Real *ofx = blk.fx, *ofy = blk.fy, *ofz = blk.fz;
    Real *tax = blk.tax, *tay = blk.tay, *taz = blk.taz, *tbx = blk.tbx, *tby = blk.tby, *tbz = blk.tbz;
    const Real *tmu = blk.mu;
    Real *oe = blk.energy, *oviscous = blk.viscous, *ofriction = blk.friction;
    Real(*const oloss)[pair_block] = blk.addon_loss;
    std::uint32_t *touching_list = blk.candidate, *ta_list = blk.a, *tb_list = blk.b;
    std::uint8_t *tnow = blk.touching, *live = spring_live_.data();
    double *tsx = blk.sx, *tsy = blk.sy, *tsz = blk.sz, *treach = blk.reach;
    double(*const th)[pair_block] = blk.addon_history;
    const double(*const xa)[pair_block] = blk.side_a.pos, (*const xb)[pair_block] = blk.side_b.pos;
    const double(*const ma)[pair_block] = blk.side_a.mot, (*const mb)[pair_block] = blk.side_b.mot;
    for (std::size_t s0 = c0; s0 < c1; s0 += pair_block) {
        const std::size_t s1 = std::min(c1, s0 + pair_block);
        std::size_t touching_count = 0;
        // the compaction stores only the candidate and its particles (few
        // live pointers: nothing spills); springs and reach follow for the touching
        for (std::size_t k = s0; k < s1; ++k) {
            const std::uint32_t c = B ? fr[k] : static_cast<std::uint32_t>(k), a = ci[c], b = cj[c];
            const double *qa = pos + 4 * static_cast<std::size_t>(a), *qb = pos + 4 * static_cast<std::size_t>(b);
            const double dx = qb[0] - qa[0], dy = qb[1] - qa[1], dz = qb[2] - qa[2];
            const bool touching = contact_touches(dx, dy, dz, B ? creach[c] : qa[3] + qb[3]);
            touching_list[touching_count] = c;
            ta_list[touching_count] = a;
            tb_list[touching_count] = b;
            touching_count += touching ? 1 : 0;
            if constexpr (C::friction)
                tnow[k - s0] = touching ? 1 : 0;
        }
        if constexpr (C::friction) { // the springs of the pairs that came apart are cleared
            for (std::size_t k = s0; k < s1; ++k) {
                const std::size_t c = B ? fr[k] : k;
                const std::uint8_t now = tnow[k - s0];
                if (live[c] > now) {
                    fsx[c] = fsy[c] = fsz[c] = 0.0;
                    each_addon_column([&](std::size_t h) { hcol[h][c] = 0.0; });
                }
                live[c] = now;
            }
        }
        for (std::size_t t = 0; t < touching_count; ++t) {
            const std::size_t c = touching_list[t];
            treach[t] = B ? creach[c]
                          : pos[4 * static_cast<std::size_t>(ta_list[t]) + 3] +
                                pos[4 * static_cast<std::size_t>(tb_list[t]) + 3];
            if constexpr (C::friction) {
                tsx[t] = fsx[c];
                tsy[t] = fsy[c];
                tsz[t] = fsz[c];
                blk.mu[t] = faces && face[c] ? mu_face : mu;
            }
            each_addon_column([&](std::size_t h) { th[h][t] = hcol[h][c]; });
        }
        blk.side_a.fill(pos, mot, ta_list, touching_count);
        blk.side_b.fill(pos, mot, tb_list, touching_count);
#pragma GCC ivdep
        for (std::size_t t = 0; t < touching_count; ++t) {
            const double ra = xa[3][t], rb = xb[3][t];
            const Vec3<Real> wa = R ? field3<Real>(ma, 3, t) : Vec3<Real>{},
                             wb = R ? field3<Real>(mb, 3, t) : Vec3<Real>{};
            // initialised, not assigned: an aggregate assignment blocks vectorisation
            const PairKinematics<Real> k = [&]() AEDEM_INLINE_LAMBDA {
                if constexpr (is_mixed<Real>) {
                    const double dx = xb[0][t] - xa[0][t], dy = xb[1][t] - xa[1][t], dz = xb[2][t] - xa[2][t];
                    return split_kinematics(dx, dy, dz, dx * dx + dy * dy + dz * dz, field3<Real>(ma, 0, t),
                                            field3<Real>(mb, 0, t), wa, wb, ra, rb, treach[t]);
                } else {
                    return contact_kinematics(field3<double>(xa, 0, t), field3<double>(xb, 0, t),
                                              field3<double>(ma, 0, t), field3<double>(mb, 0, t), wa, wb, ra, rb,
                                              treach[t]);
                }
            }();
            const Real m_eff = D ? effective_mass(static_cast<Real>(ma[6][t]), static_cast<Real>(mb[6][t]),
                                                  static_cast<Real>(ma[7][t]), static_cast<Real>(mb[7][t]))
                                 : Real(0);
            const ContactParams<Real> cpar =
                ContactParams<Real>::template pair<D>(m, ra, rb, m_eff, C::friction ? tmu[t] : Real(0));
            const ContactResult<Real, double> r = [&]() AEDEM_INLINE_LAMBDA {
                if constexpr (C::friction)
                    return contact_law(k, cpar, Vec3d{tsx[t], tsy[t], tsz[t]}, static_cast<Real>(dt));
                else
                    return frictionless_contact_law<Real, double>(k, cpar);
            }();
            if constexpr (C::friction) {
                tsx[t] = r.shear_spring.x;
                tsy[t] = r.shear_spring.y;
                tsz[t] = r.shear_spring.z;
            }
            ofx[t] = r.force_on_b.x;
            ofy[t] = r.force_on_b.y;
            ofz[t] = r.force_on_b.z;
            Real e = r.strain_energy;
            if constexpr (R) {
                Vec3<Real> ta = cross(k.lever_a, -r.force_on_b), tb = cross(k.lever_b, r.force_on_b);
                // each active add-on: a moment on B (on A its negative), no force
                each_addon([&](auto i) AEDEM_INLINE_LAMBDA {
                    constexpr std::size_t I = i.value, J = C::template slot<I>; // the add-on, its slot
                    if constexpr (C::template has<I>) {
                        const AddOnPair<Real> pair{cpar.ks,
                                                   r.normal_force,
                                                   static_cast<Real>(ra),
                                                   static_cast<Real>(rb),
                                                   static_cast<Real>(ma[7][t]),
                                                   static_cast<Real>(mb[7][t])};
                        const AddOnResult<Real, double> a = ContactAddOn<I>::pair(
                            std::get<I>(addons), k, pair, Vec3d{th[3 * J][t], th[3 * J + 1][t], th[3 * J + 2][t]},
                            static_cast<Real>(dt));
                        th[3 * J][t] = a.history.x;
                        th[3 * J + 1][t] = a.history.y;
                        th[3 * J + 2][t] = a.history.z;
                        ta -= a.moment_on_b;
                        tb += a.moment_on_b;
                        e += a.strain_energy;
                        if constexpr (Budget)
                            oloss[J][t] = a.loss;
                    }
                });
                tax[t] = ta.x;
                tay[t] = ta.y;
                taz[t] = ta.z;
                tbx[t] = tb.x;
                tby[t] = tb.y;
                tbz[t] = tb.z;
            }
            if constexpr (Energy)
                oe[t] = e;
            if constexpr (Budget) {
                oviscous[t] = r.viscous_power * static_cast<Real>(dt);
                ofriction[t] = r.friction_loss;
            }
        }
        if constexpr (Energy)
            add_in_order(energy, oe, 0, touching_count);
        if constexpr (Budget) {
            add_in_order(losses.viscous, oviscous, 0, touching_count);
            add_in_order(losses.friction, ofriction, 0, touching_count);
            each_addon([&](auto i) {
                if constexpr (C::template has<i.value>)
                    add_in_order(losses.addon[i.value], oloss[C::template slot<i.value>], 0, touching_count);
            });
        }
        f.touch_block(ta_list, tb_list, touching_count);
        for (std::size_t t = 0; t < touching_count; ++t) {
            if constexpr (C::friction) {
                const std::size_t c = touching_list[t];
                fsx[c] = tsx[t];
                fsy[c] = tsy[t];
                fsz[c] = tsz[t];
            }
            if constexpr (C::any_addon) {
                const std::size_t c = touching_list[t];
                each_addon_column([&](std::size_t h) { hcol[h][c] = th[h][t]; });
            }
            f.add_pair_force(ta_list[t], tb_list[t], ofx[t], ofy[t], ofz[t]);
            if constexpr (R)
                f.add_pair_torques(ta_list[t], tb_list[t], tax[t], tay[t], taz[t], tbx[t], tby[t], tbz[t]);
        }
    }
}

} // namespace aedem::fast
