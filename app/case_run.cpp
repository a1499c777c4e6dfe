#include "app/case_run.hpp"

#include "app/disk_space.hpp"
#include "app/figures.hpp"
#include "app/mpi_launch.hpp"
#include "app/output_lock.hpp"
#include "app/progress.hpp"
#include "app/scene_builder.hpp"
#include "app/stop_signal.hpp"
#include "core/critical_timestep.hpp"
#include "core/version.hpp"
#include "io/ae_analysis.hpp"
#include "io/case_spec.hpp"
#include "io/checkpoint.hpp"
#include "io/console.hpp"
#include "io/results_file.hpp"
#include "io/sha256.hpp"
#include "io/xdmf_writer.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/reference/reference_kernel.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>

namespace aedem {

namespace {
struct Prepared {
    CaseSpec spec;
    BuiltScene built;
    TimestepEstimate estimate;
    double dt_limit = 0.0;
};

Prepared prepare(const RunOptions &o) {
    // every value checked when bound, before the (possibly long) scene build
    Prepared p{o.case_text.empty() ? CaseSpec::load(o.case_path, o.sets) : CaseSpec::parse(o.case_text, o.case_path, o.sets),
               {}, {}, 0.0};
    p.built = build_scene(p.spec);
    if (const std::size_t wanted = p.spec.sensors.count; wanted > 0) {
        const std::size_t found = choose_sensors(p.built.scene.particles, wanted).id.size();
        if (found < wanted)
            p.spec.fail("sensors.count", fmt::format("{} sensors asked, but the specimen has only {} free particles on "
                                                     "its side faces to carry them", wanted, found));
    }
    p.estimate = estimate_critical_timestep(p.built.scene);
    if (!std::isfinite(p.estimate.dt_critical) || p.estimate.dt_critical <= 0.0)
        throw CaseError(fmt::format("{}: the critical time step is {} (coincident spheres, or a stiffness or mass that is "
                                    "not finite?); the scene cannot be integrated", p.spec.config().path(),
                                    p.estimate.dt_critical));
    p.dt_limit = p.spec.integration.dt_safety * p.estimate.dt_critical;
    const double ratio = p.spec.integration.dt_ratio;
    if (ratio > 0.0) {
        BuiltScene &b = p.built;
        b.scene.dt = ratio * p.estimate.dt_critical;
        b.steps_to_end = static_cast<std::int64_t>(std::ceil(b.end_time / b.scene.dt - 1e-9));
    }
    return p;
}

void print_derived(const Prepared &p) {
    const BuiltScene &b = p.built;
    say("case            {}\n", p.spec.config().path());
    if (p.spec.config().sets_nothing())
        say("note            {} sets no key: every value is its default, which is the paper's case "
            "(Ji & Di 2013; `aedem keys` lists them)\n", p.spec.config().path());
    say("particles       {}\n", b.scene.particles.size());
    say("bonds           {}\n", b.scene.bonds.size());
    say("mean diameter   {:.6g} m\n", b.mean_diameter);
    say("coordination    {:.3f} bonds per particle\n", b.mean_coordination);
    say("bond fabric     eigenvalues {:.4f} {:.4f} {:.4f} (isotropic: 1/3 each)\n", b.fabric[0], b.fabric[1], b.fabric[2]);
    if (b.generated) {
        const GeneratorReport &g = b.generator;
        say("packing         solid fraction {:.4f}, porosity {:.4f}, {} sweeps, {:.2f} s\n",
                   g.solid_fraction, g.porosity, g.sweeps, g.seconds);
        say("overlaps        largest {:.3g} m after the final shrink (relaxed: {:.3g} of the mean diameter, shrink factor {:.8f})\n",
                   g.largest_overlap, g.largest_overlap_relaxed, g.shrink_factor);
    }
    if (b.frame.tension)
        say("grips           {} fixed at the bottom, {} pulled up at {:.4g} m/s at the top\n", b.touching_bottom,
            b.touching_top, b.frame.grip_velocity);
    else if (b.confined)
        say("on the walls    {} bottom, {} top, {} {} {} {} at the sides (within the bond gap); confined at {:.4g} MPa\n",
            b.touching_bottom, b.touching_top, b.touching_sides[0], b.touching_sides[1], b.touching_sides[2],
            b.touching_sides[3], b.confinement.pressure / 1e6);
    else if (!b.scene.platens.empty())
        say("on platens      {} bottom, {} top (within the bond gap)\n", b.touching_bottom, b.touching_top);
    say("damping ratio   {:.6f}\n", b.scene.material.damping_ratio);
    say("critical dt     {:.4g} s (omega_max {:.4g} rad/s, damping factor {:.4f}, {} springs)\n",
               p.estimate.dt_critical, p.estimate.omega_max, p.estimate.damping_factor, p.estimate.springs);
    say("dt              {:.4g} s (limit {:.4g} s = dt_safety x critical; dt / critical = {:.3f})\n",
               b.scene.dt, p.dt_limit, b.scene.dt / p.estimate.dt_critical);
    say("end             t = {:.6g} s, {} steps\n", b.end_time, b.steps_to_end);
}

std::string output_folder(const RunOptions &o, const CaseSpec &spec) {
    namespace fs = std::filesystem;
    if (o.out_dir.empty()) {
        fs::create_directories(fs::path("out") / spec.case_.name);
        return (fs::path("out") / spec.case_.name).string();
    }
    return create_out_folder(o.out_dir);
}

void check_writable(const std::string &folder) {
    const std::string probe = folder + "/.aedem_write_test";
    std::ofstream f(probe);
    if (!f) throw CaseError(fmt::format("--out {}: the folder is not writable", folder));
    f.close();
    std::filesystem::remove(probe);
}

RunMetadata metadata(const Prepared &p, const RunOptions &o) {
    RunMetadata m;
    m.case_path = p.spec.config().path();
    m.case_text = p.spec.config().case_text();
    m.case_sha256 = sha256_hex(m.case_text);
    m.resolved_config = p.spec.config().resolved_toml();
    m.version = version_string;
    m.argv = o.argv;
    m.seed = p.built.seed;
    m.threads = o.threads;
    const BuiltScene &b = p.built;
    m.derived["particle_count"] = {static_cast<double>(b.scene.particles.size()), "1"};
    m.derived["bond_count"] = {static_cast<double>(b.scene.bonds.size()), "1"};
    m.derived["mean_diameter"] = {b.mean_diameter, "m"};
    m.derived["density"] = {p.spec.specimen.density, "kg/m^3"};
    m.derived["mean_coordination"] = {b.mean_coordination, "1"};
    m.derived["bond_fabric_min_eigenvalue"] = {b.fabric[0], "1"};
    m.derived["bond_fabric_max_eigenvalue"] = {b.fabric[2], "1"};
    m.derived["dt"] = {b.scene.dt, "s"};
    m.derived["dt_critical"] = {p.estimate.dt_critical, "s"};
    m.derived["damping_ratio"] = {b.scene.material.damping_ratio, "1"};
    m.derived["steps_to_end"] = {static_cast<double>(b.steps_to_end), "1"};
    m.derived["initial_height"] = {b.frame.initial_height, "m"};
    m.derived["loaded_area"] = {b.frame.area, "m^2"};
    m.derived["particles_touching_bottom"] = {static_cast<double>(b.touching_bottom), "1"};
    m.derived["particles_touching_top"] = {static_cast<double>(b.touching_top), "1"};
    if (p.spec.specimen.shape == CaseSpec::Specimen::Shape::disc) {
        m.derived["disc_diameter"] = {p.spec.specimen.box[0], "m"};
        m.derived["disc_thickness"] = {p.spec.specimen.box[1], "m"};
    }
    if (b.frame.tension) {
        m.derived["direct_tension"] = {1.0, "1"};
        m.derived["grip_velocity"] = {b.frame.grip_velocity, "m/s"};
    }
    if (b.confined) {
        m.derived["confining_pressure"] = {b.confinement.pressure, "Pa"};
        m.derived["confining_tolerance"] = {b.confinement.tolerance, "1"};
        const char *sides[4] = {"x_low", "x_high", "y_low", "y_high"};
        for (int w = 0; w < 4; ++w)
            m.derived[std::string("particles_touching_") + sides[w]] = {static_cast<double>(b.touching_sides[static_cast<std::size_t>(w)]), "1"};
    }
    if (b.generated) {
        m.derived["solid_fraction"] = {b.generator.solid_fraction, "1"};
        m.derived["porosity"] = {b.generator.porosity, "1"};
        m.derived["largest_initial_overlap"] = {b.generator.largest_overlap, "m"};
        m.derived["relaxed_overlap_ratio"] = {b.generator.largest_overlap_relaxed, "1"};
        m.derived["generator_seconds"] = {b.generator.seconds, "s"};
    }
    return m;
}

double rest_energy(const ParticleStore &p) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) e += p.kinetic_energy(i);
    return e;
}

