#pragma once
// The optimised kernel's member definitions, templated on the per-pair
// arithmetic type; fast_kernel_double.cpp and fast_kernel_mixed.cpp each
// instantiate one (two translation units: they compile in parallel).
#include "kernels/fast/fast_kernel_impl.hpp"

#include <stdexcept>

namespace aedem::fast {

namespace {


// This thread's share [begin, end) of n items under a static partition.
inline void chunk(std::size_t n, int t, int threads, std::size_t &begin, std::size_t &end) {
    begin = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
    end = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(threads);
}

template <class A> inline void grow(A &a, std::size_t n) {
    if (a.size() < n) a.resize(n);
}

template <class Real> inline constexpr bool is_mixed = !std::is_same_v<Real, double>;

template <class T> AEDEM_INLINE Vec3<T> vec_of(const double *x, const double *y, const double *z, std::size_t i) {
    return {static_cast<T>(x[i]), static_cast<T>(y[i]), static_cast<T>(z[i])};
}
// Fields k, k+1, k+2 of entry q of a block's field arrays.
template <class T, std::size_t N> AEDEM_INLINE Vec3<T> field3(const double (*f)[N], std::size_t k, std::size_t q) {
    return {static_cast<T>(f[k][q]), static_cast<T>(f[k + 1][q]), static_cast<T>(f[k + 2][q])};
}
// Three consecutive fields of a packed record from offset o.
template <class T> AEDEM_INLINE Vec3<T> vec_of(const double *rec, std::size_t o) {
    return {static_cast<T>(rec[o]), static_cast<T>(rec[o + 1]), static_cast<T>(rec[o + 2])};
}

// total += a[i0] + ... + a[i1 - 1], in index order, summed in a local: through
// the reference (which may alias the array) every add would be a load and a store.
template <class T> inline void add_in_order(double &total, const T *a, std::size_t i0, std::size_t i1) {
    double sum = total;
    for (std::size_t i = i0; i < i1; ++i) sum += a[i];
    total = sum;
}

// Calls f(i) for every i in [i0, i1) whose flag is set, in order, testing
// eight flags at a time (a step breaks a few bonds of thousands to millions).
template <class F> inline void for_each_set_flag(const std::uint8_t *flags, std::size_t i0, std::size_t i1, F &&f) {
    std::size_t i = i0;
    for (; i + 8 <= i1; i += 8) {
        std::uint64_t word;
        std::memcpy(&word, flags + i, 8);
        if (word == 0) continue;
        for (std::size_t q = i; q < i + 8; ++q)
            if (flags[q]) f(q);
    }
    for (; i < i1; ++i)
        if (flags[i]) f(i);
}

template <bool Rotation> inline Vec3d spin_of(const ParticleStore &p, std::size_t i) {
    if constexpr (Rotation) return {p.wx[i], p.wy[i], p.wz[i]};
    return Vec3d{};
}

} // namespace

template <class Real, bool B, bool R, bool F, bool D>
void FastKernel<Real, B, R, F, D>::pack_particles(const ParticleStore &p, std::size_t i0, std::size_t i1) {
    const double *x = p.x.data(), *y = p.y.data(), *z = p.z.data(), *rad = p.radius.data();
    const double *vx = p.vx.data(), *vy = p.vy.data(), *vz = p.vz.data();
    const double *wx = p.wx.data(), *wy = p.wy.data(), *wz = p.wz.data();
    const double *im = p.inv_mass.data(), *mass = p.mass.data();
    double *pos = pos_.data(), *mot = mot_.data();
#pragma omp simd
    for (std::size_t i = i0; i < i1; ++i) {
        double *q = pos + 4 * i, *m = mot + 8 * i;
        q[0] = x[i]; q[1] = y[i]; q[2] = z[i]; q[3] = rad[i];
        m[0] = vx[i]; m[1] = vy[i]; m[2] = vz[i];
        m[3] = R ? wx[i] : 0.0; m[4] = R ? wy[i] : 0.0; m[5] = R ? wz[i] : 0.0;
        m[6] = im[i]; m[7] = mass[i];
    }
}

template <class Real, bool B, bool R, bool F, bool D>
template <bool Energy, bool Budget>
void FastKernel<Real, B, R, F, D>::bond_loop(Scene &s, typename Forces::View f, std::size_t b0, std::size_t b1,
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
    const double *rest = bd.rest_distance.data(), *disk = bd.disk_radius.data(), *kn = bd.kn.data(),
                 *ks = bd.ks.data(), *kt = bd.k_twist.data(), *kb = bd.k_bend.data(),
                 *sig_c = bd.tensile_strength.data(), *tau_c = bd.shear_strength.data();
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
    double *csx = cp.fsx.data(), *csy = cp.fsy.data(), *csz = cp.fsz.data();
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
            if constexpr (F) {
                const double sign = spring_sign(s0 + q);
                ksx[q] = has ? sign * csx[c] : 0.0; ksy[q] = has ? sign * csy[c] : 0.0;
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
            const Vec3<Real> wa = R ? field3<Real>(ma, 3, q) : Vec3<Real>{}, wc = R ? field3<Real>(mc, 3, q) : Vec3<Real>{};
            const double dx = xc[0][q] - xa[0][q], dy = xc[1][q] - xa[1][q], dz = xc[2][q] - xa[2][q],
                         d2 = dx * dx + dy * dy + dz * dz;
            ktouch[q] = contact_touches(dx, dy, dz, at_rest ? rest[b] : ra + rc) ? Real(1) : Real(0);
            const PairKinematics<Real> k = [&]() AEDEM_INLINE_LAMBDA {
                if constexpr (is_mixed<Real>)
                    return split_kinematics(dx, dy, dz, d2, field3<Real>(ma, 0, q), field3<Real>(mc, 0, q), wa, wc, ra, rc);
                else
                    return pair_kinematics(field3<double>(xa, 0, q), field3<double>(xc, 0, q), field3<double>(ma, 0, q),
                                           field3<double>(mc, 0, q), wa, wc, ra, rc);
            }();
            if constexpr (is_mixed<Real>) kcomp[q] = split_compression(rest[b], d2, k.distance);
            else kcomp[q] = rest[b] - k.distance;
            // the contact is compressed from the same reach as the touching test
            kover[q] = at_rest ? kcomp[q] : k.overlap;
            knx[q] = k.normal.x; kny[q] = k.normal.y; knz[q] = k.normal.z;
            kvtx[q] = k.v_tangent.x; kvty[q] = k.v_tangent.y; kvtz[q] = k.v_tangent.z;
            kvn[q] = k.v_normal;
            if constexpr (R) {
                kwx[q] = k.w_rel.x; kwy[q] = k.w_rel.y; kwz[q] = k.w_rel.z;
                kspin[q] = k.mean_spin_normal;
                klax[q] = k.lever_a.x; klay[q] = k.lever_a.y; klaz[q] = k.lever_a.z;
                klbx[q] = k.lever_b.x; klby[q] = k.lever_b.y; klbz[q] = k.lever_b.z;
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
            const PairKinematics<Real> k{{knx[q], kny[q], knz[q]}, Real(0), kover[q], {}, {}, {}, {},
                                         {kvtx[q], kvty[q], kvtz[q]}, kvn[q], {}, R ? kspin[q] : Real(0)};
            const Real ckn = bckn[s0 + q];
            const ContactParams<Real> cpar{ckn, static_cast<Real>(m.ks_over_kn) * ckn, D ? bcn[s0 + q] : Real(0),
                                           D ? bcs[s0 + q] : Real(0), static_cast<Real>(m.friction)};
            const ContactResult<Real, double> r = [&]() AEDEM_INLINE_LAMBDA {
                if constexpr (F) return contact_law(k, cpar, Vec3d{ksx[q], ksy[q], ksz[q]}, static_cast<Real>(dt));
                else return frictionless_contact_law<Real, double>(k, cpar);
            }();
            kcfx[q] = on ? r.force_on_b.x : Real(0); kcfy[q] = on ? r.force_on_b.y : Real(0);
            kcfz[q] = on ? r.force_on_b.z : Real(0);
            if constexpr (F) {
                ksx[q] = on ? r.shear_spring.x : 0.0; ksy[q] = on ? r.shear_spring.y : 0.0;
                ksz[q] = on ? r.shear_spring.z : 0.0;
            }
            if constexpr (Energy) kce[q] = on ? r.strain_energy : Real(0);
            if constexpr (Budget) {
                kcv[q] = on ? r.viscous_power * static_cast<Real>(dt) : Real(0);
                kcf[q] = on ? r.friction_loss : Real(0);
            }
        }
        if constexpr (F) { // the springs back; one of a pair apart is zero
            for (std::size_t q = 0; q < count; ++q) {
                const std::uint32_t c = bcand[s0 + q];
                if (c == no_candidate) continue;
                const double sign = spring_sign(s0 + q);
                csx[c] = sign * ksx[q]; csy[c] = sign * ksy[q]; csz[c] = sign * ksz[q];
                live[c] = ktouch[q] != Real(0) ? 1 : 0;
            }
        }
#pragma GCC ivdep
        for (std::size_t b = s0; b < s1; ++b) {
            const std::size_t q = b - s0;
            const BondConstants<Real> constants{Real(0), Real(0), static_cast<Real>(kn[b]), static_cast<Real>(ks[b]),
                                                Real(0), Real(0), Real(0), Real(0), Real(0), Real(0)};
            const Vec3d fs = bond_shear_force(Vec3<Real>{knx[q], kny[q], knz[q]}, Vec3<Real>{kvtx[q], kvty[q], kvtz[q]},
                                              R ? kspin[q] : Real(0), constants, Vec3d{fsx[b], fsy[b], fsz[b]},
                                              static_cast<Real>(dt));
            fn[b] = bond_normal_force<Real, double>(constants, kcomp[q]);
            fsx[b] = fs.x; fsy[b] = fs.y; fsz[b] = fs.z;
        }
#pragma GCC ivdep
        for (std::size_t b = s0; b < s1; ++b) {
            const std::size_t q = b - s0;
            const BondConstants<Real> constants{Real(0), Real(0), Real(0), Real(0), static_cast<Real>(kt[b]),
                                                static_cast<Real>(kb[b]), Real(0), Real(0), Real(0), Real(0)};
            // without rotation the moments only turn with the plane
            const Vec3<Real> normal{knx[q], kny[q], knz[q]};
            const Vec3<Real> w = R ? Vec3<Real>{kwx[q], kwy[q], kwz[q]} : Vec3<Real>{};
            const Vec3d ms = bond_bending_moment(normal, w, R ? kspin[q] : Real(0), constants,
                                                 Vec3d{msx[b], msy[b], msz[b]}, static_cast<Real>(dt));
            mn[b] = bond_twisting_moment(normal, w, constants, mn[b], static_cast<Real>(dt));
            msx[b] = ms.x; msy[b] = ms.y; msz[b] = ms.z;
        }
#pragma GCC ivdep
        for (std::size_t b = s0; b < s1; ++b) {
            const std::size_t q = b - s0;
            // the bond's dashpots are the contact's (model.md §4: they act on bonded pairs at all times)
            const Real cn = D ? bcn[b] : Real(0), cs = D ? bcs[b] : Real(0);
            const BondConstants<Real> constants{Real(0), static_cast<Real>(disk[b]), Real(0), Real(0), Real(0), Real(0),
                                                static_cast<Real>(sig_c[b]), static_cast<Real>(tau_c[b]), cn, cs};
            const double kappa_old = kappa[b];
            const BondState<double> advanced{fn[b], {fsx[b], fsy[b], fsz[b]}, mn[b], {msx[b], msy[b], msz[b]}, kappa_old};
            const Vec3<Real> normal{knx[q], kny[q], knz[q]};
            BondTransmission<Real> r;
            bond_transmit(r, normal, kvn[q], {kvtx[q], kvty[q], kvtz[q]}, constants, advanced, law, ktouch[q] != Real(0));
            kappa[b] = static_cast<double>(r.kappa);
            ofx[q] = r.force_on_b.x + kcfx[q]; ofy[q] = r.force_on_b.y + kcfy[q]; ofz[q] = r.force_on_b.z + kcfz[q];
            if constexpr (R) { omx[q] = r.moment_on_b.x; omy[q] = r.moment_on_b.y; omz[q] = r.moment_on_b.z; }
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
            if constexpr (Budget) ogrew[q] = fgrew[q] != Real(0) ? 1 : 0;
        }
        if constexpr (R) {
#pragma GCC ivdep
            for (std::size_t q = 0; q < count; ++q) {
                const Vec3<Real> force{ofx[q], ofy[q], ofz[q]}, moment{omx[q], omy[q], omz[q]};
                const Vec3<Real> ta = cross(Vec3<Real>{klax[q], klay[q], klaz[q]}, -force) - moment;
                const Vec3<Real> tb = cross(Vec3<Real>{klbx[q], klby[q], klbz[q]}, force) + moment;
                tax[q] = ta.x; tay[q] = ta.y; taz[q] = ta.z;
                tbx[q] = tb.x; tby[q] = tb.y; tbz[q] = tb.z;
            }
        }
        // The energies (bond_law's, from the new state just stored): on a
        // sampled step for every bond, for the budget only in a block where an
        // intact bond's damage grew (elsewhere its damage loss is zero).
        bool damage_grew = false;
        if constexpr (Budget)
            for (std::size_t q = 0; q < count; ++q) damage_grew |= ogrew[q] != 0;
        if (Energy || damage_grew) {
#pragma GCC ivdep
            for (std::size_t b = s0; b < s1; ++b) {
                const std::size_t q = b - s0;
                const BondState<Real> st{static_cast<Real>(fn[b]),
                                         {static_cast<Real>(fsx[b]), static_cast<Real>(fsy[b]), static_cast<Real>(fsz[b])},
                                         static_cast<Real>(mn[b]),
                                         {static_cast<Real>(msx[b]), static_cast<Real>(msy[b]), static_cast<Real>(msz[b])},
                                         Real(0)};
                const Real undamaged = undamaged_bond_energy(st, static_cast<Real>(kn[b]), static_cast<Real>(ks[b]),
                                                             static_cast<Real>(kt[b]), static_cast<Real>(kb[b]));
                if constexpr (Energy) ostored[q] = okeep[q] * undamaged;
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
            if (damage_grew) add_in_order(losses.damage, odamage, 0, count);
        }
        log_breaks(s, s0, s1, blk);
        f.touch_block(bi + s0, bj + s0, count);
        for (std::size_t b = s0; b < s1; ++b) {
            const std::size_t q = b - s0;
            f.add_pair_force(bi[b], bj[b], ofx[q], ofy[q], ofz[q]);
            if constexpr (R) f.add_pair_torques(bi[b], bj[b], tax[q], tay[q], taz[q], tbx[q], tby[q], tbz[q]);
        }
    }
}

template <class Real, bool B, bool R, bool F, bool D>
void FastKernel<Real, B, R, F, D>::log_breaks(Scene &s, std::size_t b0, std::size_t b1, const BondBlock<Real> &blk) {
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
        const BondState<double> at_break{bd.fn[b], {bd.fsx[b], bd.fsy[b], bd.fsz[b]}, bd.mn[b],
                                         {bd.msx[b], bd.msy[b], bd.msz[b]}, bd.kappa[b]};
        const BondStress<double> stress = bond_stress(at_break, bd.disk_radius[b]);
        const double energy_before = (1.0 - s.damage.damage(blk.kappa_before[q])) *
                                     undamaged_bond_energy(at_break, bd.kn[b], bd.ks[b], bd.k_twist[b], bd.k_bend[b]);
        const Vec3d released = released_force_on_b(at_break, bd.kn[b], bd.ks[b], bd.k_twist[b], bd.k_bend[b],
                                                   energy_before, k.normal);
        s.breaks.append(BreakRecord{s.step, s.time, bd.id[b], p.id[a], p.id[c], centre.x, centre.y, centre.z,
                                    blk.tensile[q] ? BreakMode::tensile : BreakMode::shear, stress.sigma, stress.tau,
                                    energy_before, released, p.position(c) - p.position(a)});
    });
}

