#pragma once
// Records of the stores that travel between ranks (ParticleStore, BondStore,
// ContactStore all list their arrays with for_each_array): a record is every
// array's entry k, sent as doubles (the integer fields, ids and motion, are
// exact in one).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <type_traits>
#include <vector>

namespace aedem {

template <class Store> void pack_record(Store &s, std::size_t k, std::vector<double> &out) {
    s.for_each_array([&](const auto &a) { out.push_back(static_cast<double>(a[k])); });
}

// A contact store's record is as wide as its history layout: the count is the store's, not its type's.
template <class Store> std::size_t record_size(Store &s) {
    std::size_t n = 0;
    s.for_each_array([&n](const auto &) { ++n; });
    return n;
}

template <class Store> void append_record(Store &s, const double *v) {
    std::size_t f = 0;
    s.for_each_array(
        [&](auto &a) { a.push_back(static_cast<typename std::decay_t<decltype(a)>::value_type>(v[f++])); });
}

// Every record of `in` appended to s.
template <class Store> void append_records(Store &s, const std::vector<double> &in) {
    const std::size_t w = record_size(s);
    for (std::size_t at = 0; at + w <= in.size(); at += w)
        append_record(s, in.data() + at);
}

template <class Store> void truncate(Store &s, std::size_t n) {
    s.for_each_array([n](auto &a) { a.resize(n); });
}

// Keeps the first `keep.size()` records whose flag is set, in order (and drops any after them).
template <class Store> void keep_records(Store &s, const std::vector<std::uint8_t> &keep) {
    std::size_t out = 0;
    for (std::size_t k = 0; k < keep.size(); ++k) {
        if (!keep[k])
            continue;
        if (out != k)
            s.for_each_array([k, out](auto &a) { a[out] = a[k]; });
        ++out;
    }
    truncate(s, out);
}

// Puts the records of s in the order `order` (a permutation).
template <class Store> void permute(Store &s, const std::vector<std::size_t> &order) {
    s.for_each_array([&order](auto &a) {
        const auto was = a;
        for (std::size_t k = 0; k < order.size(); ++k)
            a[k] = was[order[k]];
    });
}

// The records in increasing order of their `id` (particles and bonds: their permanent ids).
template <class Store> void sort_by_id(Store &s) {
    std::vector<std::size_t> order(s.id.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&s](std::size_t a, std::size_t b) { return s.id[a] < s.id[b]; });
    permute(s, order);
}

} // namespace aedem