// More threads than cores wait on each other at every barrier of every step.
void warn_oversubscribed(int threads) {
    const int cores = omp_get_num_procs();
    if (threads > cores)
        say_to(stderr, "aedem: warning: {} threads on {} cores: the threads share cores and wait for each other at every "
                       "step (many times slower); use --threads {} or fewer\n", threads, cores, cores);
}

std::string checkpoint_path(const std::string &folder) { return folder + "/checkpoint.h5"; }

// A checkpoint's size before one is written: the particles', bonds' and contacts' state in doubles.
std::uint64_t checkpoint_estimate(const Scene &s) {
    return 64 * 1024 + 8 * (30 * s.particles.size() + 25 * s.bonds.size() + 8 * s.contacts.size());
}

// The kinetic-magnitude recorder's radius and window (see the case keys).
ae::KineticSettings kinetic_settings(const Prepared &p) {
    const CaseSpec::Ae &a = p.spec.ae;
    const Scene &s = p.built.scene;
    ae::KineticSettings k;
    k.interval_steps = a.kinetic_interval_steps;
    k.radius = a.kinetic_radius > 0.0   ? a.kinetic_radius
               : a.length_window > 0.0 ? a.length_window
                                        : p.built.mean_diameter;
    if (a.kinetic_window > 0.0 || a.time_window > 0.0) {
        k.window = a.kinetic_window > 0.0 ? a.kinetic_window : a.time_window;
    } else {
        // the modulus is measured only after the run: the contact modulus E0 bounds it from above
        const ParticleStore &ps = s.particles;
        const double density = ps.size() ? ps.mass[0] / (4.0 / 3.0 * std::numbers::pi * std::pow(ps.radius[0], 3)) : 1.0;
        const double solid = p.built.generated ? p.built.generator.solid_fraction : 1.0;
        const double g = s.material.youngs_modulus / (2.0 * (1.0 + a.poisson_ratio));
        k.window = k.radius / (0.5 * std::sqrt(g / (density * solid)));
    }
    return k;
}

