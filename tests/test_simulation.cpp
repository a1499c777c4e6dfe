// The stepping loop without any file: a recording observer sees the samples,
// snapshots, sensors, stops and instabilities the loop's rules promise.
#include "core/bond_factory.hpp"
#include "core/critical_timestep.hpp"
#include "core/specimen_generator.hpp"
#include "io/case_config.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "scene_helpers.hpp"
#include "sim/protocols/load_protocol.hpp"
#include "sim/simulation.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <set>
#include <sstream>

using namespace aedem;

namespace {

struct Test {
    Scene scene;
    LoadFrame frame;
};

// A small bonded pack between platens, the top one moving down.
Test small_test(double top_speed = 0.5) {
    GeneratorSettings g;
    g.box = {0.03, 0.03, 0.03};
    g.count = 80;
    g.seed = 5;
    const GeneratedSpecimen spec = generate_specimen(g);
    Test t{test::empty_scene(30e9, 0.5), {}};
    Scene &s = t.scene;
    double z_low = 1e300, z_high = -1e300;
    for (std::size_t i = 0; i < spec.x.size(); ++i) {
        test::add_sphere(s, {spec.x[i], spec.y[i], spec.z[i]}, spec.radius[i]);
        z_low = std::min(z_low, spec.z[i] - spec.radius[i]);
        z_high = std::max(z_high, spec.z[i] + spec.radius[i]);
    }
    Random rng(3);
    bond_pairs(s, spec.contacts, BondRecipe{}, rng);
    finish_bonds(s);
    s.platens = {Platen{"bottom", {0, 0, z_low}, {0, 0, 1}, {0, 0, 0}, 0.0, {}, {}, 0.0},
                 Platen{"top", {0, 0, z_high}, {0, 0, -1}, {0, 0, -top_speed}, 0.0, {}, {}, 0.0}};
    t.frame = LoadFrame{1, 0, z_high - z_low, 0.03 * 0.03, {}, {-1, -1, -1, -1}};
    s.dt = 0.2 * estimate_critical_timestep(s).dt_critical;
    return t;
}

struct Recorder final : LoopObserver {
    std::vector<std::int64_t> sample_steps;
    std::vector<double> snapshot_strains;
    std::vector<std::int64_t> sensor_steps;
    std::size_t sensor_width = 0;
    std::int64_t progress_calls = 0, checkpoints = 0;
    std::int64_t stop_after = -1; // stop once this many steps have run
    bool scheduled = false;
    std::int64_t last_step = 0;

    void sample(const Scene &, const Observables &o) override { sample_steps.push_back(o.step); }
    void snapshot(const Scene &, double strain) override { snapshot_strains.push_back(strain); }
    void sensors(std::int64_t step, double, const std::vector<double> &row, const std::vector<double> &) override {
        sensor_steps.push_back(step);
        sensor_width = row.size();
    }
    void progress(std::int64_t step, double) override {
        ++progress_calls;
        last_step = step;
    }
    bool stop_requested() override { return stop_after >= 0 && last_step >= stop_after; }
    bool checkpoints_scheduled() const override { return scheduled; }
    void checkpoint(const Scene &, const Kernel &, const LoopState &) override { ++checkpoints; }
};

} // namespace

TEST_CASE("simulation loop: samples every interval and the last step, snapshots at their strains, sensor rows") {
    Test t = small_test();
    fast::FastOptions budget;
    budget.energy_budget = true;
    std::unique_ptr<Kernel> kernel = fast::make_fast_kernel(t.scene, budget);
    LoopSettings settings;
    settings.total_steps = 1003;
    settings.samples = Schedule::steps(100);
    const double strain_per_step = 0.5 * t.scene.dt / t.frame.initial_height;
    settings.snapshots.at_strains = {200.5 * strain_per_step, 700.5 * strain_per_step};
    settings.sensors = choose_sensors(t.scene.particles, 4);
    settings.sensor_rows = Schedule::steps(50);
    LoopState state;
    Recorder rec;
    const LoopOutcome end = run_loop(t.scene, *kernel, t.frame, settings, 1.0, state, rec);
    CHECK(end.end == LoopEnd::completed);
    CHECK(t.scene.step == 1003);
    std::vector<std::int64_t> expected;
    for (std::int64_t k = 0; k < 1003; k += 100)
        expected.push_back(k);
    expected.push_back(1002);
    CHECK(rec.sample_steps == expected);
    REQUIRE(rec.snapshot_strains.size() == 2);
    for (int q = 0; q < 2; ++q) { // the first step at or past each strain
        CHECK(rec.snapshot_strains[q] >= settings.snapshots.at_strains[q]);
        CHECK(rec.snapshot_strains[q] < settings.snapshots.at_strains[q] + 1.01 * strain_per_step);
    }
    CHECK(state.next_snapshot == 2);
    CHECK(rec.sensor_width == 4);
    CHECK(rec.sensor_steps.size() == 1003 / 50);
    CHECK(rec.sensor_steps.front() == 50);
    CHECK(rec.progress_calls == 1003);
    CHECK(rec.checkpoints == 0);
    CHECK(state.energy.input(t.scene) > 0.0); // the platen did work
    CHECK(state.energy.viscous > 0.0);        // the budget's losses were kept
}

