#include "sim/thread_governor.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <numeric>

namespace aedem {

ThreadGovernor::ThreadGovernor(int max_threads, Settings settings)
    : settings_(settings), period_(settings.first_period) {
    for (int t = std::max(max_threads, 1);; t /= 2) {
        candidates_.push_back(t);
        if (t == 1)
            break;
    }
    steps_with_.assign(candidates_.size(), 0);
    trial_seconds_per_step_.assign(candidates_.size(), 0.0);
    in_trials_ = candidates_.size() > 1;
    start_window(0);
}

void ThreadGovernor::start_window(std::size_t candidate) {
    trying_ = candidate;
    current_ = candidates_[candidate];
    window_time_ = 0.0;
    window_count_ = 0;
}

int ThreadGovernor::record(double seconds) {
    ++steps_with_[trying_];
    if (!in_trials_) {
        since_trials_ += seconds;
        if (since_trials_ >= period_) {
            in_trials_ = true;
            start_window(0);
        }
        return current_;
    }
    window_time_ += seconds;
    trials_time_ += seconds;
    ++window_count_;
    if (window_time_ < settings_.window_seconds || window_count_ < settings_.window_steps)
        return current_;
    trial_seconds_per_step_[trying_] = window_time_ / window_count_;
    if (trying_ + 1 < candidates_.size())
        start_window(trying_ + 1);
    else
        end_trials();
    return current_;
}

void ThreadGovernor::end_trials() {
    // the fastest count; the one kept so far unless another beats it by the margin
    std::size_t best = chosen_;
    for (std::size_t k = 0; k < candidates_.size(); ++k)
        if (trial_seconds_per_step_[k] < trial_seconds_per_step_[best] * (1.0 - settings_.margin))
            best = k;
    if (best != chosen_) {
        ++switches_;
        period_ = settings_.first_period;
    } else {
        period_ = std::min(2.0 * period_, settings_.max_period);
    }
    // trials of slow steps take long: keep them a small share of the run
    period_ = std::max(period_, trials_time_ / settings_.trial_share);
    trials_time_ = 0.0;
    chosen_ = best;
    in_trials_ = false;
    since_trials_ = 0.0;
    trying_ = best;
    current_ = candidates_[best];
}

std::string ThreadGovernor::summary() const {
    const std::int64_t total = std::accumulate(steps_with_.begin(), steps_with_.end(), std::int64_t{0});
    std::string s;
    for (std::size_t k = 0; k < candidates_.size(); ++k) {
        if (!s.empty())
            s += ", ";
        s += fmt::format("{} thread{} {:.0f} %", candidates_[k], candidates_[k] == 1 ? "" : "s",
                         total ? 100.0 * static_cast<double>(steps_with_[k]) / static_cast<double>(total) : 0.0);
    }
    return fmt::format("{} of the steps; {} switch{}", s, switches_, switches_ == 1 ? "" : "es");
}

void record_step(ThreadGovernor &governor, double seconds) {
    const int before = governor.threads();
    const int next = governor.record(seconds);
    if (next != before)
        omp_set_num_threads(next);
}

} // namespace aedem