LoopSettings loop_settings(const Prepared &p, const OutputContent &content) {
    LoopSettings l;
    l.total_steps = p.built.steps_to_end;
    l.sample_interval = p.spec.output.interval_steps;
    l.energy_budget = content.energy_budget;
    if (p.built.cyclic) l.cycles = p.built.cycles;
    if (p.built.confined) l.confinement = p.built.confinement;
    l.snapshot_strains = p.spec.output.snapshot_strains;
    l.sensors = content.sensors;
    l.sensor_interval = p.spec.sensors.interval_steps;
    if (content.kinetic_magnitude) l.kinetic = kinetic_settings(p);
    return l;
}

// The loop's outputs: results.h5 (with the XDMF sidecar), checkpoints, the
// progress line and the stop signal.
class RunOutputs final : public LoopObserver {
  public:
    struct Schedule {
        bool xdmf = true;
        std::int64_t checkpoint_steps = 0; // 0: by steps never
        double checkpoint_seconds = 0.0;   // 0: by time never
    };
    RunOutputs(ResultsFile &results, std::string folder, Schedule schedule, CheckpointIdentity identity,
               double wall_before, DriverState &state, Progress &progress, DiskReserve &disk)
        : results_(results), folder_(std::move(folder)), schedule_(schedule), identity_(std::move(identity)),
          wall_before_(wall_before), state_(state), progress_(progress), disk_(disk) {}
    const DiskReserve &disk() const { return disk_; }

