#include "app/case_run.hpp"

#include "app/active_sources.hpp"
#include "app/disk_space.hpp"
#include "app/kernel_factory.hpp"
#include "app/mpi_launch.hpp"
#include "app/output_lock.hpp"
#include "app/progress.hpp"
#include "app/rank_follower.hpp"
#include "app/resume_checks.hpp"
#include "app/run_outputs.hpp"
#include "app/run_report.hpp"
#include "app/run_setup.hpp"
#include "app/run_status.hpp"
#include "app/stop_signal.hpp"
#include "core/version.hpp"
#include "io/ae_analysis.hpp"
#include "io/case_spec.hpp"
#include "io/checkpoint.hpp"
#include "io/console.hpp"
#include "io/results_file.hpp"
#include "io/xdmf_writer.hpp"
#include "sim/protocols/load_protocol.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <filesystem>
#include <fstream>
#include <optional>

namespace aedem {

using namespace setup;

std::string create_out_folder(const std::string &out_dir) {
    namespace fs = std::filesystem;
    const fs::path out(out_dir);
    const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(parent))
        throw CaseError(fmt::format("--out {}: the parent folder '{}' does not exist", out_dir, parent.string()));
    if (fs::exists(out) && !fs::is_directory(out))
        throw CaseError(fmt::format("--out {}: exists and is not a folder", out_dir));
    std::error_code ec;
    fs::create_directory(out, ec);
    if (ec)
        throw CaseError(fmt::format("--out {}: cannot create the folder: {}", out_dir, ec.message()));
    return out.string();
}

// An earlier run's files in OUT: its checkpoint, figures, event catalogue, status and ParaView sidecar, so that
// an interrupted new run never sits beside the old run's figures. Only the names aedem writes.
static void remove_old_run(const std::string &folder) {
    namespace fs = std::filesystem;
    fs::remove(checkpoint_path(folder));
    if (!fs::exists(fs::path(folder) / "results.h5") && !fs::exists(fs::path(folder) / "status.toml"))
        return; // no earlier run: a figures/ folder here is someone else's
    for (const char *name : {"ae_events.csv", "results.xdmf", "status.toml"})
        fs::remove(fs::path(folder) / name);
    const fs::path figures = fs::path(folder) / "figures";
    if (fs::is_directory(figures))
        fs::remove_all(figures);
}

AnalysisSettings analysis_settings(const CaseSpec &spec) {
    AnalysisSettings a;
    a.lc = spec.ae.length_window;
    a.tc = spec.ae.time_window;
    if (spec.ae.poisson_ratio_given)
        a.poisson = spec.ae.poisson_ratio; // else measured
    a.onset_fraction = spec.ae.onset_fraction;
    a.magnitude_energy =
        spec.ae.magnitude_from_largest_break ? ae::MagnitudeEnergy::largest_break : ae::MagnitudeEnergy::event_sum;
    return a;
}

CaseReport check_case(const RunOptions &o, bool print) {
    const Prepared p = prepare(o);
    if (print) {
        print_warnings(p, o.quiet_warnings);
        print_derived(p);
    }
    CaseReport r;
    for (const auto &[name, q] : metadata(p, o).derived)
        r.derived[name] = DerivedQuantity{q.first, q.second};
    r.derived["dt_limit"] = {p.dt_limit, "s"};
    if (p.built.scene.dt > p.dt_limit)
        r.dt_error = fmt::format("{}: dt = {:.4g} s is above the stable limit {:.4g} s",
                                 p.spec.locate("integration.dt"), p.built.scene.dt, p.dt_limit);
    return r;
}

