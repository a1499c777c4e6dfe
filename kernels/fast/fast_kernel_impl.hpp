#pragma once
// Implementation of the optimised kernel (see fast_kernel.hpp). Only
// fast_kernel.cpp includes this file.
#include "core/morton.hpp"
#include "core/pair_owner.hpp"
#include "core/verlet_list.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/fast/record_gather.hpp"
#include "kernels/fast/thread_forces.hpp"
#include "laws/bond_law.hpp"
#include "laws/contact_law.hpp"
#include "laws/contact_model.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>

namespace aedem::fast {

// Particles that may touch a platen, with their contacts' history.
struct PlatenCandidates : WallContactStore {
    Vec3d origin_at_build;
};

// Pairs are processed in blocks: a block's particle fields and law results
// stay in L1 (the chunk's scratch) from the gather to the scatter.
inline constexpr std::size_t pair_block = 64;

// The bond law's results for one block.
template <class Real> struct alignas(64) BondBlock {
    SideRecords<pair_block> side_a, side_b; // the fields of particles i and j, field by field
    // the pair's kinematics, from the first of the law's loops to the others
    Real nx[pair_block], ny[pair_block], nz[pair_block];    // unit normal
    Real vtx[pair_block], vty[pair_block], vtz[pair_block]; // tangential relative velocity
    Real vn[pair_block];                                    // normal relative velocity
    Real wx[pair_block], wy[pair_block], wz[pair_block];    // relative spin
    Real spin[pair_block];                                  // mean spin about the normal
    Real compression[pair_block];                           // rest distance - centre distance
    Real lax[pair_block], lay[pair_block], laz[pair_block], lbx[pair_block], lby[pair_block], lbz[pair_block]; // levers
    // the pair's contact acts; the bond broke, broke in tension, its damage grew
    // (1 or 0, as wide as the arithmetic: see the bond loop)
    Real touching[pair_block], broken_flag[pair_block], tensile_flag[pair_block], grew_flag[pair_block];
    // the pair's contact (bonded pairs' contacts are computed with their bond:
    // same particles, same kinematics): overlap from the contact's reach,
    // whether the pair is a Verlet candidate (1 or 0), its spring, its force
    // on j and its energies
    Real overlap[pair_block], candidate[pair_block];
    double sx[pair_block], sy[pair_block], sz[pair_block];
    Real cfx[pair_block], cfy[pair_block], cfz[pair_block];
    Real contact_energy[pair_block], contact_viscous[pair_block], contact_friction[pair_block];
    Real fx[pair_block], fy[pair_block], fz[pair_block];
    Real mx[pair_block], my[pair_block], mz[pair_block]; // the bond's moment on j (torques below)
    Real tax[pair_block], tay[pair_block], taz[pair_block], tbx[pair_block], tby[pair_block], tbz[pair_block];
    Real keep[pair_block], stored[pair_block], viscous[pair_block], damage[pair_block];
    double kappa_before[pair_block]; // the loading history before this step: a break's released energy needs it
    std::uint8_t tensile[pair_block];
    std::uint8_t damage_grew[pair_block]; // the damage of an intact bond grew this step: it dissipated energy
};

// One block of contact candidates: the touching ones compacted with their
// particles and springs, and the law's results for them.
// Slots: the kernel's active add-ons (one slot's arrays kept without any).
template <class Real, std::size_t Slots> struct alignas(64) ContactBlock {
    SideRecords<pair_block> side_a, side_b;
    std::uint32_t candidate[pair_block], a[pair_block], b[pair_block];
    std::uint8_t touching[pair_block]; // by place in the block of candidates
    double sx[pair_block], sy[pair_block], sz[pair_block], reach[pair_block];
    double addon_history[3 * (Slots ? Slots : 1)][pair_block]; // each active add-on's three columns
    Real fx[pair_block], fy[pair_block], fz[pair_block];
    Real tax[pair_block], tay[pair_block], taz[pair_block], tbx[pair_block], tby[pair_block], tbz[pair_block];
    Real energy[pair_block], viscous[pair_block], friction[pair_block], addon_loss[Slots ? Slots : 1][pair_block];
    Real mu[pair_block]; // the touching pair's Coulomb coefficient: a broken bond's faces may have their own
};

// Real: the type of the per-pair arithmetic and its result arrays (double,
// or float for mixed precision).
template <class Real, bool Bonds, bool Rotation, class Contact, bool Damping> class FastKernel final : public Kernel {
  public:
    FastKernel(Scene &s, const FastOptions &o)
        : options_(o), chunks_(o.deterministic ? o.chunks : omp_get_max_threads()) {
        double dsum = 0.0;
        for (double r : s.particles.radius)
            dsum += 2.0 * r;
        const double mean_d = s.particles.size() ? dsum / static_cast<double>(s.particles.size()) : 0.0;
        verlet_.set_skin(o.skin > 0.0 ? o.skin : o.skin_ratio * mean_d);
        if (o.owned != FastOptions::every)
            options_.reorder = false;
        s.fit_contact_history();
        if (s.contacts.history.width() != Contact::width)
            throw std::logic_error("fast kernel: the scene's contact history does not fit its laws");
        verlet_.seed(s.contacts);
        drop_pairs_of_others(s.particles);
        set_reach(verlet_.pairs(), s.particles, s.bonded_rest);
        candidates_changed();
        platens_.resize(s.platens.size());
        for (std::size_t k = 0; k < s.platens.size(); ++k) {
            static_cast<WallContactStore &>(platens_[k]) = s.platens[k].contacts;
        }
    }

    void compute_forces(Scene &s, bool energy) override {
        maybe_rebuild(s);
        log_mark_ = s.breaks.size(); // this step's breaks are those logged from here on
        dispatch<false>(s, energy);
        finish_breaks(s);
    }

    StepReport step(Scene &s, bool energy) override {
        maybe_rebuild(s);
        log_mark_ = s.breaks.size();
        StepReport r;
        r.motion = dispatch<true>(s, energy);
        r.breaks = finish_breaks(s);
        s.advance_clock();
        return r;
    }

    PhaseTimes profile_step(Scene &s) override {
        PhaseTimes t;
        const double t0 = omp_get_wtime();
        maybe_rebuild(s);
        log_mark_ = s.breaks.size();
        const double t1 = omp_get_wtime();
        region<false, true, false, true>(s, &t);
        const double t2 = omp_get_wtime();
        finish_breaks(s);
        s.advance_clock();
        const double t3 = omp_get_wtime();
        t.rebuild = t1 - t0;
        t.topology = t3 - t2;
        t.total = t3 - t0;
        return t;
    }

    void sync_contacts(Scene &s) override;
    const ContactStore &contact_pairs(const Scene &) const override { return verlet_.pairs(); }
    KernelState save_state() const override;
    void restore_state(const Scene &s, const KernelState &state) override;

    std::string name() const override {
        return std::string("fast[") + (Bonds ? "bonds," : "") + (Rotation ? "rotation," : "") + Contact::label() +
               (Damping ? "damping" : "") + "]" + (std::is_same_v<Real, double> ? "" : "-mixed");
    }

  private:
    // Losses of one chunk's pairs this step (J).
    struct Losses {
        double viscous = 0.0, friction = 0.0, damage = 0.0;
        std::array<double, addon_count> addon{}; // each contact add-on's
    };
    template <bool Integrate> LeapfrogResult dispatch(Scene &s, bool energy) {
        if (options_.energy_budget)
            return energy ? region<true, Integrate, true>(s) : region<false, Integrate, true>(s);
        return energy ? region<true, Integrate, false>(s) : region<false, Integrate, false>(s);
    }
    void maybe_rebuild(Scene &s);
    // Profile: thread 0 stamps the end of each part into `times` (benchmarks only).
    template <bool Energy, bool Integrate, bool Budget, bool Profile = false>
    LeapfrogResult region(Scene &s, PhaseTimes *times = nullptr);
    // force records: force and torque side by side with rotation, force alone without
    static constexpr std::size_t record = Rotation ? 8 : 4;
    using Forces = ThreadForces<record>;
    // `contact_energy` and `losses` also take the bonded pairs' contacts
    template <bool Energy, bool Budget>
    void bond_loop(Scene &s, typename Forces::View f, std::size_t b0, std::size_t b1, double &energy,
                   double &contact_energy, Losses &losses, BondBlock<Real> &blk);
    template <bool Energy, bool Budget>
    void contact_loop(Scene &s, typename Forces::View f, std::size_t c0, std::size_t c1, double &energy, Losses &losses,
                      ContactBlock<Real, Contact::addon_slots> &blk);
    template <bool Energy, bool Budget>
    void platen_loop(Scene &s, std::size_t k, typename Forces::View f, int piece, int pieces, double &energy,
                     Losses &losses, Vec3d &force);
    void log_breaks(Scene &s, std::size_t b0, std::size_t b1, const BondBlock<Real> &blk);
    // The particle fields a pair reads together, copied side by side at the
    // start of each step: x, y, z, r (one half line) and vx, vy, vz, wx, wy, wz,
    // 1/m, m (one line), so a pair's gathers touch two lines per particle.
    void pack_particles(const ParticleStore &p, std::size_t i0, std::size_t i1);
    std::size_t finish_breaks(Scene &s);

    FastOptions options_;
    // the work is cut into this many chunks, whatever the threads running them
    int chunks_;
    VerletList verlet_;
    std::vector<PlatenCandidates> platens_;
    Forces forces_;
    std::size_t log_mark_ = 0;
    AlignedVector<double> pos_, mot_;     // packed particle fields (pack_particles)
    AlignedVector<std::uint8_t> bbroken_; // per bond: broke this step (read by finish_breaks)
    // Per bond, in the scene's bond order: the normal stiffness and dashpots
    // of the pair's contact (constants of the pair; the dashpots' square
    // roots and divisions were a fifth of the bond law). Made again after
    // every reorder of the bonds, moved with them when broken bonds are removed.
    AlignedVector<Real> bond_ckn_, bond_cn_, bond_cs_;
    // Per bond: the Verlet candidate of its pair (no_candidate if the pair is
    // not one), whose contact the bond loop computes, as its spring lives
    // there. With bonds the contact loop runs over the other candidates
    // (`free_`, ascending); a broken bond's candidate joins them. Made again whenever
    // the list or the bonds' order changes (`bonds_mapped_` false).
    static constexpr std::uint32_t no_candidate = 0xffffffffu;
    AlignedVector<std::uint32_t> bond_candidate_, free_;
    bool bonds_mapped_ = false;
    void map_bonded_candidates(const Scene &s);
    // By Verlet candidate: 0 when its tangential spring is zero (it was apart
    // at its last step), so a pair that stays apart costs a byte, not the
    // three stores of clearing its spring again.
    AlignedVector<std::uint8_t> spring_live_;
    // After the list was built, seeded or restored: its live bytes from the
    // springs, and the bonds mapped to it again before the next step.
    void candidates_changed() {
        bonds_mapped_ = false;
        const ContactStore &cp = verlet_.pairs();
        spring_live_.resize(cp.size());
        for (std::size_t c = 0; c < cp.size(); ++c)
            spring_live_[c] = cp.history.any(c) ? 1 : 0;
    }
    void set_bond_contacts(const Scene &s);
    // Under a decomposition: the particles a rank owns, and the Verlet
    // candidates it does not compute (another rank does) dropped.
    std::size_t owned_count(const ParticleStore &p) const {
        return options_.owned == FastOptions::every ? p.size() : std::min(options_.owned, p.size());
    }
    void drop_pairs_of_others(const ParticleStore &p);
    std::vector<std::uint32_t> removed_; // this step's broken bonds, by decreasing index
    // per chunk: the scratch of its current block
    std::vector<BondBlock<Real>, AlignedAllocator<BondBlock<Real>>> bond_blocks_;
    using ContactBlockType = ContactBlock<Real, Contact::addon_slots>;
    std::vector<ContactBlockType, AlignedAllocator<ContactBlockType>> contact_blocks_;
    std::vector<Vec3d> platen_force_; // per chunk and platen
    std::vector<double> partial_;     // per chunk: energies, kinetic energy, external work, losses
};

// The kernel for the scene's features with pair arithmetic in Real (defined in
// fast_kernel_members.hpp, instantiated in fast_kernel_{double,mixed}.cpp).
template <class Real> std::unique_ptr<Kernel> make_fast_kernel_for(Scene &s, const Features &f, const FastOptions &o);

} // namespace aedem::fast
