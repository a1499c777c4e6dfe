#include "io/run_driver.hpp"

#include "core/critical_timestep.hpp"
#include "core/version.hpp"
#include "io/ae_analysis.hpp"
#include "io/checkpoint.hpp"
#include "io/figures.hpp"
#include "io/sha256.hpp"
#include "io/xdmf_writer.hpp"
#include "io/case_config.hpp"
#include "io/csv_reader.hpp"
#include "io/progress.hpp"
#include "io/results_file.hpp"
#include "io/scene_builder.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/reference/reference_kernel.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>

namespace aedem {

namespace {

// Set by SIGINT/SIGTERM; the loop finishes the step, flushes and stops.
std::atomic<bool> stop_requested{false};
extern "C" void on_stop_signal(int) { stop_requested.store(true); }

// A particle moving more than this fraction of its radius in one step means
// the integration has left its stability region (contacts would be skipped).
constexpr double max_step_over_radius = 0.05;

struct Prepared {
    CaseConfig config;
    BuiltScene built;
    TimestepEstimate estimate;
    double dt_limit = 0.0;
};

Prepared prepare(const RunOptions &o) {
    Prepared p{CaseConfig::load(o.case_path, o.sets), {}, {}, 0.0};
    const CaseConfig &cfg = p.config;
    // checked before the (possibly long) scene build
    if (!(cfg.real("sensors.detrigger_ratio") < cfg.real("sensors.trigger_ratio")))
        throw CaseError(fmt::format("{}: must be below sensors.trigger_ratio ({}), or the picker never re-arms",
                                    cfg.locate("sensors.detrigger_ratio"), cfg.real("sensors.trigger_ratio")));
    if (cfg.text("integration.precision") != "double" && cfg.text("integration.kernel") == "reference")
        throw CaseError(fmt::format("{}: the reference kernel is the double-precision oracle; \"{}\" needs "
                                    "integration.kernel = \"fast\"",
                                    cfg.locate("integration.precision"), cfg.text("integration.precision")));
    p.built = build_scene(p.config);
    p.estimate = estimate_critical_timestep(p.built.scene);
    p.dt_limit = p.config.real("integration.dt_safety") * p.estimate.dt_critical;
    const double ratio = p.config.real("integration.dt_ratio");
    if (ratio > 0.0) {
        BuiltScene &b = p.built;
        b.scene.dt = ratio * p.estimate.dt_critical;
        b.steps_to_end = static_cast<std::int64_t>(std::ceil(b.end_time / b.scene.dt - 1e-9));
    }
    return p;
}

void print_derived(const Prepared &p) {
    const BuiltScene &b = p.built;
    fmt::print("case            {}\n", p.config.path());
    fmt::print("particles       {}\n", b.scene.particles.size());
    fmt::print("bonds           {}\n", b.scene.bonds.size());
    fmt::print("mean diameter   {:.6g} m\n", b.mean_diameter);
    fmt::print("coordination    {:.3f} bonds per particle\n", b.mean_coordination);
    fmt::print("bond fabric     eigenvalues {:.4f} {:.4f} {:.4f} (isotropic: 1/3 each)\n", b.fabric[0], b.fabric[1], b.fabric[2]);
    if (b.generated) {
        const GeneratorReport &g = b.generator;
        fmt::print("packing         solid fraction {:.4f}, porosity {:.4f}, {} sweeps, {:.2f} s\n",
                   g.solid_fraction, g.porosity, g.sweeps, g.seconds);
        fmt::print("overlaps        largest {:.3g} m after the final shrink (relaxed: {:.3g} of the mean diameter, shrink factor {:.8f})\n",
                   g.largest_overlap, g.largest_overlap_relaxed, g.shrink_factor);
    }
    if (!b.scene.platens.empty())
        fmt::print("on platens      {} bottom, {} top (within the bond gap)\n", b.touching_bottom, b.touching_top);
    fmt::print("damping ratio   {:.6f}\n", b.scene.material.damping_ratio);
    fmt::print("critical dt     {:.4g} s (omega_max {:.4g} rad/s, damping factor {:.4f}, {} springs)\n",
               p.estimate.dt_critical, p.estimate.omega_max, p.estimate.damping_factor, p.estimate.springs);
    fmt::print("dt              {:.4g} s (limit {:.4g} s = dt_safety x critical; dt / critical = {:.3f})\n",
               b.scene.dt, p.dt_limit, b.scene.dt / p.estimate.dt_critical);
    fmt::print("end             t = {:.6g} s, {} steps\n", b.end_time, b.steps_to_end);
}

std::string output_folder(const RunOptions &o, const CaseConfig &cfg) {
    namespace fs = std::filesystem;
    if (o.out_dir.empty()) {
        fs::create_directories(fs::path("out") / cfg.name());
        return (fs::path("out") / cfg.name()).string();
    }
    const fs::path out(o.out_dir);
    const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(parent))
        throw CaseError(fmt::format("--out {}: the parent folder '{}' does not exist", o.out_dir, parent.string()));
    if (fs::exists(out) && !fs::is_directory(out))
        throw CaseError(fmt::format("--out {}: exists and is not a folder", o.out_dir));
    std::error_code ec;
    fs::create_directory(out, ec);
    if (ec) throw CaseError(fmt::format("--out {}: cannot create the folder: {}", o.out_dir, ec.message()));
    return out.string();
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
    m.case_path = p.config.path();
    m.case_text = p.config.case_text();
    m.case_sha256 = sha256_hex(m.case_text);
    m.resolved_config = p.config.resolved_toml();
    m.version = version_string;
    m.argv = o.argv;
    m.kernel = p.config.text("integration.kernel");
    if (m.kernel == "fast" && p.config.text("integration.precision") == "mixed") m.kernel = "fast (mixed precision)";
    m.seed = p.built.seed;
    m.threads = o.threads;
    const BuiltScene &b = p.built;
    m.derived["particle_count"] = {static_cast<double>(b.scene.particles.size()), "1"};
    m.derived["bond_count"] = {static_cast<double>(b.scene.bonds.size()), "1"};
    m.derived["mean_diameter"] = {b.mean_diameter, "m"};
    m.derived["density"] = {p.config.real("specimen.density"), "kg/m^3"};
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

// Energy cannot be created: the stored and kinetic energy may not exceed what
// was there at the start plus the work put in (platens, gravity, driven
// particles). An unstable step size creates energy, often by snapping bonds
// before any particle moves far, so this catches what the displacement test misses.
bool energy_created(const EnergyLedger &e, const Scene &s, double kinetic) {
    return !(EnergyLedger::held(s, kinetic) <= 2.0 * std::max(e.input(s), 0.0) + 1e-15);
}

// Everything the loop writes to, and when.
struct Outputs {
    ResultsFile &results;
    std::string folder;
    std::vector<double> snapshot_strains; // ascending
    bool xdmf = true;
    std::int64_t checkpoint_steps = 0;    // 0: by steps never
    double checkpoint_seconds = 0.0;      // 0: by time never
    CheckpointIdentity identity;
    double wall_before = 0.0;             // wall time of the run before a resume
};

std::string checkpoint_path(const std::string &folder) { return folder + "/checkpoint.h5"; }

// The kinetic-magnitude recorder's radius and window (see the case keys).
ae::KineticSettings kinetic_settings(const Prepared &p) {
    const CaseConfig &cfg = p.config;
    const Scene &s = p.built.scene;
    ae::KineticSettings k;
    k.interval_steps = cfg.integer("ae.kinetic_interval_steps");
    k.radius = cfg.real("ae.kinetic_radius") > 0.0   ? cfg.real("ae.kinetic_radius")
               : cfg.real("ae.length_window") > 0.0 ? cfg.real("ae.length_window")
                                                     : p.built.mean_diameter;
    if (cfg.real("ae.kinetic_window") > 0.0 || cfg.real("ae.time_window") > 0.0) {
        k.window = cfg.real("ae.kinetic_window") > 0.0 ? cfg.real("ae.kinetic_window") : cfg.real("ae.time_window");
    } else {
        // the modulus is measured only after the run: the contact modulus E0 bounds it from above
        const ParticleStore &ps = s.particles;
        const double density = ps.size() ? ps.mass[0] / (4.0 / 3.0 * 3.14159265358979323846 * std::pow(ps.radius[0], 3)) : 1.0;
        const double solid = p.built.generated ? p.built.generator.solid_fraction : 1.0;
        const double g = s.material.youngs_modulus / (2.0 * (1.0 + cfg.real("ae.poisson_ratio")));
        k.window = k.radius / (0.5 * std::sqrt(g / (density * solid)));
    }
    return k;
}

int stepping_loop(Prepared &p, Outputs &out, const RunOptions &o, Kernel &kernel, DriverState &state) {
    Scene &s = p.built.scene;
    ResultsFile &results = out.results;
    const LoadFrame &frame = p.built.frame;
    const std::int64_t total = p.built.steps_to_end;
    const std::int64_t interval = p.config.integer("output.interval_steps");
    Progress progress(total, p.config.real("output.progress_seconds"));
    EnergyLedger &energy = state.energy;
    const bool budget = results.content().energy_budget;
    SensorRecorder sensors(results.content().sensors);
    std::unique_ptr<ae::KineticRecorder> kinetic;
    if (results.content().kinetic_magnitude) {
        kinetic = std::make_unique<ae::KineticRecorder>(kinetic_settings(p));
        if (!state.recorder.reals.empty()) kinetic->restore(state.recorder.reals, state.recorder.indices);
    }
    const std::int64_t sensor_interval = p.config.integer("sensors.interval_steps");
    std::vector<double> sensor_row;
    LoadController controller(p.built.cycles);
    controller.restore(state.controller);
    const bool cyclic = p.built.cyclic;
    const auto start = std::chrono::steady_clock::now();
    auto last_checkpoint = start;
    const auto sample = [&](const StepReport &r, std::int64_t step) {
        kernel.sync_contacts(s);
        Observables obs = measure(s, frame, r.motion.kinetic_energy, step);
        if (budget) {
            obs.viscous_loss = energy.viscous;
            obs.friction_loss = energy.friction;
            obs.damage_loss = energy.damage;
            obs.broken_bond_energy = energy.broken;
            obs.energy_residual = energy.residual(s, r.motion.kinetic_energy);
        }
        obs.cycle = controller.cycle();
        obs.loading = cyclic && controller.unloading() ? -1.0 : 1.0;
        results.append(obs);
        results.append_breaks(s.breaks);
        results.flush();
    };
    const auto checkpoint = [&] {
        kernel.sync_contacts(s);
        results.append_breaks(s.breaks);
        results.flush();
        state.controller = controller.state();
        state.recorder = KernelState{};
        if (kinetic) kinetic->save(state.recorder.reals, state.recorder.indices);
        state.columns = results.sizes();
        Checkpoint c{out.identity, state, kernel.save_state()};
        c.identity.wall_seconds =
            out.wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        write_checkpoint(checkpoint_path(out.folder), s, c);
        last_checkpoint = std::chrono::steady_clock::now();
    };
    const auto snapshot_due = [&] {
        return state.next_snapshot < out.snapshot_strains.size() &&
               platen_strain(s, frame) >= out.snapshot_strains[state.next_snapshot];
    };
    // A run killed before its first timed checkpoint can still be resumed.
    if (s.step == 0 && (out.checkpoint_steps > 0 || out.checkpoint_seconds > 0.0)) checkpoint();
    // A cyclic protocol decides when the test ends; `total` is then only an
    // estimate for the progress line, and a bound of 20 x it stops a runaway.
    while (cyclic ? !controller.done() && s.step < 20 * total : s.step < total) {
        // Step k evaluates forces at step k; energies are summed only when
        // step k is sampled (and audited then).
        const std::int64_t k = s.step;
        const bool sampled = k % interval == 0 || k == total - 1;
        if (cyclic) {
            const double stress = 0.5 * (platen_stress(s, frame, frame.top) + platen_stress(s, frame, frame.bottom));
            s.platens[static_cast<std::size_t>(frame.top)].velocity = Vec3d{0, 0, -controller.speed(platen_strain(s, frame), stress)};
            if (controller.done()) break;
        }
        const std::size_t breaks_before = s.breaks.size();
        const StepReport r = kernel.step(s, sampled);
        if (k == 0) energy.initial += s.totals.bond_strain_energy + s.totals.contact_strain_energy;
        energy.external += r.motion.external_work;
        if (budget) energy.add_losses(s, breaks_before);
        const bool moved_too_far = r.motion.max_step_over_radius > max_step_over_radius;
        const bool created = sampled && energy_created(energy, s, r.motion.kinetic_energy);
        if (!r.motion.finite || moved_too_far || created) {
            const std::string cause =
                !r.motion.finite ? "non-finite velocity"
                : moved_too_far  ? fmt::format("a particle moved {:.3g} radii in one step", r.motion.max_step_over_radius)
                                 : fmt::format("the energy grew to {:.4g} J, more than twice the {:.4g} J put in",
                                               EnergyLedger::held(s, r.motion.kinetic_energy), energy.input(s));
            const std::string why = fmt::format(
                "numerical instability at step {} (t = {:.6g} s): {}; dt = {:.4g} s, critical estimate {:.4g} s{}",
                k, static_cast<double>(k) * s.dt, cause, s.dt, p.estimate.dt_critical,
                o.force ? " (dt forced with --force)" : "");
            fmt::print(stderr, "\naedem: {}. Stopped; results.h5 holds everything up to the last sample.\n", why);
            results.set_status("stopped: " + why);
            results.flush();
            return exit_instability;
        }
        if (sampled) sample(r, k);
        if (kinetic) results.append_kinetic(kinetic->update(s, breaks_before));
        if (sensors.size() > 0 && s.step % sensor_interval == 0) {
            sensors.record(s.particles, sensor_row);
            results.append_sensors(s.step, s.time, sensor_row);
        }
        if (snapshot_due()) {
            kernel.sync_contacts(s);
            results.append_snapshot(s, platen_strain(s, frame));
            ++state.next_snapshot;
            if (out.xdmf) write_xdmf(out.folder + "/results.xdmf", "results.h5", results);
            results.flush();
        }
        progress.update(s.step, platen_strain(s, frame));
        if (stop_requested.load()) {
            checkpoint();
            results.set_status(fmt::format("interrupted at step {}", s.step));
            results.flush();
            fmt::print(stderr, "\naedem: interrupted at step {}; checkpoint written, continue with: aedem resume {}\n",
                       s.step, out.folder);
            return exit_interrupted;
        }
        const bool by_steps = out.checkpoint_steps > 0 && s.step % out.checkpoint_steps == 0;
        const bool by_time = out.checkpoint_seconds > 0.0 &&
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >=
                                 out.checkpoint_seconds;
        if (by_steps || by_time) checkpoint();
    }
    progress.finish(s.step, platen_strain(s, frame));
    if (kinetic) results.append_kinetic(kinetic->finish()); // watches cut short by the end of the test
    results.append_breaks(s.breaks);
    results.set_status("completed");
    results.flush();
    return exit_ok;
}

// The kernel the case asks for; resuming, specialised as the saved one was
// (a scene whose bonds have all broken still continues on the bonded variant).
std::unique_ptr<Kernel> make_kernel(const CaseConfig &cfg, Scene &s, const KernelState *saved = nullptr) {
    if (cfg.text("integration.kernel") == "reference") return std::make_unique<reference::ReferenceKernel>();
    fast::FastOptions options;
    options.skin_ratio = cfg.real("integration.verlet_skin_ratio");
    options.reorder = cfg.boolean("integration.morton_reorder");
    options.deterministic = cfg.boolean("integration.deterministic");
    options.chunks = static_cast<int>(cfg.integer("integration.deterministic_chunks"));
    options.energy_budget = cfg.boolean("output.energy_budget");
    options.mixed_precision = cfg.text("integration.precision") == "mixed";
    if (saved && saved->indices.count("features") && saved->indices.at("features").size() == 4) {
        const std::vector<std::uint32_t> &f = saved->indices.at("features");
        return fast::make_fast_kernel(s, fast::Features{f[0] != 0, f[1] != 0, f[2] != 0, f[3] != 0}, options);
    }
    return fast::make_fast_kernel(s, options);
}

template <class F> int guarded(F &&f) {
    try {
        return f();
    } catch (const CaseError &e) {
        fmt::print(stderr, "aedem: error: {}\n", e.what());
        return exit_bad_input;
    } catch (const CsvError &e) {
        fmt::print(stderr, "aedem: error: {}\n", e.what());
        return exit_bad_input;
    } catch (const H5Error &e) {
        fmt::print(stderr, "aedem: output error: {}\n", e.what());
        return exit_io_error;
    } catch (const std::filesystem::filesystem_error &e) {
        fmt::print(stderr, "aedem: error: {}\n", e.what());
        return exit_bad_input;
    } catch (const std::invalid_argument &e) {
        fmt::print(stderr, "aedem: error: {}\n", e.what());
        return exit_bad_input;
    }
}

} // namespace

AnalysisSettings analysis_settings(const CaseConfig &cfg);

int validate_case(const RunOptions &o) {
    return guarded([&] {
        const Prepared p = prepare(o);
        print_derived(p);
        if (p.built.scene.dt > p.dt_limit) {
            fmt::print(stderr, "aedem: error: {}: dt = {:.4g} s is above the stable limit {:.4g} s\n",
                       p.config.locate("integration.dt"), p.built.scene.dt, p.dt_limit);
            return static_cast<int>(exit_bad_input);
        }
        return static_cast<int>(exit_ok);
    });
}

namespace {

std::string join_lines(const std::vector<std::string> &v) {
    std::string out;
    for (const std::string &x : v) out += x + "\n";
    return out;
}
std::vector<std::string> split_lines(const std::string &text) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        out.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    return out;
}

OutputContent output_content(const CaseConfig &cfg, const Scene &scene) {
    OutputContent c;
    c.sensors = choose_sensors(scene.particles, static_cast<std::size_t>(cfg.integer("sensors.count")));
    c.kinetic_magnitude = cfg.boolean("ae.kinetic_magnitude");
    c.picker = ae::PickerSettings{static_cast<int>(cfg.integer("sensors.sta_samples")),
                                  static_cast<int>(cfg.integer("sensors.lta_samples")), cfg.real("sensors.trigger_ratio"),
                                  cfg.real("sensors.detrigger_ratio")};
    c.enabled = !cfg.reals("output.snapshot_strains").empty();
    c.bonds = cfg.boolean("output.snapshot_bonds");
    c.contacts = cfg.boolean("output.snapshot_contacts");
    c.energy_budget = cfg.boolean("output.energy_budget");
    return c;
}

std::vector<double> snapshot_strains(const CaseConfig &cfg) {
    std::vector<double> v = cfg.reals("output.snapshot_strains");
    std::sort(v.begin(), v.end());
    return v;
}

// The loop with its outputs, and what happens after it (both run and resume).
int run_and_finish(Prepared &p, ResultsFile &results, const RunOptions &o, Kernel &kernel, DriverState &state,
                   const std::string &folder, CheckpointIdentity identity, double wall_before) {
    Outputs out{results, folder, snapshot_strains(p.config), p.config.boolean("output.xdmf"),
                p.config.integer("output.checkpoint_interval_steps"), 60.0 * p.config.real("output.checkpoint_minutes"),
                std::move(identity), wall_before};
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
    Scene &s = p.built.scene;
    const std::int64_t first = s.step;
    const auto start = std::chrono::steady_clock::now();
    const int code = stepping_loop(p, out, o, kernel, state);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::int64_t steps = s.step - first;
    fmt::print("wall time       {:.2f} s ({:.1f} us per step over {} steps){}, {} breaks\n", wall,
               steps ? 1e6 * wall / static_cast<double>(steps) : 0.0, steps,
               wall_before > 0.0 ? fmt::format(", {:.2f} s before the resume", wall_before) : std::string(), s.breaks.size());
    results.file().write_array("/parameters/wall_seconds_" + std::to_string(first), std::vector<double>{wall}, "s");
    if (out.xdmf && results.content().enabled) write_xdmf(folder + "/results.xdmf", "results.h5", results);
    results.flush();
    return code;
}

int after_run(const Prepared &p, const std::string &folder, int code) {
    if (code != exit_ok) return code;
    // A finished run has nothing to resume: a stale checkpoint would only mislead.
    std::filesystem::remove(checkpoint_path(folder));
    if (p.config.boolean("output.ae_analysis")) print_summary(analyze_results_file(folder + "/results.h5", analysis_settings(p.config)));
    // A run whose figures failed still has its results: say so, keep exit 0.
    if (p.config.boolean("output.figures") && plot_figures(folder) != 0)
        fmt::print(stderr, "aedem: warning: the figures could not be drawn; results.h5 is complete (retry: aedem plot {})\n", folder);
    return code;
}

} // namespace

