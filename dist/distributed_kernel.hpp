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
#include "dist/halo_exchange.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/kernel.hpp"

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
    // resumed run's, so it splits the scene as the interrupted run did).
    DistributedKernel(MPI_Comm comm, const Scene &whole, Scene &local, const fast::FastOptions &options,
                      const fast::Features &features, const DomainDecomposition *given = nullptr);
    ~DistributedKernel() override;

    void compute_forces(Scene &s, bool energy) override;
    StepReport step(Scene &s, bool energy) override;
    PhaseTimes profile_step(Scene &s) override; // the step timed whole (total only)
    // This rank's part: the touching pairs it computes, the platen contacts
    // of its owned particles (local indices). Collective (the ghosts are
    // refreshed first, so the touching test sees them where they are).
    void sync_contacts(Scene &s) override;
    std::string name() const override;
    // The whole scene is the state: a run resumed from a gathered checkpoint
    // splits it again (redistribute_next makes the uninterrupted run do the same).
    KernelState save_state() const override { return {}; }
    void restore_state(const Scene &, const KernelState &) override {}

    // Collective: the whole scene on `root` from every rank's part (particles
    // in id order, bonds in id order, contacts and platen contacts with their
    // springs, from sync_contacts), the rest copied from the root's part.
    // `whole` is left alone on the other ranks.
    void gather(Scene &local, Scene &whole, int root);
    // The next step splits the scene afresh, as a run resumed here would.
    void redistribute_next() { redistribute_ = true; }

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
    // ends are particle ids: ghosts built, pairs to their computing ranks,
    // ends made local, owned particles in Morton order, a fresh kernel.
    void settle(Scene &s);
    void redistribute(Scene &s);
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
    int pieces_ = 1; // the integration's pieces, summed in order
    std::vector<double> x0_, y0_, z0_; // owned positions at the last split
    bool redistribute_ = false;
    std::size_t redistributions_ = 0;
    std::vector<double> sums_; // scratch of reduce
};

} // namespace aedem
