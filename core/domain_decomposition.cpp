#include "core/domain_decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace aedem {

namespace {

double &component(Vec3d &v, int axis) {
    return axis == 0 ? v.x : axis == 1 ? v.y : v.z;
}
double component(const Vec3d &v, int axis) {
    return axis == 0 ? v.x : axis == 1 ? v.y : v.z;
}

double gap(double lo, double hi, double v) {
    return v < lo ? lo - v : v > hi ? v - hi : 0.0;
}

double box_gap(const Box &a, const Box &b, int axis) {
    const double d =
        std::max(component(b.lo, axis) - component(a.hi, axis), component(a.lo, axis) - component(b.hi, axis));
    return d > 0.0 ? d : 0.0;
}

} // namespace

double distance_to_box(const Vec3d &p, const Box &b) {
    const double gx = gap(b.lo.x, b.hi.x, p.x), gy = gap(b.lo.y, b.hi.y, p.y), gz = gap(b.lo.z, b.hi.z, p.z);
    return std::sqrt(gx * gx + gy * gy + gz * gz);
}

DomainDecomposition DomainDecomposition::bisect(std::span<const double> x, std::span<const double> y,
                                                std::span<const double> z, int ranks, const Box &bounds) {
    if (ranks < 1)
        throw std::invalid_argument("domain decomposition: " + std::to_string(ranks) + " ranks");
    if (y.size() != x.size() || z.size() != x.size())
        throw std::invalid_argument("domain decomposition: position arrays of unequal length");
    const auto within = [](double v, double lo, double hi) { return v >= lo && v <= hi; }; // false for NaN
    for (std::size_t i = 0; i < x.size(); ++i)
        if (!(within(x[i], bounds.lo.x, bounds.hi.x) && within(y[i], bounds.lo.y, bounds.hi.y) &&
              within(z[i], bounds.lo.z, bounds.hi.z)))
            throw std::invalid_argument("domain decomposition: particle " + std::to_string(i) +
                                        " lies outside the bounds");
    DomainDecomposition d;
    d.boxes_.resize(static_cast<std::size_t>(ranks));
    d.nodes_.reserve(2 * static_cast<std::size_t>(ranks));
    std::vector<std::uint32_t> order(x.size());
    std::iota(order.begin(), order.end(), 0u);
    d.split(order, 0, order.size(), 0, ranks, bounds, x, y, z);
    return d;
}

int DomainDecomposition::split(std::vector<std::uint32_t> &order, std::size_t begin, std::size_t end, int rank0,
                               int rank1, const Box &box, std::span<const double> x, std::span<const double> y,
                               std::span<const double> z) {
    const int self = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    if (rank1 - rank0 == 1) {
        nodes_[static_cast<std::size_t>(self)].rank = rank0;
        boxes_[static_cast<std::size_t>(rank0)] = box;
        return self;
    }
    const Vec3d side = box.hi - box.lo;
    const int axis = side.x >= side.y && side.x >= side.z ? 0 : side.y >= side.z ? 1 : 2;
    const std::span<const double> c = axis == 0 ? x : axis == 1 ? y : z;
    const int lower_ranks = (rank1 - rank0) / 2;
    const std::size_t count = end - begin;
    double cut = 0.5 * (component(box.lo, axis) + component(box.hi, axis)); // no particles: halve the box
    if (count > 0) {
        // the k-th in (coordinate, index) order: a total order, so the cut
        // does not depend on how nth_element breaks ties
        const std::size_t k =
            begin + count * static_cast<std::size_t>(lower_ranks) / static_cast<std::size_t>(rank1 - rank0);
        const auto before = [c](std::uint32_t a, std::uint32_t b) { return c[a] < c[b] || (c[a] == c[b] && a < b); };
        std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(begin),
                         order.begin() + static_cast<std::ptrdiff_t>(k),
                         order.begin() + static_cast<std::ptrdiff_t>(end), before);
        const double first_upper = c[order[k]];
        cut = first_upper;
        if (k > begin) {
            double last_lower = c[order[begin]];
            for (std::size_t q = begin; q < k; ++q)
                last_lower = std::max(last_lower, c[order[q]]);
            if (last_lower < first_upper)
                cut = 0.5 * (last_lower + first_upper);
        }
    }
    // the sides by the geometric rule owner() applies (a tie at the cut goes up)
    const auto mid = std::partition(order.begin() + static_cast<std::ptrdiff_t>(begin),
                                    order.begin() + static_cast<std::ptrdiff_t>(end),
                                    [c, cut](std::uint32_t i) { return c[i] < cut; });
    const std::size_t split_at = static_cast<std::size_t>(mid - order.begin());
    Box lower_box = box, upper_box = box;
    component(lower_box.hi, axis) = cut;
    component(upper_box.lo, axis) = cut;
    const int lower = split(order, begin, split_at, rank0, rank0 + lower_ranks, lower_box, x, y, z);
    const int upper = split(order, split_at, end, rank0 + lower_ranks, rank1, upper_box, x, y, z);
    Node &n = nodes_[static_cast<std::size_t>(self)];
    n.axis = axis;
    n.cut = cut;
    n.lower = lower;
    n.upper = upper;
    return self;
}

