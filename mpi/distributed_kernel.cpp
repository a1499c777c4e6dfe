#include "mpi/distributed_kernel.hpp"

#include "core/morton.hpp"
#include "mpi/gather.hpp"
#include "mpi/kernel_state_records.hpp"
#include "mpi/pair_ownership.hpp"
#include "mpi/refuse.hpp"
#include "mpi/store_records.hpp"

#include <omp.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace aedem {

namespace {

// A box holding every particle (the decomposition needs one), a little wider.
Box bounds_of(const ParticleStore &p) {
    Box b{{0, 0, 0}, {1, 1, 1}};
    if (p.size() == 0)
        return b;
    b.lo = b.hi = p.position(0);
    for (std::size_t i = 1; i < p.size(); ++i) {
        b.lo = {std::min(b.lo.x, p.x[i]), std::min(b.lo.y, p.y[i]), std::min(b.lo.z, p.z[i])};
        b.hi = {std::max(b.hi.x, p.x[i]), std::max(b.hi.y, p.y[i]), std::max(b.hi.z, p.z[i])};
    }
    const double pad = 1e-6 * std::max({b.hi.x - b.lo.x, b.hi.y - b.lo.y, b.hi.z - b.lo.z, 1e-9});
    b.lo = b.lo - Vec3d{pad, pad, pad};
    b.hi = b.hi + Vec3d{pad, pad, pad};
    return b;
}

template <class Store> void ends_to_ids(Store &s, const ParticleStore &p) {
    for (std::size_t k = 0; k < s.size(); ++k) {
        s.i[k] = p.id[s.i[k]];
        s.j[k] = p.id[s.j[k]];
    }
}

// A platen's contacts, their particles given by id, as pairs whose both ends
// are that id, so they travel as contact springs do (to the particle's owner).
ContactStore wall_as_pairs(const WallContactStore &w) {
    ContactStore c;
    c.history.set_layout(w.history.columns, 0);
    for (std::size_t q = 0; q < w.size(); ++q)
        c.push(w.particle[q], w.particle[q], w.history, q, 0.0);
    return c;
}

void pairs_to_wall(const ContactStore &c, WallContactStore &w) {
    w = WallContactStore::like(w);
    for (std::size_t q = 0; q < c.size(); ++q)
        w.push(c.i[q], c.history, q);
}

template <class Store> std::vector<double> records_of(Store &s, std::size_t n) {
    std::vector<double> out;
    out.reserve(n * record_size(s));
    for (std::size_t k = 0; k < n; ++k)
        pack_record(s, k, out);
    return out;
}

// Pair ends from ids to indices of `index` (index_by_id), in the contact list's order.
void contacts_by_index(ContactStore &c, const std::vector<std::uint32_t> &index) {
    for (std::size_t k = 0; k < c.size(); ++k) {
        c.i[k] = index[c.i[k]];
        c.j[k] = index[c.j[k]];
    }
    order_contact_pairs(c);
}

// A saved layout's problem on some rank, refused on every rank.
void refuse_layout(MPI_Comm comm, const std::string &problem) {
    refuse_anywhere(comm, problem, "distributed kernel: another rank's saved layout does not fit the scene");
}

const std::string inner_prefix = "inner.";

// A saved layout's owned ids and split positions, checked against the scene:
// the problem, or an empty string. (An id on two ranks is the constructor's
// count over the ranks to find.)
std::string check_layout(const KernelState &k, const ParticleStore &p, const std::vector<std::uint32_t> &index) {
    const auto ids = k.indices.find("owned_ids");
    if (ids == k.indices.end())
        return "distributed kernel: the saved layout has no owned_ids";
    if (!k.indices.count("bond_ids"))
        return "distributed kernel: the saved layout has no bond_ids";
    for (const char *axis : {"split_x", "split_y", "split_z"}) {
        const auto it = k.reals.find(axis);
        if (it == k.reals.end() || it->second.size() != ids->second.size())
            return std::string("distributed kernel: the saved layout's ") + axis + " does not match its owned_ids";
    }
    std::vector<std::uint8_t> seen(index.size(), 0);
    for (std::uint32_t id : ids->second) {
        if (id >= index.size() || p.size() == 0 || p.id[index[id]] != id)
            return "distributed kernel: the saved layout names particle id " + std::to_string(id) +
                   ", not in the scene";
        if (seen[id]++)
            return "distributed kernel: the saved layout names particle id " + std::to_string(id) + " twice";
    }
    return {};
}

} // namespace

