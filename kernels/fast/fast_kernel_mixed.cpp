// The fast kernel with single-precision pair arithmetic (positions, forces
// and accumulated pair state stay double): integration.precision = "mixed".
#include "kernels/fast/fast_kernel_members.hpp"

namespace aedem::fast {
template std::unique_ptr<Kernel> make_fast_kernel_for<float>(Scene &, const Features &, const FastOptions &);
}
