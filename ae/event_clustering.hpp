#pragma once
// AE events from bond breaks (model.md §6): two breaks belong to the same event
// when they are within Lc in space and Tc in time; events are the connected
// components of that relation. Time-sorted sweep with a spatial hash of the
// breaks still inside the time window: O(B log B) for the sort plus the
// local neighbour checks; the result does not depend on the input order.
#include <cstdint>
#include <vector>

namespace aedem::ae {

struct BreakCatalog {
    std::vector<double> time, x, y, z, energy;  // s, m, J
    std::vector<std::uint8_t> mode;             // 0 tensile, 1 shear
    std::vector<std::uint32_t> i, j;            // particle ids (empty for lab catalogues)
    std::size_t size() const { return time.size(); }
};

struct ClusteringParams {
    double length = 0.0;   // Lc (m)
    double duration = 0.0; // Tc (s)
};

struct AeEvent {
    std::int64_t id = 0;
    double start_time = 0.0, end_time = 0.0;
    std::int64_t break_count = 0;
    std::int64_t particle_count = 0; // distinct particles of its bonds
    double x = 0.0, y = 0.0, z = 0.0; // centroid of its breaks
    double energy = 0.0;      // summed released strain energy (J)
    double energy_max = 0.0;  // largest single-break energy (J)
    std::int64_t tensile = 0, shear = 0;
};

// Growth of the events (paper Fig. 4): one row per break, in time order within
// each event: time since the event started, and the distinct particles and
// broken bonds it involves up to then.
struct EventGrowth {
    std::vector<std::int64_t> event, particles, breaks;
    std::vector<double> time;
};

struct EventCatalog {
    std::vector<AeEvent> events;          // ordered by start time (ties: first break index)
    std::vector<std::int64_t> event_of_break; // per input break
    EventGrowth growth;                   // rows grouped by event id, ascending
};

EventCatalog cluster_breaks(const BreakCatalog &breaks, const ClusteringParams &params);

} // namespace aedem::ae