struct CaseRun::Parts {
    RunOptions options;
    Prepared p;
    std::optional<OutputLock> lock;
    std::unique_ptr<Kernel> kernel;
    DriverState state;
    CheckpointIdentity identity;
    std::optional<DiskReserve> disk;
    std::optional<ResultsFile> results;
    std::optional<Progress> progress;
    std::optional<StatusWriter> status; // OUT/status.toml, for `aedem status`
    std::optional<RunOutputs> out;
    std::optional<RankObserver> ranks; // under mpirun: what the loop reports to (rank 0: `out`)
    LoopSettings settings;
    LoopObserver &observer() { return ranks ? static_cast<LoopObserver &>(*ranks) : *out; }
};

// A case given as text is written into the run's folder, and that file is the
// run's case: results.h5 names it and `aedem resume` reads it.
static void write_case_text(RunOptions &o, const std::string &folder) {
    const std::string path = folder + "/case.toml";
    {
        std::ofstream f(path, std::ios::binary | std::ios::trunc);
        f << o.case_text;
        if (!f)
            throw CaseError(fmt::format("{}: cannot write the case", path));
    }
    o.case_path = path;
    o.case_text.clear();
}

std::unique_ptr<CaseRun> CaseRun::start(const RunOptions &options) {
    if (options.ranks > 1 && !options.case_text.empty())
        throw CaseError(fmt::format("{}: a case given as text runs on one rank, not under mpirun", options.case_path));
    if (options.rank > 0)
        return follow(options, {});
    RootWord tell(options.ranks);
    try {
        std::unique_ptr<CaseRun> run(new CaseRun);
        run->parts_ = std::make_unique<Parts>();
        Parts &r = *run->parts_;
        RunOptions &o = r.options;
        o = options;
        std::string folder;
        if (!o.case_text.empty()) {
            // every key checked before anything is written
            const CaseSpec spec = CaseSpec::parse(o.case_text, o.case_path, o.sets);
            folder = output_folder(o, spec);
            r.lock.emplace(folder, o.argv);
            if (std::filesystem::exists(folder + "/results.h5") && !o.overwrite)
                throw CaseError(fmt::format("{}/results.h5: exists; pass overwrite to replace it", folder));
            write_case_text(o, folder);
        }
        r.p = prepare(o);
        Prepared &p = r.p;
        if (p.built.scene.dt > p.dt_limit) {
            const std::string msg = fmt::format(
                "{}: dt = {:.4g} s is above the stable limit {:.4g} s (dt_safety {} x critical step {:.4g} s); "
                "lower integration.dt or pass --force to run anyway",
                p.spec.locate("integration.dt"), p.built.scene.dt, p.dt_limit, p.spec.integration.dt_safety,
                p.built.estimate.dt_critical);
            if (!o.force)
                throw CaseError(msg);
            say_to(stderr, "aedem: warning (--force): {}\n", msg);
        }
        if (folder.empty()) {
            folder = output_folder(o, p.spec);
            // held until the analysis and figures are done: the existence check below cannot race
            r.lock.emplace(folder, o.argv);
        }
        run->folder_ = folder;
        if (o.own_signals)
            install_stop_handlers();
        check_writable(folder);
        const std::string path = folder + "/results.h5";
        if (std::filesystem::exists(path) && !o.overwrite)
            throw CaseError(fmt::format("{}: exists; pass --overwrite to replace it", path));
        if (stop_requested()) {
            tell(0);
            return nullptr;
        }
        remove_old_run(folder); // what an earlier run left belongs to the results being replaced
        warn_oversubscribed(o.threads);
        omp_set_num_threads(o.threads);
        print_warnings(p, o.quiet_warnings || o.rank != 0);
        print_derived(p);
        say("output          {}\n", path);
        std::fflush(stdout);
        Scene &s = p.built.scene;
        tell(1);
        const LoopSettings loop = loop_settings(p, output_content(p.spec, s, p.built.frame));
        // the calibration shots on the scene as built, before the run's kernel takes it (under mpirun: its parts)
        const ActiveShots shots = fire_active_sources(p, s, loop.sensors);
        r.kernel = make_kernel(p.spec, s, nullptr, o.ranks, loop);
        say("kernel          {} on {} thread(s){}\n", r.kernel->name(), o.threads, o.ranks > 1 ? " per rank" : "");
        std::fflush(stdout);
        RunMetadata meta = metadata(p, o);
        meta.kernel = r.kernel->name();
        r.identity = identity_of(p, o, r.kernel->name());
        r.state.energy.initial = rest_energy(s.particles);
        r.disk.emplace(folder, checkpoint_estimate(s));
        r.disk->require("a run of this case");
        r.results.emplace(path, meta, s, output_content(p.spec, s, p.built.frame));
        write_active_sources(shots, loop.sensors.id.size(), r.results->file());
        if (!shots.source.empty()) {
            say("active sources  {} calibration shots timed at the sensors ({:.1f} s)\n", shots.source.size(),
                shots.seconds);
            std::fflush(stdout);
        }
        run->open_outputs(0.0);
        return run;
    } catch (...) {
        tell(0);
        throw;
    }
}

