#pragma once
#include "app/disk_space.hpp"
#include "app/progress.hpp"
#include "app/run_setup.hpp"
#include "app/run_status.hpp"
#include "app/stop_signal.hpp"
#include "io/checkpoint.hpp"
#include "io/console.hpp"
#include "io/results_file.hpp"
#include "io/xdmf_writer.hpp"
#include "sim/simulation.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

namespace aedem {

// The loop's outputs: results.h5 (with the XDMF sidecar), checkpoints, the
// progress line and the stop signal.
class RunOutputs final : public LoopObserver {
  public:
    // `checkpoints`: by steps and wall time; `xdmf`: the sidecar rewritten at each snapshot
    RunOutputs(ResultsFile &results, std::string folder, Schedule checkpoints, bool xdmf, CheckpointIdentity identity,
               double wall_before, DriverState &state, Progress &progress, DiskReserve &disk, StatusWriter &status)
        : results_(results), folder_(std::move(folder)), checkpoint_due_(std::move(checkpoints)), xdmf_(xdmf),
          identity_(std::move(identity)), wall_before_(wall_before), state_(state), progress_(progress), disk_(disk),
          status_(status) {}
    const DiskReserve &disk() const { return disk_; }

    void sample(const Scene &s, const Observables &obs) override {
        results_.append(obs);
        results_.append_breaks(s.breaks);
        results_.flush();
        disk_.results_written(file_bytes(folder_ + "/results.h5"));
        status_.update(obs.step, obs.strain, obs.time, s.breaks.size());
    }
    void sensors(std::int64_t step, double time, const std::vector<double> &row,
                 const std::vector<double> &normal_velocity) override {
        results_.append_sensors(step, time, row, normal_velocity);
    }
    void kinetic(const std::vector<ae::KineticResult> &done) override { results_.append_kinetic(done); }
    void moments(const std::vector<ae::MomentResult> &done) override { results_.append_moments(done); }
    void softening(const std::vector<SofteningOnset> &onsets) override { results_.append_softening(onsets); }
    void snapshot(const Scene &s, double strain) override {
        results_.append_snapshot(s, strain);
        if (xdmf_)
            write_xdmf(folder_ + "/results.xdmf", "results.h5", results_);
        results_.flush();
    }
    void progress(std::int64_t step, double strain) override {
        progress_.update(step, strain);
        if (step % 4096 == 0)
            (void)stdout_reader_gone(); // one poll(2) per 4096 steps
    }
    // a signal, or the disk about to fill up: either way the loop checkpoints and stops
    bool stop_requested() override { return aedem::stop_requested() || disk_.low(); }
    bool checkpoints_scheduled() const override { return checkpoint_due_.scheduled(); }
    bool checkpoint_due(std::int64_t step) override { return checkpoint_due_.due(step); }
    void checkpoint(const Scene &s, const Kernel &kernel, const LoopState &) override {
        // `state_` is the loop's state: the loop has just filled it
        results_.append_breaks(s.breaks);
        results_.flush();
        state_.columns = results_.marks();
        Checkpoint c{identity_, state_, kernel.save_state()};
        c.identity.wall_seconds =
            wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        write_checkpoint(setup::checkpoint_path(folder_), s, c);
        disk_.checkpoint_written(file_bytes(setup::checkpoint_path(folder_)));
        checkpoint_due_.fired();
    }

  private:
    ResultsFile &results_;
    std::string folder_;
    Trigger checkpoint_due_;
    bool xdmf_;
    CheckpointIdentity identity_;
    double wall_before_;
    DriverState &state_;
    Progress &progress_;
    DiskReserve &disk_;
    StatusWriter &status_;
    static std::uint64_t file_bytes(const std::string &path) {
        std::error_code ec;
        const std::uintmax_t n = std::filesystem::file_size(path, ec);
        return ec ? 0 : static_cast<std::uint64_t>(n);
    }
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

} // namespace aedem
