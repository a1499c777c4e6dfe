#include "core/leapfrog.hpp"

#include <cmath>

namespace aedem {

LeapfrogResult leapfrog_update(ParticleStore &p, const Vec3d &gravity, double dt, double local_damping) {
    LeapfrogResult r;
    double ke2 = 0.0, worst = 0.0, work = 0.0, damped = 0.0;
    const LeapfrogArrays a(p);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const LeapfrogTerms t = leapfrog_particle<true>(a, i, gravity, dt, local_damping, held_on_path(a, i));
        ke2 += t.ke2;
        work += t.work;
        damped += t.damped;
        if (!(t.ratio <= worst))
            worst = t.ratio; // also takes NaN
    }
    r.damping_loss = damped;
    r.kinetic_energy = 0.5 * ke2;
    r.external_work = work;
    r.max_step_over_radius = worst;
    r.finite = std::isfinite(worst) && std::isfinite(ke2);
    return r;
}

} // namespace aedem