DistributedKernel::DistributedKernel(MPI_Comm comm, const Scene &whole, Scene &local, const fast::FastOptions &options,
                                     const fast::Features &features, const DomainDecomposition *given,
                                     const KernelState *layout)
    : comm_(comm), options_(options), features_(features) {
    features_.friction = features_.friction || features_.addons != 0; // as make_fast_kernel makes them
    features_.rotation = features_.rotation || features_.bonds || features_.friction;
    MPI_Comm_rank(comm_, &rank_);
    int size = 1;
    MPI_Comm_size(comm_, &size);
    // fixed now, as the fast kernel fixes its chunks: the sums do not change when the thread count does
    pieces_ = std::max(1, options.deterministic ? options.chunks : omp_get_max_threads());
    const ParticleStore &g = whole.particles;
    if (given && given->ranks() != size)
        throw std::invalid_argument("distributed kernel: a decomposition for " + std::to_string(given->ranks()) +
                                    " ranks on " + std::to_string(size));
    decomposition_ = (given ? *given
                            : DomainDecomposition::bisect({g.x.data(), g.size()}, {g.y.data(), g.size()},
                                                          {g.z.data(), g.size()}, size, bounds_of(g)))
                         .open_outer_faces();
    double dsum = 0.0;
    for (double r : g.radius)
        dsum += 2.0 * r;
    const double mean_d = g.size() ? dsum / static_cast<double>(g.size()) : 0.0;
    skin_ = options.skin > 0.0 ? options.skin : options.skin_ratio * mean_d;
    double r_max = 0.0;
    for (double r : g.radius)
        r_max = std::max(r_max, r);
    halo_width_ = halo_width(r_max, whole.bonded_rest.max_gap, skin_);
    halo_ = std::make_unique<HaloExchange>(comm_, decomposition_, halo_width_);

    local = whole;
    ParticleStore &p = local.particles;
    std::vector<std::uint8_t> mine(g.size(), 0);
    if (layout) { // the particles the saved split gave this rank; every particle owned once over the ranks
        if (!given)
            throw std::invalid_argument("distributed kernel: a saved layout without its decomposition");
        const std::vector<std::uint32_t> index = index_by_id(g);
        const std::string problem = check_layout(*layout, g, index);
        refuse_layout(comm_, problem);
        for (std::uint32_t id : layout->indices.at("owned_ids"))
            mine[index[id]] = 1;
        std::vector<int> owners(g.size());
        for (std::size_t i = 0; i < g.size(); ++i)
            owners[i] = mine[i];
        MPI_Allreduce(MPI_IN_PLACE, owners.data(), static_cast<int>(owners.size()), MPI_INT, MPI_SUM, comm_);
        const auto odd = std::find_if(owners.begin(), owners.end(), [](int n) { return n != 1; });
        refuse_layout(comm_, odd == owners.end()
                                 ? std::string{}
                                 : "distributed kernel: the saved layouts own particle id " +
                                       std::to_string(g.id[static_cast<std::size_t>(odd - owners.begin())]) + " " +
                                       std::to_string(*odd) + " times");
    } else {
        for (std::size_t i = 0; i < g.size(); ++i)
            mine[i] = decomposition_.owner(g.position(i)) == rank_ ? 1 : 0;
    }
    // the pairs this rank computes (their lower-id particle is its), ends as ids
    const auto computed_here = [&](std::size_t a, std::size_t b) { return mine[g.id[a] < g.id[b] ? a : b] != 0; };
    std::vector<std::uint8_t> keep(local.bonds.size());
    for (std::size_t k = 0; k < keep.size(); ++k)
        keep[k] = computed_here(local.bonds.i[k], local.bonds.j[k]);
    keep_records(local.bonds, keep);
    ends_to_ids(local.bonds, g);
    keep.assign(local.contacts.size(), 0);
    for (std::size_t k = 0; k < keep.size(); ++k)
        keep[k] = computed_here(local.contacts.i[k], local.contacts.j[k]);
    keep_records(local.contacts, keep);
    ends_to_ids(local.contacts, g);
    for (Platen &pl : local.platens) {
        WallContactStore w = WallContactStore::like(pl.contacts);
        for (std::size_t q = 0; q < pl.contacts.size(); ++q) {
            const std::uint32_t i = pl.contacts.particle[q];
            if (mine[i])
                w.push(g.id[i], pl.contacts.history, q);
        }
        pl.contacts = w;
    }
    keep_records(p, mine);
    owned_ = p.size();
    settle(local, layout);
}

