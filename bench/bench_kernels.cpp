// Kernels on the paper specimen (the case as shipped: rolling resistance on), optimised against reference in the same
// run, 1 and 2 threads; feature specialisation (granular scene with and without bond code), energy sums on sampled
// steps and the energy budget's losses on every step, on and off; double against mixed-precision pair arithmetic.
#include "app/scene_builder.hpp"
#include "io/case_spec.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/reference/reference_kernel.hpp"

#include "sim/thread_governor.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

namespace {

// The paper specimen after 20 000 steps of loading (contacts closed, platens pressing).
const aedem::Scene &loaded_paper_specimen() {
    static const aedem::Scene scene = [] {
        aedem::BuiltScene b = aedem::build_scene(aedem::CaseSpec::load(AEDEM_SOURCE_DIR "/cases/ji2013_uniaxial.toml"));
        omp_set_num_threads(2);
        auto k = aedem::fast::make_fast_kernel(b.scene);
        for (int n = 0; n < 20000; ++n)
            k->step(b.scene, false);
        k->sync_contacts(b.scene);
        return b.scene;
    }();
    return scene;
}

aedem::Scene granular(const aedem::Scene &bonded) {
    aedem::Scene s = bonded;
    s.bonds.resize(0);
    return s;
}

// Touching contacts whose pair is an intact bond (the fast kernel computes
// them in its bond loop).
std::size_t bonded_contacts(const aedem::Scene &s) {
    const auto key = aedem::BondedRest::key_of; // a key of any two indices
    std::vector<std::uint64_t> bonded;
    for (std::size_t b = 0; b < s.bonds.size(); ++b)
        bonded.push_back(key(s.bonds.i[b], s.bonds.j[b]));
    std::sort(bonded.begin(), bonded.end());
    std::size_t n = 0;
    for (std::size_t c = 0; c < s.contacts.size(); ++c)
        n += std::binary_search(bonded.begin(), bonded.end(), key(s.contacts.i[c], s.contacts.j[c])) ? 1 : 0;
    return n;
}

void report(benchmark::State &state, const aedem::Scene &s) {
    state.counters["particles"] = static_cast<double>(s.particles.size());
    state.counters["bonds"] = static_cast<double>(s.bonds.size());
    state.counters["contacts"] = static_cast<double>(s.contacts.size());
    state.counters["bonded_contacts"] = static_cast<double>(bonded_contacts(s));
    state.counters["particle_steps_per_s"] = benchmark::Counter(
        static_cast<double>(s.particles.size()) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void paper_step_reference(benchmark::State &state) {
    aedem::Scene s = loaded_paper_specimen();
    aedem::reference::ReferenceKernel k;
    for (auto _ : state)
        k.step(s, false);
    report(state, s);
}
BENCHMARK(paper_step_reference)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

void paper_step_fast(benchmark::State &state) {
    omp_set_num_threads(static_cast<int>(state.range(0)));
    aedem::Scene s = loaded_paper_specimen();
    auto k = aedem::fast::make_fast_kernel(s);
    for (auto _ : state)
        k->step(s, false);
    k->sync_contacts(s);
    report(state, s);
}
BENCHMARK(paper_step_fast)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

// The same without rolling resistance (the case's [rolling] off): what the law costs. Early in the loading few
// contacts are free of an intact bond, so this measures its fixed cost, not its cost in the debris after the peak.
void paper_step_fast_without_rolling(benchmark::State &state) {
    omp_set_num_threads(static_cast<int>(state.range(0)));
    aedem::Scene s = loaded_paper_specimen();
    s.addon<aedem::RollingResistance>() = aedem::RollingMaterial{};
    auto k = aedem::fast::make_fast_kernel(s);
    for (auto _ : state)
        k->step(s, false);
    k->sync_contacts(s);
    report(state, s);
}
BENCHMARK(paper_step_fast_without_rolling)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

// integration.precision = "mixed": single-precision pair arithmetic.
void paper_step_fast_mixed(benchmark::State &state) {
    omp_set_num_threads(static_cast<int>(state.range(0)));
    aedem::Scene s = loaded_paper_specimen();
    aedem::fast::FastOptions o;
    o.mixed_precision = true;
    auto k = aedem::fast::make_fast_kernel(s, o);
    for (auto _ : state)
        k->step(s, false);
    k->sync_contacts(s);
    report(state, s);
}
BENCHMARK(paper_step_fast_mixed)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

void paper_step_fast_with_energy(benchmark::State &state) {
    omp_set_num_threads(static_cast<int>(state.range(0)));
    aedem::Scene s = loaded_paper_specimen();
    auto k = aedem::fast::make_fast_kernel(s);
    for (auto _ : state)
        k->step(s, true);
    report(state, s);
}
BENCHMARK(paper_step_fast_with_energy)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

// The energy budget's losses summed on every step (output.energy_budget),
// against paper_step_fast in the same run.
void paper_step_fast_with_budget(benchmark::State &state) {
    omp_set_num_threads(static_cast<int>(state.range(0)));
    aedem::Scene s = loaded_paper_specimen();
    aedem::fast::FastOptions o;
    o.energy_budget = true;
    auto k = aedem::fast::make_fast_kernel(s, o);
    for (auto _ : state)
        k->step(s, false);
    report(state, s);
}
BENCHMARK(paper_step_fast_with_budget)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

// The same packing without bonds: the kernel picked for it has no bond code;
// the forced variant carries the (empty) bond loop and its bookkeeping.
void granular_step_specialised(benchmark::State &state) {
    omp_set_num_threads(1);
    aedem::Scene s = granular(loaded_paper_specimen());
    auto k = aedem::fast::make_fast_kernel(s);
    for (auto _ : state)
        k->step(s, false);
    report(state, s);
}
BENCHMARK(granular_step_specialised)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

void granular_step_with_bond_code(benchmark::State &state) {
    omp_set_num_threads(1);
    aedem::Scene s = granular(loaded_paper_specimen());
    auto k = aedem::fast::make_fast_kernel(s, aedem::fast::Features{true, true, true, true}, {});
    for (auto _ : state)
        k->step(s, false);
    report(state, s);
}
BENCHMARK(granular_step_with_bond_code)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

void granular_frictionless_step(benchmark::State &state) {
    omp_set_num_threads(1);
    aedem::Scene s = granular(loaded_paper_specimen());
    s.material.friction = 0.0;
    auto k = aedem::fast::make_fast_kernel(s);
    for (auto _ : state)
        k->step(s, false);
    report(state, s);
}
BENCHMARK(granular_frictionless_step)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

} // namespace

// The paper case on a busy machine: a child process spins on a core for the
// whole benchmark, as another user's job would. Arg: 1 = one thread; 2 = two
// threads, every step; 0 = two threads under the run's thread governor.
void paper_step_busy(benchmark::State &state) {
    const int mode = static_cast<int>(state.range(0));
    omp_set_num_threads(mode == 1 ? 1 : 2);
    aedem::Scene s = loaded_paper_specimen();
    auto k = aedem::fast::make_fast_kernel(s);
    const pid_t spinner = fork();
    if (spinner == 0) { // the busy neighbour: spins until killed
        for (;;)
            asm volatile("");
    }
    aedem::ThreadGovernor governor(2);
    if (mode == 0)
        omp_set_num_threads(governor.threads());
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        k->step(s, false);
        if (mode == 0)
            aedem::record_step(governor, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    kill(spinner, SIGKILL);
    waitpid(spinner, nullptr, 0);
    report(state, s);
    if (mode == 0)
        state.counters["one_thread_share"] =
            static_cast<double>(governor.steps_with()[1]) /
            static_cast<double>(std::max<std::int64_t>(1, governor.steps_with()[0] + governor.steps_with()[1]));
}
BENCHMARK(paper_step_busy)->Arg(1)->Arg(2)->Arg(0)->Unit(benchmark::kMicrosecond)->MinTime(4.0)->UseRealTime();

BENCHMARK_MAIN();
