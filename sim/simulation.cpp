#include "sim/simulation.hpp"

#include "sim/protocols/load_protocol.hpp"

#include "sim/thread_governor.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>

namespace aedem {

namespace {

// Energy cannot be created: the stored and kinetic energy may not exceed what
// was there at the start plus the work put in (platens, gravity, driven
// particles). An unstable step size creates energy, often by snapping bonds
// before any particle moves far, so this catches what the displacement test misses.
bool energy_created(const EnergyLedger &e, const Scene &s, double kinetic) {
    return !(EnergyLedger::held(s, kinetic) <= 2.0 * std::max(e.input(s), 0.0) + 1e-15);
}

std::string instability_cause(const StepReport &r, const EnergyLedger &e, const Scene &s) {
    if (!r.motion.finite)
        return "non-finite velocity";
    if (r.motion.max_step_over_radius > max_step_over_radius)
        return fmt::format("a particle moved {:.3g} radii in one step", r.motion.max_step_over_radius);
    return fmt::format("the energy grew to {:.4g} J, more than twice the {:.4g} J put in",
                       EnergyLedger::held(s, r.motion.kinetic_energy), e.input(s));
}

// The in-run recorders that follow breaks (kinetic-energy watches, moment-tensor
// sources): made from the settings, restored from a resumed run's state.
class EventRecorders {
  public:
    EventRecorders(const LoopSettings &settings, const LoopState &state, const Scene &s) {
        const KernelState &saved = state.recorder;
        if (settings.softening) // no state of its own: the bonds' kappa says which have softened
            softening_ = std::make_unique<SofteningRecorder>(s.bonds);
        if (settings.kinetic) {
            kinetic_ = std::make_unique<ae::KineticRecorder>(*settings.kinetic);
            if (saved.reals.count("kinetic_row"))
                kinetic_->restore(saved.reals, saved.indices);
        }
        if (settings.moments) {
            moments_ = std::make_unique<ae::MomentRecorder>(*settings.moments);
            if (saved.reals.count("moment_sources"))
                moments_->restore(saved.reals, saved.indices);
        }
    }
    void save(LoopState &state) const {
        state.recorder = KernelState{};
        if (kinetic_)
            kinetic_->save(state.recorder.reals, state.recorder.indices);
        if (moments_)
            moments_->save(state.recorder.reals, state.recorder.indices);
    }
    void after_step(Kernel &kernel, Scene &s, std::size_t breaks_before, LoopObserver &observer) {
        if (kinetic_)
            observer.kinetic(kinetic_->update(s, breaks_before));
        if (moments_)
            observer.moments(moments_->update(s, breaks_before, kernel.contact_pairs(s)));
        if (softening_) {
            const std::vector<SofteningOnset> &found = softening_->scan(s);
            if (!found.empty())
                observer.softening(found);
        }
    }
    void finish(LoopObserver &observer) {
        if (kinetic_)
            observer.kinetic(kinetic_->finish());
        if (moments_)
            observer.moments(moments_->finish());
    }

