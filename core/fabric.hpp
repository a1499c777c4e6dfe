#pragma once
// Isotropy of a bond network: eigenvalues of the fabric tensor
// F = <n n^T> over bond normals (1/3 each for an isotropic network).
#include "core/scene.hpp"

#include <array>

namespace aedem {

// Sorted ascending; all zero when there are no bonds.
std::array<double, 3> bond_fabric_eigenvalues(const Scene &scene);

} // namespace aedem
