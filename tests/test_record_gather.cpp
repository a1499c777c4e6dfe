// The fast kernel's record transpose against the records themselves: every
// field of every gathered particle, for counts that are and are not multiples
// of the four- and eight-record transposes, with repeated and out-of-order indices.
#include "kernels/fast/record_gather.hpp"

#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

TEST_CASE("record gather: the fields of the indexed particles, field by field") {
    const std::size_t n = 97;
    std::vector<double> pos(4 * n + 4, -1.0), mot(8 * n, -1.0);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < 4; ++k)
            pos[4 * i + k] = 10.0 * static_cast<double>(i) + static_cast<double>(k) + 0.25;
        for (std::size_t k = 0; k < 8; ++k)
            mot[8 * i + k] = -100.0 * static_cast<double>(i) - static_cast<double>(k) - 0.5;
    }
    static aedem::fast::SideRecords<64> side;
    for (std::size_t count : {0, 1, 7, 8, 9, 16, 33, 63, 64}) {
        std::vector<std::uint32_t> idx;
        for (std::size_t q = 0; q < count; ++q)
            idx.push_back(static_cast<std::uint32_t>((q * 37 + 5) % n));
        if (count > 3)
            idx[3] = idx[1]; // a particle twice
        if (count > 0)
            idx[count - 1] = static_cast<std::uint32_t>(n - 1); // the last record
        side.fill(pos.data(), mot.data(), idx.data(), count);
        for (std::size_t q = 0; q < count; ++q) {
            for (std::size_t k = 0; k < 4; ++k)
                CHECK(side.pos[k][q] == pos[4 * idx[q] + k]);
            for (std::size_t k = 0; k < 8; ++k)
                CHECK(side.mot[k][q] == mot[8 * idx[q] + k]);
        }
    }
}