int DomainDecomposition::owner(const Vec3d &p) const {
    int node = 0;
    while (nodes_[static_cast<std::size_t>(node)].axis >= 0) {
        const Node &n = nodes_[static_cast<std::size_t>(node)];
        node = component(p, n.axis) < n.cut ? n.lower : n.upper;
    }
    return nodes_[static_cast<std::size_t>(node)].rank;
}

void DomainDecomposition::near(int node, const Vec3d &p, double halo, int except, std::vector<int> &out) const {
    const Node &n = nodes_[static_cast<std::size_t>(node)];
    if (n.axis < 0) {
        if (n.rank != except && distance_to_box(p, boxes_[static_cast<std::size_t>(n.rank)]) < halo)
            out.push_back(n.rank);
        return;
    }
    const double v = component(p, n.axis);
    if (v - n.cut < halo)
        near(n.lower, p, halo, except, out);
    if (n.cut - v < halo)
        near(n.upper, p, halo, except, out);
}

void DomainDecomposition::ranks_near(const Vec3d &p, double halo, int except, std::vector<int> &out) const {
    out.clear();
    near(0, p, halo, except, out); // lower sides first: increasing ranks
}

std::vector<int> DomainDecomposition::neighbours(int rank, double halo) const {
    std::vector<int> out;
    const Box &a = box(rank);
    for (int s = 0; s < ranks(); ++s) {
        if (s == rank)
            continue;
        const Box &b = box(s);
        const double gx = box_gap(a, b, 0), gy = box_gap(a, b, 1), gz = box_gap(a, b, 2);
        if (std::sqrt(gx * gx + gy * gy + gz * gz) < halo)
            out.push_back(s);
    }
    return out;
}

DomainDecomposition DomainDecomposition::open_outer_faces() const {
    DomainDecomposition d = *this;
    if (boxes_.empty())
        return d;
    Box all = boxes_[0];
    for (const Box &b : boxes_)
        for (int a = 0; a < 3; ++a) {
            component(all.lo, a) = std::min(component(all.lo, a), component(b.lo, a));
            component(all.hi, a) = std::max(component(all.hi, a), component(b.hi, a));
        }
    const double inf = std::numeric_limits<double>::infinity();
    for (Box &b : d.boxes_)
        for (int a = 0; a < 3; ++a) {
            if (component(b.lo, a) == component(all.lo, a))
                component(b.lo, a) = -inf;
            if (component(b.hi, a) == component(all.hi, a))
                component(b.hi, a) = inf;
        }
    return d;
}

std::vector<double> DomainDecomposition::to_values() const {
    std::vector<double> v{static_cast<double>(boxes_.size()), static_cast<double>(nodes_.size())};
    for (const Node &n : nodes_)
        v.insert(v.end(), {double(n.axis), n.cut, double(n.lower), double(n.upper), double(n.rank)});
    for (const Box &b : boxes_)
        v.insert(v.end(), {b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z});
    return v;
}

DomainDecomposition DomainDecomposition::from_values(std::span<const double> v) {
    const auto bad = [](const char *why) { return std::invalid_argument(std::string("decomposition: ") + why); };
    if (v.size() < 2 || !(v[0] >= 1 && v[1] >= 1) || v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]))
        throw bad("no rank or node count");
    const std::size_t ranks = static_cast<std::size_t>(v[0]), nodes = static_cast<std::size_t>(v[1]);
    if (nodes != 2 * ranks - 1 || v.size() != 2 + 5 * nodes + 6 * ranks)
        throw bad("the lengths do not match the counts");
    DomainDecomposition d;
    std::vector<int> leaves(ranks, 0);
    const auto index = [&](double x, std::size_t n) {
        if (!(x >= 0 && x < static_cast<double>(n)) || x != std::floor(x))
            throw bad("an index out of range");
        return static_cast<int>(x);
    };
    for (std::size_t k = 0; k < nodes; ++k) {
        const double *n = v.data() + 2 + 5 * k;
        Node node;
        if (!(n[0] == -1 || n[0] == 0 || n[0] == 1 || n[0] == 2))
            throw bad("an axis that is not -1, 0, 1 or 2");
        node.axis = static_cast<int>(n[0]);
        node.cut = n[1];
        if (node.axis < 0) {
            node.rank = index(n[4], ranks);
            ++leaves[static_cast<std::size_t>(node.rank)];
        } else {
            if (!std::isfinite(node.cut))
                throw bad("a cut that is not finite");
            node.lower = index(n[2], nodes);
            node.upper = index(n[3], nodes);
            if (node.lower <= static_cast<int>(k) || node.upper <= static_cast<int>(k))
                throw bad("a node whose child comes first");
        }
        d.nodes_.push_back(node);
    }
    for (int c : leaves)
        if (c != 1)
            throw bad("a rank without exactly one box");
    for (std::size_t r = 0; r < ranks; ++r) {
        const double *b = v.data() + 2 + 5 * nodes + 6 * r;
        d.boxes_.push_back(Box{{b[0], b[1], b[2]}, {b[3], b[4], b[5]}});
    }
    return d;
}

} // namespace aedem