DistributedKernel::~DistributedKernel() = default;

void DistributedKernel::settle(Scene &s, const KernelState *layout) {
    ParticleStore &p = s.particles;
    truncate(p, owned_);
    AlignedVector<double> x, y, z; // with a layout: the positions now, while the split's choose as they did then
    if (layout) {
        const std::vector<std::uint32_t> index = index_by_id(p);
        const std::vector<std::uint32_t> &ids = layout->indices.at("owned_ids");
        std::vector<std::size_t> order(ids.size());
        for (std::size_t k = 0; k < ids.size(); ++k)
            order[k] = index[ids[k]];
        permute(p, order);
        x = p.x;
        y = p.y;
        z = p.z;
        const auto at_split = [&](const char *axis, AlignedVector<double> &to) {
            const std::vector<double> &v = layout->reals.at(axis);
            std::copy(v.begin(), v.end(), to.begin());
        };
        at_split("split_x", p.x);
        at_split("split_y", p.y);
        at_split("split_z", p.z);
    } else if (owned_ > 1) { // nearby particles near in memory, as the one-rank kernel keeps them (ties by id)
        double r_max = 0.0;
        for (double r : p.radius)
            r_max = std::max(r_max, r);
        const std::vector<std::uint32_t> order = morton_order(p, 2.0 * r_max);
        permute(p, std::vector<std::size_t>(order.begin(), order.end()));
    }
    halo_->build(p, owned_);
    halo_->move_bonds(s.bonds, p);
    if (layout)
        restore_bond_order(s.bonds, layout->indices.at("bond_ids"));
    halo_->move_springs(s.contacts, p);
    for (Platen &pl : s.platens) {
        ContactStore c = wall_as_pairs(pl.contacts);
        halo_->move_springs(c, p);
        pairs_to_wall(c, pl.contacts);
    }
    x0_.assign(p.x.begin(), p.x.begin() + static_cast<std::ptrdiff_t>(owned_));
    y0_.assign(p.y.begin(), p.y.begin() + static_cast<std::ptrdiff_t>(owned_));
    z0_.assign(p.z.begin(), p.z.begin() + static_cast<std::ptrdiff_t>(owned_));
    owned_ids_.assign(p.id.begin(), p.id.begin() + static_cast<std::ptrdiff_t>(owned_));
    if (layout) { // back to now, the ghosts too
        std::copy(x.begin(), x.end(), p.x.begin());
        std::copy(y.begin(), y.end(), p.y.begin());
        std::copy(z.begin(), z.end(), p.z.begin());
        halo_->refresh(p);
    }
    fast::FastOptions o = options_;
    o.owned = owned_;
    o.skin = skin_;
    o.reorder = false;
    inner_ = fast::make_fast_kernel(s, features_, o);
    if (layout) {
        KernelState lists;
        for (const auto &[name, v] : layout->indices)
            if (name.rfind(inner_prefix, 0) == 0)
                lists.indices[name.substr(inner_prefix.size())] = v;
        for (const auto &[name, v] : layout->reals)
            if (name.rfind(inner_prefix, 0) == 0)
                lists.reals[name.substr(inner_prefix.size())] = v;
        std::string problem;
        try {
            inner_->restore_state(s, lists);
        } catch (const std::invalid_argument &e) {
            problem = std::string("distributed kernel: the saved layout's lists: ") + e.what();
        }
        refuse_layout(comm_, problem);
    }
    ++redistributions_;
}

