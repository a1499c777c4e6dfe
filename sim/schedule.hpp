#pragma once
// When the loop's outputs happen, one kind of object for all of them
// (samples, sensor rows, snapshots, checkpoints; HOOMD's Trigger): every N
// steps, at given strains (each once, in order), every T seconds of wall
// time, or any of these together. A Trigger evaluates a Schedule as the run
// goes; what it must carry across a checkpoint (the next strain) it reports.
#include <chrono>
#include <cstdint>
#include <vector>

namespace aedem {

struct Schedule {
    std::int64_t every_steps = 0;   // > 0: at every step that is a multiple of this
    std::vector<double> at_strains; // ascending: the first step at or past each
    double every_seconds = 0.0;     // > 0: when this much wall time has passed since the last firing

    bool empty() const { return every_steps <= 0 && at_strains.empty() && every_seconds <= 0.0; }
    static Schedule steps(std::int64_t n) { return Schedule{n, {}, 0.0}; }
};

class Trigger {
  public:
    using Clock = std::chrono::steady_clock;
    // `next_strain`: the index of the first strain not yet reached (a resumed run's)
    explicit Trigger(Schedule schedule, std::uint64_t next_strain = 0)
        : s_(std::move(schedule)), next_strain_(next_strain) {}

    // At `step` and `strain`: is the output due? A strain reached is consumed
    // (one per call, as the loop writes one snapshot per step).
    bool due(std::int64_t step, double strain = 0.0) {
        const bool by_steps = s_.every_steps > 0 && step % s_.every_steps == 0;
        const bool by_strain = next_strain_ < s_.at_strains.size() && strain >= s_.at_strains[next_strain_];
        if (by_strain)
            ++next_strain_;
        const bool by_time =
            s_.every_seconds > 0.0 && std::chrono::duration<double>(Clock::now() - last_).count() >= s_.every_seconds;
        return by_steps || by_strain || by_time;
    }
    // The output was written (whatever asked for it): the wall-time interval restarts.
    void fired() { last_ = Clock::now(); }
    bool scheduled() const { return !s_.empty(); }
    std::uint64_t next_strain() const { return next_strain_; }

  private:
    Schedule s_;
    std::uint64_t next_strain_;
    Clock::time_point last_ = Clock::now();
};

} // namespace aedem
