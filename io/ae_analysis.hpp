#pragma once
// The AE post-processing of a run or of a laboratory catalogue: events,
// magnitudes, Gutenberg-Richter b values, the Kaiser point. Reads the break
// log from results.h5 and writes /events/ae and /analysis back into it.
#include "ae/event_clustering.hpp"
#include "ae/gutenberg_richter.hpp"
#include "ae/kaiser.hpp"
#include "io/catalogue_columns.hpp"
#include "sim/measurements.hpp"

#include <array>
#include <atomic>
#include <limits>
#include <stdexcept>
#include <string>

namespace aedem {

// The Poisson ratio behind the wave speeds when the case gives none and the run measured none.
inline constexpr double assumed_poisson_ratio = 0.25;

struct AnalysisSettings {
    double lc = 0.0; // 0: the mean particle diameter (model.md §6)
    double tc = 0.0; // 0: Lc / (0.5 Vs) with Vs from the measured modulus
    // for G = E / (2 (1 + nu)); NaN: the ratio the specimen's gauges measured, or
    // assumed_poisson_ratio where they measured none
    double poisson = std::numeric_limits<double>::quiet_NaN();
    double onset_fraction = 0.01;
    double bin_width = 0.1;
    ae::MagnitudeEnergy magnitude_energy = ae::MagnitudeEnergy::largest_break; // the paper's dE_Kmax
    // checked between the analysis's phases: set, it stops with AnalysisInterrupted
    const std::atomic<bool> *cancel = nullptr;
    bool overwrite = false;                                        // a catalogue's OUT/analysis.h5 may be replaced
    MagnitudeSource magnitude_source = MagnitudeSource::automatic; // a catalogue's magnitudes
};

// The analysis was asked to stop; what it wrote is marked `running` and is
// redone by the next `aedem analyze`.
struct AnalysisInterrupted : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct AnalysisSummary {
    // a laboratory catalogue: what it held and which of its columns were used
    bool catalogue = false;
    bool catalogue_strain = false, catalogue_stress = false;
    std::string magnitude_source; // which column the magnitudes came from
    std::string magnitude_rule;   // how: as given, M = A / 20, eq. 5 of the energy
    // the events' energies as written: J, or relative where the catalogue gave magnitudes, amplitudes or a
    // system's own energy units (the analysis's eq. 5 energies times energy_scale, in energy_unit)
    double energy_scale = 1.0;
    std::string energy_unit = "J", energy_meaning;
    double energy_magnitude_difference = 0.0;                         // both columns: largest |M(energy) - magnitude|
    std::vector<std::string> extra_columns;                           // kept under /catalogue/ in analysis.h5
    double lc = 0.0, tc = 0.0, shear_wave_speed = 0.0, modulus = 0.0; // NaN: not measurable
    // a run: the largest stress (the deviator when confined, the tension in direct tension, from the
    // axial stage) and whether the specimen failed there; strengths below are read at this peak
    PeakReading peak;
    // a confined (triaxial) test: the stress the analysis used is the deviator sigma1 - sigma3
    struct Confinement {
        bool present = false;
        double pressure = 0.0;             // Pa, the target
        double hydrostatic_end_time = 0.0; // s, the first sample of the axial stage
        double peak_axial_stress = 0.0, peak_deviator = 0.0, peak_strain = 0.0, confining_at_peak = 0.0;
        // |sigma3 - p| / p of each side pair over the axial stage up to the peak
        double deviation_p95 = 0.0, deviation_max = 0.0;
    } confinement;
    // a Brazilian disc: sigma_t = 2 F / (pi D t) from the peak platen force F
    bool brazilian = false;
    double brazilian_strength = 0.0, brazilian_force = 0.0, brazilian_strain = 0.0;
    // direct tension: the peak of the grips' mean tension and the elongation there
    bool tension = false;
    double tensile_strength = 0.0, tensile_peak_strain = 0.0;
    // the specimen's gauges (NaN without them); the Poisson ratio behind Vs and where it came from
    GaugeReadings gauges;
    double poisson_used = 0.0;
    std::string poisson_source;
    ae::MagnitudeEnergy magnitude_energy = ae::MagnitudeEnergy::largest_break;
    std::size_t breaks = 0, events = 0;
    ae::GutenbergRichter gr;
    ae::KaiserPoint kaiser;
    ae::BValueSeries b_series;
    std::vector<ae::FelicityRatio> felicity; // cyclic runs
    // Hazzard & Young kinetic-energy magnitudes (when the run recorded them)
    bool kinetic = false;
    ae::GutenbergRichter gr_kinetic;
    // every magnitude reading's Gutenberg-Richter fit, side by side (io/analysis_readings.cpp)
    struct Reading {
        std::string name, definition;
        ae::GutenbergRichter gr;
    };
    std::vector<Reading> readings;
    // virtual sensors (when the run recorded them)
    std::size_t sensors = 0, picks = 0, matched_picks = 0;
    std::vector<std::size_t> sensor_counts;
    std::vector<double> detection_rate, detection_rate_above_mc;
    // the same with the sensors' kinetic energy as the picker's record (the former picking)
    std::size_t picks_kinetic = 0, matched_picks_kinetic = 0;
    std::vector<double> detection_rate_kinetic;
    // moment tensors (when the run recorded the forces its breaks released)
    bool moment_tensors = false;
    ae::GutenbergRichter gr_mw;
    double mw_min = 0.0, mw_max = 0.0;
    std::array<std::size_t, 4> source_types{};        // by ae::SourceType, of the main (dynamic if recorded) tensors
    std::array<std::size_t, 4> source_types_static{}; // of the static tensors
    bool dynamic_moments = false;                     // the run recorded dynamic moment tensors
    // source location from the sensors' picks: the AE events (break clusters), and the bonds' softening onsets
    // (the moments they radiate) when the run recorded them
    std::size_t located = 0, isolated_events = 0, picked_events = 0;
    double p_wave_speed = 0.0, location_error_median = 0.0, location_error_p90 = 0.0;
    double p_wave_speed_modulus = 0.0; // from the measured modulus; p_wave_speed is the shots' when they were fired
    bool p_wave_speed_measured = false;
    std::size_t onsets = 0, onsets_isolated = 0, onsets_picked = 0, onsets_located = 0;
    double onset_error_median = 0.0, onset_error_p90 = 0.0;
};

// Analyses OUT/results.h5 in place (replacing an earlier analysis) and
// writes the event catalogue as OUT/ae_events.csv beside it.
AnalysisSummary analyze_results_file(const std::string &path, const AnalysisSettings &settings);
// A laboratory catalogue (CSV: time,x,y,z and energy or magnitude or both;
// optional strain, stress; any other column kept) into OUT_DIR/analysis.h5.
AnalysisSummary analyze_catalogue(const std::string &csv, const std::string &out_dir, const AnalysisSettings &settings);

} // namespace aedem
