#include "mpi/mirrored_kernel.hpp"
#include "mpi/gather.hpp"
#include "mpi/kernel_state_records.hpp"
#include "mpi/refuse.hpp"

#include <climits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>

namespace aedem {

namespace {
constexpr std::size_t motion_fields = 10; // id, x, v, w
}

MirroredKernel::MirroredKernel(MPI_Comm comm, Scene &whole, const fast::FastOptions &options,
                               const fast::Features &features, const KernelState *saved, int root)
    : comm_(comm), root_(root) {
    MPI_Comm_rank(comm_, &rank_);
    int size = 1;
    MPI_Comm_size(comm_, &size);
    std::optional<DomainDecomposition> given;
    std::optional<KernelState> layout;
    if (saved) {
        const auto it = saved->reals.find("decomposition");
        if (it != saved->reals.end() && !it->second.empty() && it->second[0] == static_cast<double>(size))
            given = DomainDecomposition::from_values(it->second);
        const auto states = saved->reals.find("rank_states");
        const auto sizes = saved->indices.find("rank_state_sizes");
        if (given && states != saved->reals.end() && sizes != saved->indices.end()) {
            // the same checkpoint on every rank: each reaches the same verdict on its shape
            const std::vector<std::uint32_t> &n = sizes->second;
            if (n.size() != static_cast<std::size_t>(size) ||
                std::accumulate(n.begin(), n.end(), std::size_t{0}) != states->second.size())
                throw std::invalid_argument("mirrored kernel: the saved ranks' states do not match their sizes");
            const double *first = states->second.data() + std::accumulate(n.begin(), n.begin() + rank_, std::size_t{0});
            std::string problem;
            try {
                layout = unpack_state(first, first + n[static_cast<std::size_t>(rank_)]);
            } catch (const std::invalid_argument &e) {
                problem = e.what();
            }
            refuse_anywhere(comm_, problem, "mirrored kernel: another rank's saved state is malformed");
        }
    }
    if (motion_fields * whole.particles.size() > static_cast<std::size_t>(INT_MAX))
        throw std::length_error("mirrored kernel: " + std::to_string(whole.particles.size()) +
                                " particles are more than one MPI message gathers");
    kernel_ = std::make_unique<DistributedKernel>(comm_, whole, local_, options, features, given ? &*given : nullptr,
                                                  layout ? &*layout : nullptr);
    index_ = index_by_id(whole.particles);
}

void MirroredKernel::push_controls(const Scene &whole) {
    for (std::size_t k = 0; k < whole.platens.size(); ++k) {
        local_.platens[k].velocity = whole.platens[k].velocity;
        local_.platens[k].friction = whole.platens[k].friction;
    }
}

void MirroredKernel::pull_results(Scene &whole, std::size_t mark) {
    for (std::size_t k = 0; k < whole.platens.size(); ++k) {
        Platen &to = whole.platens[k];
        const Platen &from = local_.platens[k];
        to.force_on_particles = from.force_on_particles;
        to.work = from.work;
        to.travel = from.travel;
    }
    whole.totals = local_.totals;
    whole.step = local_.step;
    whole.time = local_.time;
    if (local_.breaks.size() > mark) {
        std::vector<BreakRecord> fresh;
        for (std::size_t k = mark; k < local_.breaks.size(); ++k)
            fresh.push_back(local_.breaks[k]);
        whole.breaks.replace_since(mark, fresh);
    }
    if (!read_after_step(mark))
        return;
    // every particle's motion on the root
    const ParticleStore &p = local_.particles;
    const std::size_t n = kernel_->owned();
    send_.resize(motion_fields * n);
    for (std::size_t i = 0; i < n; ++i) {
        double *v = send_.data() + motion_fields * i;
        v[0] = p.id[i];
        v[1] = p.x[i];
        v[2] = p.y[i];
        v[3] = p.z[i];
        v[4] = p.vx[i];
        v[5] = p.vy[i];
        v[6] = p.vz[i];
        v[7] = p.wx[i];
        v[8] = p.wy[i];
        v[9] = p.wz[i];
    }
    gather_doubles(comm_, send_, root_, recv_, counts_, offsets_);
    if (rank_ != root_)
        return;
    ParticleStore &q = whole.particles;
    for (std::size_t at = 0; at + motion_fields <= recv_.size(); at += motion_fields) {
        const double *v = recv_.data() + at;
        const std::size_t i = index_[static_cast<std::uint32_t>(v[0])];
        q.x[i] = v[1];
        q.y[i] = v[2];
        q.z[i] = v[3];
        q.vx[i] = v[4];
        q.vy[i] = v[5];
        q.vz[i] = v[6];
        q.wx[i] = v[7];
        q.wy[i] = v[8];
        q.wz[i] = v[9];
    }
}

bool MirroredKernel::read_after_step(std::size_t mark) const {
    if (!reads_known_)
        return true;
    const std::int64_t step = local_.step;
    const ParticleReads &r = reads_;
    if (r.sensor_interval > 0 && step % r.sensor_interval == 0)
        return true;
    if (r.kinetic_interval > 0) {
        if (local_.breaks.size() > mark)
            return true; // the recorder gathers the particles around each new break
        // a watch is read every interval while its break is younger than the window, and once more when it closes
        const std::size_t n = local_.breaks.size();
        if (n > 0 && step % r.kinetic_interval == 0 &&
            local_.breaks[n - 1].time + r.kinetic_window + static_cast<double>(r.kinetic_interval) * local_.dt >=
                local_.time)
            return true;
    }
    return false;
}

void MirroredKernel::compute_forces(Scene &whole, bool energy) {
    const std::size_t mark = local_.breaks.size();
    push_controls(whole);
    kernel_->compute_forces(local_, energy);
    pull_results(whole, mark);
}

StepReport MirroredKernel::step(Scene &whole, bool energy) {
    const std::size_t mark = local_.breaks.size();
    if (whole.breaks.size() != mark || whole.step != local_.step)
        throw std::logic_error("mirrored kernel: the mirror and the ranks' scenes have come apart");
    push_controls(whole);
    const StepReport r = kernel_->step(local_, energy);
    pull_results(whole, mark);
    return r;
}

PhaseTimes MirroredKernel::profile_step(Scene &whole) {
    return time_whole_step(*this, whole);
}

void MirroredKernel::sync_contacts(Scene &whole) {
    Scene gathered;
    kernel_->gather(local_, gathered, root_);
    if (rank_ != root_)
        return;
    whole.particles = std::move(gathered.particles);
    whole.bonds = std::move(gathered.bonds);
    whole.contacts = std::move(gathered.contacts);
    for (std::size_t k = 0; k < whole.platens.size(); ++k)
        whole.platens[k].contacts = gathered.platens[k].contacts;
    index_ = index_by_id(whole.particles);
}

void MirroredKernel::capture_state() {
    std::vector<double> mine;
    pack_state(kernel_->layout_state(local_), mine);
    rank_states_ = gather_checked(comm_, mine, root_, &rank_state_sizes_);
    captured_step_ = local_.step;
}

KernelState MirroredKernel::save_state() const {
    if (rank_ == root_ && captured_step_ != local_.step)
        throw std::logic_error("mirrored kernel: save_state without capture_state at this step");
    KernelState k;
    const fast::Features &f = kernel_->features();
    k.indices["features"] = fast::feature_record(f);
    k.indices["ranks"] = {static_cast<std::uint32_t>(kernel_->ranks())};
    k.reals["decomposition"] = kernel_->decomposition().to_values();
    k.reals["rank_states"] = rank_states_;
    k.indices["rank_state_sizes"].assign(rank_state_sizes_.begin(), rank_state_sizes_.end());
    return k;
}

} // namespace aedem
