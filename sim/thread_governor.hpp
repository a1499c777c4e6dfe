#pragma once
// Picks, while a run goes, the thread count that steps fastest on the machine
// as it is now. On a machine shared with other work, a thread that waits at a
// barrier for a partner the scheduler has taken off its core makes every step
// wait (measured: 2 threads beside one busy process ran the paper case 3 x
// slower than 1 thread). The governor times the steps, tries each candidate
// count (the threads asked for, halved down to 1) for a short window, keeps
// the fastest, and tries again now and then, since the load changes.
//
// The fast kernel's chunks are fixed when it is made, so the thread count
// changes which thread runs which chunk, never the results.
#include <cstdint>
#include <string>
#include <vector>

namespace aedem {

class ThreadGovernor {
  public:
    struct Settings {
        double window_seconds = 0.05; // time per trial of one thread count
        int window_steps = 4;         // and at least this many steps
        double first_period = 2.0;    // seconds between trials; doubled each time the choice holds
        double max_period = 32.0;
        double trial_share = 0.05; // and at least 1 / this times the last trials' time (slow steps)
        double margin = 0.05;      // switch only to a count at least this much faster
    };
    explicit ThreadGovernor(int max_threads) : ThreadGovernor(max_threads, Settings{}) {}
    ThreadGovernor(int max_threads, Settings settings);

    // The thread count for the next step.
    int threads() const { return current_; }
    // Reports the wall time of one step run with threads(); returns threads()
    // for the next one.
    int record(double seconds);

    // Steps run with each candidate count (candidates(): largest first).
    const std::vector<int> &candidates() const { return candidates_; }
    const std::vector<std::int64_t> &steps_with() const { return steps_with_; }
    int switches() const { return switches_; }
    // One line for the run's log: how many steps ran with how many threads.
    std::string summary() const;

  private:
    void start_window(std::size_t candidate);
    void end_trials();

    Settings settings_;
    std::vector<int> candidates_;
    std::vector<std::int64_t> steps_with_;
    std::vector<double> trial_seconds_per_step_;
    std::size_t chosen_ = 0; // index of the count kept between trials
    std::size_t trying_ = 0; // index being timed
    bool in_trials_ = true;
    int current_ = 1;
    int switches_ = 0;
    double window_time_ = 0.0;
    int window_count_ = 0;
    double since_trials_ = 0.0; // seconds stepped since the last trials
    double trials_time_ = 0.0;  // seconds the current round of trials has taken
    double period_ = 0.0;
};

// Reports one step's wall time to the governor and, when its choice for the
// next step changes, sets OpenMP's thread count to it.
void record_step(ThreadGovernor &governor, double seconds);

} // namespace aedem
