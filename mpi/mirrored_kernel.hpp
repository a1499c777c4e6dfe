#pragma once
// The distributed kernel behind the one-scene interface the stepping loop,
// its recorders and the output writers use: every rank keeps a copy of the
// whole scene (the mirror) whose shared state (platens, clock, totals, the
// merged break log) follows every step, and one rank's mirror also gets every
// particle's position, velocity and spin after the steps its recorders read
// them (a gather: set_particle_reads), and the bonds and contacts whenever
// the loop syncs contacts (samples, snapshots, checkpoints). So on that rank
// the loop, the sensors, gauges, kinetic magnitudes, results.h5 and
// checkpoints work on the whole scene as on one rank. The gathers are the part
// of an mpirun run that grows with the specimen on one rank; the physics is
// split.
#include "mpi/distributed_kernel.hpp"

#include <mpi.h>

#include <memory>
#include <string>
#include <vector>

namespace aedem {

class MirroredKernel final : public Kernel {
  public:
    // Collective. `whole`: the same scene on every rank; it becomes the
    // mirror. `saved`: a checkpoint's state (its decomposition is used when
    // it was made for this many ranks).
    MirroredKernel(MPI_Comm comm, Scene &whole, const fast::FastOptions &options, const fast::Features &features,
                   const KernelState *saved = nullptr, int root = 0);

    void compute_forces(Scene &whole, bool energy) override;
    StepReport step(Scene &whole, bool energy) override;
    PhaseTimes profile_step(Scene &whole) override;
    // Collective: the root's mirror gets the bonds, contacts and platen
    // contacts (the ranks' parts are left as they are).
    void sync_contacts(Scene &whole) override;
    std::string name() const override { return kernel_->name(); }
    // Collective: every rank's layout (DistributedKernel::layout_state) to the root.
    void capture_state() override;
    // The features (a resumed run keeps the bonded variant), the rank count,
    // the decomposition and every rank's layout as capture_state took it at
    // this step: resumed on as many ranks, each takes its part back and the
    // run goes on bit for bit; on another count the scene is split afresh.
    KernelState save_state() const override;
    void restore_state(const Scene &, const KernelState &) override {}

    // The steps the loop's recorders read particles on, after which the
    // root's mirror must have every particle's motion: every
    // `sensor_interval`-th step (virtual sensors), and for the kinetic
    // recorder the steps that broke bonds and, while a break is watched
    // (`kinetic_window` after it), every `kinetic_interval`-th. 0: that
    // recorder is off. Until this is set, every step is gathered. The same
    // on every rank (the gather is collective; the break log is whole on each).
    struct ParticleReads {
        std::int64_t sensor_interval = 0, kinetic_interval = 0;
        double kinetic_window = 0.0;
    };
    void set_particle_reads(const ParticleReads &r) {
        reads_ = r;
        reads_known_ = true;
    }

    const DistributedKernel &distributed() const { return *kernel_; }

  private:
    // the loop's controls (platen velocities) to the ranks' scenes, and the step's results back
    void push_controls(const Scene &whole);
    void pull_results(Scene &whole, std::size_t mark);

    MPI_Comm comm_;
    int root_ = 0, rank_ = 0;
    Scene local_;
    std::unique_ptr<DistributedKernel> kernel_;
    std::vector<std::uint32_t> index_; // the mirror's index of each particle id
    bool read_after_step(std::size_t mark) const;
    ParticleReads reads_;
    bool reads_known_ = false;
    std::vector<double> send_, recv_;
    std::vector<double> rank_states_; // the root's: every rank's layout, packed, in rank order
    std::vector<int> rank_state_sizes_;
    std::int64_t captured_step_ = -1;
    std::vector<int> counts_, offsets_;
};

} // namespace aedem
