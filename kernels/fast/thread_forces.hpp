#pragma once
// Per-thread force and torque accumulators: thread 0 writes the particle
// arrays themselves, threads 1..T-1 their own buffers, which the integrator
// loop adds in and clears. No two threads ever write the same memory.
#include "core/particles.hpp"

#include <vector>

namespace aedem::fast {

class ThreadForces {
  public:
    struct View {
        double *fx, *fy, *fz, *tx, *ty, *tz;
    };

    // Sizes the buffers for `threads` threads and n particles (cleared).
    void prepare(std::size_t n, int threads) {
        if (n == n_ && threads == threads_) return;
        n_ = n;
        threads_ = threads;
        stride_ = (n + 7) / 8 * 8; // whole cache lines per array: no false sharing
        buffer_.assign(static_cast<std::size_t>(std::max(threads - 1, 0)) * 6 * stride_, 0.0);
    }

    View view(int thread, ParticleStore &p) {
        if (thread == 0) return {p.fx.data(), p.fy.data(), p.fz.data(), p.tx.data(), p.ty.data(), p.tz.data()};
        double *b = buffer_.data() + static_cast<std::size_t>(thread - 1) * 6 * stride_;
        return {b, b + stride_, b + 2 * stride_, b + 3 * stride_, b + 4 * stride_, b + 5 * stride_};
    }
    // Adds the buffers of threads 1..T-1 into particle i and clears them there.
    void gather(ParticleStore &p, std::size_t i) {
        for (int t = 1; t < threads_; ++t) {
            double *b = buffer_.data() + static_cast<std::size_t>(t - 1) * 6 * stride_ + i;
            p.fx[i] += b[0]; b[0] = 0.0;
            p.fy[i] += b[stride_]; b[stride_] = 0.0;
            p.fz[i] += b[2 * stride_]; b[2 * stride_] = 0.0;
            p.tx[i] += b[3 * stride_]; b[3 * stride_] = 0.0;
            p.ty[i] += b[4 * stride_]; b[4 * stride_] = 0.0;
            p.tz[i] += b[5 * stride_]; b[5 * stride_] = 0.0;
        }
    }
    // Clears everything (after a reordering, before the next step).
    void clear() { std::fill(buffer_.begin(), buffer_.end(), 0.0); }

  private:
    std::size_t n_ = static_cast<std::size_t>(-1), stride_ = 0;
    int threads_ = 0;
    AlignedVector<double> buffer_;
};

} // namespace aedem::fast