    void sample(const Scene &s, const Observables &obs) override {
        results_.append(obs);
        results_.append_breaks(s.breaks);
        results_.flush();
        disk_.results_written(file_bytes(folder_ + "/results.h5"));
    }
    void sensors(std::int64_t step, double time, const std::vector<double> &row,
                 const std::vector<double> &normal_velocity) override {
        results_.append_sensors(step, time, row, normal_velocity);
    }
    void kinetic(const std::vector<ae::KineticResult> &done) override { results_.append_kinetic(done); }
    void snapshot(const Scene &s, double strain) override {
        results_.append_snapshot(s, strain);
        if (schedule_.xdmf) write_xdmf(folder_ + "/results.xdmf", "results.h5", results_);
        results_.flush();
    }
    void progress(std::int64_t step, double strain) override {
        progress_.update(step, strain);
        if (step % 4096 == 0) (void)stdout_reader_gone(); // one poll(2) per 4096 steps
    }
    // a signal, or the disk about to fill up: either way the loop checkpoints and stops
    bool stop_requested() override { return aedem::stop_requested() || disk_.low(); }
    bool checkpoints_scheduled() const override {
        return schedule_.checkpoint_steps > 0 || schedule_.checkpoint_seconds > 0.0;
    }
    bool checkpoint_due(std::int64_t step) override {
        const bool by_steps = schedule_.checkpoint_steps > 0 && step % schedule_.checkpoint_steps == 0;
        const bool by_time = schedule_.checkpoint_seconds > 0.0 &&
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint_).count() >=
                                 schedule_.checkpoint_seconds;
        return by_steps || by_time;
    }
    void checkpoint(const Scene &s, const Kernel &kernel, const LoopState &) override {
        // `state_` is the loop's state: the loop has just filled it
        results_.append_breaks(s.breaks);
        results_.flush();
        state_.columns = results_.marks();
        Checkpoint c{identity_, state_, kernel.save_state()};
        c.identity.wall_seconds =
            wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        write_checkpoint(checkpoint_path(folder_), s, c);
        disk_.checkpoint_written(file_bytes(checkpoint_path(folder_)));
        last_checkpoint_ = std::chrono::steady_clock::now();
    }

  private:
    ResultsFile &results_;
    std::string folder_;
    Schedule schedule_;
    CheckpointIdentity identity_;
    double wall_before_;
    DriverState &state_;
    Progress &progress_;
    DiskReserve &disk_;
    static std::uint64_t file_bytes(const std::string &path) {
        std::error_code ec;
        const std::uintmax_t n = std::filesystem::file_size(path, ec);
        return ec ? 0 : static_cast<std::uint64_t>(n);
    }
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_checkpoint_ = start_;
};

// The kernel the case asks for; resuming, specialised as the saved one was
// (a scene whose bonds have all broken still continues on the bonded variant).
// Under mpirun (ranks > 1) the fast kernel's physics split over the ranks.
// `loop`: the loop it will run in (under mpirun, when its recorders read particles).
std::unique_ptr<Kernel> make_kernel(const CaseSpec &spec, Scene &s, const KernelState *saved, int ranks,
                                    const LoopSettings &loop) {
    const CaseSpec::Integration &i = spec.integration;
    if (i.kernel == CaseSpec::Integration::Kernel::reference) {
        if (ranks > 1)
            throw CaseError(fmt::format("{}: the reference kernel runs on one rank; under mpirun use the fast kernel",
                                        spec.locate("integration.kernel")));
        return std::make_unique<reference::ReferenceKernel>();
    }
    fast::FastOptions options;
    options.skin_ratio = i.verlet_skin_ratio;
    options.reorder = i.morton_reorder;
    options.deterministic = i.deterministic;
    options.chunks = i.deterministic_chunks;
    options.energy_budget = spec.output.energy_budget;
    options.mixed_precision = i.precision == CaseSpec::Integration::Precision::mixed;
    fast::Features features = fast::scene_features(s);
    if (saved && saved->indices.count("features") && saved->indices.at("features").size() == 4) {
        const std::vector<std::uint32_t> &f = saved->indices.at("features");
        features = fast::Features{f[0] != 0, f[1] != 0, f[2] != 0, f[3] != 0};
    }
    if (ranks > 1) {
        ParticleReads reads; // what the loop's recorders read, and when
        reads.sensor_interval = loop.sensors.id.empty() ? 0 : loop.sensor_interval;
        reads.kinetic_interval = loop.kinetic ? loop.kinetic->interval_steps : 0;
        reads.kinetic_window = loop.kinetic ? loop.kinetic->window : 0.0;
        return make_distributed_kernel(s, features, options, saved, reads);
    }
    return fast::make_fast_kernel(s, features, options);
}