std::unique_ptr<CaseRun> CaseRun::follow(const RunOptions &options, const std::string &resume_folder) {
    std::unique_ptr<CaseRun> run(new CaseRun);
    run->parts_ = std::make_unique<Parts>();
    Parts &r = *run->parts_;
    RunOptions &o = r.options;
    o = options;
    std::optional<Checkpoint> saved;
    if (!resume_folder.empty()) { // the case as the run was started; rank 0 checks the rest
        saved = read_checkpoint(checkpoint_path(resume_folder), nullptr);
        o.case_path = saved->identity.case_path;
        o.sets = saved->identity.overrides;
        if (o.threads <= 0)
            o.threads = static_cast<int>(saved->identity.threads);
        o.force = true;
    }
    r.p = prepare(o);
    Prepared &p = r.p;
    if (p.built.scene.dt > p.dt_limit && !o.force)
        throw CaseError("dt above the stable limit (rank 0 says more)");
    if (o.own_signals)
        install_stop_handlers(); // mpirun forwards a stop to every rank: rank 0 decides
    Scene &s = p.built.scene;
    if (saved)
        saved = read_checkpoint(checkpoint_path(resume_folder), &s);
    if (broadcast_from_root(0) == 0)
        throw CaseError("rank 0 did not start the run");
    omp_set_num_threads(o.threads);
    const LoopSettings loop = loop_settings(p, output_content(p.spec, s, p.built.frame)); // rank 0's
    r.kernel = make_kernel(p.spec, s, saved ? &saved->kernel : nullptr, o.ranks, loop);
    if (saved)
        r.state = saved->state;
    else
        r.state.energy.initial = rest_energy(s.particles);
    r.settings = follower_settings(loop);
    r.settings.adapt_threads = o.fixed_threads ? 0 : o.threads;
    r.ranks.emplace(nullptr);
    run->first_step_ = s.step;
    return run;
}

