#pragma once
// The AE pipeline as one pure function (no file format): a break log (or a
// laboratory catalogue's events as breaks) and the test's loading series in,
// events, magnitudes, the Gutenberg-Richter fit and its b(t), the AE onset
// and, for a cyclic test, the Felicity ratios out. io/ae_analysis.cpp reads a
// results file into it and writes what it returns.
#include "ae/event_clustering.hpp"
#include "ae/gutenberg_richter.hpp"
#include "ae/kaiser.hpp"

#include <vector>

namespace aedem::ae {

struct PipelineSettings {
    double lc = 0.0, tc = 0.0; // the clustering windows (model.md §6), both given
    MagnitudeEnergy magnitude_energy = MagnitudeEnergy::largest_break;
    double bin_width = 0.1;       // magnitude bins of the G-R fit
    double onset_fraction = 0.01; // the AE onset rule
};

// The test's samples: time, strain and stress; cycle and loading direction
// (+1 loading, -1 unloading) for a cyclic test, else empty.
struct LoadingSeries {
    const std::vector<double> &time, &strain, &stress, &cycle, &loading;
};

struct PipelineResult {
    EventCatalog events;
    std::vector<double> magnitudes; // per event, paper eq. 5 of the chosen energy
    GutenbergRichter gr;
    BValueSeries b_series;
    KaiserPoint kaiser;
    std::vector<FelicityRatio> felicity; // cyclic tests
};

PipelineResult run_pipeline(const BreakCatalog &breaks, const LoadingSeries &series, const PipelineSettings &s);

} // namespace aedem::ae