TEST_CASE("simulation loop: a stop request writes a checkpoint and ends the run as interrupted") {
    Test t = small_test();
    std::unique_ptr<Kernel> kernel = fast::make_fast_kernel(t.scene);
    LoopSettings settings;
    settings.total_steps = 500;
    LoopState state;
    Recorder rec;
    rec.scheduled = true;
    rec.stop_after = 37;
    const LoopOutcome end = run_loop(t.scene, *kernel, t.frame, settings, 1.0, state, rec);
    CHECK(end.end == LoopEnd::interrupted);
    CHECK(t.scene.step == 37);
    CHECK(rec.checkpoints == 2); // the one before the first step, and the one at the stop
}

TEST_CASE("simulation loop: a time step far above the critical one stops with its cause") {
    Test t = small_test();
    const double critical = estimate_critical_timestep(t.scene).dt_critical;
    t.scene.dt = 8.0 * critical;
    std::unique_ptr<Kernel> kernel = fast::make_fast_kernel(t.scene);
    LoopSettings settings;
    settings.total_steps = 100000;
    settings.samples = Schedule::steps(10);
    LoopState state;
    Recorder rec;
    const LoopOutcome end = run_loop(t.scene, *kernel, t.frame, settings, critical, state, rec);
    CHECK(end.end == LoopEnd::instability);
    CHECK(end.why.find("numerical instability at step") == 0);
    CHECK(t.scene.step < 100000);
}

TEST_CASE("simulation loop: a cyclic protocol unloads after its peak and ends at the final strain") {
    Test t = small_test(0.5);
    std::unique_ptr<Kernel> kernel = fast::make_fast_kernel(t.scene);
    LoopSettings settings;
    const double h = t.frame.initial_height;
    // the mode as a case binds it: one strain peak at 300 steps of loading, the end at 600
    const double peak = 300 * 0.5 * t.scene.dt / h, final_strain = 600 * 0.5 * t.scene.dt / h;
    std::ostringstream text;
    text.precision(17);
    text << "[loading]\nprotocol = \"cyclic\"\ncycle_peaks = [" << peak
         << "]\nunload_velocity = 0.5\nunload_stress_ratio = 0.5\n";
    const CaseConfig keys = CaseConfig::parse(text.str(), "cyclic.toml");
    const BoundLoading bound =
        find_loading_mode("cyclic").bind(LoadingCase{keys, true, false, false, 0.5, 0.0, final_strain, 0.0});
    settings.protocol = bound(t.frame, 0.0).make;
    settings.total_steps = 2000;
    settings.samples = Schedule::steps(1);
    LoopState state;
    struct Legs final : LoopObserver {
        std::set<double> cycles;
        bool unloaded = false;
        double strain = 0.0;
        void sample(const Scene &, const Observables &o) override {
            cycles.insert(o.cycle);
            unloaded = unloaded || o.loading < 0.0;
            strain = o.strain;
        }
    } legs;
    const LoopOutcome end = run_loop(t.scene, *kernel, t.frame, settings, 1.0, state, legs);
    CHECK(end.end == LoopEnd::completed);
    CHECK(legs.unloaded);
    CHECK(legs.cycles == std::set<double>{0.0, 1.0});
    CHECK(legs.strain == doctest::Approx(final_strain).epsilon(0.01));
}