template <class Real, bool B, bool R, bool F, bool D>
template <bool Energy, bool Budget>
void FastKernel<Real, B, R, F, D>::contact_loop(Scene &s, typename Forces::View f, std::size_t c0, std::size_t c1,
                                                double &energy, Losses &losses, ContactBlock<Real> &blk) {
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
    double *fsx = cp.fsx.data(), *fsy = cp.fsy.data(), *fsz = cp.fsz.data();
    // a scene without bonds has no bonded rest distances: its reach is rA + rB
    const double *creach = cp.reach.data();
    // indexed by the slot t of a touching candidate in the block
    Real *ofx = blk.fx, *ofy = blk.fy, *ofz = blk.fz;
    Real *tax = blk.tax, *tay = blk.tay, *taz = blk.taz, *tbx = blk.tbx, *tby = blk.tby, *tbz = blk.tbz;
    Real *oe = blk.energy, *oviscous = blk.viscous, *ofriction = blk.friction;
    std::uint32_t *touching_list = blk.candidate, *ta_list = blk.a, *tb_list = blk.b;
    std::uint8_t *tnow = blk.touching, *live = spring_live_.data();
    double *tsx = blk.sx, *tsy = blk.sy, *tsz = blk.sz, *treach = blk.reach;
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
            if constexpr (F) tnow[k - s0] = touching ? 1 : 0;
        }
        if constexpr (F) { // the springs of the pairs that came apart are cleared
            for (std::size_t k = s0; k < s1; ++k) {
                const std::size_t c = B ? fr[k] : k;
                const std::uint8_t now = tnow[k - s0];
                if (live[c] > now) fsx[c] = fsy[c] = fsz[c] = 0.0;
                live[c] = now;
            }
        }
        for (std::size_t t = 0; t < touching_count; ++t) {
            const std::size_t c = touching_list[t];
            treach[t] = B ? creach[c] : pos[4 * static_cast<std::size_t>(ta_list[t]) + 3] + pos[4 * static_cast<std::size_t>(tb_list[t]) + 3];
            if constexpr (F) {
                tsx[t] = fsx[c]; tsy[t] = fsy[c]; tsz[t] = fsz[c];
            }
        }
        blk.side_a.fill(pos, mot, ta_list, touching_count);
        blk.side_b.fill(pos, mot, tb_list, touching_count);
