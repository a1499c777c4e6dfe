#pragma once
// Structure-of-arrays parallel-bond storage (model.md §4). Geometric constants are
// computed once when the bond is made; the effective (undamaged) state is
// what the damage law reads, the transmitted state is (1 - D) times it.
#include "core/aligned.hpp"

#include <cstdint>

namespace aedem {

struct BondStore {
    // topology
    AlignedVector<std::uint32_t> i, j; // particle indices (i < j not required)
    AlignedVector<std::uint32_t> id;   // permanent bond id
    // constants
    AlignedVector<double> rest_distance;                    // centre distance when bonded (m)
    AlignedVector<double> disk_radius;                      // R = lambda min(rA, rB) (m)
    AlignedVector<double> kn, ks;                           // normal, shear stiffness (N/m)
    AlignedVector<double> k_twist, k_bend;                  // twisting, bending stiffness (N m/rad)
    AlignedVector<double> tensile_strength, shear_strength; // Pa
    // effective state (undamaged)
    AlignedVector<double> fn;            // normal force, compression positive (N)
    AlignedVector<double> fsx, fsy, fsz; // shear force on particle j (N)
    AlignedVector<double> mn;            // twisting moment on j about n (N m)
    AlignedVector<double> msx, msy, msz; // bending moment on j (N m)
    AlignedVector<double> kappa;         // damage history: max loading ratio

    std::size_t size() const { return i.size(); }

    // The one list of the real arrays, with the names checkpoints store them by.
    template <class F> void for_each_named_real(F &&f) { named_reals(*this, f); }
    template <class F> void for_each_named_real(F &&f) const { named_reals(*this, f); }
    template <class F> void for_each_array(F &&f) {
        f(i);
        f(j);
        f(id);
        for_each_named_real([&f](const char *, auto &a) { f(a); });
    }

    void resize(std::size_t n) {
        for_each_array([n](auto &a) { a.resize(n); });
    }

    // Removes the bonds at `descending` (strictly decreasing indices) by
    // moving the last bond into each hole: O(removed), not O(bonds). The order
    // changes (deterministically); the fast kernel re-sorts the bonds at each
    // Morton reorder, and everything else finds a bond by its id.
    template <class Indices> void swap_remove(const Indices &descending) {
        std::size_t n = size();
        for (const std::size_t b : descending) {
            --n;
            if (b != n)
                for_each_array([b, n](auto &a) { a[b] = a[n]; });
        }
        resize(n);
    }

    // Keeps the bonds whose flag is set, preserving order (deterministic).
    template <class Keep> void compact(const Keep &keep) {
        std::size_t out = 0;
        const std::size_t n = size();
        for (std::size_t b = 0; b < n; ++b) {
            if (!keep[b])
                continue;
            if (out != b)
                for_each_array([b, out](auto &a) { a[out] = a[b]; });
            ++out;
        }
        resize(out);
    }

  private:
    template <class S, class F> static void named_reals(S &s, F &f) {
        f("rest_distance", s.rest_distance);
        f("disk_radius", s.disk_radius);
        f("kn", s.kn);
        f("ks", s.ks);
        f("k_twist", s.k_twist);
        f("k_bend", s.k_bend);
        f("tensile_strength", s.tensile_strength);
        f("shear_strength", s.shear_strength);
        f("fn", s.fn);
        f("fsx", s.fsx);
        f("fsy", s.fsy);
        f("fsz", s.fsz);
        f("mn", s.mn);
        f("msx", s.msx);
        f("msy", s.msy);
        f("msz", s.msz);
        f("kappa", s.kappa);
    }
};

} // namespace aedem