  private:
    std::unique_ptr<ae::KineticRecorder> kinetic_;
    std::unique_ptr<ae::MomentRecorder> moments_;
    std::unique_ptr<SofteningRecorder> softening_;
};

} // namespace

LoopOutcome run_loop(Scene &s, Kernel &kernel, const LoadFrame &frame, const LoopSettings &settings, double dt_critical,
                     LoopState &state, LoopObserver &observer) {
    const std::int64_t total = settings.total_steps;
    Trigger sample_due(settings.samples), sensor_due(settings.sensor_rows),
        snapshot_due(settings.snapshots, state.next_snapshot);
    EnergyLedger &energy = state.energy;
    const bool budget = settings.energy_budget;
    SensorRecorder sensors(settings.sensors);
    std::vector<double> sensor_row, sensor_velocity;
    EventRecorders recorders(settings, state, s);
    const std::unique_ptr<LoadProtocol> protocol = make_load_protocol(settings, state);
    // what the next call or a resume restores
    const auto keep_state = [&] {
        protocol->save(state);
        recorders.save(state);
    };
    const auto sample = [&](const StepReport &r, std::int64_t step) {
        kernel.sync_contacts(s);
        Observables obs = measure(s, frame, r.motion.kinetic_energy, step);
        if (budget) {
            obs.viscous_loss = energy.viscous;
            obs.friction_loss = energy.friction;
            obs.damage_loss = energy.damage;
            obs.addon_loss = energy.addons;
            obs.broken_bond_energy = energy.broken;
            obs.energy_residual = energy.residual(s, r.motion.kinetic_energy);
        }
        protocol->label(obs);
        observer.sample(s, obs);
    };
    const auto checkpoint = [&] {
        kernel.sync_contacts(s);
        kernel.capture_state();
        keep_state();
        observer.checkpoint(s, kernel, state);
    };
    if (settings.adapt_threads > 1) {
        if (!state.governor)
            state.governor = std::make_shared<ThreadGovernor>(settings.adapt_threads);
        omp_set_num_threads(state.governor->threads());
    }
    ThreadGovernor *const governor = settings.adapt_threads > 1 ? state.governor.get() : nullptr;
    const auto ended = [&](LoopOutcome o) {
        if (governor) {
            o.threads = governor->summary();
            omp_set_num_threads(settings.adapt_threads);
        }
        return o;
    };
    // A run killed before its first timed checkpoint can still be resumed.
    if (s.step == 0 && observer.checkpoints_scheduled())
        checkpoint();
    while (protocol->going(s, frame, total)) {
        // Step k evaluates forces at step k; energies are summed only when
        // step k is sampled (and audited then).
        const std::int64_t k = s.step;
        const bool sampled = sample_due.due(k) || k == total - 1;
        if (!protocol->drive(s, frame))
            break;
        const std::size_t breaks_before = s.breaks.size();
        const auto started = std::chrono::steady_clock::now();
        const StepReport r = kernel.step(s, sampled);
        if (governor && !sampled) // a sampled step also sums energies: not timed
            record_step(*governor, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
        if (k == 0)
            energy.initial += s.totals.bond_strain_energy + s.totals.contact_strain_energy;
        energy.external += r.motion.external_work;
        if (budget)
            energy.add_losses(s, breaks_before);
        const bool moved_too_far = r.motion.max_step_over_radius > max_step_over_radius;
        const bool created = sampled && energy_created(energy, s, r.motion.kinetic_energy);
        if (!r.motion.finite || moved_too_far || created)
            return ended(
                {LoopEnd::instability,
                 fmt::format(
                     "numerical instability at step {} (t = {:.6g} s): {}; dt = {:.4g} s, critical estimate {:.4g} s",
                     k, static_cast<double>(k) * s.dt, instability_cause(r, energy, s), s.dt, dt_critical),
                 {}});
        if (sampled)
            sample(r, k);
        recorders.after_step(kernel, s, breaks_before, observer);
        if (sensors.size() > 0 && sensor_due.due(s.step)) {
            sensors.record(s.particles, sensor_row, sensor_velocity);
            observer.sensors(s.step, s.time, sensor_row, sensor_velocity);
        }
        const double strain = platen_strain(s, frame); // the step's; nothing below moves the platens
        const bool snapshot = snapshot_due.due(s.step, strain);
        state.next_snapshot = snapshot_due.next_strain();
        if (snapshot) {
            kernel.sync_contacts(s);
            observer.snapshot(s, strain);
        }
        observer.progress(s.step, strain);
        if (observer.stop_requested()) {
            checkpoint();
            return ended({LoopEnd::interrupted, {}, {}});
        }
        if (observer.checkpoint_due(s.step))
            checkpoint();
        if (s.step >= settings.pause_step || s.time >= settings.pause_time || strain >= settings.pause_strain) {
            keep_state(); // as a checkpoint would keep it
            return ended({LoopEnd::paused, {}, {}});
        }
    }
    recorders.finish(observer); // watches and sources cut short by the end of the test
    return ended({LoopEnd::completed, {}, {}});
}

} // namespace aedem
