#pragma once
// A KernelState as one run of doubles, so every rank's state can travel in
// one gather and sit in a checkpoint as one array: for each map (indices,
// then reals) its entry count, then per entry the name's length, its
// characters, the array's length and its values. Indices (32-bit) and
// characters are exact in a double.
#include "kernels/kernel.hpp"

#include <cstddef>
#include <vector>

namespace aedem {

void pack_state(const KernelState &k, std::vector<double> &out);
// The state packed in [at, end); throws std::invalid_argument when the run
// does not hold exactly one well-formed state.
KernelState unpack_state(const double *at, const double *end);

} // namespace aedem
