#pragma once
#include "io/case_spec.hpp"
#include "kernels/kernel.hpp"
#include "sim/simulation.hpp"

#include <memory>

namespace aedem {

// The kernel the case asks for; resuming, specialised as the saved one was
// (a scene whose bonds have all broken still continues on the bonded variant).
// Under mpirun (ranks > 1) the fast kernel's physics split over the ranks.
// `loop`: the loop it will run in (under mpirun, when its recorders read particles).
std::unique_ptr<Kernel> make_kernel(const CaseSpec &spec, Scene &s, const KernelState *saved, int ranks,
                                    const LoopSettings &loop);

// A checkpoint written under mpirun holds no neighbour lists (each rank's
// are made again from the scene): resumed on any rank count.
bool saved_by_ranks(const KernelState &k);

} // namespace aedem
