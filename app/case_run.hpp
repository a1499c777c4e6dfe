#pragma once
// One run of a case, whole or in parts. `aedem run` and `aedem resume` step it
// to its end in one call; a script (the Python module) steps it, looks at the
// scene, and steps it again. Both go through this class, so a script's run
// writes the same results.h5 as the command's, bit for bit on the same threads.
#include "app/run_driver.hpp"
#include "core/scene.hpp"
#include "sim/simulation.hpp"

#include <chrono>
#include <limits>
#include <map>
#include <memory>
#include <string>

namespace aedem {

struct CaseSpec;
struct AnalysisSettings;
// The analysis settings a case asks for (its ae.* keys).
AnalysisSettings analysis_settings(const CaseSpec &spec);
// --out FOLDER: made if its parent exists (one level, so a typo does not grow a tree).
std::string create_out_folder(const std::string &out_dir);

struct DerivedQuantity {
    double value = 0.0;
    std::string unit;
};
// What `aedem validate` finds: the scene built and the quantities it derives
// (printed when asked), and the step-size check's verdict.
struct CaseReport {
    std::map<std::string, DerivedQuantity> derived;
    std::string dt_error; // empty: dt within the stable limit
};
CaseReport check_case(const RunOptions &options, bool print);

// Where a call to advance() stops at the latest (the run's end comes first).
struct AdvanceLimits {
    std::int64_t steps = std::numeric_limits<std::int64_t>::max(); // this many more steps
    double strain = std::numeric_limits<double>::infinity();       // the platen strain reached
    double time = std::numeric_limits<double>::infinity();         // the simulated time reached (s)
};

class CaseRun {
  public:
    // A fresh run: the case prepared and its step size checked, OUT claimed
    // (created, locked, results.h5 begun). Throws CaseError on bad input;
    // nullptr when a stop signal came first (nothing written).
    static std::unique_ptr<CaseRun> start(const RunOptions &options);
    // The run whose checkpoint is OUT/checkpoint.h5 (threads 0: as it was started).
    static std::unique_ptr<CaseRun> resume(const std::string &folder, int threads, bool fixed_threads,
                                           bool own_signals = true, const ScriptHost &scripts = {});
    ~CaseRun();
    CaseRun(const CaseRun &) = delete;
    CaseRun &operator=(const CaseRun &) = delete;

    // Steps until a limit, the end of the test, a stop request (a checkpoint
    // is written) or an instability. Returns paused while the test can go on.
    LoopEnd advance(const AdvanceLimits &limits = {});
    // Once advance() returned anything but paused: the status and run time
    // into results.h5, then a completed run's analysis and figures. The exit
    // code of `aedem run`.
    int finish();
    // A paused run given up (a script that stops early): a checkpoint, the
    // status "interrupted", so `aedem resume` continues it. Then finish().
    void interrupt();
    // Lets go of OUT (files closed, lock released); the scene stays readable.
    void release();

    bool ended() const { return ended_; }
    const Scene &scene() const;
    Scene &scene();
    const LoadFrame &frame() const;
    double strain() const;
    std::int64_t steps_to_end() const;
    const std::string &folder() const { return folder_; }
    const std::string &kernel_name() const;
    const CaseSpec &spec() const;

    struct Parts; // what a run holds (defined where it is built)

  private:
    CaseRun() = default;
    // A rank other than 0 under mpirun: the scene (from the case, or from
    // the checkpoint in `resume_folder`) and the loop, no outputs.
    static std::unique_ptr<CaseRun> follow(const RunOptions &options, const std::string &resume_folder);
    void open_outputs(double wall_before);
    std::unique_ptr<Parts> parts_;
    std::string folder_;
    bool ended_ = false;
    int code_ = exit_ok;
    double wall_ = 0.0;        // seconds spent in advance()
    double wall_before_ = 0.0; // a resumed run's time before its checkpoint
    std::int64_t first_step_ = 0;
    std::string threads_used_;
};

} // namespace aedem
