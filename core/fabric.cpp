#include "core/fabric.hpp"

#include <Eigen/Eigenvalues>

namespace aedem {

std::array<double, 3> bond_fabric_eigenvalues(const Scene &s) {
    Eigen::Matrix3d fabric = Eigen::Matrix3d::Zero();
    const ParticleStore &p = s.particles;
    for (std::size_t b = 0; b < s.bonds.size(); ++b) {
        const Vec3d d = p.position(s.bonds.j[b]) - p.position(s.bonds.i[b]);
        const Eigen::Vector3d n = Eigen::Vector3d(d.x, d.y, d.z).normalized();
        fabric += n * n.transpose();
    }
    if (s.bonds.size() == 0)
        return {0.0, 0.0, 0.0};
    fabric /= static_cast<double>(s.bonds.size());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(fabric);
    const Eigen::Vector3d v = solver.eigenvalues(); // ascending
    return {v[0], v[1], v[2]};
}

} // namespace aedem
