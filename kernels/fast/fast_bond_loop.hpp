#pragma once
// The fast kernel's particle packing, bond loop and break logging (a part of fast_kernel_members.hpp, which
// includes every part into the two precisions' translation units).
#include "kernels/fast/fast_kernel_helpers.hpp"

namespace aedem::fast {

template <class Real, bool B, bool R, class C, bool D>
void FastKernel<Real, B, R, C, D>::pack_particles(const ParticleStore &p, std::size_t i0, std::size_t i1) {
    const double *x = p.x.data(), *y = p.y.data(), *z = p.z.data(), *rad = p.radius.data();
    const double *vx = p.vx.data(), *vy = p.vy.data(), *vz = p.vz.data();
    const double *wx = p.wx.data(), *wy = p.wy.data(), *wz = p.wz.data();
    const double *im = p.inv_mass.data(), *mass = p.mass.data();
    double *pos = pos_.data(), *mot = mot_.data();
#pragma omp simd
    for (std::size_t i = i0; i < i1; ++i) {
        double *q = pos + 4 * i, *m = mot + 8 * i;
        q[0] = x[i];
        q[1] = y[i];
        q[2] = z[i];
        q[3] = rad[i];
        m[0] = vx[i];
        m[1] = vy[i];
        m[2] = vz[i];
        m[3] = R ? wx[i] : 0.0;
        m[4] = R ? wy[i] : 0.0;
        m[5] = R ? wz[i] : 0.0;
        m[6] = im[i];
        m[7] = mass[i];
    }
}

template <class Real, bool B, bool R, class C, bool D>
template <bool Energy, bool Budget>
void FastKernel<Real, B, R, C, D>::bond_loop(Scene &s, typename Forces::View f, std::size_t b0, std::size_t b1,
                                             double &energy, double &contact_energy, Losses &losses,
                                             BondBlock<Real> &blk) {
    BondStore &bd = s.bonds;
    const MaterialParams m = s.material;
    const DamageLaw law = s.damage;
    const double dt = s.dt;
    // `GCC ivdep`, not `omp simd`: GCC 12 vectorises this body under ivdep
    // but gives up under omp simd (its per-lane privatisation of the law's
    // temporaries fails with "no vectype"). No reduction in here either: an
    // FP sum may not be reordered, so energies go to an array summed below.
    // Raw pointers: through the vectors, every store could move their data
    // pointers and the loop would reload them (and not vectorise).
    const std::uint32_t *bi = bd.i.data(), *bj = bd.j.data();
    const double *pos = pos_.data(), *mot = mot_.data();
    const double *rest = bd.rest_distance.data(), *disk = bd.disk_radius.data(), *kn = bd.kn.data(), *ks = bd.ks.data(),
                 *kt = bd.k_twist.data(), *kb = bd.k_bend.data(), *sig_c = bd.tensile_strength.data(),
                 *tau_c = bd.shear_strength.data();
    double *fn = bd.fn.data(), *fsx = bd.fsx.data(), *fsy = bd.fsy.data(), *fsz = bd.fsz.data(), *mn = bd.mn.data(),
           *msx = bd.msx.data(), *msy = bd.msy.data(), *msz = bd.msz.data(), *kappa = bd.kappa.data();
    // indexed by the bond's place q in the block
    Real *ofx = blk.fx, *ofy = blk.fy, *ofz = blk.fz, *omx = blk.mx, *omy = blk.my, *omz = blk.mz;
    Real *tax = blk.tax, *tay = blk.tay, *taz = blk.taz, *tbx = blk.tbx, *tby = blk.tby, *tbz = blk.tbz;
    Real *okeep = blk.keep, *ostored = blk.stored, *oviscous = blk.viscous, *odamage = blk.damage;
    double *okappa = blk.kappa_before;
    std::uint8_t *otensile = blk.tensile, *ogrew = blk.damage_grew;
    Real *fbroken = blk.broken_flag, *ftensile = blk.tensile_flag, *fgrew = blk.grew_flag;
    std::uint8_t *obroken = bbroken_.data(); // by bond: finish_breaks reads it
    const Real *bcn = bond_cn_.data(), *bcs = bond_cs_.data(), *bckn = bond_ckn_.data();
    // the springs of the bonded pairs' contacts, where the contact loop keeps the others'
    ContactStore &cp = verlet_.pairs();
    double *csx = cp.column(0).data(), *csy = cp.column(1).data(), *csz = cp.column(2).data();
    const std::uint32_t *bcand = bond_candidate_.data();
    std::uint8_t *live = spring_live_.data();
    Real *kover = blk.overlap, *khas = blk.candidate, *kcfx = blk.cfx, *kcfy = blk.cfy, *kcfz = blk.cfz;
    Real *kce = blk.contact_energy, *kcv = blk.contact_viscous, *kcf = blk.contact_friction;
    double *ksx = blk.sx, *ksy = blk.sy, *ksz = blk.sz;
    // a candidate's spring is the force on its larger index: on the bond's j, negated if that is the smaller
    const auto spring_sign = [bi, bj](std::size_t b) { return bi[b] < bj[b] ? 1.0 : -1.0; };
    // the contact of a bonded pair reaches to its bonded distance when the case measures it from there
    const bool at_rest = !s.bonded_rest.empty();
    const double(*const xa)[pair_block] = blk.side_a.pos, (*const xc)[pair_block] = blk.side_b.pos;
    const double(*const ma)[pair_block] = blk.side_a.mot, (*const mc)[pair_block] = blk.side_b.mot;
    for (std::size_t s0 = b0; s0 < b1; s0 += pair_block) {
        const std::size_t s1 = std::min(b1, s0 + pair_block), count = s1 - s0;
        blk.side_a.fill(pos, mot, bi + s0, count);
        blk.side_b.fill(pos, mot, bj + s0, count);
        for (std::size_t q = 0; q < count; ++q) {
            const std::uint32_t c = bcand[s0 + q];
            const bool has = c != no_candidate;
            khas[q] = has ? Real(1) : Real(0);
            if constexpr (C::friction) {
                const double sign = spring_sign(s0 + q);
                ksx[q] = has ? sign * csx[c] : 0.0;
                ksy[q] = has ? sign * csy[c] : 0.0;
                ksz[q] = has ? sign * csz[c] : 0.0;
            }
        }
        // The law in five passes over the block (kinematics; forces; moments;
        // what the advanced state transmits; torques), each keeping few enough
        // values alive for the vector registers: as one loop, half its vector
        // instructions were stack spills and reloads.
        Real *knx = blk.nx, *kny = blk.ny, *knz = blk.nz, *kvtx = blk.vtx, *kvty = blk.vty, *kvtz = blk.vtz,
             *kvn = blk.vn, *kwx = blk.wx, *kwy = blk.wy, *kwz = blk.wz, *kspin = blk.spin, *kcomp = blk.compression,
             *klax = blk.lax, *klay = blk.lay, *klaz = blk.laz, *klbx = blk.lbx, *klby = blk.lby, *klbz = blk.lbz;
        Real *ktouch = blk.touching;
#pragma GCC ivdep
        for (std::size_t b = s0; b < s1; ++b) {
            const std::size_t q = b - s0;
            const double ra = xa[3][q], rc = xc[3][q];
            const Vec3<Real> wa = R ? field3<Real>(ma, 3, q) : Vec3<Real>{},
                             wc = R ? field3<Real>(mc, 3, q) : Vec3<Real>{};
            const double dx = xc[0][q] - xa[0][q], dy = xc[1][q] - xa[1][q], dz = xc[2][q] - xa[2][q],
                         d2 = dx * dx + dy * dy + dz * dz;
            ktouch[q] = contact_touches(dx, dy, dz, at_rest ? rest[b] : ra + rc) ? Real(1) : Real(0);
            const PairKinematics<Real> k = [&]() AEDEM_INLINE_LAMBDA {
                if constexpr (is_mixed<Real>)
                    return split_kinematics(dx, dy, dz, d2, field3<Real>(ma, 0, q), field3<Real>(mc, 0, q), wa, wc, ra,
                                            rc);
                else
                    return pair_kinematics(field3<double>(xa, 0, q), field3<double>(xc, 0, q), field3<double>(ma, 0, q),
                                           field3<double>(mc, 0, q), wa, wc, ra, rc);
            }();
            if constexpr (is_mixed<Real>)
                kcomp[q] = split_compression(rest[b], d2, k.distance);
            else
                kcomp[q] = rest[b] - k.distance;
            // the contact is compressed from the same reach as the touching test
            kover[q] = at_rest ? kcomp[q] : k.overlap;
            knx[q] = k.normal.x;
            kny[q] = k.normal.y;
            knz[q] = k.normal.z;
            kvtx[q] = k.v_tangent.x;
            kvty[q] = k.v_tangent.y;
            kvtz[q] = k.v_tangent.z;
            kvn[q] = k.v_normal;
            if constexpr (R) {
                kwx[q] = k.w_rel.x;
                kwy[q] = k.w_rel.y;
                kwz[q] = k.w_rel.z;
                kspin[q] = k.mean_spin_normal;
                klax[q] = k.lever_a.x;
                klay[q] = k.lever_a.y;
                klaz[q] = k.lever_a.z;
                klbx[q] = k.lever_b.x;
                klby[q] = k.lever_b.y;
                klbz[q] = k.lever_b.z;
            }
        }
        // The pair's contact, where it touches and its pair is a candidate (a
        // pair that is not cannot touch before the list is rebuilt): the
        // contact law on the bond's kinematics, whose levers equal the
        // contact's (the contact point mid-overlap), so the torques below
        // take the contact's force with the bond's.
#pragma GCC ivdep
        for (std::size_t q = 0; q < count; ++q) {
            const Real touch = ktouch[q] * khas[q];
            ktouch[q] = touch;
            const bool on = touch != Real(0);
            const PairKinematics<Real> k{
                {knx[q], kny[q], knz[q]}, Real(0), kover[q], {}, {}, {}, {}, {kvtx[q], kvty[q], kvtz[q]}, kvn[q], {},
                R ? kspin[q] : Real(0)};
            const Real ckn = bckn[s0 + q];
            const ContactParams<Real> cpar{ckn, static_cast<Real>(m.ks_over_kn) * ckn, D ? bcn[s0 + q] : Real(0),
                                           D ? bcs[s0 + q] : Real(0), static_cast<Real>(m.friction)};
            const ContactResult<Real, double> r = [&]() AEDEM_INLINE_LAMBDA {
                if constexpr (C::friction)
                    return contact_law(k, cpar, Vec3d{ksx[q], ksy[q], ksz[q]}, static_cast<Real>(dt));
                else
                    return frictionless_contact_law<Real, double>(k, cpar);
            }();
            kcfx[q] = on ? r.force_on_b.x : Real(0);
            kcfy[q] = on ? r.force_on_b.y : Real(0);
            kcfz[q] = on ? r.force_on_b.z : Real(0);
            if constexpr (C::friction) {
                ksx[q] = on ? r.shear_spring.x : 0.0;
                ksy[q] = on ? r.shear_spring.y : 0.0;
                ksz[q] = on ? r.shear_spring.z : 0.0;
            }
            if constexpr (Energy)
                kce[q] = on ? r.strain_energy : Real(0);
            if constexpr (Budget) {
                kcv[q] = on ? r.viscous_power * static_cast<Real>(dt) : Real(0);
                kcf[q] = on ? r.friction_loss : Real(0);
            }
        }
        if constexpr (C::friction) { // the springs back; one of a pair apart is zero
            for (std::size_t q = 0; q < count; ++q) {
                const std::uint32_t c = bcand[s0 + q];
                if (c == no_candidate)
                    continue;
                const double sign = spring_sign(s0 + q);
                csx[c] = sign * ksx[q];
                csy[c] = sign * ksy[q];
                csz[c] = sign * ksz[q];
                live[c] = ktouch[q] != Real(0) ? 1 : 0;
            }
        }
#pragma GCC ivdep
        for (std::size_t b = s0; b < s1; ++b) {
            const std::size_t q = b - s0;
            const BondConstants<Real> constants{Real(0),
                                                Real(0),
                                                static_cast<Real>(kn[b]),
                                                static_cast<Real>(ks[b]),
                                                Real(0),
                                                Real(0),
                                                Real(0),
                                                Real(0),
                                                Real(0),
                                                Real(0)};
            const Vec3d fs = bond_shear_force(Vec3<Real>{knx[q], kny[q], knz[q]}, Vec3<Real>{kvtx[q], kvty[q], kvtz[q]},
                                              R ? kspin[q] : Real(0), constants, Vec3d{fsx[b], fsy[b], fsz[b]},
                                              static_cast<Real>(dt));
            fn[b] = bond_normal_force<Real, double>(constants, kcomp[q]);
            fsx[b] = fs.x;
            fsy[b] = fs.y;
            fsz[b] = fs.z;
        }
#pragma GCC ivdep
        for (std::size_t b = s0; b < s1; ++b) {
            const std::size_t q = b - s0;
            const BondConstants<Real> constants{
                Real(0), Real(0), Real(0), Real(0), static_cast<Real>(kt[b]), static_cast<Real>(kb[b]),
                Real(0), Real(0), Real(0), Real(0)};
            // without rotation the moments only turn with the plane
            const Vec3<Real> normal{knx[q], kny[q], knz[q]};
            const Vec3<Real> w = R ? Vec3<Real>{kwx[q], kwy[q], kwz[q]} : Vec3<Real>{};
            const Vec3d ms = bond_bending_moment(normal, w, R ? kspin[q] : Real(0), constants,
                                                 Vec3d{msx[b], msy[b], msz[b]}, static_cast<Real>(dt));
            mn[b] = bond_twisting_moment(normal, w, constants, mn[b], static_cast<Real>(dt));
            msx[b] = ms.x;
            msy[b] = ms.y;
            msz[b] = ms.z;
        }
#pragma GCC ivdep
        for (std::size_t b = s0; b < s1; ++b) {
            const std::size_t q = b - s0;
            // the bond's dashpots are the contact's (model.md §4: they act on bonded pairs at all times)
            const Real cn = D ? bcn[b] : Real(0), cs = D ? bcs[b] : Real(0);
            const BondConstants<Real> constants{Real(0),
                                                static_cast<Real>(disk[b]),
                                                Real(0),
                                                Real(0),
                                                Real(0),
                                                Real(0),
                                                static_cast<Real>(sig_c[b]),
                                                static_cast<Real>(tau_c[b]),
                                                cn,
                                                cs};
            const double kappa_old = kappa[b];
            const BondState<double> advanced{
                fn[b], {fsx[b], fsy[b], fsz[b]}, mn[b], {msx[b], msy[b], msz[b]}, kappa_old};
            const Vec3<Real> normal{knx[q], kny[q], knz[q]};
            BondTransmission<Real> r;
            bond_transmit(r, normal, kvn[q], {kvtx[q], kvty[q], kvtz[q]}, constants, advanced, law,
                          ktouch[q] != Real(0));
            kappa[b] = static_cast<double>(r.kappa);
            ofx[q] = r.force_on_b.x + kcfx[q];
            ofy[q] = r.force_on_b.y + kcfy[q];
            ofz[q] = r.force_on_b.z + kcfz[q];
            if constexpr (R) {
                omx[q] = r.moment_on_b.x;
                omy[q] = r.moment_on_b.y;
                omz[q] = r.moment_on_b.z;
            }
            fbroken[q] = r.broken ? Real(1) : Real(0);
            ftensile[q] = r.tensile ? Real(1) : Real(0);
            okappa[q] = kappa_old;
            okeep[q] = r.keep;
            if constexpr (Budget) {
                oviscous[q] = r.dashpot_power * static_cast<Real>(dt);
                const double kappa_new = static_cast<double>(r.kappa);
                fgrew[q] = (!r.broken && kappa_new > kappa_old && kappa_new > 1.0) ? Real(1) : Real(0);
            }
        }
        // the flags to bytes in a loop of their own: a byte stored in the law's
        // loop makes GCC vectorise it 32 lanes wide, each double value then
        // held in eight registers (most of them spilled)
        for (std::size_t q = 0; q < count; ++q) {
            obroken[s0 + q] = fbroken[q] != Real(0) ? 1 : 0;
            otensile[q] = ftensile[q] != Real(0) ? 1 : 0;
            if constexpr (Budget)
                ogrew[q] = fgrew[q] != Real(0) ? 1 : 0;
        }
        if constexpr (R) {
#pragma GCC ivdep
            for (std::size_t q = 0; q < count; ++q) {
                const Vec3<Real> force{ofx[q], ofy[q], ofz[q]}, moment{omx[q], omy[q], omz[q]};
                const Vec3<Real> ta = cross(Vec3<Real>{klax[q], klay[q], klaz[q]}, -force) - moment;
                const Vec3<Real> tb = cross(Vec3<Real>{klbx[q], klby[q], klbz[q]}, force) + moment;
                tax[q] = ta.x;
                tay[q] = ta.y;
                taz[q] = ta.z;
                tbx[q] = tb.x;
                tby[q] = tb.y;
                tbz[q] = tb.z;
            }
        }
        // The energies (bond_law's, from the new state just stored): on a
        // sampled step for every bond, for the budget only in a block where an
        // intact bond's damage grew (elsewhere its damage loss is zero).
        bool damage_grew = false;
        if constexpr (Budget)
            for (std::size_t q = 0; q < count; ++q)
                damage_grew |= ogrew[q] != 0;
        if (Energy || damage_grew) {
#pragma GCC ivdep
            for (std::size_t b = s0; b < s1; ++b) {
                const std::size_t q = b - s0;
                const BondState<Real> st{
                    static_cast<Real>(fn[b]),
                    {static_cast<Real>(fsx[b]), static_cast<Real>(fsy[b]), static_cast<Real>(fsz[b])},
                    static_cast<Real>(mn[b]),
                    {static_cast<Real>(msx[b]), static_cast<Real>(msy[b]), static_cast<Real>(msz[b])},
                    Real(0)};
                const Real undamaged = undamaged_bond_energy(st, static_cast<Real>(kn[b]), static_cast<Real>(ks[b]),
                                                             static_cast<Real>(kt[b]), static_cast<Real>(kb[b]));
                if constexpr (Energy)
                    ostored[q] = okeep[q] * undamaged;
                if constexpr (Budget) {
                    const Real loss = ((Real(1) - okeep[q]) - law.damage(static_cast<Real>(okappa[q]))) * undamaged;
                    odamage[q] = obroken[b] ? Real(0) : loss;
                }
            }
        }
        // in bond order, the running totals carried from block to block
        if constexpr (Energy) {
            add_in_order(energy, ostored, 0, count);
            add_in_order(contact_energy, kce, 0, count);
        }
        if constexpr (Budget) {
            add_in_order(losses.viscous, oviscous, 0, count);
            add_in_order(losses.viscous, kcv, 0, count);
            add_in_order(losses.friction, kcf, 0, count);
            if (damage_grew)
                add_in_order(losses.damage, odamage, 0, count);
        }
        log_breaks(s, s0, s1, blk);
        f.touch_block(bi + s0, bj + s0, count);
        for (std::size_t b = s0; b < s1; ++b) {
            const std::size_t q = b - s0;
            f.add_pair_force(bi[b], bj[b], ofx[q], ofy[q], ofz[q]);
            if constexpr (R)
                f.add_pair_torques(bi[b], bj[b], tax[q], tay[q], taz[q], tbx[q], tby[q], tbz[q]);
        }
    }
}

template <class Real, bool B, bool R, class C, bool D>
void FastKernel<Real, B, R, C, D>::log_breaks(Scene &s, std::size_t b0, std::size_t b1, const BondBlock<Real> &blk) {
    const ParticleStore &p = s.particles;
    const BondStore &bd = s.bonds;
    for_each_set_flag(bbroken_.data(), b0, b1, [&](std::size_t b) {
        const std::size_t q = b - b0;
        const std::size_t a = bd.i[b], c = bd.j[b];
        const PairKinematics<double> k = pair_kinematics(p.position(a), p.position(c), p.velocity(a), p.velocity(c),
                                                         spin_of<R>(p, a), spin_of<R>(p, c), p.radius[a], p.radius[c]);
        const Vec3d centre = p.position(a) + k.lever_a;
        // the bond's arrays hold its effective state at the break; its stresses
        // and released energy as bond_law has them
        const BondState<double> at_break{
            bd.fn[b], {bd.fsx[b], bd.fsy[b], bd.fsz[b]}, bd.mn[b], {bd.msx[b], bd.msy[b], bd.msz[b]}, bd.kappa[b]};
        const BondStress<double> stress = bond_stress(at_break, bd.disk_radius[b]);
        const double energy_before = (1.0 - s.damage.damage(blk.kappa_before[q])) *
                                     undamaged_bond_energy(at_break, bd.kn[b], bd.ks[b], bd.k_twist[b], bd.k_bend[b]);
        const Vec3d released =
            released_force_on_b(at_break, bd.kn[b], bd.ks[b], bd.k_twist[b], bd.k_bend[b], energy_before, k.normal);
        s.breaks.append(BreakRecord{s.step, s.time, bd.id[b], p.id[a], p.id[c], centre.x, centre.y, centre.z,
                                    blk.tensile[q] ? BreakMode::tensile : BreakMode::shear, stress.sigma, stress.tau,
                                    energy_before, released, p.position(c) - p.position(a)});
    });
}

} // namespace aedem::fast