// A checkpoint written under mpirun holds no neighbour lists (each rank's
// are made again from the scene): resumed on any rank count.
bool saved_by_ranks(const KernelState &k) { return k.indices.count("ranks") != 0; }

// Under mpirun every rank runs the loop on its part; rank 0's observer
// writes. Its decisions that do not follow from the scene (a stop signal, a
// checkpoint by wall time) are broadcast, so every rank takes the same path.
class RankObserver final : public LoopObserver {
  public:
    explicit RankObserver(LoopObserver *root) : root_(root) {}
    void sample(const Scene &s, const Observables &o) override {
        if (root_) root_->sample(s, o);
    }
    void sensors(std::int64_t step, double time, const std::vector<double> &ke, const std::vector<double> &vn) override {
        if (root_) root_->sensors(step, time, ke, vn);
    }
    void kinetic(const std::vector<ae::KineticResult> &done) override {
        if (root_) root_->kinetic(done);
    }
    void snapshot(const Scene &s, double strain) override {
        if (root_) root_->snapshot(s, strain);
    }
    void progress(std::int64_t step, double strain) override {
        if (root_) root_->progress(step, strain);
    }
    bool stop_requested() override { return broadcast_from_root(root_ && root_->stop_requested() ? 1 : 0) != 0; }
    bool checkpoints_scheduled() const override {
        return broadcast_from_root(root_ && root_->checkpoints_scheduled() ? 1 : 0) != 0;
    }
    bool checkpoint_due(std::int64_t step) override {
        return broadcast_from_root(root_ && root_->checkpoint_due(step) ? 1 : 0) != 0;
    }
    void checkpoint(const Scene &s, const Kernel &k, const LoopState &state) override {
        if (root_) root_->checkpoint(s, k, state);
    }

  private:
    LoopObserver *root_;
};

// Under mpirun the other ranks wait for rank 0's word (go on: 1, or not: 0)
// before their first collective call; said once (a second call is ignored).
class RootWord {
  public:
    explicit RootWord(int ranks) : told_(ranks == 1) {}
    void operator()(int go) {
        if (!told_) broadcast_from_root(go);
        told_ = true;
    }

  private:
    bool told_;
};

// The loop of a rank other than 0: no sensors or kinetic watches (rank 0's mirror has the particles they read).
LoopSettings follower_settings(LoopSettings l) {
    l.sensors = SensorLayout{};
    l.kinetic.reset();
    return l;
}

std::string file_sha256(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CaseError(fmt::format("{}: cannot read", path));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return sha256_hex(text);
}

// What `aedem resume` checks it continues: the absolute case path (resume works
// from any folder), the overrides one item each, and every file the case names.
CheckpointIdentity identity_of(const Prepared &p, const RunOptions &o, const std::string &kernel) {
    CheckpointIdentity id;
    id.version = version_string;
    id.case_path = std::filesystem::weakly_canonical(std::filesystem::absolute(p.spec.config().path())).string();
    id.case_sha256 = sha256_hex(p.spec.config().case_text());
    id.overrides = o.sets;
    id.kernel = kernel;
    id.threads = o.threads;
    id.seed = p.built.seed;
    for (const std::string &csv : {p.spec.specimen.source == CaseSpec::Specimen::Source::csv ? p.spec.specimen.csv : std::string(),
                                   p.spec.bonds.source == CaseSpec::Bonds::Source::csv ? p.spec.bonds.csv : std::string()}) {
        if (csv.empty()) continue;
        id.inputs.push_back(std::filesystem::weakly_canonical(std::filesystem::absolute(csv)).string());
        id.input_sha256.push_back(file_sha256(csv));
    }
    return id;
}

OutputContent output_content(const CaseSpec &spec, const Scene &scene, const LoadFrame &frame) {
    OutputContent c;
    c.gauges = frame.gauges.valid();
    c.confined = frame.confined();
    const CaseSpec::Sensors &sn = spec.sensors;
    c.sensors = choose_sensors(scene.particles, sn.count, 2, sn.face_diameter);
    c.kinetic_magnitude = spec.ae.kinetic_magnitude;
    c.picker = ae::PickerSettings{sn.sta_samples, sn.lta_samples, sn.trigger_ratio, sn.detrigger_ratio};
    c.enabled = !spec.output.snapshot_strains.empty();
    c.bonds = spec.output.snapshot_bonds;
    c.contacts = spec.output.snapshot_contacts;
    c.energy_budget = spec.output.energy_budget;
    return c;
}

