#pragma once
// The parts of the AE analysis of a run (io/ae_analysis.cpp), one file each:
// the pipeline's results written under /events/ae and /analysis
// (analysis_write.cpp), the virtual sensors' picks and locations
// (analysis_sensors.cpp), moment tensors and kinetic magnitudes
// (analysis_moments.cpp). For those files only.
#include "io/ae_analysis.hpp"
#include "io/h5_writer.hpp"

#include <string>
#include <vector>

namespace aedem::analysis {

struct Series {
    std::vector<double> time, strain, stress, cycle, loading; // cycle/loading: empty unless recorded
    std::vector<double> gauge_axial, lateral, volumetric;     // empty unless the run had valid gauges
    // a confined test: the axial stress (stress holds the deviator), the side walls' stresses and the stage
    std::vector<double> axial, confining_x, confining_y, stage;
    double pressure = 0.0;
    bool tension = false; // direct tension: strain is the elongation, stress the tension
    double disc_diameter = 0.0, disc_thickness = 0.0, loaded_area = 0.0; // a Brazilian disc
};

// Events, magnitudes, G-R and Kaiser point from breaks (or catalogue events).
AnalysisSummary analyse(const ae::BreakCatalog &breaks, const Series &series, const AnalysisSettings &s,
                        ae::EventCatalog &events);

template <class T> std::vector<T> column(const std::vector<ae::AeEvent> &ev, T ae::AeEvent::*field) {
    std::vector<T> out;
    for (const ae::AeEvent &e : ev)
        out.push_back(e.*field);
    return out;
}

void write_scalar(H5File &f, const std::string &path, double v, const std::string &unit);
// One G-R fit under `gr` ("/analysis/gutenberg_richter/" or its kinetic twin);
// `definition` names the magnitudes it fitted.
void write_gutenberg_richter(H5File &f, const ae::GutenbergRichter &g, const std::string &gr,
                             const std::string &definition);
// The events, the fit, the series, the Kaiser point and the Felicity ratios.
void write_analysis(H5File &f, const AnalysisSummary &a, const ae::EventCatalog &events, const Series &series);
// Picks on every sensor, matched to the events (paper Fig. 9), the detection
// rate against the number of sensors, and the events located from the picks.
void analyse_sensors(H5File &f, AnalysisSummary &a, const ae::EventCatalog &events, double vp);
// Moment tensors: per event the sum of its breaks' force-dipole tensors,
// decomposed (ae/moment_tensor.hpp); Mw and its own Gutenberg-Richter fit.
void analyse_moment_tensors(H5File &f, AnalysisSummary &a, const ae::BreakCatalog &b, const ae::EventCatalog &events,
                            double bin_width);
// Kinetic-energy magnitudes: an event's kinetic energy is the largest rise
// recorded after any of its breaks.
void analyse_kinetic(H5File &f, AnalysisSummary &a, const ae::EventCatalog &events, double bin_width);
// The magnitude readings side by side: the largest break's and the summed
// strain energy, the kinetic-energy rise (when recorded), the moment magnitude
// (when tensors were made); each one's b by least squares and by maximum
// likelihood under the same rules, under /analysis/magnitude_readings/.
void analyse_magnitude_readings(H5File &f, AnalysisSummary &a, const ae::EventCatalog &events, double bin_width);
// The event catalogue as CSV, for spreadsheets and other codes.
void write_event_csv(const std::string &path, const ae::EventCatalog &events, const Series &series,
                     ae::MagnitudeEnergy magnitude_energy);

} // namespace aedem::analysis