int run_case(const RunOptions &o) {
    return guarded([&] {
        Prepared p = prepare(o);
        if (p.built.scene.dt > p.dt_limit) {
            const std::string msg = fmt::format(
                "{}: dt = {:.4g} s is above the stable limit {:.4g} s (dt_safety {} x critical step {:.4g} s); "
                "lower integration.dt or pass --force to run anyway",
                p.config.locate("integration.dt"), p.built.scene.dt, p.dt_limit,
                p.config.real("integration.dt_safety"), p.estimate.dt_critical);
            if (!o.force) throw CaseError(msg);
            fmt::print(stderr, "aedem: warning (--force): {}\n", msg);
        }
        const std::string folder = output_folder(o, p.config);
        check_writable(folder);
        const std::string path = folder + "/results.h5";
        if (std::filesystem::exists(path) && !o.overwrite)
            throw CaseError(fmt::format("{}: exists; pass --overwrite to replace it", path));
        std::filesystem::remove(checkpoint_path(folder)); // belongs to the results being replaced
        omp_set_num_threads(o.threads);
        print_derived(p);
        fmt::print("output          {}\n", path);
        std::fflush(stdout);
        Scene &s = p.built.scene;
        std::unique_ptr<Kernel> kernel = make_kernel(p.config, s);
        fmt::print("kernel          {} on {} thread(s)\n", kernel->name(), o.threads);
        std::fflush(stdout);
        RunMetadata meta = metadata(p, o);
        meta.kernel = kernel->name();
        CheckpointIdentity identity{version_string, p.config.path(), sha256_hex(p.config.case_text()),
                                    join_lines(o.sets), kernel->name(), o.threads, p.built.seed, 0, 0.0};
        DriverState state;
        state.energy.initial = rest_energy(s.particles);
        int code = exit_ok;
        {
            ResultsFile results(path, meta, s, output_content(p.config, s));
            code = run_and_finish(p, results, o, *kernel, state, folder, identity, 0.0);
        }
        return after_run(p, folder, code);
    });
}