int after_run(const Prepared &p, const std::string &folder, int code, const ScriptHost &scripts) {
    if (code != exit_ok) return code;
    // A finished run has nothing to resume: a stale checkpoint would only mislead.
    std::filesystem::remove(checkpoint_path(folder));
    const std::string path = folder + "/results.h5";
    if (p.spec.output.ae_analysis) {
        AnalysisSettings settings = analysis_settings(p.spec);
        settings.cancel = &stop_flag();
        print_summary(analyze_results_file(path, settings));
    }
    if (!p.spec.output.figures) return code;
    if (stop_requested()) {
        say_to(stderr, "aedem: stopped before the figures; results.h5 is complete (draw them with: aedem plot {})\n", folder);
        return exit_interrupted;
    }
    const int figures = plot_figures(folder, "", scripts);
    if (figures == script_stopped) {
        say_to(stderr, "aedem: the figures were stopped; results.h5 is complete (draw them with: aedem plot {})\n", folder);
        return exit_interrupted;
    }
    // A run whose figures failed still has its results: say so, keep exit 0.
    if (figures != 0)
        say_to(stderr, "aedem: warning: the figures could not be drawn; results.h5 is complete (retry: aedem plot {})\n", folder);
    return code;
}

} // namespace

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
    if (ec) throw CaseError(fmt::format("--out {}: cannot create the folder: {}", out_dir, ec.message()));
    return out.string();
}


AnalysisSettings analysis_settings(const CaseSpec &spec) {
    AnalysisSettings a;
    a.lc = spec.ae.length_window;
    a.tc = spec.ae.time_window;
    if (spec.ae.poisson_ratio_given) a.poisson = spec.ae.poisson_ratio; // else measured
    a.onset_fraction = spec.ae.onset_fraction;
    a.magnitude_energy = spec.ae.magnitude_from_largest_break ? ae::MagnitudeEnergy::largest_break : ae::MagnitudeEnergy::event_sum;
    return a;
}

CaseReport check_case(const RunOptions &o, bool print) {
    const Prepared p = prepare(o);
    if (print) print_derived(p);
    CaseReport r;
    for (const auto &[name, q] : metadata(p, o).derived) r.derived[name] = DerivedQuantity{q.first, q.second};
    r.derived["dt_limit"] = {p.dt_limit, "s"};
    if (p.built.scene.dt > p.dt_limit)
        r.dt_error = fmt::format("{}: dt = {:.4g} s is above the stable limit {:.4g} s", p.spec.locate("integration.dt"),
                                 p.built.scene.dt, p.dt_limit);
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
        if (!f) throw CaseError(fmt::format("{}: cannot write the case", path));
    }
    o.case_path = path;
    o.case_text.clear();
}

