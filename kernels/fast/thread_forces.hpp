#pragma once
// Per-thread force and torque accumulators: thread 0 writes the particle
// arrays themselves, threads 1..T-1 their own buffers, which the integrator
// loop adds in and clears. No two threads ever write the same memory.
#include "core/particles.hpp"

#include <vector>

namespace aedem::fast {

class ThreadForces {
  public:
    // The particle-index range a buffer was written in this step: a chunk of
    // Morton-sorted pairs touches a narrow range, and the gather skips a
    // buffer outside it (one cache line each: no false sharing).
    struct alignas(64) Range {
        std::size_t lo = 0, hi = 0;
        void touch(std::size_t a, std::size_t b) {
            const std::size_t mn = a < b ? a : b, mx = a < b ? b : a;
            lo = mn < lo ? mn : lo;
            hi = mx + 1 > hi ? mx + 1 : hi;
        }
        void touch(std::size_t a) { touch(a, a); }
    };
    struct View {
        double *fx, *fy, *fz, *tx, *ty, *tz;
        Range *range; // of this buffer (thread 0 writes the particle arrays: a dummy)

        // A pair's force on b (on a its negative).
        template <class Real> void add_pair_force(std::size_t a, std::size_t b, Real f_x, Real f_y, Real f_z) {
            range->touch(a, b);
            fx[b] += f_x; fy[b] += f_y; fz[b] += f_z;
            fx[a] -= f_x; fy[a] -= f_y; fz[a] -= f_z;
        }
        // Its torques on a and on b (after add_pair_force: the range is touched).
        template <class Real>
        void add_pair_torques(std::size_t a, std::size_t b, Real ta_x, Real ta_y, Real ta_z, Real tb_x, Real tb_y,
                              Real tb_z) {
            tx[a] += ta_x; ty[a] += ta_y; tz[a] += ta_z;
            tx[b] += tb_x; ty[b] += tb_y; tz[b] += tb_z;
        }
    };

    // Sizes the buffers for `threads` threads and n particles (cleared).
    void prepare(std::size_t n, int threads) {
        if (n == n_ && threads == threads_) return;
        n_ = n;
        threads_ = threads;
        stride_ = (n + 7) / 8 * 8; // whole cache lines per array: no false sharing
        buffer_.assign(static_cast<std::size_t>(std::max(threads - 1, 0)) * 6 * stride_, 0.0);
        ranges_.assign(static_cast<std::size_t>(std::max(threads, 1)), Range{});
    }
    // Before a step's scatter: no buffer written yet.
    void begin_step() {
        for (Range &r : ranges_) r = Range{n_, 0};
    }

    View view(int thread, ParticleStore &p) {
        Range *r = &ranges_[static_cast<std::size_t>(thread)];
        if (thread == 0) return {p.fx.data(), p.fy.data(), p.fz.data(), p.tx.data(), p.ty.data(), p.tz.data(), r};
        double *b = buffer_.data() + static_cast<std::size_t>(thread - 1) * 6 * stride_;
        return {b, b + stride_, b + 2 * stride_, b + 3 * stride_, b + 4 * stride_, b + 5 * stride_, r};
    }
    // Adds the buffers of threads 1..T-1 into particle i and clears them there
    // (always in buffer order, so the sum does not depend on who wrote what).
    void gather(ParticleStore &p, std::size_t i) {
        for (int t = 1; t < threads_; ++t) {
            const Range &r = ranges_[static_cast<std::size_t>(t)];
            if (i < r.lo || i >= r.hi) continue; // never written here this step: holds zeros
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
    std::vector<Range> ranges_;
};

} // namespace aedem::fast
