#pragma once
// One scene stepped by many MPI ranks: each rank holds the particles its
// box owns (core/domain_decomposition.hpp) followed by ghost copies of its
// neighbours' particles within the halo (the interaction range plus the
// Verlet skin), and steps them with the fast kernel (OpenMP inside the rank,
// the same code as on one rank) told which particles are ghosts. A step:
// - the ghosts' positions and spins from their owners (HaloExchange::refresh),
//   or, when any particle has moved half the skin since the last exchange,
//   a new split: particles migrate to the rank whose box holds them now,
//   bonds and contact springs travel to the rank that computes them (the
//   owner of their lower-id particle), the ghosts are built again;
// - the forces of the pairs this rank computes (each pair on one rank), the
//   ghosts' shares returned to their owners, the owned particles integrated;
// - the platen forces, energies and the integrator's sums added over the
//   ranks, and the step's break records of every rank merged into every
//   rank's log in bond id order: each rank's scene then reports what a
//   one-rank run's would (the observables, the whole break log), so the
//   stepping loop, its stability guard and the energy ledger run unchanged
//   on every rank.
// Particle-level outputs (snapshots, checkpoints) gather the whole scene on
// one rank (gather).
#include "core/domain_decomposition.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/kernel.hpp"
#include "mpi/halo_exchange.hpp"

#include <mpi.h>

#include <memory>
#include <string>
#include <vector>

namespace aedem {

// One step timed whole (the distributed kernels' profile: its parts run on
// several ranks, so only the total is one rank's to report).
PhaseTimes time_whole_step(Kernel &k, Scene &s);

class DistributedKernel final : public Kernel {
  public:
    // Collective. Every rank passes the same whole scene (built from the same
    // case and seed, or read from the same checkpoint); `local` becomes this
    // rank's part of it. The decomposition is made from the whole scene's
    // positions, balanced by count, and kept for the run; or `given` (a
    // resumed run's). With `given`, `layout` may be this rank's layout_state
    // from that run: the part is then the one the run held (its particles in
    // its order, the ghosts and pairs its last split made, its lists), so the
    // resumed run goes on bit for bit; a layout that does not fit the scene is
    // refused on every rank (std::invalid_argument).
    DistributedKernel(MPI_Comm comm, const Scene &whole, Scene &local, const fast::FastOptions &options,
                      const fast::Features &features, const DomainDecomposition *given = nullptr,
                      const KernelState *layout = nullptr);
    ~DistributedKernel() override;

    void compute_forces(Scene &s, bool energy) override;
    StepReport step(Scene &s, bool energy) override;
    PhaseTimes profile_step(Scene &s) override; // the step timed whole (total only)
    // This rank's part: the touching pairs it computes, the platen contacts
    // of its owned particles (local indices). Collective (the ghosts are
    // refreshed first, so the touching test sees them where they are).
    void sync_contacts(Scene &s) override;
    std::string name() const override;
    // A rank's state is its layout (layout_state), which only the
    // constructor can put back.
    KernelState save_state() const override { return {}; }
    void restore_state(const Scene &, const KernelState &) override {}
    // This rank's part `s` as its last split made it, besides the scene: its
    // owned particles' ids in their order, their positions at that split (the
    // ghosts and the pairs' ranks follow from them), its bonds' order, the
    // inner kernel's lists.
    KernelState layout_state(const Scene &s) const;

    // Collective: the whole scene on `root` from every rank's part (particles
    // in id order, bonds in id order, contacts and platen contacts with their
    // springs, from sync_contacts), the rest copied from the root's part.
    // `whole` is left alone on the other ranks.
    void gather(Scene &local, Scene &whole, int root);

    const DomainDecomposition &decomposition() const { return decomposition_; }
    const fast::Features &features() const { return features_; }
    int rank() const { return rank_; }
    int ranks() const { return decomposition_.ranks(); }
    std::size_t owned() const { return owned_; }
    std::size_t ghosts() const { return halo_ ? halo_->ghosts() : 0; }
    std::size_t redistributions() const { return redistributions_; }
    double halo() const { return halo_width_; }

  private:
    // From owned particles [0, owned_) (ghosts gone) and pair stores whose
    // ends are particle ids: owned particles in Morton order, ghosts built,
    // pairs to their computing ranks, ends made local, a fresh kernel. With
    // `layout`, the split it records made again: its order, the ghosts and
    // ranks its positions chose, its kernel's lists.
    void settle(Scene &s, const KernelState *layout = nullptr);
    void redistribute(Scene &s);
    // `b` (the bonds this rank computes) in the order of `ids`; refused on every rank when they are other bonds.
    void restore_bond_order(BondStore &b, const std::vector<std::uint32_t> &ids) const;
    bool moved_half_skin(const Scene &s) const;
    // The ghosts refreshed, the forces of this rank's pairs, the ghosts'
    // shares returned (the breaks logged on this rank since `mark` kept).
    void forces(Scene &s, bool energy);
    // Sums over the ranks into every rank's scene; the step's breaks merged.
    LeapfrogResult reduce(Scene &s, const LeapfrogSums &sums, std::size_t mark, bool integrated);

    MPI_Comm comm_;
    int rank_ = 0;
    DomainDecomposition decomposition_;
    fast::FastOptions options_;
    fast::Features features_;
    double skin_ = 0.0, halo_width_ = 0.0;
    std::unique_ptr<HaloExchange> halo_;
    std::unique_ptr<Kernel> inner_;
    std::size_t owned_ = 0;
    int pieces_ = 1;                       // the integration's pieces, summed in order
    std::vector<double> x0_, y0_, z0_;     // owned positions at the last split
    std::vector<std::uint32_t> owned_ids_; // in their order then (the inner kernel never reorders)
    std::size_t redistributions_ = 0;
    std::vector<double> sums_; // scratch of reduce
};

} // namespace aedem
