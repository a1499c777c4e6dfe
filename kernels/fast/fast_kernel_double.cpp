// The fast kernel with double-precision pair arithmetic (the default).
#include "kernels/fast/fast_kernel_members.hpp"

namespace aedem::fast {
template std::unique_ptr<Kernel> make_fast_kernel_for<double>(Scene &, const Features &, const FastOptions &);
}
