#pragma once
// Pulse picking on virtual-sensor records and matching the picks to AE events
// (paper Fig. 9: "each kinetic pulse corresponds to one AE event"; the paper
// leaves the detection rate against the number of sensors open).
#include <cstdint>
#include <vector>

namespace aedem::ae {

// Classic STA/LTA trigger on a non-negative record (kinetic energy is already
// an energy, so it is its own characteristic function): STA = mean of the
// last `sta` samples, LTA = mean of the `lta` samples before those; a pick
// where STA/LTA first reaches `trigger`, re-armed once it falls below `detrigger`.
struct PickerSettings {
    int sta = 5;
    int lta = 200;
    double trigger = 4.0;
    double detrigger = 1.5;
};

// Sample indices of the picks. The first pick is possible at sample sta + lta - 1.
std::vector<std::size_t> sta_lta_picks(const std::vector<double> &record, const PickerSettings &s);

// The onset inside a window of a record (Maeda 1985): the split k of
// [from, to) that minimises AIC(k) = (k - from) log var(x[from, k)) +
// (to - k) log var(x[k, to)), the point where the record stops looking like
// the noise before it. Refines an STA/LTA trigger, which fires some samples
// after the onset, more for weaker arrivals. Windows of fewer than 6 samples: `to`.
std::size_t aic_onset(const std::vector<double> &x, std::size_t from, std::size_t to);

// The noise level of x[from, to): 1.4826 x its median absolute deviation (the
// standard deviation of Gaussian noise; a pulse inside moves it little).
double robust_noise(const std::vector<double> &x, std::size_t from, std::size_t to);

// First-lobe picks on a signed record (the P-wave picker of location): a
// lobe starts where |x| first exceeds `trigger` x noise; it runs while x keeps
// that sign; it counts when its peak reaches `quality` x noise, and its pick is
// the first sample that reaches `fraction` of the peak. A fixed fraction of
// the pulse's own height is picked alike at every distance and strength, where
// a threshold on the noise would pick the weak precursor of a strong pulse and
// the body of a weak one. After a lobe the search goes on past its end, up to
// `most` picks in [from, to).
struct LobePicker {
    double trigger = 5.0;
    double quality = 10.0;
    double fraction = 0.2;
};
std::vector<std::size_t> lobe_picks(const std::vector<double> &x, std::size_t from, std::size_t to, double noise,
                                    const LobePicker &s, std::size_t most);

struct EventWindow {
    double start = 0.0, end = 0.0; // s
    double x = 0.0, y = 0.0, z = 0.0;
};

// A pick at time t on a sensor at distance d from an event's centroid matches
// that event when start <= t <= end + d / speed + slack (speed: the slowest
// wave the rule accepts; slack: the picker's own delay). Of the events that
// qualify, the one that started last before the pick. -1: no event.
struct MatchRule {
    double speed = 1000.0; // m/s
    double slack = 0.0;    // s
};
std::vector<std::int64_t> match_picks(const std::vector<double> &pick_time, double sx, double sy, double sz,
                                      const std::vector<EventWindow> &events, const MatchRule &rule);

// Fraction of the events (all, or those flagged in `counted`) detected by at
// least one of the first k sensors, for each k in `sensor_counts`.
// detected[s][e]: sensor s matched a pick to event e.
std::vector<double> detection_rate(const std::vector<std::vector<std::uint8_t>> &detected,
                                   const std::vector<std::size_t> &sensor_counts,
                                   const std::vector<std::uint8_t> &counted);

} // namespace aedem::ae