void DistributedKernel::restore_bond_order(BondStore &b, const std::vector<std::uint32_t> &ids) const {
    std::unordered_map<std::uint32_t, std::size_t> at;
    at.reserve(b.size());
    for (std::size_t k = 0; k < b.size(); ++k)
        at.emplace(b.id[k], k);
    std::vector<std::size_t> order;
    order.reserve(ids.size());
    for (std::uint32_t id : ids) {
        const auto it = at.find(id);
        if (it == at.end())
            break;
        order.push_back(it->second);
        at.erase(it);
    }
    const bool fits = order.size() == ids.size() && at.empty();
    refuse_layout(comm_, fits ? std::string{}
                              : "distributed kernel: the saved layout's bonds are not the ones this rank computes");
    permute(b, order);
}

KernelState DistributedKernel::layout_state(const Scene &s) const {
    KernelState k = inner_->save_state();
    KernelState out;
    for (auto &[name, v] : k.indices)
        out.indices[inner_prefix + name] = std::move(v);
    for (auto &[name, v] : k.reals)
        out.reals[inner_prefix + name] = std::move(v);
    out.indices["owned_ids"].assign(owned_ids_.begin(), owned_ids_.end());
    // the bonds as their breaks left them (each removed by swapping in the last), in the order forces add up
    out.indices["bond_ids"].assign(s.bonds.id.begin(), s.bonds.id.end());
    out.reals["split_x"].assign(x0_.begin(), x0_.end());
    out.reals["split_y"].assign(y0_.begin(), y0_.end());
    out.reals["split_z"].assign(z0_.begin(), z0_.end());
    return out;
}

void DistributedKernel::redistribute(Scene &s) {
    ParticleStore &p = s.particles;
    // the springs in canonical form (touching pairs), judged at the current
    // positions of the ghosts too (their last refresh was a step ago)
    halo_->refresh(p);
    inner_->sync_contacts(s);
    ends_to_ids(s.bonds, p);
    ends_to_ids(s.contacts, p);
    for (Platen &pl : s.platens)
        for (auto &i : pl.contacts.particle)
            i = p.id[i];
    owned_ = halo_->migrate(p, owned_);
    settle(s);
}

bool DistributedKernel::moved_half_skin(const Scene &s) const {
    const ParticleStore &p = s.particles;
    double worst = 0.0; // squared; a NaN position is the stability guard's to report, not a reason to split
    for (std::size_t i = 0; i < owned_; ++i) {
        const double dx = p.x[i] - x0_[i], dy = p.y[i] - y0_[i], dz = p.z[i] - z0_[i];
        const double d2 = dx * dx + dy * dy + dz * dz;
        worst = d2 > worst ? d2 : worst;
    }
    double all = 0.0;
    MPI_Allreduce(&worst, &all, 1, MPI_DOUBLE, MPI_MAX, comm_);
    return std::sqrt(all) > 0.5 * skin_;
}

void DistributedKernel::forces(Scene &s, bool energy) {
    const bool split = moved_half_skin(s); // collective first: every rank agrees
    if (split)
        redistribute(s);
    else
        halo_->refresh(s.particles);
    inner_->compute_forces(s, energy);
    halo_->return_forces(s.particles);
}