std::unique_ptr<CaseRun> CaseRun::resume(const std::string &folder, int threads_override, bool fixed_threads,
                                         bool own_signals, const ScriptHost &scripts) {
    const Ranks world = world_ranks();
    if (world.rank > 0) {
        RunOptions f;
        f.threads = threads_override;
        f.fixed_threads = fixed_threads;
        f.own_signals = own_signals;
        f.rank = world.rank;
        f.ranks = world.size;
        return follow(f, folder);
    }
    RootWord tell(world.size);
    try {
        std::unique_ptr<CaseRun> run(new CaseRun);
        run->parts_ = std::make_unique<Parts>();
        run->folder_ = folder;
        Parts &r = *run->parts_;
        r.options.rank = 0;
        r.options.ranks = world.size;
        const std::string cpath = checkpoint_path(folder);
        const std::string path = folder + "/results.h5";
        if (!std::filesystem::is_directory(folder))
            throw CaseError(fmt::format("{}: no such folder", folder));
        r.lock.emplace(folder, "aedem resume " + folder);
        if (own_signals)
            install_stop_handlers();
        if (!std::filesystem::exists(cpath))
            throw CaseError(fmt::format("{}: no checkpoint (the run finished, or never wrote one)", cpath));
        if (!std::filesystem::exists(path))
            throw CaseError(fmt::format("{}: missing; nothing to resume", path));
        // A damaged checkpoint is bad input to `resume`, not an output error.
        const auto checked = [&](Scene *scene) {
            try {
                return read_checkpoint(cpath, scene);
            } catch (const H5Error &e) {
                throw CaseError(fmt::format("{}: not a usable checkpoint: {}", cpath, e.what()));
            }
        };
        const Checkpoint saved = checked(nullptr);
        RunOptions &o = r.options;
        o.case_path = saved.identity.case_path;
        o.sets = saved.identity.overrides;
        o.own_signals = own_signals;
        o.scripts = scripts;
        o.threads =
            threads_override > 0 ? static_cast<int>(threads_override) : static_cast<int>(saved.identity.threads);
        o.fixed_threads = fixed_threads;
        o.argv = "aedem resume " + folder;
        o.force = true; // the dt was accepted when the run started
        // every file checked before the scene is built from them
        check_inputs_unchanged(saved.identity, o.case_path);
        r.p = prepare(o);
        Prepared &p = r.p;
        if (saved.identity.version != version_string)
            say_to(stderr,
                   "aedem: warning: the run started with aedem {}, this is {}; the continuation is not "
                   "guaranteed to be bitwise identical\n",
                   saved.identity.version, version_string);
        if (o.threads != saved.identity.threads && !p.spec.integration.deterministic)
            say_to(stderr,
                   "aedem: warning: the run used {} thread(s), resuming on {}: identical up to round-off only "
                   "(integration.deterministic = true makes it bitwise)\n",
                   saved.identity.threads, o.threads);
        Scene &s = p.built.scene;
        Checkpoint c = checked(&s);
        warn_oversubscribed(o.threads);
        omp_set_num_threads(o.threads);
        const std::size_t saved_ranks = saved_by_ranks(c.kernel) ? c.kernel.indices.at("ranks").at(0) : 1;
        if (saved_ranks != static_cast<std::size_t>(world.size))
            say_to(stderr,
                   "aedem: warning: the run went on {} rank(s), resuming on {}: identical up to round-off only\n",
                   saved_ranks, world.size);
        tell(1);
        const LoopSettings loop = loop_settings(p, output_content(p.spec, s, p.built.frame));
        try { // under mpirun each rank takes its saved part back here (refused alike on every rank)
            r.kernel = make_kernel(p.spec, s, &c.kernel, world.size, loop);
            (void)make_load_protocol(loop, c.state); // the protocol's saved state checked before the run goes on
        } catch (const std::invalid_argument &e) {
            throw CaseError(fmt::format("{}: not a usable checkpoint: {}", cpath, e.what()));
        }
        // lists saved by one rank are restored; a checkpoint written under mpirun holds the ranks' parts (taken
        // back by the distributed kernel on as many ranks), and on one rank its lists are made again
        if (world.size == 1 && !saved_by_ranks(c.kernel)) {
            try {
                r.kernel->restore_state(s, c.kernel);
            } catch (const std::invalid_argument &e) {
                throw CaseError(fmt::format("{}: not a usable checkpoint: {}", cpath, e.what()));
            }
        }
        say("resuming        {} at step {} of {} ({} breaks so far)\n", folder, s.step, p.built.steps_to_end,
            s.breaks.size());
        say("kernel          {} on {} thread(s){}\n", r.kernel->name(), o.threads, world.size > 1 ? " per rank" : "");
        std::fflush(stdout);
        // results.h5 is cut back to the checkpoint only when the run can go on writing
        std::error_code ec;
        const std::uintmax_t saved_bytes = std::filesystem::file_size(cpath, ec);
        r.disk.emplace(folder, ec ? checkpoint_estimate(s) : static_cast<std::uint64_t>(saved_bytes));
        r.disk->require("resuming");
        r.state = c.state;
        r.identity = c.identity;
        r.results.emplace(path, s, output_content(p.spec, s, p.built.frame), c.state.columns);
        run->open_outputs(c.identity.wall_seconds);
        return run;
    } catch (...) {
        tell(0);
        throw;
    }
}

