#pragma once
// Per-chunk force and torque accumulators. Each chunk of pairs writes its own
// buffer, and the integrator loop adds the buffers into the particle arrays
// in chunk order and clears them: no two threads ever write the same memory,
// and the sums do not depend on which thread ran which chunk.
//
// A buffer holds one record per particle, force and torque side by side
// (W = 4 doubles without rotation, 8 with: one cache line), so the scatter of
// a pair touches one line per particle instead of one per component array.
#include "core/particles.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace aedem::fast {

template <std::size_t W> class ThreadForces {
    static_assert(W == 4 || W == 8, "a record is force (+ pad) or force, torque (+ pad)");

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
        double *acc;  // W doubles per particle
        Range *range; // of this buffer

        // Marks the particles of a block of n pairs (indices ia, ib) as written:
        // once per block, not per pair (the scatter then does no range work).
        void touch_block(const std::uint32_t *ia, const std::uint32_t *ib, std::size_t n) {
            std::uint32_t lo = 0xffffffffu, hi = 0;
            for (std::size_t q = 0; q < n; ++q) {
                const std::uint32_t a = ia[q], b = ib[q];
                lo = std::min(lo, std::min(a, b));
                hi = std::max(hi, std::max(a, b));
            }
            if (n > 0)
                range->touch(lo, hi);
        }
        // A pair's force on b (on a its negative); its particles marked by touch_block.
        template <class Real> void add_pair_force(std::size_t a, std::size_t b, Real f_x, Real f_y, Real f_z) {
            double *ra = acc + W * a, *rb = acc + W * b;
            rb[0] += f_x;
            rb[1] += f_y;
            rb[2] += f_z;
            ra[0] -= f_x;
            ra[1] -= f_y;
            ra[2] -= f_z;
        }
        // Its torques on a and on b.
        template <class Real>
        void add_pair_torques(std::size_t a, std::size_t b, Real ta_x, Real ta_y, Real ta_z, Real tb_x, Real tb_y,
                              Real tb_z) {
            static_assert(W == 8, "torques need the wide record");
            double *ra = acc + W * a, *rb = acc + W * b;
            ra[3] += ta_x;
            ra[4] += ta_y;
            ra[5] += ta_z;
            rb[3] += tb_x;
            rb[4] += tb_y;
            rb[5] += tb_z;
        }
        // One particle's force (and torque) from a wall.
        void add_force(std::size_t i, double f_x, double f_y, double f_z) {
            range->touch(i);
            double *r = acc + W * i;
            r[0] += f_x;
            r[1] += f_y;
            r[2] += f_z;
        }
        void add_torque(std::size_t i, double t_x, double t_y, double t_z) {
            static_assert(W == 8, "torques need the wide record");
            double *r = acc + W * i;
            r[3] += t_x;
            r[4] += t_y;
            r[5] += t_z;
        }
    };

    // Sizes the buffers for `chunks` chunks and n particles (cleared).
    void prepare(std::size_t n, int chunks) {
        if (n == n_ && chunks == chunks_)
            return;
        n_ = n;
        chunks_ = chunks;
        buffer_.assign(static_cast<std::size_t>(std::max(chunks, 1)) * W * n, 0.0);
        ranges_.assign(static_cast<std::size_t>(std::max(chunks, 1)), Range{});
    }
    // Before a step's scatter: no buffer written yet.
    void begin_step() {
        for (Range &r : ranges_)
            r = Range{n_, 0};
    }

    View view(int chunk) {
        return {buffer_.data() + static_cast<std::size_t>(chunk) * W * n_, &ranges_[static_cast<std::size_t>(chunk)]};
    }
    // Sets the forces (and, with Torques, the torques; without, zeros) of
    // particles [i0, i1) to the sum of the buffers, added in chunk order
    // starting from +0, and clears the buffers there. Outside a buffer's range
    // it holds zeros.
    template <bool Torques> void gather(ParticleStore &p, std::size_t i0, std::size_t i1) {
        double *fx = p.fx.data(), *fy = p.fy.data(), *fz = p.fz.data();
        double *tx = p.tx.data(), *ty = p.ty.data(), *tz = p.tz.data();
        for (std::size_t i = i0; i < i1; ++i)
            fx[i] = fy[i] = fz[i] = tx[i] = ty[i] = tz[i] = 0.0;
        for (int c = 0; c < chunks_; ++c) {
            const Range &r = ranges_[static_cast<std::size_t>(c)];
            const std::size_t lo = std::max(i0, r.lo), hi = std::min(i1, r.hi);
            double *b = buffer_.data() + static_cast<std::size_t>(c) * W * n_;
#pragma omp simd
            for (std::size_t i = lo; i < hi; ++i) {
                double *q = b + W * i;
                fx[i] += q[0];
                fy[i] += q[1];
                fz[i] += q[2];
                if constexpr (Torques) {
                    tx[i] += q[3];
                    ty[i] += q[4];
                    tz[i] += q[5];
                }
                for (std::size_t k = 0; k < W; ++k)
                    q[k] = 0.0;
            }
        }
    }
    // Clears everything (after a reordering, before the next step).
    void clear() {
        std::fill(buffer_.begin(), buffer_.end(), 0.0);
    }

  private:
    std::size_t n_ = static_cast<std::size_t>(-1);
    int chunks_ = 0;
    AlignedVector<double> buffer_;
    std::vector<Range> ranges_;
};

} // namespace aedem::fast