LeapfrogResult DistributedKernel::reduce(Scene &s, const LeapfrogSums &sums, std::size_t mark, bool integrated) {
    const std::size_t np = s.platens.size();
    const std::size_t fresh = s.breaks.size() - mark;
    const bool finite = std::isfinite(sums.worst) && std::isfinite(sums.ke2);
    std::vector<double> &b = sums_;
    b.assign(3 * np + 10 + addon_count, 0.0);
    for (std::size_t k = 0; k < np; ++k) {
        const Vec3d f = s.platens[k].force_on_particles;
        b[3 * k] = f.x;
        b[3 * k + 1] = f.y;
        b[3 * k + 2] = f.z;
    }
    double *t = b.data() + 3 * np;
    t[0] = s.totals.bond_strain_energy;
    t[1] = s.totals.contact_strain_energy;
    t[2] = s.totals.viscous_loss;
    t[3] = s.totals.friction_loss;
    t[4] = s.totals.damage_loss;
    t[5] = sums.ke2;
    t[6] = sums.work;
    t[7] = sums.damped;
    t[8] = finite ? 0.0 : 1.0;
    t[9] = static_cast<double>(fresh);
    for (std::size_t a = 0; a < addon_count; ++a)
        t[10 + a] = s.totals.addon_loss[a];
    MPI_Allreduce(MPI_IN_PLACE, b.data(), static_cast<int>(b.size()), MPI_DOUBLE, MPI_SUM, comm_);
    double worst = finite ? sums.worst : std::numeric_limits<double>::infinity();
    MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, comm_);
    for (std::size_t k = 0; k < np; ++k) {
        Platen &pl = s.platens[k];
        pl.force_on_particles = {b[3 * k], b[3 * k + 1], b[3 * k + 2]};
        if (integrated)
            pl.work += dot(pl.force_on_particles, pl.velocity) * s.dt;
    }
    s.totals.bond_strain_energy = t[0];
    s.totals.contact_strain_energy = t[1];
    s.totals.viscous_loss = t[2] + (options_.energy_budget ? t[7] : 0.0); // local damping's loss, as one rank counts it
    s.totals.friction_loss = t[3];
    s.totals.damage_loss = t[4];
    for (std::size_t a = 0; a < addon_count; ++a)
        s.totals.addon_loss[a] = t[10 + a];
    const std::size_t total = static_cast<std::size_t>(t[9]);
    if (total > 0) { // every rank's breaks of this step, in bond id order, into every rank's log
        int size = 1;
        MPI_Comm_size(comm_, &size);
        const int bytes = static_cast<int>(fresh * sizeof(BreakRecord));
        std::vector<int> counts(static_cast<std::size_t>(size)), offsets(counts.size());
        MPI_Allgather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
        int at = 0;
        for (std::size_t r = 0; r < counts.size(); ++r) {
            offsets[r] = at;
            at += counts[r];
        }
        std::vector<BreakRecord> mine(fresh), merged(total);
        for (std::size_t k = 0; k < fresh; ++k)
            mine[k] = s.breaks[mark + k];
        MPI_Allgatherv(mine.data(), bytes, MPI_BYTE, merged.data(), counts.data(), offsets.data(), MPI_BYTE, comm_);
        std::sort(merged.begin(), merged.end(),
                  [](const BreakRecord &x, const BreakRecord &y) { return x.bond < y.bond; });
        s.breaks.replace_since(mark, merged);
    }
    s.totals.breaks_this_step = total;
    LeapfrogResult r;
    r.kinetic_energy = 0.5 * t[5];
    r.external_work = t[6];
    r.max_step_over_radius = t[8] > 0.0 ? std::numeric_limits<double>::quiet_NaN() : worst;
    r.finite = t[8] == 0.0;
    return r;
}

void DistributedKernel::compute_forces(Scene &s, bool energy) {
    const std::size_t mark = s.breaks.size();
    forces(s, energy);
    reduce(s, LeapfrogSums{}, mark, false);
}

