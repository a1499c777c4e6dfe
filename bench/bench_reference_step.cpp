// Time per step of the reference kernel on the paper's specimen (the
// baseline every optimised kernel is measured against).
#include "io/case_config.hpp"
#include "io/scene_builder.hpp"
#include "kernels/reference/reference_kernel.hpp"

#include <benchmark/benchmark.h>

namespace {

const aedem::BuiltScene &paper_scene() {
    static const aedem::BuiltScene built =
        aedem::build_scene(aedem::CaseConfig::load(AEDEM_SOURCE_DIR "/cases/ji2013_uniaxial.toml"));
    return built;
}

void reference_step_paper_specimen(benchmark::State &state) {
    aedem::Scene scene = paper_scene().scene;
    aedem::reference::ReferenceKernel kernel;
    for (int n = 0; n < 1000; ++n) kernel.step(scene); // platen in contact, contacts formed
    for (auto _ : state) {
        kernel.step(scene);
        benchmark::ClobberMemory();
    }
    state.counters["particles"] = static_cast<double>(scene.particles.size());
    state.counters["bonds"] = static_cast<double>(scene.bonds.size());
    state.counters["contacts"] = static_cast<double>(scene.contacts.size());
}
BENCHMARK(reference_step_paper_specimen)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

void reference_forces_only(benchmark::State &state) {
    aedem::Scene scene = paper_scene().scene;
    aedem::reference::ReferenceKernel kernel;
    for (int n = 0; n < 1000; ++n) kernel.step(scene);
    for (auto _ : state) {
        kernel.compute_forces(scene);
        benchmark::ClobberMemory();
    }
}
BENCHMARK(reference_forces_only)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

} // namespace

BENCHMARK_MAIN();