void CaseRun::open_outputs(double wall_before) {
    Parts &r = *parts_;
    const CaseSpec::Output &o_spec = r.p.spec.output;
    const Schedule checkpoints{o_spec.checkpoint_interval_steps, {}, 60.0 * o_spec.checkpoint_minutes};
    r.progress.emplace(r.p.built.steps_to_end, o_spec.progress_seconds);
    RunRecord record;
    record.case_path = r.p.spec.config().path();
    record.version = version_string;
    record.command = r.options.argv;
    record.step = r.p.built.scene.step;
    record.steps_total = r.p.built.steps_to_end;
    record.strain = platen_strain(r.p.built.scene, r.p.built.frame);
    record.time = r.p.built.scene.time;
    record.breaks = r.p.built.scene.breaks.size();
    record.wall_before = wall_before;
    r.status.emplace(folder_, record);
    r.out.emplace(*r.results, folder_, checkpoints, o_spec.xdmf, r.identity, wall_before, r.state, *r.progress, *r.disk,
                  *r.status);
    r.settings = loop_settings(r.p, r.results->content());
    r.settings.adapt_threads = r.options.fixed_threads ? 0 : r.options.threads;
    if (r.options.ranks > 1)
        r.ranks.emplace(&*r.out);
    first_step_ = r.p.built.scene.step;
    wall_before_ = wall_before;
}

CaseRun::~CaseRun() = default;

LoopEnd CaseRun::advance(const AdvanceLimits &limits) {
    if (ended_)
        throw std::logic_error("CaseRun::advance after the run ended");
    Parts &r = *parts_;
    Scene &s = r.p.built.scene;
    const LoadFrame &frame = r.p.built.frame;
    LoopSettings settings = r.settings;
    if (limits.steps != std::numeric_limits<std::int64_t>::max())
        settings.pause_step = s.step + limits.steps;
    settings.pause_strain = limits.strain;
    settings.pause_time = limits.time;
    const auto start = std::chrono::steady_clock::now();
    const LoopOutcome end =
        run_loop(s, *r.kernel, frame, settings, r.p.built.estimate.dt_critical, r.state, r.observer());
    wall_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    threads_used_ = end.threads;
    if (!r.results) { // a rank other than 0 under mpirun: rank 0 reports and writes
        if (end.end == LoopEnd::paused)
            return end.end;
        code_ = end.end == LoopEnd::completed     ? exit_ok
                : end.end == LoopEnd::instability ? exit_instability
                                                  : exit_interrupted;
        ended_ = true;
        return end.end;
    }
    ResultsFile &results = *r.results;
    switch (end.end) {
    case LoopEnd::paused:
        return end.end;
    case LoopEnd::instability: {
        const std::string why = end.why + (r.options.force ? " (dt forced with --force)" : "");
        say_to(stderr, "\naedem: {}. Stopped; results.h5 holds everything up to the last sample.\n", why);
        results.set_status("stopped: " + why);
        results.flush();
        code_ = exit_instability;
        break;
    }
    case LoopEnd::interrupted:
        if (r.out->disk().low() && !stop_requested()) {
            const DiskReserve &disk = r.out->disk();
            const std::string why =
                fmt::format("the disk is nearly full ({:.2f} MB free, {:.2f} MB kept for the "
                            "checkpoint and the next samples)",
                            static_cast<double>(disk.last_free()) / 1e6, static_cast<double>(disk.reserve()) / 1e6);
            results.set_status(fmt::format("stopped at step {}: {}", s.step, why));
            results.flush();
            say_to(stderr,
                   "\naedem: {}: stopped at step {}: {}; results.h5 holds every sample so far and a checkpoint "
                   "was written: free some space, then continue with: aedem resume {}\n",
                   folder_, s.step, why, folder_);
            code_ = exit_io_error;
            break;
        }
        results.set_status(fmt::format("interrupted at step {}", s.step));
        results.flush();
        say_to(stderr, "\naedem: interrupted at step {}; checkpoint written, continue with: aedem resume {}\n", s.step,
               folder_);
        code_ = exit_interrupted;
        break;
    case LoopEnd::completed:
        r.progress->finish(s.step, platen_strain(s, frame));
        results.append_breaks(s.breaks);
        results.set_status("completed");
        results.flush();
        code_ = exit_ok;
        break;
    }
    r.status->ended(results.status(), s.step, platen_strain(s, frame), s.time, s.breaks.size());
    ended_ = true;
    return end.end;
}

