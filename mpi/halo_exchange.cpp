#include "mpi/halo_exchange.hpp"
#include "mpi/pair_ownership.hpp"
#include "mpi/store_records.hpp"

#include <algorithm>
#include <climits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace aedem {

namespace {

int count_of(std::size_t n) {
    if (n > static_cast<std::size_t>(INT_MAX))
        throw std::length_error("halo exchange: a message of more than 2^31 values");
    return static_cast<int>(n);
}

// Any rank's flag raised: every rank throws `what` (before any waits for a message that will not come).
void refuse_everywhere(MPI_Comm comm, long local, const std::string &what_prefix, const std::string &what_suffix) {
    long any = local;
    MPI_Allreduce(&local, &any, 1, MPI_LONG, MPI_MAX, comm);
    if (any >= 0)
        throw std::runtime_error(what_prefix + std::to_string(any) + what_suffix);
}

} // namespace

HaloExchange::HaloExchange(MPI_Comm comm, const DomainDecomposition &d, double halo) : comm_(comm), d_(d), halo_(halo) {
    MPI_Comm_rank(comm_, &rank_);
    int size = 0;
    MPI_Comm_size(comm_, &size);
    if (size != d_.ranks())
        throw std::invalid_argument("halo exchange: " + std::to_string(size) + " ranks, a decomposition for " +
                                    std::to_string(d_.ranks()));
    partners_ = d_.neighbours(rank_, halo_); // increasing; the relation is symmetric
    send_.assign(partners_.size(), {});
    recv_begin_.assign(partners_.size() + 1, 0);
}

std::size_t HaloExchange::partner_index(int rank) const {
    const auto it = std::lower_bound(partners_.begin(), partners_.end(), rank);
    return it != partners_.end() && *it == rank ? static_cast<std::size_t>(it - partners_.begin()) : partners_.size();
}

void HaloExchange::exchange(std::vector<std::vector<double>> &out, std::vector<std::vector<double>> &in, bool sized,
                            int tag) {
    const std::size_t m = partners_.size();
    std::vector<MPI_Request> req;
    req.reserve(2 * m);
    if (sized) {
        std::vector<unsigned long long> out_n(m), in_n(m);
        for (std::size_t k = 0; k < m; ++k)
            out_n[k] = out[k].size();
        for (std::size_t k = 0; k < m; ++k)
            MPI_Irecv(&in_n[k], 1, MPI_UNSIGNED_LONG_LONG, partners_[k], tag, comm_, &req.emplace_back());
        for (std::size_t k = 0; k < m; ++k)
            MPI_Isend(&out_n[k], 1, MPI_UNSIGNED_LONG_LONG, partners_[k], tag, comm_, &req.emplace_back());
        MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
        req.clear();
        for (std::size_t k = 0; k < m; ++k)
            in[k].resize(in_n[k]);
    }
    for (std::size_t k = 0; k < m; ++k)
        MPI_Irecv(in[k].data(), count_of(in[k].size()), MPI_DOUBLE, partners_[k], tag + 1, comm_, &req.emplace_back());
    for (std::size_t k = 0; k < m; ++k)
        MPI_Isend(out[k].data(), count_of(out[k].size()), MPI_DOUBLE, partners_[k], tag + 1, comm_,
                  &req.emplace_back());
    MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
}

void HaloExchange::build(ParticleStore &p, std::size_t owned) {
    truncate(p, owned);
    const std::size_t m = partners_.size();
    for (auto &s : send_)
        s.clear();
    std::vector<int> near;
    for (std::size_t i = 0; i < owned; ++i) {
        d_.ranks_near(p.position(i), halo_, rank_, near);
        for (int r : near)
            send_[partner_index(r)].push_back(static_cast<std::uint32_t>(i)); // near the box: a partner
    }
    std::vector<std::vector<double>> out(m), in(m);
    for (std::size_t k = 0; k < m; ++k)
        for (std::uint32_t i : send_[k])
            pack_record(p, i, out[k]);
    exchange(out, in, true, 10);
    for (std::size_t k = 0; k < m; ++k) {
        recv_begin_[k] = p.size();
        append_records(p, in[k]);
    }
    recv_begin_[m] = p.size();
    owned_ = owned;
    ghosts_ = p.size() - owned;
}

void HaloExchange::refresh(ParticleStore &p) {
    const std::size_t m = partners_.size();
    std::vector<std::vector<double>> out(m), in(m);
    for (std::size_t k = 0; k < m; ++k) {
        for (std::uint32_t i : send_[k])
            out[k].insert(out[k].end(), {p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i]});
        in[k].resize(9 * (recv_begin_[k + 1] - recv_begin_[k]));
    }
    exchange(out, in, false, 20);
    for (std::size_t k = 0; k < m; ++k)
        for (std::size_t g = recv_begin_[k], at = 0; g < recv_begin_[k + 1]; ++g, at += 9) {
            const double *v = in[k].data() + at;
            p.x[g] = v[0];
            p.y[g] = v[1];
            p.z[g] = v[2];
            p.vx[g] = v[3];
            p.vy[g] = v[4];
            p.vz[g] = v[5];
            p.wx[g] = v[6];
            p.wy[g] = v[7];
            p.wz[g] = v[8];
        }
}