#pragma GCC ivdep
        for (std::size_t t = 0; t < touching_count; ++t) {
            const double ra = xa[3][t], rb = xb[3][t];
            const Vec3<Real> wa = R ? field3<Real>(ma, 3, t) : Vec3<Real>{}, wb = R ? field3<Real>(mb, 3, t) : Vec3<Real>{};
            // initialised, not assigned: an aggregate assignment blocks vectorisation
            const PairKinematics<Real> k = [&]() AEDEM_INLINE_LAMBDA {
                if constexpr (is_mixed<Real>) {
                    const double dx = xb[0][t] - xa[0][t], dy = xb[1][t] - xa[1][t], dz = xb[2][t] - xa[2][t];
                    return split_kinematics(dx, dy, dz, dx * dx + dy * dy + dz * dz, field3<Real>(ma, 0, t),
                                            field3<Real>(mb, 0, t), wa, wb, ra, rb, treach[t]);
                } else {
                    return contact_kinematics(field3<double>(xa, 0, t), field3<double>(xb, 0, t), field3<double>(ma, 0, t),
                                              field3<double>(mb, 0, t), wa, wb, ra, rb, treach[t]);
                }
            }();
            const Real m_eff = D ? effective_mass(static_cast<Real>(ma[6][t]), static_cast<Real>(mb[6][t]),
                                                  static_cast<Real>(ma[7][t]), static_cast<Real>(mb[7][t]))
                                 : Real(0);
            const ContactParams<Real> cpar =
                ContactParams<Real>::template pair<D>(m, ra, rb, m_eff, static_cast<Real>(m.friction));
            const ContactResult<Real, double> r = [&]() AEDEM_INLINE_LAMBDA {
                if constexpr (F) return contact_law(k, cpar, Vec3d{tsx[t], tsy[t], tsz[t]}, static_cast<Real>(dt));
                else return frictionless_contact_law<Real, double>(k, cpar);
            }();
            if constexpr (F) {
                tsx[t] = r.shear_spring.x; tsy[t] = r.shear_spring.y; tsz[t] = r.shear_spring.z;
            }
            ofx[t] = r.force_on_b.x; ofy[t] = r.force_on_b.y; ofz[t] = r.force_on_b.z;
            if constexpr (R) {
                const Vec3<Real> ta = cross(k.lever_a, -r.force_on_b), tb = cross(k.lever_b, r.force_on_b);
                tax[t] = ta.x; tay[t] = ta.y; taz[t] = ta.z;
                tbx[t] = tb.x; tby[t] = tb.y; tbz[t] = tb.z;
            }
            if constexpr (Energy) oe[t] = r.strain_energy;
            if constexpr (Budget) {
                oviscous[t] = r.viscous_power * static_cast<Real>(dt);
                ofriction[t] = r.friction_loss;
            }
        }
        if constexpr (Energy) add_in_order(energy, oe, 0, touching_count);
        if constexpr (Budget) {
            add_in_order(losses.viscous, oviscous, 0, touching_count);
            add_in_order(losses.friction, ofriction, 0, touching_count);
        }
        f.touch_block(ta_list, tb_list, touching_count);
        for (std::size_t t = 0; t < touching_count; ++t) {
            if constexpr (F) {
                const std::size_t c = touching_list[t];
                fsx[c] = tsx[t]; fsy[c] = tsy[t]; fsz[c] = tsz[t];
            }
            f.add_pair_force(ta_list[t], tb_list[t], ofx[t], ofy[t], ofz[t]);
            if constexpr (R) f.add_pair_torques(ta_list[t], tb_list[t], tax[t], tay[t], taz[t], tbx[t], tby[t], tbz[t]);
        }
    }
}

