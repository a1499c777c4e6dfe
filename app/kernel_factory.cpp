#include "app/kernel_factory.hpp"

#include "app/mpi_launch.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/reference/reference_kernel.hpp"

#include <fmt/format.h>

namespace aedem {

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
    // the features the run started with (fewer values: saved before an add-on existed)
    if (saved && saved->indices.count("features"))
        if (const std::optional<fast::Features> f = fast::features_from_record(saved->indices.at("features")))
            features = *f;
    if (const LoadingMode &mode = find_loading_mode(spec.loading.protocol); ranks > 1 && !mode.one_rank.empty())
        throw CaseError(fmt::format("{}: \"{}\" runs on one rank ({}); run it without mpirun",
                                    spec.locate("loading.protocol"), mode.name, mode.one_rank));
    if (ranks > 1 && loop.moments) // it reads the bonds and contacts around every break
        throw CaseError(fmt::format("{}: dynamic moment tensors run on one rank (the bonds and contacts around a break "
                                    "are read from the whole scene); run without mpirun or set it false",
                                    spec.locate("ae.dynamic_moments")));
    if (ranks > 1 && loop.softening) // it reads every bond's damage after every step
        throw CaseError(fmt::format("{}: softening onsets are recorded on one rank (every bond is read after every "
                                    "step); run without mpirun or set it false",
                                    spec.locate("ae.softening_onsets")));
    if (ranks > 1) {
        ParticleReads reads; // what the loop's recorders read, and when
        reads.sensor_interval = loop.sensors.id.empty() ? 0 : loop.sensor_rows.every_steps;
        reads.kinetic_interval = loop.kinetic ? loop.kinetic->interval_steps : 0;
        reads.kinetic_window = loop.kinetic ? loop.kinetic->window : 0.0;
        return make_distributed_kernel(s, features, options, saved, reads);
    }
    return fast::make_fast_kernel(s, features, options);
}

bool saved_by_ranks(const KernelState &k) {
    return k.indices.count("ranks") != 0;
}

} // namespace aedem
