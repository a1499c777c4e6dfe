#pragma once
// A run's own account of how it is doing, for `aedem status OUT`: the run
// rewrites OUT/status.toml (atomically, at most once a second at its samples,
// and at its end), and the status command reads it together with the folder's
// lock, which tells a live run from one that ended or was killed.
#include <chrono>
#include <cstdint>
#include <string>

namespace aedem {

// What the run writes: where it stands, how fast it goes, how it ended.
struct RunRecord {
    std::string state = "running"; // "running", or results.h5's status once the run ended
    std::string case_path, version, command;
    long pid = 0;
    std::int64_t step = 0, steps_total = 0, first_step = 0; // first_step: where this process began
    double strain = 0.0, time = 0.0;                        // platen strain, simulated time (s)
    std::size_t breaks = 0;
    std::int64_t events = -1;      // -1 until the analysis clustered the breaks
    double wall_before = 0.0;      // s spent by the processes before this one (a resumed run)
    double process_seconds = 0.0;  // s since this process began stepping
    double steps_per_second = 0.0; // this process, over the last interval between records
    double eta_seconds = 0.0;      // the steps left at that rate
    std::int64_t updated = 0;      // Unix time of the record
};

class StatusWriter {
  public:
    StatusWriter(std::string folder, RunRecord base);
    // At a sample: rewritten when a second has passed since the last record (or `now_anyway`).
    void update(std::int64_t step, double strain, double time, std::size_t breaks, bool now_anyway = false);
    // The run ended (or stopped) with results.h5's status `state`.
    void ended(const std::string &state, std::int64_t step, double strain, double time, std::size_t breaks);

  private:
    void write();
    std::string folder_;
    RunRecord r_;
    std::chrono::steady_clock::time_point start_, last_;
    std::int64_t last_step_ = 0;
    bool written_ = false;
};

// The analysis's event count added to the record (a folder without one: nothing).
void record_events(const std::string &folder, std::size_t events);

// `aedem status OUT [--json]`: exit 0, or exit_bad_input when OUT holds no run.
int print_status(const std::string &folder, bool json);

} // namespace aedem
