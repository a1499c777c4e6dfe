// What a scene needs, and the kernel specialised for it.
#include "kernels/fast/fast_kernel_impl.hpp"

namespace aedem::fast {

Features scene_features(const Scene &s) {
    Features f;
    f.bonds = s.bonds.size() > 0;
    bool platen_friction = false;
    for (const Platen &pl : s.platens)
        platen_friction = platen_friction || pl.friction > 0.0;
    // the faces of broken bonds may slide with friction where other contacts have none
    const bool face_friction = !s.bonded_rest.face_key.empty() && s.material.residual_friction > 0.0;
    f.friction = s.material.friction > 0.0 || platen_friction || face_friction;
    // Without bonds and friction nothing exerts a torque: spins never change.
    f.rotation = f.bonds || f.friction;
    f.damping = s.material.damping_ratio > 0.0;
    f.addons = s.active_addons();
    f.rotation = f.rotation || f.addons != 0;
    return f;
}

std::unique_ptr<Kernel> make_fast_kernel(Scene &s, const Features &f, const FastOptions &o) {
    // Friction and bonds exert torques: they cannot run without rotation.
    Features g = f;
    g.friction = g.friction || g.addons != 0;
    g.rotation = g.rotation || g.bonds || g.friction;
    return o.mixed_precision ? make_fast_kernel_for<float>(s, g, o) : make_fast_kernel_for<double>(s, g, o);
}

std::vector<std::uint32_t> feature_record(const Features &f) {
    std::vector<std::uint32_t> r{f.bonds, f.rotation, f.friction, f.damping};
    for (std::size_t i = 0; i < addon_count; ++i)
        r.push_back(addon_active(f.addons, i) ? 1 : 0);
    return r;
}

std::optional<Features> features_from_record(const std::vector<std::uint32_t> &r) {
    if (r.size() < 4 || r.size() > 4 + addon_count)
        return std::nullopt;
    Features f{r[0] != 0, r[1] != 0, r[2] != 0, r[3] != 0, 0};
    for (std::size_t i = 4; i < r.size(); ++i)
        f.addons |= r[i] != 0 ? AddOnMask{1} << (i - 4) : 0;
    return f;
}

std::unique_ptr<Kernel> make_fast_kernel(Scene &s, const FastOptions &o) {
    return make_fast_kernel(s, scene_features(s), o);
}

} // namespace aedem::fast