void CaseRun::interrupt() {
    if (ended_)
        return;
    Parts &r = *parts_;
    Scene &s = r.p.built.scene;
    // the loop paused with its state saved: the checkpoint a stop request would have written
    r.kernel->sync_contacts(s);
    r.kernel->capture_state();
    r.out->checkpoint(s, *r.kernel, r.state);
    r.results->set_status(fmt::format("interrupted at step {}", s.step));
    r.results->flush();
    r.status->ended(r.results->status(), s.step, platen_strain(s, r.p.built.frame), s.time, s.breaks.size());
    say_to(stderr, "aedem: stopped at step {}; checkpoint written, continue with: aedem resume {}\n", s.step, folder_);
    code_ = exit_interrupted;
    ended_ = true;
}

int CaseRun::finish() {
    if (!ended_)
        throw std::logic_error("CaseRun::finish before the run ended");
    Parts &r = *parts_;
    if (!r.results)
        return code_; // finished already
    Scene &s = r.p.built.scene;
    ResultsFile &results = *r.results;
    const std::int64_t steps = s.step - first_step_;
    say("wall time       {:.2f} s ({:.1f} us per step over {} steps){}, {} breaks\n", wall_,
        steps ? 1e6 * wall_ / static_cast<double>(steps) : 0.0, steps,
        wall_before_ > 0.0 ? fmt::format(", {:.2f} s before the resume", wall_before_) : std::string(),
        s.breaks.size());
    results.file().write_array("/parameters/wall_seconds_" + std::to_string(first_step_), std::vector<double>{wall_},
                               "s");
    if (!threads_used_.empty()) {
        say("threads         {}\n", threads_used_);
        results.file().write_text("/parameters/threads_used_" + std::to_string(first_step_), threads_used_);
    }
    const CaseSpec::Output &o_spec = r.p.spec.output;
    if (o_spec.xdmf && results.content().enabled)
        write_xdmf(folder_ + "/results.xdmf", "results.h5", results);
    results.flush();
    r.out.reset();
    r.results.reset(); // closed: the analysis opens it again
    return after_run(r.p, folder_, code_, r.options.scripts);
}

void CaseRun::release() {
    Parts &r = *parts_;
    r.out.reset();
    r.results.reset();
    r.lock.reset();
}

const Scene &CaseRun::scene() const {
    return parts_->p.built.scene;
}
Scene &CaseRun::scene() {
    return parts_->p.built.scene;
}
const LoadFrame &CaseRun::frame() const {
    return parts_->p.built.frame;
}
double CaseRun::strain() const {
    return platen_strain(parts_->p.built.scene, parts_->p.built.frame);
}
std::int64_t CaseRun::steps_to_end() const {
    return parts_->p.built.steps_to_end;
}
const std::string &CaseRun::kernel_name() const {
    return parts_->identity.kernel;
}
const CaseSpec &CaseRun::spec() const {
    return parts_->p.spec;
}

} // namespace aedem
