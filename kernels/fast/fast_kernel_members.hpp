#pragma once
// The optimised kernel's member definitions, templated on the per-pair
// arithmetic type; fast_kernel_double.cpp and fast_kernel_mixed.cpp each
// instantiate one (two translation units: they compile in parallel). One
// file per stage of the step.
#include "kernels/fast/fast_bond_loop.hpp"
#include "kernels/fast/fast_contact_loop.hpp"
#include "kernels/fast/fast_pair_lists.hpp"
#include "kernels/fast/fast_platen_loop.hpp"
#include "kernels/fast/fast_region.hpp"
#include "kernels/fast/fast_state.hpp"

namespace aedem::fast {

namespace {

template <class Real, bool B, bool R, class C>
std::unique_ptr<Kernel> pick_damping(Scene &s, const Features &f, const FastOptions &o) {
    if (f.damping)
        return std::make_unique<FastKernel<Real, B, R, C, true>>(s, o);
    return std::make_unique<FastKernel<Real, B, R, C, false>>(s, o);
}
// Every combination of the contact add-ons is compiled (2^n kernels per
// choice of the other features), each with rotation and friction: the
// add-ons exert moments (make_fast_kernel turns rotation on for them), and
// their contacts keep a shear spring (a frictionless scene's stays zero).
template <class Real, bool B, AddOnMask M>
std::unique_ptr<Kernel> pick_addons(Scene &s, const Features &f, const FastOptions &o) {
    if constexpr (M < (AddOnMask{1} << addon_count)) {
        if (f.addons == M)
            return pick_damping<Real, B, true, ContactModel<true, M>>(s, f, o);
        return pick_addons<Real, B, M + 1>(s, f, o);
    } else {
        throw std::logic_error("fast kernel: an unknown contact add-on");
    }
}
template <class Real, bool B, bool R>
std::unique_ptr<Kernel> pick_contact(Scene &s, const Features &f, const FastOptions &o) {
    if constexpr (R) {
        if (f.addons != 0)
            return pick_addons<Real, B, 1>(s, f, o);
    } else if (f.addons != 0) {
        throw std::logic_error("fast kernel: a contact add-on without rotation");
    }
    return f.friction ? pick_damping<Real, B, R, ContactModel<true, 0>>(s, f, o)
                      : pick_damping<Real, B, R, ContactModel<false, 0>>(s, f, o);
}
template <class Real, bool B> std::unique_ptr<Kernel> pick_rotation(Scene &s, const Features &f, const FastOptions &o) {
    return f.rotation ? pick_contact<Real, B, true>(s, f, o) : pick_contact<Real, B, false>(s, f, o);
}

} // namespace

template <class Real> std::unique_ptr<Kernel> make_fast_kernel_for(Scene &s, const Features &f, const FastOptions &o) {
    return f.bonds ? pick_rotation<Real, true>(s, f, o) : pick_rotation<Real, false>(s, f, o);
}

} // namespace aedem::fast
