#pragma once
// The fast kernel's parallel region: one step of every loop, summed in chunk order, then the leapfrog (a part of
// fast_kernel_members.hpp, which includes every part into the two precisions' translation units).
#include "kernels/fast/fast_kernel_helpers.hpp"

namespace aedem::fast {

template <class Real, bool B, bool R, class C, bool D>
template <bool Energy, bool Integrate, bool Budget, bool Profile>
LeapfrogResult FastKernel<Real, B, R, C, D>::region(Scene &s, PhaseTimes *times) {
    ParticleStore &p = s.particles;
    // The chunks are fixed when the kernel is made (see FastOptions): the
    // threads running them now may be fewer (or more).
    const int chunks = chunks_;
    const std::size_t n = p.size(), nb = B ? s.bonds.size() : 0;
    // A small scene runs on one thread (the same chunks, so the same
    // results): below a few thousand pairs per thread the barriers cost more
    // than the second thread saves.
    const std::size_t pairs = nb + verlet_.pairs().size(), per = options_.pairs_per_thread;
    const int by_work =
        per == 0 ? chunks : static_cast<int>(std::min<std::size_t>(std::max<std::size_t>(pairs / per, 1), 4096));
    const int threads = std::min({omp_get_max_threads(), chunks, by_work});
    forces_.prepare(p.size(), chunks);
    forces_.begin_step();
    const std::size_t nchunks = static_cast<std::size_t>(chunks);
    if constexpr (B) {
        grow(bbroken_, nb);
        if (bond_ckn_.size() != nb)
            set_bond_contacts(s); // a new kernel, or one restored from a checkpoint
        if (bond_blocks_.size() < nchunks)
            bond_blocks_.resize(nchunks);
    }
    if constexpr (B)
        if (!bonds_mapped_ || bond_candidate_.size() != nb)
            map_bonded_candidates(s);
    if (contact_blocks_.size() < nchunks)
        contact_blocks_.resize(nchunks);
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
    constexpr std::size_t stride = 8 + addon_count;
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
            if (t == 0)
                stamp[k] = omp_get_wtime();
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
            if constexpr (Profile)
                clock0 = omp_get_wtime();
            if constexpr (B) {
                chunk(nb, c, chunks, c0, c1);
                bond_loop<Energy, Budget>(s, f, c0, c1, e_b, e_c, losses, bond_blocks_[static_cast<std::size_t>(c)]);
            }
            if constexpr (Profile)
                clock1 = omp_get_wtime();
            chunk(nc, c, chunks, c0, c1);
            contact_loop<Energy, Budget>(s, f, c0, c1, e_c, losses, contact_blocks_[static_cast<std::size_t>(c)]);
            if constexpr (Profile)
                clock2 = omp_get_wtime();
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
            for (std::size_t a = 0; a < addon_count; ++a)
                mine[8 + a] = losses.addon[a];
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
                if (!(sums.worst <= local_worst))
                    local_worst = sums.worst; // also takes NaN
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
        for (std::size_t a = 0; a < addon_count; ++a)
            losses.addon[a] += partial[c * stride + 8 + a];
    }
    for (std::size_t k = 0; k < np; ++k) {
        Platen &pl = s.platens[k];
        pl.force_on_particles = Vec3d{};
        for (std::size_t c = 0; c < nchunks; ++c)
            pl.force_on_particles += platen_force[c * np + k];
        if constexpr (Integrate)
            pl.work += dot(pl.force_on_particles, pl.velocity) * dt;
    }
    if constexpr (Energy) {
        s.totals.bond_strain_energy = e_bond;
        s.totals.contact_strain_energy = e_contact;
    }
    if constexpr (Budget) {
        s.totals.viscous_loss = losses.viscous;
        s.totals.friction_loss = losses.friction;
        s.totals.damage_loss = losses.damage;
        s.totals.addon_loss = losses.addon;
    }
    LeapfrogResult r;
    r.kinetic_energy = 0.5 * ke2;
    r.external_work = work;
    r.max_step_over_radius = worst;
    r.finite = std::isfinite(worst) && std::isfinite(ke2);
    return r;
}

} // namespace aedem::fast
