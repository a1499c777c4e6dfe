#pragma once
// A running digest of the rows a results.h5 column holds, in file order. The
// checkpoint records it with the row count, so a resumed run can tell the rows
// it keeps are the rows the run wrote, whatever happened to the file after the
// checkpoint (HDF5's own chunk checksums cover whole chunks, and a kill inside
// the rewrite of a chunk leaves a checksum that no longer matches rows that
// are still intact).
//
// Rows are the unit: the digest of a column does not depend on how many rows
// each append carried. Any change to one row changes the digest (every step
// below is a bijection of the running value).
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace aedem {

inline std::uint64_t digest_rows(std::uint64_t digest, const void *data, std::size_t rows, std::size_t row_bytes) {
    constexpr std::uint64_t prime = 0x100000001b3ull;
    const unsigned char *p = static_cast<const unsigned char *>(data);
    for (std::size_t r = 0; r < rows; ++r, p += row_bytes) {
        std::uint64_t h = 0xcbf29ce484222325ull ^ row_bytes;
        std::size_t k = 0;
        for (; k + 8 <= row_bytes; k += 8) {
            std::uint64_t w;
            std::memcpy(&w, p + k, 8);
            h = (h ^ w) * prime;
        }
        if (k < row_bytes) {
            std::uint64_t w = 0;
            std::memcpy(&w, p + k, row_bytes - k);
            h = (h ^ w) * prime;
        }
        // splitmix64's finaliser: spreads the row's high bits into the low ones
        std::uint64_t z = digest ^ h;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        digest = z ^ (z >> 31);
    }
    return digest;
}

} // namespace aedem
