#pragma once
// OUT/results.h5 in H5MD conventions (layout documented in the README):
// /h5md, /parameters, /particles/specimen (constants and snapshot series),
// /connectivity/bonds, /bonds (constants and snapshot series), /contacts
// (snapshots, concatenated), /observables/<name>/{step,time,value},
// /events/breaks/<column>.
//
// Every appendable column is registered by path, so a checkpoint can record
// how many rows each held and a resumed run can cut the file back to them.
#include "ae/picking.hpp"
#include "io/h5_rebuild.hpp"
#include "io/h5_writer.hpp"
#include "sim/kinetic_recorder.hpp"
#include "sim/measurements.hpp"
#include "sim/moment_recorder.hpp"
#include "sim/sensors.hpp"
#include "sim/softening_recorder.hpp"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace aedem {

struct RunMetadata {
    std::string case_path, case_text, case_sha256, resolved_config, version, argv, kernel;
    // which test: uniaxial_compression, confined_compression, direct_tension, brazilian, none (no platens), or
    // the loading mode's own (LoadingMode::test_kind: cyclic_compression, lateral_servo_compression, ...)
    std::string test_kind;
    std::uint64_t seed = 0;
    int threads = 1;
    std::vector<std::string> warnings; // the case's implausible values, one per line in /parameters/warnings
    // derived quantities, name -> (value, unit)
    std::map<std::string, std::pair<double, std::string>> derived;
};

// What the file holds beyond the always-written series (SPEC: only what the
// case asks for).
struct OutputContent {
    bool enabled = false;           // any snapshot strains at all
    bool bonds = true;              // snapshots: bond series
    bool contacts = true;           // snapshots: contact series
    bool energy_budget = false;     // observables: the losses and the energy-balance residual
    bool gauges = false;            // observables: the specimen's gauge strains (valid gauges only)
    bool confined = false;          // observables: the side walls' stresses and the test's stage
    SensorLayout sensors;           // virtual sensors (none: no /sensors group)
    ae::PickerSettings picker;      // stored with the sensors for the analysis
    bool kinetic_magnitude = false; // /events/breaks_kinetic: the kinetic-energy rise after each break
    bool dynamic_moments = false;   // /events/sources: the moment-tensor recorder's sources
    bool softening = false;         // /events/softening: each bond's softening onset
};

// One written snapshot, as the XDMF sidecar needs it.
struct SnapshotEntry {
    std::int64_t step = 0;
    double time = 0.0, strain = 0.0;
    std::size_t contact_offset = 0, contact_count = 0;
};

class ResultsFile {
  public:
    // Creates the file (the caller has checked it may).
    ResultsFile(const std::string &path, const RunMetadata &meta, const Scene &scene, const OutputContent &content);
    // Reopens the results of an interrupted run with every column cut back to
    // `marks` (what the checkpoint recorded): the file is rebuilt from its
    // intact rows first (io/h5_rebuild.hpp).
    ResultsFile(const std::string &path, const Scene &scene, const OutputContent &content, const ColumnMarks &marks);
    ResultsFile(const ResultsFile &) = delete;
    ResultsFile &operator=(const ResultsFile &) = delete;

    void append(const Observables &o);
    // Appends the break records [written, log.size()).
    void append_breaks(const BreakLog &log);
    // Particles (and bonds, contacts as configured) in id order; the scene's
    // contacts must be synced.
    void append_snapshot(const Scene &scene, double strain);
    // One row of the virtual sensors' kinetic energy (J), one value per sensor.
    void append_sensors(std::int64_t step, double time, const std::vector<double> &kinetic_energy,
                        const std::vector<double> &normal_velocity);
    // Finished kinetic-energy watches (break-log row, energy rise in J).
    void append_kinetic(const std::vector<ae::KineticResult> &done);
    // Finished moment-tensor sources (their break rows, tensor at the largest scalar moment).
    void append_moments(const std::vector<ae::MomentResult> &done);
    // Bonds that passed their strength this step.
    void append_softening(const std::vector<SofteningOnset> &onsets);
    void set_status(const std::string &status);
    const std::string &status() const { return status_; } // the last set_status ("" before any)
    // Writes what is buffered (sensor rows) and flushes the file.
    void flush();

    // Every column's rows and their digest, by dataset path.
    ColumnMarks marks() const;
    const std::vector<SnapshotEntry> &snapshots() const { return snapshots_; }
    const OutputContent &content() const { return content_; }
    std::size_t particle_count() const { return particle_count_; }
    std::size_t bond_count() const { return bond_count_; }
    H5File &file() { return file_; }

  private:
    template <class T> struct Series {
        H5Column<std::int64_t> step;
        H5Column<double> time;
        H5Column<T> value;
    };
    void open_columns();
    void open_sensor_columns();
    void open_moment_columns();
    void open_softening_columns();
    template <class T>
    void column(H5Column<T> &c, const std::string &path, const std::string &unit, std::vector<std::size_t> row = {});
    template <class T>
    void series(Series<T> &s, const std::string &group, const std::string &unit, std::vector<std::size_t> row = {});
    template <class T> void append_frame(Series<T> &s, std::int64_t step, double time, const std::vector<T> &v);

    H5File file_;
    OutputContent content_;
    const ColumnMarks *reopen_ = nullptr; // set while reopening
    std::map<std::string, std::function<ColumnMark()>> registry_;
    std::size_t particle_count_ = 0, bond_count_ = 0;
    std::vector<SnapshotEntry> snapshots_;

    std::map<std::string, Series<double>> observables_;
    Series<double> sensor_ke_, sensor_vn_;
    std::vector<std::int64_t> sensor_steps_; // rows buffered until the next flush: one HDF5 write per
    std::vector<double> sensor_times_, sensor_rows_, sensor_vn_rows_; // output interval, not per sensor sample
    H5Column<std::int64_t> k_row_;
    H5Column<double> k_energy_;
    H5Column<std::int64_t> m_first_, m_count_, m_rows_;
    H5Column<double> m_tensor_, m_m0_, m_time_;
    H5Column<std::uint32_t> m_particles_;
    H5Column<std::int64_t> so_step_;
    H5Column<double> so_time_, so_x_, so_y_, so_z_;
    H5Column<std::uint32_t> so_bond_, so_i_, so_j_;
    std::size_t breaks_written_ = 0;
    std::string status_;
    H5Column<std::int64_t> b_step_;
    H5Column<double> b_time_, b_x_, b_y_, b_z_, b_sigma_, b_tau_, b_energy_;
    H5Column<double> b_fx_, b_fy_, b_fz_, b_dx_, b_dy_, b_dz_; // released force and branch vector
    H5Column<std::uint32_t> b_bond_, b_i_, b_j_;
    H5Column<std::uint8_t> b_mode_;

    Series<double> s_position_, s_velocity_, s_spin_, s_damage_, s_strain_;
    Series<std::uint32_t> s_broken_bonds_;
    Series<double> s_bond_fn_, s_bond_fs_, s_bond_damage_;
    Series<std::uint8_t> s_bond_broken_;
    H5Column<std::int64_t> c_step_;
    H5Column<double> c_time_;
    H5Column<std::uint32_t> c_count_, c_pairs_;
    H5Column<double> c_fn_, c_ft_;
};

} // namespace aedem