int resume_run(const std::string &folder, int threads_override) {
    return guarded([&] {
        const std::string cpath = checkpoint_path(folder);
        const std::string path = folder + "/results.h5";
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
        RunOptions o;
        o.case_path = saved.identity.case_path;
        o.sets = split_lines(saved.identity.overrides);
        o.threads = threads_override > 0 ? static_cast<int>(threads_override) : static_cast<int>(saved.identity.threads);
        o.argv = "aedem resume " + folder;
        o.force = true; // the dt was accepted when the run started
        Prepared p = prepare(o);
        if (sha256_hex(p.config.case_text()) != saved.identity.case_sha256)
            throw CaseError(fmt::format("{}: the case file changed since the run started (sha256 differs); "
                                        "restore it or start a new run", p.config.path()));
        if (saved.identity.version != version_string)
            fmt::print(stderr, "aedem: warning: the run started with aedem {}, this is {}; the continuation is not "
                               "guaranteed to be bitwise identical\n", saved.identity.version, version_string);
        if (o.threads != saved.identity.threads && !p.config.boolean("integration.deterministic"))
            fmt::print(stderr, "aedem: warning: the run used {} thread(s), resuming on {}: identical up to round-off only "
                               "(integration.deterministic = true makes it bitwise)\n", saved.identity.threads, o.threads);
        Scene &s = p.built.scene;
        Checkpoint c = checked(&s);
        omp_set_num_threads(o.threads);
        std::unique_ptr<Kernel> kernel = make_kernel(p.config, s, &c.kernel);
        try {
            kernel->restore_state(s, c.kernel);
        } catch (const std::invalid_argument &e) {
            throw CaseError(fmt::format("{}: not a usable checkpoint: {}", cpath, e.what()));
        }
        fmt::print("resuming        {} at step {} of {} ({} breaks so far)\n", folder, s.step, p.built.steps_to_end,
                   s.breaks.size());
        fmt::print("kernel          {} on {} thread(s)\n", kernel->name(), o.threads);
        std::fflush(stdout);
        int code = exit_ok;
        {
            ResultsFile results(path, s, output_content(p.config, s), c.state.columns);
            code = run_and_finish(p, results, o, *kernel, c.state, folder, c.identity, c.identity.wall_seconds);
        }
        return after_run(p, folder, code);
    });
}

AnalysisSettings analysis_settings(const CaseConfig &cfg) {
    AnalysisSettings a;
    a.lc = cfg.real("ae.length_window");
    a.tc = cfg.real("ae.time_window");
    a.poisson = cfg.real("ae.poisson_ratio");
    a.onset_fraction = cfg.real("ae.onset_fraction");
    return a;
}

int analyze(const std::string &input, const std::string &out_dir, const AnalysisSettings &settings) {
    return guarded([&] {
        const bool csv = input.size() > 4 && input.substr(input.size() - 4) == ".csv";
        if (!std::filesystem::exists(input)) throw CaseError(fmt::format("{}: no such file", input));
        print_summary(csv ? analyze_catalogue(input, out_dir.empty() ? "." : out_dir, settings)
                          : analyze_results_file(input, settings));
        return static_cast<int>(exit_ok);
    });
}

void print_keys() {
    for (const KeyDef &k : case_schema())
        fmt::print("{:34} {:20} {:8} default {:24} {}\n", k.path, type_name(k.type), k.unit, k.default_toml, k.help);
}

} // namespace aedem