template <class Real, bool B, bool R, bool F, bool D>
template <bool Energy, bool Budget>
void FastKernel<Real, B, R, F, D>::platen_loop(Scene &s, std::size_t pk, typename Forces::View f, int piece,
                                               int pieces, double &energy, Losses &losses, Vec3d &total) {
    ParticleStore &p = s.particles;
    const Platen &pl = s.platens[pk];
    PlatenCandidates &pc = platens_[pk];
    const Vec3d origin = s.platen_position(pl);
    const MaterialParams m = s.material;
    std::size_t q0, q1;
    chunk(pc.particle.size(), piece, pieces, q0, q1);
    for (std::size_t q = q0; q < q1; ++q) {
        const std::size_t i = pc.particle[q];
        const double gap = dot(p.position(i) - origin, pl.normal);
        if (gap >= p.radius[i]) {
            pc.fsx[q] = pc.fsy[q] = pc.fsz[q] = 0.0;
            continue;
        }
        const PairKinematics<double> k = wall_kinematics(pl.normal, gap, pl.velocity, p.velocity(i), spin_of<R>(p, i), p.radius[i]);
        const ContactParams<double> cpar = ContactParams<double>::template wall<D>(m, p.radius[i], p.mass[i], pl.friction);
        ContactResult<double> r;
        if constexpr (F) {
            r = contact_law(k, cpar, Vec3d{pc.fsx[q], pc.fsy[q], pc.fsz[q]}, s.dt);
            pc.fsx[q] = r.shear_spring.x; pc.fsy[q] = r.shear_spring.y; pc.fsz[q] = r.shear_spring.z;
        } else {
            r = frictionless_contact_law(k, cpar);
        }
        f.add_force(i, r.force_on_b.x, r.force_on_b.y, r.force_on_b.z);
        if constexpr (R) {
            const Vec3d t = cross(k.lever_b, r.force_on_b);
            f.add_torque(i, t.x, t.y, t.z);
        }
        total += r.force_on_b;
        if constexpr (Energy) energy += r.strain_energy;
        if constexpr (Budget) {
            losses.viscous += r.viscous_power * s.dt;
            losses.friction += r.friction_loss;
        }
    }
}

