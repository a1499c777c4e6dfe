#pragma once
// The packed particle records of one side of a block of pairs, turned into
// one array per field (structure of arrays), so the vectorised law loop reads
// contiguous lanes instead of gathering each field. With AVX-512 eight records
// are loaded whole and transposed in registers: on the machines measured
// (AMD Zen 4/5) a hardware gather costs about a cycle per element, several
// times the loads and shuffles of a transpose. With AVX (and no AVX-512) four
// records at a time, by 4 x 4 transposes; otherwise plain copies.
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__) || defined(__AVX__)
#include <immintrin.h>
#endif

namespace aedem::fast {

// pos[4 i + k]: x, y, z, r of particle i (readable 4 doubles past the last
// record); mot[8 i + k]: vx, vy, vz, wx, wy, wz, 1/m, m.
// out_pos[k][q], out_mot[k][q]: field k of the record of particle idx[q], q < count.
template <std::size_t Stride>
inline void gather_records(const double *pos, const double *mot, const std::uint32_t *idx, std::size_t count,
                           double (*out_pos)[Stride], double (*out_mot)[Stride]) {
    std::size_t q = 0;
#if defined(__AVX512F__)
    const __m512i lo4 = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11),
                  hi4 = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
    const __m512i even2 = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13),
                  odd2 = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
    // (permutes only: GCC 12's unpack and insert intrinsics trip -Wmaybe-uninitialized)
    const __m512i evens = _mm512_setr_epi64(0, 8, 2, 10, 4, 12, 6, 14),
                  odds = _mm512_setr_epi64(1, 9, 3, 11, 5, 13, 7, 15);
    const __m512i xy = _mm512_setr_epi64(0, 4, 8, 12, 1, 5, 9, 13), zr = _mm512_setr_epi64(2, 6, 10, 14, 3, 7, 11, 15);
    for (; q + 8 <= count; q += 8) {
        const std::uint32_t *j = idx + q;
        // positions: two records per register (a whole-line load reads the
        // next record too: the packed array has one spare record at its end)
        const auto pair = [&](int u) {
            return _mm512_permutex2var_pd(_mm512_loadu_pd(pos + 4 * std::size_t(j[u])), lo4,
                                          _mm512_loadu_pd(pos + 4 * std::size_t(j[u + 1])));
        };
        const __m512d p01 = pair(0), p23 = pair(2), p45 = pair(4), p67 = pair(6);
        const __m512d a0 = _mm512_permutex2var_pd(p01, xy, p23), a1 = _mm512_permutex2var_pd(p01, zr, p23);
        const __m512d b0 = _mm512_permutex2var_pd(p45, xy, p67), b1 = _mm512_permutex2var_pd(p45, zr, p67);
        _mm512_storeu_pd(out_pos[0] + q, _mm512_permutex2var_pd(a0, lo4, b0));
        _mm512_storeu_pd(out_pos[1] + q, _mm512_permutex2var_pd(a0, hi4, b0));
        _mm512_storeu_pd(out_pos[2] + q, _mm512_permutex2var_pd(a1, lo4, b1));
        _mm512_storeu_pd(out_pos[3] + q, _mm512_permutex2var_pd(a1, hi4, b1));
        // motion: an 8 x 8 transpose
        __m512d r[8];
        for (int k = 0; k < 8; ++k)
            r[k] = _mm512_loadu_pd(mot + 8 * std::size_t(j[k]));
        __m512d s[8];
        for (int k = 0; k < 8; k += 2) {
            s[k] = _mm512_permutex2var_pd(r[k], evens, r[k + 1]);    // fields 0 2 4 6 of rows k, k+1
            s[k + 1] = _mm512_permutex2var_pd(r[k], odds, r[k + 1]); // fields 1 3 5 7
        }
        __m512d t[8];
        for (int k = 0; k < 8; k += 4) {
            t[k] = _mm512_permutex2var_pd(s[k], even2, s[k + 2]);         // fields 0, 4 of rows k..k+3
            t[k + 1] = _mm512_permutex2var_pd(s[k], odd2, s[k + 2]);      // fields 2, 6
            t[k + 2] = _mm512_permutex2var_pd(s[k + 1], even2, s[k + 3]); // fields 1, 5
            t[k + 3] = _mm512_permutex2var_pd(s[k + 1], odd2, s[k + 3]);  // fields 3, 7
        }
        _mm512_storeu_pd(out_mot[0] + q, _mm512_permutex2var_pd(t[0], lo4, t[4]));
        _mm512_storeu_pd(out_mot[4] + q, _mm512_permutex2var_pd(t[0], hi4, t[4]));
        _mm512_storeu_pd(out_mot[2] + q, _mm512_permutex2var_pd(t[1], lo4, t[5]));
        _mm512_storeu_pd(out_mot[6] + q, _mm512_permutex2var_pd(t[1], hi4, t[5]));
        _mm512_storeu_pd(out_mot[1] + q, _mm512_permutex2var_pd(t[2], lo4, t[6]));
        _mm512_storeu_pd(out_mot[5] + q, _mm512_permutex2var_pd(t[2], hi4, t[6]));
        _mm512_storeu_pd(out_mot[3] + q, _mm512_permutex2var_pd(t[3], lo4, t[7]));
        _mm512_storeu_pd(out_mot[7] + q, _mm512_permutex2var_pd(t[3], hi4, t[7]));
    }
