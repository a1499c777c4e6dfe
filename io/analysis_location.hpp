#pragma once
// Source location from the virtual sensors' records (io/analysis_sensors.cpp
// calls it): each source alone in time is picked on every sensor (first-lobe
// picks, ae/picking.hpp), its picks told from the others' by moveout on a grid
// over the specimen (ae/location.hpp), then located by Geiger's method from
// the best node, arrivals that do not fit dropped. For the analysis only.
#include "ae/picking.hpp"
#include "core/vec3.hpp"
#include "io/h5_writer.hpp"

#include <string>
#include <vector>

namespace aedem::analysis {

struct SensorRecords {
    std::vector<double> time;                      // s, one per sample
    std::vector<std::vector<double>> acceleration; // [sensor][sample], along each face's normal (m/s^2)
    std::vector<Vec3d> position;                   // m
    std::vector<Vec3d> normal;                     // outward unit normal of each sensor's face
    double sample_dt = 0.0;
};

// A source to locate: when it began and ended, and where it truly was (the
// centroid of its breaks, or the softening bond) to measure the error against.
struct SourceWindow {
    double start = 0.0, end = 0.0;
    Vec3d truth{};
};

struct LocationRules {
    double speed = 0.0;         // P-wave speed (m/s)
    double origin_before = 0.0; // the origin may precede the source's start by this (s)
    double origin_after = 0.0;  // and follow its end by this (s)
    ae::LobePicker picker;
    std::size_t fewest = 6; // P picks a location needs
    // a transducer senses the motion along its face's normal: a P wave that reaches it nearly along the face
    // (incidence cosine below this, from the first location) moves it little, and its pick is a later phase's
    double grazing = 0.2;
    Vec3d lo{}, hi{}; // the specimen's box: grid, and the bound of a location
};

struct LocationOutcome {
    std::size_t isolated = 0, picked = 0, located = 0; // alone in time; with `fewest` sensors picked; inside
    double error_median = 0.0, error_p90 = 0.0;        // of those located inside (m)
};

// Locates the sources that are alone in time: no time of `others` (every
// source start, sorted; the source's own included once) falls within
// `alone` of its start or end but its own. Rows under `group`.
LocationOutcome locate_sources(H5File &f, const std::string &group, const std::vector<SourceWindow> &sources,
                               const std::vector<double> &others, double alone, const SensorRecords &records,
                               const LocationRules &rules);

// The P-wave speed of the calibration shots (/sensors/active_source), picked
// as the events are; 0 when the run fired none. Writes the picks and the fit
// under /analysis/active_source/.
double active_source_speed(H5File &f, const std::vector<Vec3d> &sensors, const ae::LobePicker &picker);

} // namespace aedem::analysis