template <class Real, bool B, bool R, bool F, bool D>
template <bool Energy, bool Integrate, bool Budget, bool Profile>
LeapfrogResult FastKernel<Real, B, R, F, D>::region(Scene &s, PhaseTimes *times) {
    ParticleStore &p = s.particles;
    // The chunks are fixed when the kernel is made (see FastOptions): the
    // threads running them now may be fewer (or more).
    const int chunks = chunks_;
    const std::size_t n = p.size(), nb = B ? s.bonds.size() : 0;
    // A small scene runs on one thread (the same chunks, so the same
    // results): below a few thousand pairs per thread the barriers cost more
    // than the second thread saves.
    const std::size_t pairs = nb + verlet_.pairs().size(), per = options_.pairs_per_thread;
    const int by_work = per == 0 ? chunks : static_cast<int>(std::min<std::size_t>(std::max<std::size_t>(pairs / per, 1), 4096));
    const int threads = std::min({omp_get_max_threads(), chunks, by_work});
    forces_.prepare(p.size(), chunks);
    forces_.begin_step();
    const std::size_t nchunks = static_cast<std::size_t>(chunks);
    if constexpr (B) {
        grow(bbroken_, nb);
        if (bond_ckn_.size() != nb) set_bond_contacts(s); // a new kernel, or one restored from a checkpoint
        if (bond_blocks_.size() < nchunks) bond_blocks_.resize(nchunks);
    }
    if constexpr (B)
        if (!bonds_mapped_ || bond_candidate_.size() != nb) map_bonded_candidates(s);
    if (contact_blocks_.size() < nchunks) contact_blocks_.resize(nchunks);
    grow(pos_, 4 * n + 4); // a spare record: gather_records reads whole lines
    grow(mot_, 8 * n);
    const std::size_t nc = B ? free_.size() : verlet_.pairs().size(); // the contact loop's candidates
    const std::size_t np = s.platens.size();
    // per-step scratch kept in the kernel: assign reuses the capacity, so the hot path does not allocate
    std::vector<Vec3d> &platen_force = platen_force_;
    platen_force.assign(nchunks * np, Vec3d{});
    // per chunk: bond energy, contact energy, 2 x kinetic energy, external work,
    // viscous, friction and damage losses, local damping's loss (padded to a cache line each: no
    // false sharing between threads)
    constexpr std::size_t stride = 8;
    std::vector<double> &partial = partial_;
    partial.assign(nchunks * stride, 0.0);
    s.totals = StepTotals{};
    double worst = 0.0;
    const Vec3d gravity = s.gravity;
    const double dt = s.dt, alpha = s.local_damping;
    // thread 0's stamps: start, packed, bonds, contacts, platens, barrier passed, integrated
    double stamp[7] = {};
    const auto mark = [&stamp](int t, int k) {
        if constexpr (Profile) {
            if (t == 0) stamp[k] = omp_get_wtime();
        }
    };
    // The step's body for thread t of `threads`: in a parallel region when
    // there are several, called directly on one (a tiny scene, or a busy
    // machine's governor), where a region's fork, join and barriers are all
    // cost and no gain. Its barriers bind to the region it runs in, if any.
    const auto body = [&](const int t) AEDEM_INLINE_LAMBDA {
        mark(t, 0);
        // consecutive chunks per thread: a thread then gathers mostly what it wrote itself
        const int first = chunks * t / threads, last = chunks * (t + 1) / threads;
        for (int c = first; c < last; ++c) {
            std::size_t i0, i1;
            chunk(n, c, chunks, i0, i1);
            pack_particles(p, i0, i1);
        }
#pragma omp barrier
        mark(t, 1);
        double part[3] = {}; // bonds, contacts, platens of this thread's chunks (profile only)
        for (int c = first; c < last; ++c) {
            const typename Forces::View f = forces_.view(c);
            double e_b = 0.0, e_c = 0.0; // bonds; contacts, the bonded pairs' first
            Losses losses;
            std::size_t c0, c1;
            double clock0 = 0.0, clock1 = 0.0, clock2 = 0.0;
            if constexpr (Profile) clock0 = omp_get_wtime();
            if constexpr (B) {
                chunk(nb, c, chunks, c0, c1);
                bond_loop<Energy, Budget>(s, f, c0, c1, e_b, e_c, losses, bond_blocks_[static_cast<std::size_t>(c)]);
            }
            if constexpr (Profile) clock1 = omp_get_wtime();
            chunk(nc, c, chunks, c0, c1);
            contact_loop<Energy, Budget>(s, f, c0, c1, e_c, losses, contact_blocks_[static_cast<std::size_t>(c)]);
            if constexpr (Profile) clock2 = omp_get_wtime();
            for (std::size_t k = 0; k < np; ++k)
                platen_loop<Energy, Budget>(s, k, f, c, chunks, e_c, losses,
                                            platen_force[static_cast<std::size_t>(c) * np + k]);
            if constexpr (Profile) {
                part[0] += clock1 - clock0;
                part[1] += clock2 - clock1;
                part[2] += omp_get_wtime() - clock2;
            }
            double *mine = &partial[static_cast<std::size_t>(c) * stride];
            mine[0] = e_b;
            mine[1] = e_c;
            mine[4] = losses.viscous;
            mine[5] = losses.friction;
            mine[6] = losses.damage;
        }
        if constexpr (Profile) {
            if (t == 0) {
                times->bonds = part[0];
                times->contacts = part[1];
                times->platens = part[2];
            }
        }
        mark(t, 4);
#pragma omp barrier
        mark(t, 5);
        double local_worst = 0.0;
        for (int c = first; c < last; ++c) {
            std::size_t i0, i1;
            chunk(n, c, chunks, i0, i1);
            forces_.template gather<R>(p, i0, i1);
            if constexpr (Integrate) {
                LeapfrogSums sums;
                leapfrog_range<R>(p, i0, i1, gravity, dt, alpha, sums);
                partial[static_cast<std::size_t>(c) * stride + 2] = sums.ke2;
                partial[static_cast<std::size_t>(c) * stride + 3] = sums.work;
                partial[static_cast<std::size_t>(c) * stride + 7] = sums.damped;
                if (!(sums.worst <= local_worst)) local_worst = sums.worst; // also takes NaN
            }
        }
        mark(t, 6);
        return local_worst;
    };
    if (threads == 1) {
        worst = body(0);
    } else {
#pragma omp parallel num_threads(threads) reduction(max : worst)
        {
            const double local_worst = body(omp_get_thread_num());
            worst = !(local_worst <= worst) ? local_worst : worst; // NaN survives the max reduction
        }
    }
    if constexpr (Profile) {
        times->zero = stamp[1] - stamp[0];
        times->wait = stamp[5] - stamp[4];
        times->integrate = stamp[6] - stamp[5];
    }
    double e_bond = 0.0, e_contact = 0.0, ke2 = 0.0, work = 0.0;
    Losses losses;
    for (std::size_t c = 0; c < nchunks; ++c) {
        e_bond += partial[c * stride];
        e_contact += partial[c * stride + 1];
        ke2 += partial[c * stride + 2];
        work += partial[c * stride + 3];
        losses.viscous += partial[c * stride + 4];
        losses.friction += partial[c * stride + 5];
        losses.damage += partial[c * stride + 6];
        losses.viscous += partial[c * stride + 7];
    }
    for (std::size_t k = 0; k < np; ++k) {
        Platen &pl = s.platens[k];
        pl.force_on_particles = Vec3d{};
        for (std::size_t c = 0; c < nchunks; ++c) pl.force_on_particles += platen_force[c * np + k];
        if constexpr (Integrate) pl.work += dot(pl.force_on_particles, pl.velocity) * dt;
    }
    if constexpr (Energy) {
        s.totals.bond_strain_energy = e_bond;
        s.totals.contact_strain_energy = e_contact;
    }
    if constexpr (Budget) {
        s.totals.viscous_loss = losses.viscous;
        s.totals.friction_loss = losses.friction;
        s.totals.damage_loss = losses.damage;
    }
    LeapfrogResult r;
    r.kinetic_energy = 0.5 * ke2;
    r.external_work = work;
    r.max_step_over_radius = worst;
    r.finite = std::isfinite(worst) && std::isfinite(ke2);
    return r;
}