#elif defined(__AVX__)
    // rows a, b, c, d of four doubles each -> columns 0..3
    const auto transpose = [](__m256d a, __m256d b, __m256d c, __m256d d, double *o0, double *o1, double *o2,
                              double *o3) {
        const __m256d ab0 = _mm256_unpacklo_pd(a, b), ab1 = _mm256_unpackhi_pd(a, b); // a0 b0 a2 b2 | a1 b1 a3 b3
        const __m256d cd0 = _mm256_unpacklo_pd(c, d), cd1 = _mm256_unpackhi_pd(c, d);
        _mm256_storeu_pd(o0, _mm256_permute2f128_pd(ab0, cd0, 0x20));
        _mm256_storeu_pd(o1, _mm256_permute2f128_pd(ab1, cd1, 0x20));
        _mm256_storeu_pd(o2, _mm256_permute2f128_pd(ab0, cd0, 0x31));
        _mm256_storeu_pd(o3, _mm256_permute2f128_pd(ab1, cd1, 0x31));
    };
    for (; q + 4 <= count; q += 4) {
        const std::uint32_t *j = idx + q;
        const double *p0 = pos + 4 * std::size_t(j[0]), *p1 = pos + 4 * std::size_t(j[1]),
                     *p2 = pos + 4 * std::size_t(j[2]), *p3 = pos + 4 * std::size_t(j[3]);
        transpose(_mm256_loadu_pd(p0), _mm256_loadu_pd(p1), _mm256_loadu_pd(p2), _mm256_loadu_pd(p3), out_pos[0] + q,
                  out_pos[1] + q, out_pos[2] + q, out_pos[3] + q);
        const double *m0 = mot + 8 * std::size_t(j[0]), *m1 = mot + 8 * std::size_t(j[1]),
                     *m2 = mot + 8 * std::size_t(j[2]), *m3 = mot + 8 * std::size_t(j[3]);
        transpose(_mm256_loadu_pd(m0), _mm256_loadu_pd(m1), _mm256_loadu_pd(m2), _mm256_loadu_pd(m3), out_mot[0] + q,
                  out_mot[1] + q, out_mot[2] + q, out_mot[3] + q);
        transpose(_mm256_loadu_pd(m0 + 4), _mm256_loadu_pd(m1 + 4), _mm256_loadu_pd(m2 + 4), _mm256_loadu_pd(m3 + 4),
                  out_mot[4] + q, out_mot[5] + q, out_mot[6] + q, out_mot[7] + q);
    }
#endif
    for (; q < count; ++q) {
        const double *p = pos + 4 * std::size_t(idx[q]), *m = mot + 8 * std::size_t(idx[q]);
        for (int k = 0; k < 4; ++k)
            out_pos[k][q] = p[k];
        for (int k = 0; k < 8; ++k)
            out_mot[k][q] = m[k];
    }
}

// One side of a block of pairs, field by field.
template <std::size_t Block> struct alignas(64) SideRecords {
    double pos[4][Block]; // x, y, z, r
    double mot[8][Block]; // vx, vy, vz, wx, wy, wz, 1/m, m
    void fill(const double *packed_pos, const double *packed_mot, const std::uint32_t *idx, std::size_t count) {
        gather_records<Block>(packed_pos, packed_mot, idx, count, pos, mot);
    }
};

} // namespace aedem::fast