std::unique_ptr<CaseRun> CaseRun::start(const RunOptions &options) {
    if (options.ranks > 1 && !options.case_text.empty())
        throw CaseError(fmt::format("{}: a case given as text runs on one rank, not under mpirun", options.case_path));
    if (options.rank > 0) return follow(options, {});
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
                p.estimate.dt_critical);
            if (!o.force) throw CaseError(msg);
            say_to(stderr, "aedem: warning (--force): {}\n", msg);
        }
        if (folder.empty()) {
            folder = output_folder(o, p.spec);
            // held until the analysis and figures are done: the existence check below cannot race
            r.lock.emplace(folder, o.argv);
        }
        run->folder_ = folder;
        if (o.own_signals) install_stop_handlers();
        check_writable(folder);
        const std::string path = folder + "/results.h5";
        if (std::filesystem::exists(path) && !o.overwrite)
            throw CaseError(fmt::format("{}: exists; pass --overwrite to replace it", path));
        if (stop_requested()) {
            tell(0);
            return nullptr;
        }
        std::filesystem::remove(checkpoint_path(folder)); // belongs to the results being replaced
        warn_oversubscribed(o.threads);
        omp_set_num_threads(o.threads);
        print_derived(p);
        say("output          {}\n", path);
        std::fflush(stdout);
        Scene &s = p.built.scene;
        tell(1);
        const LoopSettings loop = loop_settings(p, output_content(p.spec, s, p.built.frame));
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
        if (o.threads <= 0) o.threads = static_cast<int>(saved->identity.threads);
        o.force = true;
    }
    r.p = prepare(o);
    Prepared &p = r.p;
    if (p.built.scene.dt > p.dt_limit && !o.force) throw CaseError("dt above the stable limit (rank 0 says more)");
    if (o.own_signals) install_stop_handlers(); // mpirun forwards a stop to every rank: rank 0 decides
    Scene &s = p.built.scene;
    if (saved) saved = read_checkpoint(checkpoint_path(resume_folder), &s);
    if (broadcast_from_root(0) == 0) throw CaseError("rank 0 did not start the run");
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
        if (!std::filesystem::is_directory(folder)) throw CaseError(fmt::format("{}: no such folder", folder));
        r.lock.emplace(folder, "aedem resume " + folder);
        if (own_signals) install_stop_handlers();
        if (!std::filesystem::exists(cpath))
            throw CaseError(fmt::format("{}: no checkpoint (the run finished, or never wrote one)", cpath));
        if (!std::filesystem::exists(path)) throw CaseError(fmt::format("{}: missing; nothing to resume", path));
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
        if (!std::filesystem::exists(o.case_path))
            throw CaseError(fmt::format("{}: the run's case file is gone (restore it to resume)", o.case_path));
        o.threads = threads_override > 0 ? static_cast<int>(threads_override) : static_cast<int>(saved.identity.threads);
        o.fixed_threads = fixed_threads;
        o.argv = "aedem resume " + folder;
        o.force = true; // the dt was accepted when the run started
        // every file checked before the scene is built from them
        if (file_sha256(o.case_path) != saved.identity.case_sha256)
            throw CaseError(fmt::format("{}: the case file changed since the run started (sha256 differs); "
                                        "restore it or start a new run", o.case_path));
        for (std::size_t k = 0; k < saved.identity.inputs.size(); ++k) {
            const std::string &input = saved.identity.inputs[k];
            if (!std::filesystem::exists(input))
                throw CaseError(fmt::format("{}: named by the case, gone since the run started; restore it to resume", input));
            if (file_sha256(input) != saved.identity.input_sha256[k])
                throw CaseError(fmt::format("{}: named by the case, changed since the run started (sha256 differs); "
                                            "restore it or start a new run", input));
        }
        r.p = prepare(o);
        Prepared &p = r.p;
        if (saved.identity.version != version_string)
            say_to(stderr, "aedem: warning: the run started with aedem {}, this is {}; the continuation is not "
                           "guaranteed to be bitwise identical\n", saved.identity.version, version_string);
        if (o.threads != saved.identity.threads && !p.spec.integration.deterministic)
            say_to(stderr, "aedem: warning: the run used {} thread(s), resuming on {}: identical up to round-off only "
                           "(integration.deterministic = true makes it bitwise)\n", saved.identity.threads, o.threads);
        Scene &s = p.built.scene;
        Checkpoint c = checked(&s);
        warn_oversubscribed(o.threads);
        omp_set_num_threads(o.threads);
        const std::size_t saved_ranks = saved_by_ranks(c.kernel) ? c.kernel.indices.at("ranks").at(0) : 1;
        if (saved_ranks != static_cast<std::size_t>(world.size))
            say_to(stderr, "aedem: warning: the run went on {} rank(s), resuming on {}: identical up to round-off only\n",
                   saved_ranks, world.size);
        tell(1);
        const LoopSettings loop = loop_settings(p, output_content(p.spec, s, p.built.frame));
        try { // under mpirun each rank takes its saved part back here (refused alike on every rank)
            r.kernel = make_kernel(p.spec, s, &c.kernel, world.size, loop);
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
        say("resuming        {} at step {} of {} ({} breaks so far)\n", folder, s.step, p.built.steps_to_end, s.breaks.size());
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
    const RunOutputs::Schedule schedule{o_spec.xdmf, o_spec.checkpoint_interval_steps, 60.0 * o_spec.checkpoint_minutes};
    r.progress.emplace(r.p.built.steps_to_end, o_spec.progress_seconds);
    r.out.emplace(*r.results, folder_, schedule, r.identity, wall_before, r.state, *r.progress, *r.disk);
    r.settings = loop_settings(r.p, r.results->content());
    r.settings.adapt_threads = r.options.fixed_threads ? 0 : r.options.threads;
    if (r.options.ranks > 1) r.ranks.emplace(&*r.out);
    first_step_ = r.p.built.scene.step;
    wall_before_ = wall_before;
}

