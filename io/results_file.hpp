#pragma once
// OUT/results.h5 in H5MD conventions (layout documented in the README):
// /h5md, /parameters, /particles/specimen, /connectivity/bonds,
// /observables/<name>/{step,time,value}, /events/breaks/<column>.
#include "core/measurements.hpp"
#include "io/h5_writer.hpp"

#include <map>
#include <memory>
#include <string>

namespace aedem {

struct RunMetadata {
    std::string case_path, case_text, resolved_config, version, argv, kernel;
    std::uint64_t seed = 0;
    int threads = 1;
    // derived quantities, name -> (value, unit)
    std::map<std::string, std::pair<double, std::string>> derived;
};

class ResultsFile {
  public:
    ResultsFile(const std::string &path, const RunMetadata &meta, const Scene &scene);
    void append(const Observables &o);
    // Appends the break records [written, log.size()).
    void append_breaks(const BreakLog &log);
    void set_status(const std::string &status);
    void flush() { file_.flush(); }

  private:
    struct Series {
        H5Column<std::int64_t> step;
        H5Column<double> time, value;
    };
    void add_series(const std::string &name, const std::string &unit);
    H5File file_;
    std::map<std::string, Series> series_;
    std::size_t breaks_written_ = 0;
    H5Column<std::int64_t> b_step_;
    H5Column<double> b_time_, b_x_, b_y_, b_z_, b_sigma_, b_tau_, b_energy_;
    H5Column<std::uint32_t> b_bond_, b_i_, b_j_;
    H5Column<std::uint8_t> b_mode_;
};

} // namespace aedem
