#pragma once
// Under mpirun: what the ranks other than 0 run, and how they follow rank 0.
#include "app/mpi_launch.hpp"
#include "sim/simulation.hpp"

namespace aedem {

// Under mpirun every rank runs the loop on its part; rank 0's observer
// writes. Its decisions that do not follow from the scene (a stop signal, a
// checkpoint by wall time) are broadcast, so every rank takes the same path.
class RankObserver final : public LoopObserver {
  public:
    explicit RankObserver(LoopObserver *root) : root_(root) {}
    void sample(const Scene &s, const Observables &o) override {
        if (root_)
            root_->sample(s, o);
    }
    void sensors(std::int64_t step, double time, const std::vector<double> &ke,
                 const std::vector<double> &vn) override {
        if (root_)
            root_->sensors(step, time, ke, vn);
    }
    void kinetic(const std::vector<ae::KineticResult> &done) override {
        if (root_)
            root_->kinetic(done);
    }
    void moments(const std::vector<ae::MomentResult> &done) override {
        if (root_)
            root_->moments(done);
    }
    void softening(const std::vector<SofteningOnset> &onsets) override {
        if (root_)
            root_->softening(onsets);
    }
    void snapshot(const Scene &s, double strain) override {
        if (root_)
            root_->snapshot(s, strain);
    }
    void progress(std::int64_t step, double strain) override {
        if (root_)
            root_->progress(step, strain);
    }
    bool stop_requested() override { return broadcast_from_root(root_ && root_->stop_requested() ? 1 : 0) != 0; }
    bool checkpoints_scheduled() const override {
        return broadcast_from_root(root_ && root_->checkpoints_scheduled() ? 1 : 0) != 0;
    }
    bool checkpoint_due(std::int64_t step) override {
        return broadcast_from_root(root_ && root_->checkpoint_due(step) ? 1 : 0) != 0;
    }
    void checkpoint(const Scene &s, const Kernel &k, const LoopState &state) override {
        if (root_)
            root_->checkpoint(s, k, state);
    }

  private:
    LoopObserver *root_;
};

// Under mpirun the other ranks wait for rank 0's word (go on: 1, or not: 0)
// before their first collective call; said once (a second call is ignored).
class RootWord {
  public:
    explicit RootWord(int ranks) : told_(ranks == 1) {}
    void operator()(int go) {
        if (!told_)
            broadcast_from_root(go);
        told_ = true;
    }

  private:
    bool told_;
};

// The loop of a rank other than 0: no sensors or kinetic watches (rank 0's mirror has the particles they read).
inline LoopSettings follower_settings(LoopSettings l) {
    l.sensors = SensorLayout{};
    l.kinetic.reset();
    return l;
}

} // namespace aedem