CaseRun::~CaseRun() = default;

LoopEnd CaseRun::advance(const AdvanceLimits &limits) {
    if (ended_) throw std::logic_error("CaseRun::advance after the run ended");
    Parts &r = *parts_;
    Scene &s = r.p.built.scene;
    const LoadFrame &frame = r.p.built.frame;
    LoopSettings settings = r.settings;
    if (limits.steps != std::numeric_limits<std::int64_t>::max()) settings.pause_step = s.step + limits.steps;
    settings.pause_strain = limits.strain;
    settings.pause_time = limits.time;
    const auto start = std::chrono::steady_clock::now();
    const LoopOutcome end = run_loop(s, *r.kernel, frame, settings, r.p.estimate.dt_critical, r.state, r.observer());
    wall_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    threads_used_ = end.threads;
    if (!r.results) { // a rank other than 0 under mpirun: rank 0 reports and writes
        if (end.end == LoopEnd::paused) return end.end;
        code_ = end.end == LoopEnd::completed ? exit_ok : end.end == LoopEnd::instability ? exit_instability : exit_interrupted;
        ended_ = true;
        return end.end;
    }
    ResultsFile &results = *r.results;
    switch (end.end) {
    case LoopEnd::paused: return end.end;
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
            const std::string why = fmt::format("the disk is nearly full ({:.2f} MB free, {:.2f} MB kept for the "
                                                "checkpoint and the next samples)",
                                                static_cast<double>(disk.last_free()) / 1e6,
                                                static_cast<double>(disk.reserve()) / 1e6);
            results.set_status(fmt::format("stopped at step {}: {}", s.step, why));
            results.flush();
            say_to(stderr, "\naedem: {}: stopped at step {}: {}; results.h5 holds every sample so far and a checkpoint "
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
    ended_ = true;
    return end.end;
}

void CaseRun::interrupt() {
    if (ended_) return;
    Parts &r = *parts_;
    Scene &s = r.p.built.scene;
    // the loop paused with its state saved: the checkpoint a stop request would have written
    r.kernel->sync_contacts(s);
    r.kernel->capture_state();
    r.out->checkpoint(s, *r.kernel, r.state);
    r.results->set_status(fmt::format("interrupted at step {}", s.step));
    r.results->flush();
    say_to(stderr, "aedem: stopped at step {}; checkpoint written, continue with: aedem resume {}\n", s.step, folder_);
    code_ = exit_interrupted;
    ended_ = true;
}

int CaseRun::finish() {
    if (!ended_) throw std::logic_error("CaseRun::finish before the run ended");
    Parts &r = *parts_;
    if (!r.results) return code_; // finished already
    Scene &s = r.p.built.scene;
    ResultsFile &results = *r.results;
    const std::int64_t steps = s.step - first_step_;
    say("wall time       {:.2f} s ({:.1f} us per step over {} steps){}, {} breaks\n", wall_,
        steps ? 1e6 * wall_ / static_cast<double>(steps) : 0.0, steps,
        wall_before_ > 0.0 ? fmt::format(", {:.2f} s before the resume", wall_before_) : std::string(), s.breaks.size());
    results.file().write_array("/parameters/wall_seconds_" + std::to_string(first_step_), std::vector<double>{wall_}, "s");
    if (!threads_used_.empty()) {
        say("threads         {}\n", threads_used_);
        results.file().write_text("/parameters/threads_used_" + std::to_string(first_step_), threads_used_);
    }
    const CaseSpec::Output &o_spec = r.p.spec.output;
    if (o_spec.xdmf && results.content().enabled) write_xdmf(folder_ + "/results.xdmf", "results.h5", results);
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

const Scene &CaseRun::scene() const { return parts_->p.built.scene; }
Scene &CaseRun::scene() { return parts_->p.built.scene; }
const LoadFrame &CaseRun::frame() const { return parts_->p.built.frame; }
double CaseRun::strain() const { return platen_strain(parts_->p.built.scene, parts_->p.built.frame); }
std::int64_t CaseRun::steps_to_end() const { return parts_->p.built.steps_to_end; }
const std::string &CaseRun::kernel_name() const { return parts_->identity.kernel; }
const CaseSpec &CaseRun::spec() const { return parts_->p.spec; }

} // namespace aedem
