#pragma once
// Structure-of-arrays particle storage. Index order may change (Morton
// reordering); `id` is the particle's permanent identity and is what every
// output file refers to.
#include "core/aligned.hpp"
#include "core/vec3.hpp"

#include <cstdint>
#include <numbers>
#include <vector>

namespace aedem {

enum class Motion : std::uint8_t { free = 0, fixed = 1, driven = 2 };

struct ParticleStore {
    AlignedVector<double> x, y, z;      // position at step n (m)
    AlignedVector<double> vx, vy, vz;   // velocity at step n - 1/2 (m/s)
    AlignedVector<double> wx, wy, wz;   // angular velocity at n - 1/2 (rad/s)
    AlignedVector<double> fx, fy, fz;   // force at step n (N)
    AlignedVector<double> tx, ty, tz;   // torque at step n (N m)
    AlignedVector<double> radius;       // m
    AlignedVector<double> mass;         // kg
    AlignedVector<double> inv_mass;     // 1/kg, 0 for fixed and driven
    AlignedVector<double> inv_inertia;  // 1/(kg m^2), 0 for fixed and driven
    AlignedVector<std::uint8_t> motion; // Motion
    AlignedVector<std::uint32_t> id;    // permanent identity

    std::size_t size() const { return x.size(); }

    // The one list of the real arrays, with the names checkpoints store them by.
    template <class F> void for_each_named_real(F &&f) { named_reals(*this, f); }
    template <class F> void for_each_named_real(F &&f) const { named_reals(*this, f); }
    template <class F> void for_each_real_array(F &&f) {
        for_each_named_real([&f](const char *, auto &a) { f(a); });
    }
    // Every array, the real ones, the motion and the id.
    template <class F> void for_each_array(F &&f) {
        for_each_real_array(f);
        f(motion);
        f(id);
    }

    void resize(std::size_t n) {
        for_each_real_array([n](auto &a) { a.assign(n, 0.0); });
        motion.assign(n, static_cast<std::uint8_t>(Motion::free));
        id.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            id[i] = static_cast<std::uint32_t>(i);
    }

    // Appends a zeroed free particle; returns its index (and id).
    std::size_t append() {
        const std::size_t k = size();
        for_each_real_array([](auto &a) { a.push_back(0.0); });
        motion.push_back(static_cast<std::uint8_t>(Motion::free));
        id.push_back(static_cast<std::uint32_t>(k));
        return k;
    }

    Vec3d position(std::size_t i) const { return {x[i], y[i], z[i]}; }
    Vec3d velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
    Vec3d spin(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }

    void add_force(std::size_t i, const Vec3d &f) {
        fx[i] += f.x;
        fy[i] += f.y;
        fz[i] += f.z;
    }
    void add_torque(std::size_t i, const Vec3d &t) {
        tx[i] += t.x;
        ty[i] += t.y;
        tz[i] += t.z;
    }

    // Mass and inertia of a solid sphere (model.md §2: I = 2/5 m r^2).
    void set_sphere(std::size_t i, double r, double density) {
        radius[i] = r;
        mass[i] = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
        refresh_inverse(i);
    }
    void refresh_inverse(std::size_t i) {
        const bool dynamic = motion[i] == static_cast<std::uint8_t>(Motion::free);
        inv_mass[i] = dynamic ? 1.0 / mass[i] : 0.0;
        inv_inertia[i] = dynamic ? 1.0 / (0.4 * mass[i] * radius[i] * radius[i]) : 0.0;
    }
    double inertia(std::size_t i) const { return 0.4 * mass[i] * radius[i] * radius[i]; }
    // Translational + rotational kinetic energy of particle i at its (half-step) velocities (J).
    double kinetic_energy(std::size_t i) const {
        return 0.5 * mass[i] * norm2(velocity(i)) + 0.5 * inertia(i) * norm2(spin(i));
    }

  private:
    template <class S, class F> static void named_reals(S &s, F &f) {
        f("x", s.x);
        f("y", s.y);
        f("z", s.z);
        f("vx", s.vx);
        f("vy", s.vy);
        f("vz", s.vz);
        f("wx", s.wx);
        f("wy", s.wy);
        f("wz", s.wz);
        f("fx", s.fx);
        f("fy", s.fy);
        f("fz", s.fz);
        f("tx", s.tx);
        f("ty", s.ty);
        f("tz", s.tz);
        f("radius", s.radius);
        f("mass", s.mass);
        f("inv_mass", s.inv_mass);
        f("inv_inertia", s.inv_inertia);
    }
};

// index_of_id[id] = where particle `id` sits now (ids missing from the store
// map to 0: check p.id[index] == id). For recorders that follow particles by
// id across Morton reorders.
inline std::vector<std::uint32_t> index_by_id(const ParticleStore &p) {
    std::uint32_t top = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        top = top > p.id[i] ? top : p.id[i];
    std::vector<std::uint32_t> index(static_cast<std::size_t>(top) + 1, 0);
    for (std::size_t i = 0; i < p.size(); ++i)
        index[p.id[i]] = static_cast<std::uint32_t>(i);
    return index;
}

} // namespace aedem