void HaloExchange::return_forces(ParticleStore &p) {
    const std::size_t m = partners_.size();
    std::vector<std::vector<double>> out(m), in(m);
    for (std::size_t k = 0; k < m; ++k) {
        for (std::size_t g = recv_begin_[k]; g < recv_begin_[k + 1]; ++g)
            out[k].insert(out[k].end(), {p.fx[g], p.fy[g], p.fz[g], p.tx[g], p.ty[g], p.tz[g]});
        in[k].resize(6 * send_[k].size());
    }
    exchange(out, in, false, 30);
    for (std::size_t k = 0; k < m; ++k) // partners in increasing rank order: the sums do not depend on timing
        for (std::size_t q = 0; q < send_[k].size(); ++q) {
            const std::uint32_t i = send_[k][q];
            const double *v = in[k].data() + 6 * q;
            p.fx[i] += v[0];
            p.fy[i] += v[1];
            p.fz[i] += v[2];
            p.tx[i] += v[3];
            p.ty[i] += v[4];
            p.tz[i] += v[5];
        }
}

std::size_t HaloExchange::migrate(ParticleStore &p, std::size_t owned) {
    truncate(p, owned);
    const std::size_t m = partners_.size();
    std::vector<std::vector<double>> out(m), in(m);
    long stray = -1; // the id of a particle that left for a rank that is not a partner
    std::vector<std::uint8_t> keep(owned, 0);
    for (std::size_t i = 0; i < owned; ++i) {
        const int o = d_.owner(p.position(i));
        if (o == rank_) {
            keep[i] = 1;
            continue;
        }
        const std::size_t k = partner_index(o);
        if (k == partners_.size()) {
            stray = static_cast<long>(p.id[i]);
            continue;
        }
        pack_record(p, i, out[k]);
    }
    refuse_everywhere(comm_, stray, "halo exchange: particle id ",
                      " left for a rank that is not an exchange partner (it moved further than the halo since the last "
                      "exchange)");
    keep_records(p, keep);
    exchange(out, in, true, 40);
    for (std::size_t k = 0; k < m; ++k)
        append_records(p, in[k]);
    for (auto &s : send_)
        s.clear();
    std::fill(recv_begin_.begin(), recv_begin_.end(), p.size());
    owned_ = p.size();
    ghosts_ = 0;
    return owned_;
}

template <class Store> void HaloExchange::move_pairs(Store &s, const ParticleStore &p, int tag, const char *what) {
    const LocalIndex local(p.id.data(), p.size());
    const std::size_t m = partners_.size();
    std::vector<std::vector<double>> out(m), in(m);
    std::vector<std::uint8_t> keep(s.size(), 0);
    long lost = -1; // the lower-id end of a pair this rank does not hold, or whose new rank is not a partner
    for (std::size_t k = 0; k < s.size(); ++k) {
        const std::uint32_t lower = std::min(s.i[k], s.j[k]);
        const std::size_t at = local.find(lower);
        const int to = at == LocalIndex::npos ? -1 : d_.owner(p.position(at));
        if (to == rank_) {
            keep[k] = 1;
            continue;
        }
        const std::size_t q = to < 0 ? m : partner_index(to);
        if (q == m) {
            lost = static_cast<long>(lower);
            continue;
        }
        pack_record(s, k, out[q]);
    }
    refuse_everywhere(comm_, lost, std::string("halo exchange: a ") + what + " of particle id ",
                      " cannot be handed over: this rank does not hold the particle, or its rank is not a partner");
    keep_records(s, keep);
    exchange(out, in, true, tag);
    for (std::size_t k = 0; k < m; ++k)
        append_records(s, in[k]);
    long missing = -1;
    for (std::size_t k = 0; k < s.size(); ++k) {
        const std::size_t a = local.find(s.i[k]), c = local.find(s.j[k]);
        if (a == LocalIndex::npos || c == LocalIndex::npos) {
            missing = static_cast<long>(std::min(s.i[k], s.j[k]));
            continue;
        }
        s.i[k] = static_cast<std::uint32_t>(a);
        s.j[k] = static_cast<std::uint32_t>(c);
    }
    refuse_everywhere(comm_, missing, std::string("halo exchange: a ") + what + " of particle id ",
                      " has an end this rank does not hold (longer than the halo)");
}

void HaloExchange::move_bonds(BondStore &b, const ParticleStore &p) {
    move_pairs(b, p, 50, "bond");
    sort_by_id(b); // bond id order, whatever the partners sent when
}

void order_contact_pairs(ContactStore &c) {
    for (std::size_t k = 0; k < c.size(); ++k)
        if (c.i[k] > c.j[k]) {
            std::swap(c.i[k], c.j[k]);
            c.history.flip(k);
        }
    std::vector<std::size_t> order(c.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&c](std::size_t x, std::size_t y) { return c.i[x] < c.i[y] || (c.i[x] == c.i[y] && c.j[x] < c.j[y]); });
    permute(c, order);
}

void HaloExchange::move_springs(ContactStore &c, const ParticleStore &p) {
    move_pairs(c, p, 60, "contact spring");
    order_contact_pairs(c);
}

} // namespace aedem
