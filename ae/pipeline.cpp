#include "ae/pipeline.hpp"

namespace aedem::ae {

PipelineResult run_pipeline(const BreakCatalog &breaks, const LoadingSeries &series, const PipelineSettings &s) {
    PipelineResult out;
    out.events = cluster_breaks(breaks, ClusteringParams{s.lc, s.tc});
    std::vector<double> start, energy;
    for (const AeEvent &e : out.events.events) {
        out.magnitudes.push_back(magnitude_from_energy(magnitude_energy(e, s.magnitude_energy)));
        start.push_back(e.start_time);
        energy.push_back(e.energy);
    }
    out.gr = gutenberg_richter(out.magnitudes, s.bin_width);
    out.b_series = b_value_series(start, out.magnitudes, 200, 50, s.bin_width);
    out.kaiser = kaiser_point(start, energy, series.time, series.strain, series.stress, s.onset_fraction);
    if (!series.cycle.empty())
        out.felicity = felicity_ratios(start, series.time, series.stress, series.cycle, series.loading);
    return out;
}

} // namespace aedem::ae