StepReport DistributedKernel::step(Scene &s, bool energy) {
    const std::size_t mark = s.breaks.size();
    forces(s, energy);
    // the owned particles, in pieces combined in order (the sums do not depend on the threads)
    ParticleStore &p = s.particles;
    const int pieces = pieces_;
    std::vector<LeapfrogSums> part(static_cast<std::size_t>(pieces));
    const bool rotation = features_.rotation;
    const Vec3d gravity = s.gravity;
    const double dt = s.dt, alpha = s.local_damping;
    const std::size_t n = owned_;
#pragma omp parallel for schedule(static) if (n > 4096)
    for (int c = 0; c < pieces; ++c) {
        const std::size_t i0 = n * static_cast<std::size_t>(c) / static_cast<std::size_t>(pieces);
        const std::size_t i1 = n * static_cast<std::size_t>(c + 1) / static_cast<std::size_t>(pieces);
        if (rotation)
            leapfrog_range<true>(p, i0, i1, gravity, dt, alpha, part[static_cast<std::size_t>(c)]);
        else
            leapfrog_range<false>(p, i0, i1, gravity, dt, alpha, part[static_cast<std::size_t>(c)]);
    }
    LeapfrogSums sums;
    for (const LeapfrogSums &q : part) {
        sums.ke2 += q.ke2;
        sums.work += q.work;
        sums.damped += q.damped;
        if (!(q.worst <= sums.worst))
            sums.worst = q.worst;
    }
    StepReport r;
    r.motion = reduce(s, sums, mark, true);
    r.breaks = s.totals.breaks_this_step;
    s.advance_clock();
    return r;
}

PhaseTimes time_whole_step(Kernel &k, Scene &s) {
    PhaseTimes t;
    const double t0 = omp_get_wtime();
    k.step(s, false);
    t.total = omp_get_wtime() - t0;
    return t;
}

PhaseTimes DistributedKernel::profile_step(Scene &s) {
    return time_whole_step(*this, s);
}

void DistributedKernel::sync_contacts(Scene &s) {
    halo_->refresh(s.particles); // collective: every rank syncs at the same points of the run
    inner_->sync_contacts(s);
}

std::string DistributedKernel::name() const {
    return inner_->name() + " on " + std::to_string(ranks()) + " ranks";
}

void DistributedKernel::gather(Scene &local, Scene &whole, int root) {
    halo_->refresh(local.particles); // the touching test below sees the ghosts where their owners have them now
    inner_->sync_contacts(local);
    ParticleStore &p = local.particles;
    const std::vector<double> particles = gather_checked(comm_, records_of(p, owned_), root);
    BondStore bonds = local.bonds;
    ends_to_ids(bonds, p);
    const std::vector<double> bond_records = gather_checked(comm_, records_of(bonds, bonds.size()), root);
    ContactStore contacts = local.contacts;
    ends_to_ids(contacts, p);
    const std::vector<double> contact_records = gather_checked(comm_, records_of(contacts, contacts.size()), root);
    std::vector<std::vector<double>> walls;
    for (const Platen &pl : local.platens) {
        WallContactStore by_id = pl.contacts;
        for (auto &i : by_id.particle)
            i = p.id[i];
        ContactStore w = wall_as_pairs(by_id);
        walls.push_back(gather_checked(comm_, records_of(w, w.size()), root));
    }
    if (rank_ != root)
        return;
    whole = local;
    whole.particles = ParticleStore{};
    append_records(whole.particles, particles);
    sort_by_id(whole.particles);
    const std::vector<std::uint32_t> index = index_by_id(whole.particles);
    whole.bonds = BondStore{};
    append_records(whole.bonds, bond_records);
    for (std::size_t k = 0; k < whole.bonds.size(); ++k) {
        whole.bonds.i[k] = index[whole.bonds.i[k]];
        whole.bonds.j[k] = index[whole.bonds.j[k]];
    }
    sort_by_id(whole.bonds);
    whole.contacts = ContactStore::like(local.contacts);
    append_records(whole.contacts, contact_records);
    contacts_by_index(whole.contacts, index);
    for (std::size_t k = 0; k < whole.platens.size(); ++k) {
        ContactStore w = ContactStore::like(local.contacts);
        w.history.set_layout(local.platens[k].contacts.history.columns, 0);
        append_records(w, walls[k]);
        contacts_by_index(w, index);
        pairs_to_wall(w, whole.platens[k].contacts);
    }
}

} // namespace aedem
