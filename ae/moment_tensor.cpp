#include "ae/moment_tensor.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace aedem::ae {

MomentTensor break_moment_tensor(const Vec3d &f, const Vec3d &d) {
    // the removed pair: -F on j at x_j, +F on i at x_i; M_kl = sum f_k x_l = -F_k d_l, symmetrised
    return {-f.x * d.x,
            -f.y * d.y,
            -f.z * d.z,
            -0.5 * (f.x * d.y + f.y * d.x),
            -0.5 * (f.x * d.z + f.z * d.x),
            -0.5 * (f.y * d.z + f.z * d.y)};
}

double moment_magnitude(double m0) {
    return 2.0 / 3.0 * (std::log10(m0) - 9.1);
}

namespace {

// An eigenvector's sign is arbitrary: its largest component is made positive,
// so the axes do not flip between runs or platforms.
Vec3d oriented(const Eigen::Vector3d &v) {
    int big = 0;
    for (int k = 1; k < 3; ++k)
        if (std::abs(v[k]) > std::abs(v[big]))
            big = k;
    const double s = v[big] < 0.0 ? -1.0 : 1.0;
    return {s * v[0], s * v[1], s * v[2]};
}

} // namespace

SourceDecomposition decompose(const MomentTensor &m) {
    SourceDecomposition out;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (!std::all_of(m.begin(), m.end(), [](double v) { return std::isfinite(v); })) {
        out.m0 = out.mw = out.iso = out.clvd = out.dc = nan;
        out.eigenvalue = {nan, nan, nan};
        out.t_axis = out.b_axis = out.p_axis = {nan, nan, nan};
        return out;
    }
    Eigen::Matrix3d a;
    a << m[0], m[3], m[4], m[3], m[1], m[5], m[4], m[5], m[2];
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(a);
    const Eigen::Vector3d ev = solver.eigenvalues(); // ascending
    const double m1 = ev[2], m2 = ev[1], m3 = ev[0];
    out.eigenvalue = {m1, m2, m3};
    out.t_axis = oriented(solver.eigenvectors().col(2));
    out.b_axis = oriented(solver.eigenvectors().col(1));
    out.p_axis = oriented(solver.eigenvectors().col(0));
    // Vavrycuk (2015), eqs. 6-8: deviatoric eigenvalues d1 >= d2 >= d3
    const double iso = (m1 + m2 + m3) / 3.0;
    const double d1 = m1 - iso, d2 = m2 - iso, d3 = m3 - iso;
    const double clvd = 2.0 / 3.0 * (d1 + d3 - 2.0 * d2);
    const double dc = 0.5 * (d1 - d3 - std::abs(d1 + d3 - 2.0 * d2));
    out.m0 = std::abs(iso) + std::abs(clvd) + dc;
    out.mw = moment_magnitude(out.m0);
    if (!(out.m0 > 0.0)) {
        out.iso = out.clvd = out.dc = nan;
        return out;
    }
    out.iso = 100.0 * iso / out.m0;
    out.clvd = 100.0 * clvd / out.m0;
    out.dc = 100.0 * dc / out.m0;
    out.type = out.dc >= 60.0   ? SourceType::shear
               : out.dc > 40.0  ? SourceType::mixed
               : out.iso >= 0.0 ? SourceType::tensile
                                : SourceType::closing;
    return out;
}

} // namespace aedem::ae