template <class Real, bool B, bool R, bool F, bool D>
void FastKernel<Real, B, R, F, D>::set_bond_contacts(const Scene &s) {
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

template <class Real, bool B, bool R, bool F, bool D>
void FastKernel<Real, B, R, F, D>::map_bonded_candidates(const Scene &s) {
    const ContactStore &cp = verlet_.pairs();
    const std::size_t nc = cp.size(), nb = s.bonds.size();
    std::vector<std::pair<std::uint64_t, std::uint32_t>> by_pair(nc);
    for (std::size_t c = 0; c < nc; ++c) by_pair[c] = {BondedRest::key_of(cp.i[c], cp.j[c]), static_cast<std::uint32_t>(c)};
    std::sort(by_pair.begin(), by_pair.end());
    std::vector<std::uint8_t> held(nc, 0);
    bond_candidate_.assign(nb, no_candidate);
    for (std::size_t b = 0; b < nb; ++b) {
        const std::uint64_t k = BondedRest::key_of(s.bonds.i[b], s.bonds.j[b]);
        const auto it = std::lower_bound(by_pair.begin(), by_pair.end(), std::pair<std::uint64_t, std::uint32_t>{k, 0});
        if (it == by_pair.end() || it->first != k) continue;
        if (held[it->second])
            throw std::logic_error("fast kernel: two bonds join particles " + std::to_string(s.bonds.i[b]) + " and " +
                                   std::to_string(s.bonds.j[b]));
        held[it->second] = 1;
        bond_candidate_[b] = it->second;
    }
    free_.clear();
    free_.reserve(nc); // broken bonds add theirs without allocating
    for (std::size_t c = 0; c < nc; ++c)
        if (!held[c]) free_.push_back(static_cast<std::uint32_t>(c));
    bonds_mapped_ = true;
}

template <class Real, bool B, bool R, bool F, bool D>
std::size_t FastKernel<Real, B, R, F, D>::finish_breaks(Scene &s) {
    const std::size_t fresh = s.breaks.size() - log_mark_;
    s.totals.breaks_this_step = fresh;
    if (fresh == 0) return 0;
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
            if (c != no_candidate) free_.insert(std::upper_bound(free_.begin(), free_.end(), c), c);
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

template <class Real, bool B, bool R, bool F, bool D>
void FastKernel<Real, B, R, F, D>::maybe_rebuild(Scene &s) {
    ParticleStore &p = s.particles;
    double travel = 0.0;
    for (std::size_t k = 0; k < s.platens.size(); ++k)
        travel = std::max(travel, norm(s.platen_position(s.platens[k]) - platens_[k].origin_at_build));
    if (verlet_.max_displacement(p) + travel <= 0.5 * verlet_.skin()) return;
    if (options_.reorder && p.size() > 1) {
        double r_max = 0.0;
        for (double r : p.radius) r_max = std::max(r_max, r);
        const std::vector<std::uint32_t> new_index = reorder_scene(s, morton_order(p, 2.0 * r_max));
        if constexpr (B) set_bond_contacts(s);
        remap_contacts(verlet_.pairs(), new_index);
        for (PlatenCandidates &pc : platens_)
            for (auto &q : pc.particle) q = new_index[q];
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
        for (std::size_t q = 0; q < old.particle.size(); ++q) slot[old.particle[q]] = q;
        PlatenCandidates next;
        next.origin_at_build = s.platen_position(pl);
        for (std::size_t i = 0, owned = owned_count(p); i < owned; ++i) {
            const double gap = dot(p.position(i) - next.origin_at_build, pl.normal) - p.radius[i];
            if (gap >= skin) continue;
            const std::size_t q = slot[i];
            next.particle.push_back(static_cast<std::uint32_t>(i));
            next.fsx.push_back(q == static_cast<std::size_t>(-1) ? 0.0 : old.fsx[q]);
            next.fsy.push_back(q == static_cast<std::size_t>(-1) ? 0.0 : old.fsy[q]);
            next.fsz.push_back(q == static_cast<std::size_t>(-1) ? 0.0 : old.fsz[q]);
        }
        platens_[k] = std::move(next);
    }
}

template <class Real, bool B, bool R, bool F, bool D>
void FastKernel<Real, B, R, F, D>::drop_pairs_of_others(const ParticleStore &p) {
    if (options_.owned == FastOptions::every) return;
    ContactStore &cp = verlet_.pairs();
    const std::size_t owned = owned_count(p);
    std::size_t out = 0;
    for (std::size_t c = 0; c < cp.size(); ++c) {
        if (!computes_pair(cp.i[c], cp.j[c], p.id.data(), owned)) continue;
        if (out != c) cp.for_each_array([c, out](auto &a) { a[out] = a[c]; });
        ++out;
    }
    cp.resize(out);
}

template <class Real, bool B, bool R, bool F, bool D>
KernelState FastKernel<Real, B, R, F, D>::save_state() const {
    KernelState k;
    const VerletList::State v = verlet_.state();
    k.indices["features"] = {B, R, F, D};
    k.indices["pair_precision_bits"] = {8 * sizeof(Real)};
    k.indices["verlet_built"] = {v.built};
    k.indices["verlet_i"].assign(v.pairs.i.begin(), v.pairs.i.end());
    k.indices["verlet_j"].assign(v.pairs.j.begin(), v.pairs.j.end());
    k.reals["verlet_fsx"].assign(v.pairs.fsx.begin(), v.pairs.fsx.end());
    k.reals["verlet_fsy"].assign(v.pairs.fsy.begin(), v.pairs.fsy.end());
    k.reals["verlet_fsz"].assign(v.pairs.fsz.begin(), v.pairs.fsz.end());
    k.reals["verlet_x0"].assign(v.x0.begin(), v.x0.end());
    k.reals["verlet_y0"].assign(v.y0.begin(), v.y0.end());
    k.reals["verlet_z0"].assign(v.z0.begin(), v.z0.end());
    for (std::size_t q = 0; q < platens_.size(); ++q) {
        const PlatenCandidates &pc = platens_[q];
        const std::string g = "platen" + std::to_string(q) + "_";
        k.indices[g + "particle"].assign(pc.particle.begin(), pc.particle.end());
        k.reals[g + "fsx"].assign(pc.fsx.begin(), pc.fsx.end());
        k.reals[g + "fsy"].assign(pc.fsy.begin(), pc.fsy.end());
        k.reals[g + "fsz"].assign(pc.fsz.begin(), pc.fsz.end());
        k.reals[g + "origin"] = {pc.origin_at_build.x, pc.origin_at_build.y, pc.origin_at_build.z};
    }
    return k;
}

namespace {

template <class T>
const std::vector<T> &field(const std::map<std::string, std::vector<T>> &m, const std::string &name, std::size_t size = 0,
                            bool sized = false) {
    const auto it = m.find(name);
    if (it == m.end()) throw std::invalid_argument("kernel state: " + name + " is missing");
    if (sized && it->second.size() != size) throw std::invalid_argument("kernel state: " + name + " has the wrong length");
    return it->second;
}

} // namespace

template <class Real, bool B, bool R, bool F, bool D>
void FastKernel<Real, B, R, F, D>::restore_state(const Scene &s, const KernelState &k) {
    const std::size_t particles = s.particles.size();
    const std::vector<std::uint32_t> features{B, R, F, D};
    if (field(k.indices, "features") != features)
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
        if (!(vi[c] < vj[c] && vj[c] < particles)) throw std::invalid_argument("kernel state: a candidate pair is out of range");
    const auto copy = [](const std::vector<double> &from, AlignedVector<double> &to) { to.assign(from.begin(), from.end()); };
    copy(field(k.reals, "verlet_fsx", n, true), v.pairs.fsx);
    copy(field(k.reals, "verlet_fsy", n, true), v.pairs.fsy);
    copy(field(k.reals, "verlet_fsz", n, true), v.pairs.fsz);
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
            if (i >= particles) throw std::invalid_argument("kernel state: a platen candidate is out of range");
        copy(field(k.reals, g + "fsx", m, true), pc.fsx);
        copy(field(k.reals, g + "fsy", m, true), pc.fsy);
        copy(field(k.reals, g + "fsz", m, true), pc.fsz);
        const auto &o = field(k.reals, g + "origin", 3, true);
        pc.origin_at_build = {o[0], o[1], o[2]};
    }
}

template <class Real, bool B, bool R, bool F, bool D>
void FastKernel<Real, B, R, F, D>::sync_contacts(Scene &s) {
    const ParticleStore &p = s.particles;
    const ContactStore &cp = verlet_.pairs();
    s.contacts.clear();
    for (std::size_t c = 0; c < cp.size(); ++c) {
        const std::size_t a = cp.i[c], b = cp.j[c];
        const Vec3d d = p.position(b) - p.position(a);
        if (contact_touches(d.x, d.y, d.z, cp.reach[c])) // the test the contact loop applies
            s.contacts.push(cp.i[c], cp.j[c], cp.fsx[c], cp.fsy[c], cp.fsz[c], cp.reach[c]);
    }
    for (std::size_t k = 0; k < s.platens.size(); ++k) {
        Platen &pl = s.platens[k];
        const PlatenCandidates &pc = platens_[k];
        const Vec3d origin = s.platen_position(pl);
        pl.contacts.clear();
        for (std::size_t q = 0; q < pc.particle.size(); ++q) {
            const std::size_t i = pc.particle[q];
            if (dot(p.position(i) - origin, pl.normal) < p.radius[i])
                pl.contacts.push(pc.particle[q], pc.fsx[q], pc.fsy[q], pc.fsz[q]);
        }
    }
}

namespace {

template <class Real, bool B, bool R, bool F>
std::unique_ptr<Kernel> pick_damping(Scene &s, const Features &f, const FastOptions &o) {
    if (f.damping) return std::make_unique<FastKernel<Real, B, R, F, true>>(s, o);
    return std::make_unique<FastKernel<Real, B, R, F, false>>(s, o);
}
template <class Real, bool B, bool R>
std::unique_ptr<Kernel> pick_friction(Scene &s, const Features &f, const FastOptions &o) {
    return f.friction ? pick_damping<Real, B, R, true>(s, f, o) : pick_damping<Real, B, R, false>(s, f, o);
}
template <class Real, bool B> std::unique_ptr<Kernel> pick_rotation(Scene &s, const Features &f, const FastOptions &o) {
    return f.rotation ? pick_friction<Real, B, true>(s, f, o) : pick_friction<Real, B, false>(s, f, o);
}

} // namespace

template <class Real> std::unique_ptr<Kernel> make_fast_kernel_for(Scene &s, const Features &f, const FastOptions &o) {
    return f.bonds ? pick_rotation<Real, true>(s, f, o) : pick_rotation<Real, false>(s, f, o);
}

} // namespace aedem::fast
