// A kernel state packed into doubles and back: equal entry for entry, and a
// cut or garbled record refused rather than read wrongly.
#include "mpi/kernel_state_records.hpp"

#include <doctest/doctest.h>

#include <stdexcept>

using namespace aedem;

TEST_CASE("kernel state records: a state comes back whole; a cut or garbled record is refused") {
    KernelState k;
    k.indices["owned_ids"] = {7, 0, 4294967295u, 12};
    k.indices["empty"] = {};
    k.reals["inner.verlet_x0"] = {-1.5e-300, 0.1, 3.0e8};
    k.reals["split_x"] = {0.25};
    std::vector<double> packed;
    pack_state(k, packed);
    const KernelState back = unpack_state(packed.data(), packed.data() + packed.size());
    CHECK(back.indices == k.indices);
    CHECK(back.reals == k.reals);
    // two states in a row are two records: each read from its own range only
    std::vector<double> two = packed;
    pack_state(KernelState{}, two);
    CHECK_THROWS_AS(unpack_state(two.data(), two.data() + two.size()), std::invalid_argument);
    CHECK(unpack_state(two.data() + packed.size(), two.data() + two.size()).reals.empty());
    CHECK_THROWS_AS(unpack_state(packed.data(), packed.data() + packed.size() - 1), std::invalid_argument);
    std::vector<double> bad = packed;
    bad[0] = 1e12; // an entry count longer than the record
    CHECK_THROWS_AS(unpack_state(bad.data(), bad.data() + bad.size()), std::invalid_argument);
    bad = packed;
    bad[bad.size() - 2] = 0.5; // split_x's length, not a whole number
    CHECK_THROWS_AS(unpack_state(bad.data(), bad.data() + bad.size()), std::invalid_argument);
    bad = packed;
    REQUIRE(bad[21] == 4294967295.0); // owned_ids' third value, after its name and length
    bad[21] = 4294967296.0;           // past a 32-bit index
    CHECK_THROWS_AS(unpack_state(bad.data(), bad.data() + bad.size()), std::invalid_argument);
}
