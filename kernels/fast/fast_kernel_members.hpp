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

template <class Real, bool B, bool R, bool F>
std::unique_ptr<Kernel> pick_damping(Scene &s, const Features &f, const FastOptions &o) {
    if (f.damping)
        return std::make_unique<FastKernel<Real, B, R, F, true>>(s, o);
    return std::make_unique<FastKernel<Real, B, R, F, false>>(s, o);
}
template <class Real, bool B, bool R>
std::unique_ptr<Kernel> pick_friction(Scene &s, const Features &f, const FastOptions &o) {
    return f.friction ? pick_damping<Real, B, R, true>(s, f, o) : pick_damping<Real, B, R, false>(s, f, o);
}
template <class Real, bool B> std::unique_ptr<Kernel> pick_rotation(Scene &s, const Features &f, const FastOptions &o) {
    return f.rotation ? pick_friction<Real, B, true>(s, f, o) : pick_friction<Real, B, false>(s, f, o);
}

} // namespace

template <class Real> std::unique_ptr<Kernel> make_fast_kernel_for(Scene &s, const Features &f, const FastOptions &o) {
    return f.bonds ? pick_rotation<Real, true>(s, f, o) : pick_rotation<Real, false>(s, f, o);
}

} // namespace aedem::fast
