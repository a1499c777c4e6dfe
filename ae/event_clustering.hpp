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
    std::vector<double> time, x, y, z, energy; // s, m, J
    std::vector<std::uint8_t> mode;            // 0 tensile, 1 shear
    std::vector<std::uint32_t> i, j;           // particle ids (empty for lab catalogues)
    // released force on j and x_j - x_i per break (empty for lab catalogues
    // and for runs of versions that did not record them)
    std::vector<double> fx, fy, fz, dx, dy, dz; // N, m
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
    std::int64_t particle_count = 0;  // distinct particles of its bonds
    double x = 0.0, y = 0.0, z = 0.0; // centroid of its breaks
    double energy = 0.0;              // summed released strain energy (J)
    double energy_max = 0.0;          // largest single-break energy (J)
    std::int64_t tensile = 0, shear = 0;
};

// Growth of the events (paper Fig. 4): one row per break, in time order within
// each event: time since the event started, and the distinct particles and
// broken bonds it involves up to then.
struct EventGrowth {
    std::vector<std::int64_t> event, particles, breaks;
    std::vector<double> time;
};

// Which energy of an event paper eq. 5 turns into its magnitude: the paper's
// dE_Kmax, "the maximum value of AE energy in one AE event" (the largest
// single break), or the event's summed released energy.
enum class MagnitudeEnergy { largest_break, event_sum };
inline double magnitude_energy(const AeEvent &e, MagnitudeEnergy m) {
    return m == MagnitudeEnergy::largest_break ? e.energy_max : e.energy;
}
inline const char *magnitude_energy_definition(MagnitudeEnergy m) {
    return m == MagnitudeEnergy::largest_break
               ? "paper eq. 5, M = 2/3 (log10 E - 4.8), E = the largest released bond strain energy of one break "
                 "of the event (the paper's dE_Kmax) in J"
               : "paper eq. 5, M = 2/3 (log10 E - 4.8), E = the event's summed released bond strain energy in J";
}

struct EventCatalog {
    std::vector<AeEvent> events;              // ordered by start time (ties: first break index)
    std::vector<std::int64_t> event_of_break; // per input break
    EventGrowth growth;                       // rows grouped by event id, ascending
};

EventCatalog cluster_breaks(const BreakCatalog &breaks, const ClusteringParams &params);

} // namespace aedem::ae
