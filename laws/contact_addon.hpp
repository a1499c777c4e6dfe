#pragma once
// A contact add-on: a law that acts on an unbonded contact (and on a sphere
// touching a platen) beside the Coulomb contact, exerting a moment and keeping
// a vector of history acting on the pair's second sphere. One header per law
// declares, in a struct of a fixed shape:
//
//   name          its label in the kernel's name and its feature
//   loss          its term of the energy budget (results.h5 /observables/<loss.name>)
//   columns       its three history columns (after the shear spring's; they flip sign when the ends swap)
//   Material      its parameters, with active() (false: the law is not compiled into the kernel)
//   keys(), bind  its case keys and their reading into Material (once, from the case)
//   stiffness     what it adds to a contact's rotational stiffness (the critical time step)
//   pair, wall    its pure step: the contact's kinematics, stiffness, normal force and the history in; the moment
//                 on B, the new history, its strain energy and this step's loss out
//
// laws/contact_addons.hpp lists the add-ons; the stores, checkpoints, the case
// table, the critical step, the energy budget, both kernels and the results
// file read that list, so a new law is its header and its line there.
#include "core/case_keys.hpp"
#include "laws/contact_history.hpp"
#include "laws/pair_kinematics.hpp"

#include <string_view>

namespace aedem {

// What an add-on's step sees of its contact besides the kinematics: the
// contact's tangential stiffness and normal force this step (>= 0), the
// spheres' radii and masses.
template <class T> struct AddOnPair {
    T ks, fn;
    T ra, rb;
    T mass_a, mass_b;
};

// A sphere of radius r and mass `mass` on a platen (rigid, not spinning).
struct AddOnWall {
    double ks, fn, r, mass;
};

template <class T, class S = T> struct AddOnResult {
    Vec3<T> moment_on_b; // on A: the negative
    Vec3<S> history;     // the new history
    T strain_energy;     // held by the law's spring (J)
    T loss;              // dissipated this step (J, >= 0)
};

// What the law adds to a contact's rotational springs (N m / rad): about the
// normal (as a bond's twisting spring) and about a tangential axis (as its bending spring).
struct AddOnStiffness {
    double twist = 0.0, bend = 0.0;
};

// An add-on's term of the energy budget.
struct AddOnLoss {
    std::string_view name; // the observable's name
    std::string_view help;
};

} // namespace aedem
