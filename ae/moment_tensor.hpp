#pragma once
// Moment tensors of AE events from the forces their breaks release
// (docs/ae.md, "Moment tensors"). A break removes the force pair the bond
// held between its two spheres: +F on j and -F on i, applied at the two
// centres, a force dipole whose moment tensor is M = -sym(F (x) d), d = x_j - x_i
// (Aki & Richards: M_kl = sum of f_k r_l over the equivalent body forces).
// An event's tensor is the sum over its breaks. The decomposition into
// isotropic, CLVD and double-couple parts follows Vavrycuk (2015).
#include "core/vec3.hpp"

#include <array>
#include <cstdint>

namespace aedem::ae {

// Symmetric 3 x 3, six components in the order xx, yy, zz, xy, xz, yz (N m).
using MomentTensor = std::array<double, 6>;

// The tensor of one break: `force_on_j` the force the bond exerted on j just
// before it broke, `branch` = x_j - x_i. A bond in tension (force on j towards i)
// gives a positive (opening) tensor along the bond.
MomentTensor break_moment_tensor(const Vec3d &force_on_j, const Vec3d &branch);

inline void accumulate(MomentTensor &sum, const MomentTensor &m) {
    for (int k = 0; k < 6; ++k)
        sum[k] += m[k];
}

// Tensile (opening) / shear / mixed after Ohtsu (1991): a double-couple share
// of at least 60 % is shear, at most 40 % tensile (or closing, when the
// isotropic part is negative), mixed in between.
enum class SourceType : std::uint8_t { tensile = 0, shear = 1, mixed = 2, closing = 3 };
inline const char *source_type_legend() {
    return "0 tensile (opening), 1 shear, 2 mixed, 3 closing (implosive)";
}

struct SourceDecomposition {
    double m0 = 0.0;                        // scalar moment |M_ISO| + |M_CLVD| + M_DC (N m)
    double mw = 0.0;                        // Hanks & Kanamori: 2/3 (log10 M0 - 9.1)
    double iso = 0.0, clvd = 0.0, dc = 0.0; // percentages: |iso| + |clvd| + dc = 100
    std::array<double, 3> eigenvalue{};     // descending (N m)
    Vec3d t_axis{}, b_axis{}, p_axis{};     // eigenvectors of the largest, middle and smallest eigenvalue
    SourceType type = SourceType::mixed;
};

// Hanks & Kanamori (1979), M0 in N m.
double moment_magnitude(double m0);

// NaN components give a decomposition of NaNs (type mixed); a zero tensor
// gives m0 = 0, mw = -inf and NaN percentages.
SourceDecomposition decompose(const MomentTensor &m);

} // namespace aedem::ae
