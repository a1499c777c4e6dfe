#include "sim/moment_recorder.hpp"

#include "sim/source_forces.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aedem::ae {

namespace {

// m += sym(f (x) r)
void add_dipole(MomentTensor &m, const Vec3d &f, const Vec3d &r) {
    m[0] += f.x * r.x;
    m[1] += f.y * r.y;
    m[2] += f.z * r.z;
    m[3] += 0.5 * (f.x * r.y + f.y * r.x);
    m[4] += 0.5 * (f.x * r.z + f.z * r.x);
    m[5] += 0.5 * (f.y * r.z + f.z * r.y);
}

bool has(const std::vector<std::uint32_t> &sorted, std::uint32_t id) {
    return std::binary_search(sorted.begin(), sorted.end(), id);
}

void insert_sorted(std::vector<std::uint32_t> &sorted, std::uint32_t id) {
    const auto it = std::lower_bound(sorted.begin(), sorted.end(), id);
    if (it == sorted.end() || *it != id)
        sorted.insert(it, id);
}

} // namespace

void MomentRecorder::Source::add_member(std::uint32_t id, const Vec3d &break_centre, bool fresh) {
    const auto it = std::lower_bound(ids.begin(), ids.end(), id);
    if (it != ids.end() && *it == id)
        return;
    centre.insert(centre.begin() + (it - ids.begin()), break_centre);
    ids.insert(it, id);
    if (fresh)
        insert_sorted(joined, id);
}

const Vec3d &MomentRecorder::Source::centre_of(std::uint32_t id) const {
    return centre[static_cast<std::size_t>(std::lower_bound(ids.begin(), ids.end(), id) - ids.begin())];
}

void MomentRecorder::join(const Scene &s, std::size_t row) {
    const BreakRecord &br = s.breaks[row];
    const Vec3d x{br.x, br.y, br.z};
    const double l2 = settings_.link_distance * settings_.link_distance;
    std::vector<std::size_t> linked;
    for (std::size_t k = 0; k < sources_.size(); ++k) {
        const Source &src = sources_[k];
        for (std::size_t m = 0; m < src.at.size(); ++m)
            if (br.time - src.times[m] <= settings_.link_time && norm2(src.at[m] - x) <= l2) {
                linked.push_back(k);
                break;
            }
    }
    if (linked.empty()) {
        sources_.emplace_back();
        linked.push_back(sources_.size() - 1);
    }
    Source &into = sources_[linked[0]];
    // the later sources merge into the first: a force between members of two of them is internal now
    for (std::size_t q = linked.size(); q-- > 1;) {
        Source &from = sources_[linked[q]];
        for (auto it = from.forces.begin(); it != from.forces.end();) {
            const auto mine = into.forces.find(it->first);
            if (mine != into.forces.end()) {
                add_dipole(into.offset, mine->second.last - mine->second.base, mine->second.lever);
                add_dipole(into.offset, it->second.last - it->second.base, it->second.lever);
                into.forces.erase(mine);
                it = from.forces.erase(it);
            } else {
                ++it;
            }
        }
        into.forces.merge(from.forces);
        for (int c = 0; c < 6; ++c)
            into.offset[static_cast<std::size_t>(c)] += from.offset[static_cast<std::size_t>(c)];
        into.rows.insert(into.rows.end(), from.rows.begin(), from.rows.end());
        into.at.insert(into.at.end(), from.at.begin(), from.at.end());
        into.times.insert(into.times.end(), from.times.begin(), from.times.end());
        for (std::size_t m = 0; m < from.ids.size(); ++m)
            into.add_member(from.ids[m], from.centre[m], has(from.joined, from.ids[m]));
        if (from.peak_m0 > into.peak_m0) {
            into.peak = from.peak;
            into.peak_m0 = from.peak_m0;
            into.peak_time = from.peak_time;
        }
        into.last_break = std::max(into.last_break, from.last_break);
        sources_.erase(sources_.begin() + static_cast<std::ptrdiff_t>(linked[q]));
    }
    into.rows.push_back(row);
    into.at.push_back(x);
    into.times.push_back(br.time);
    into.last_break = std::max(into.last_break, br.time);
    std::vector<std::uint32_t> members{br.i, br.j};
    if (settings_.radius > 0.0) {
        const ParticleStore &p = s.particles;
        const double r2 = settings_.radius * settings_.radius;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (p.motion[i] == static_cast<std::uint8_t>(Motion::free) && norm2(p.position(i) - x) <= r2)
                members.push_back(p.id[i]);
    }
    for (std::uint32_t id : members)
        into.add_member(id, x, true);
}

void MomentRecorder::read(const Scene &s, const ContactStore &ct) {
    const ParticleStore &p = s.particles;
    const auto located = [&](std::uint32_t id) {
        return id < index_of_id_.size() && index_of_id_[id] < p.size() && p.id[index_of_id_[id]] == id;
    };
    std::vector<std::uint8_t> &any = any_, &inside = inside_;
    any.assign(p.size(), 0);
    inside.assign(p.size(), 0);
    for (const Source &src : sources_)
        for (std::uint32_t id : src.ids) {
            if (!located(id))
                index_of_id_ = index_by_id(p);
            if (!located(id))
                throw std::invalid_argument("moment recorder: a source particle id is not in the scene");
            any[index_of_id_[id]] = 1;
        }
    // the bonds and contacts that touch any source, found once for all of them
    std::vector<std::uint32_t> &bonds = bonds_, &contacts = contacts_;
    bonds.clear();
    contacts.clear();
    for (std::size_t b = 0; b < s.bonds.size(); ++b)
        if (any[s.bonds.i[b]] || any[s.bonds.j[b]])
            bonds.push_back(static_cast<std::uint32_t>(b));
    for (std::size_t n = 0; n < ct.size(); ++n)
        if (any[ct.i[n]] || any[ct.j[n]])
            contacts.push_back(static_cast<std::uint32_t>(n));
    std::vector<BoundaryForce> &now = now_;
    for (Source &src : sources_) {
        for (std::uint32_t id : src.ids)
            inside[index_of_id_[id]] = 1;
        boundary_forces(s, ct, inside, now, &bonds, &contacts);
        for (std::uint32_t id : src.ids)
            inside[index_of_id_[id]] = 0;
        // forces between members are internal: what they had added stays
        for (auto it = src.forces.begin(); it != src.forces.end();) {
            const auto a = static_cast<std::uint32_t>(it->first.first >> 32);
            const auto b = static_cast<std::uint32_t>(it->first.first & 0xffffffffu);
            if (has(src.ids, a) && has(src.ids, b)) {
                add_dipole(src.offset, it->second.last - it->second.base, it->second.lever);
                it = src.forces.erase(it);
            } else {
                it->second.last = Vec3d{}; // gone unless read below
                ++it;
            }
        }
        for (const BoundaryForce &f : now) {
            const auto [it, fresh] = src.forces.try_emplace(Key{f.pair, f.kind});
            // a member that joined now starts from its present forces; a contact made later from zero
            if (fresh && has(src.joined, p.id[f.inside]))
                it->second.base = f.force;
            it->second.last = f.force;
            it->second.lever = f.point - src.centre_of(p.id[f.inside]);
        }
        src.joined.clear();
        MomentTensor m = src.offset;
        for (auto it = src.forces.begin(); it != src.forces.end();) {
            add_dipole(m, it->second.last - it->second.base, it->second.lever);
            const bool idle = norm2(it->second.base) == 0.0 && norm2(it->second.last) == 0.0;
            it = idle ? src.forces.erase(it) : std::next(it);
        }
        const double m0 = decompose(m).m0;
        if (m0 > src.peak_m0) {
            src.peak = m;
            src.peak_m0 = m0;
            src.peak_time = s.time;
        }
    }
}

MomentResult MomentRecorder::result(const Source &src) const {
    MomentResult r;
    r.rows = src.rows;
    std::sort(r.rows.begin(), r.rows.end());
    r.tensor = src.peak;
    r.m0 = src.peak_m0;
    r.peak_time = src.peak_time;
    r.particles = static_cast<std::uint32_t>(src.ids.size());
    return r;
}

std::vector<MomentResult> MomentRecorder::update(const Scene &s, std::size_t first, const ContactStore &contacts) {
    const bool reading = reads(s, first);
    for (std::size_t row = first; row < s.breaks.size(); ++row)
        join(s, row);
    std::vector<MomentResult> done;
    if (!reading)
        return done;
    read(s, contacts);
    std::size_t kept = 0;
    for (std::size_t k = 0; k < sources_.size(); ++k) {
        if (s.time - sources_[k].last_break >= settings_.window) {
            done.push_back(result(sources_[k]));
        } else {
            if (kept != k)
                sources_[kept] = std::move(sources_[k]);
            ++kept;
        }
    }
    sources_.resize(kept);
    return done;
}

std::vector<MomentResult> MomentRecorder::finish() {
    std::vector<MomentResult> done;
    for (const Source &src : sources_)
        done.push_back(result(src));
    sources_.clear();
    return done;
}

// Flat arrays: per source 15 reals (peak m0, peak time, last break, offset, peak
// tensor) and 4 counts (breaks, members, members not read yet, forces); per
// break its row, centre and time; per member its break centre; per force its
// pair (two ids), kind and three vectors.
void MomentRecorder::save(std::map<std::string, std::vector<double>> &reals,
                          std::map<std::string, std::vector<std::uint32_t>> &ids) const {
    std::vector<double> src_reals, breaks, forces, centres;
    std::vector<std::uint32_t> counts, members, keys;
    for (const Source &src : sources_) {
        src_reals.insert(src_reals.end(), {src.peak_m0, src.peak_time, src.last_break});
        src_reals.insert(src_reals.end(), src.offset.begin(), src.offset.end());
        src_reals.insert(src_reals.end(), src.peak.begin(), src.peak.end());
        counts.insert(counts.end(),
                      {static_cast<std::uint32_t>(src.rows.size()), static_cast<std::uint32_t>(src.ids.size()),
                       static_cast<std::uint32_t>(src.joined.size()), static_cast<std::uint32_t>(src.forces.size())});
        for (std::size_t m = 0; m < src.rows.size(); ++m)
            breaks.insert(breaks.end(),
                          {static_cast<double>(src.rows[m]), src.at[m].x, src.at[m].y, src.at[m].z, src.times[m]});
        members.insert(members.end(), src.ids.begin(), src.ids.end());
        members.insert(members.end(), src.joined.begin(), src.joined.end());
        for (const Vec3d &c : src.centre)
            centres.insert(centres.end(), {c.x, c.y, c.z});
        for (const auto &[key, f] : src.forces) {
            keys.insert(keys.end(), {static_cast<std::uint32_t>(key.first >> 32),
                                     static_cast<std::uint32_t>(key.first & 0xffffffffu), key.second});
            forces.insert(forces.end(), {f.base.x, f.base.y, f.base.z, f.last.x, f.last.y, f.last.z, f.lever.x,
                                         f.lever.y, f.lever.z});
        }
    }
    reals["moment_sources"] = src_reals;
    reals["moment_breaks"] = breaks;
    reals["moment_forces"] = forces;
    reals["moment_centres"] = centres;
    ids["moment_counts"] = counts;
    ids["moment_members"] = members;
    ids["moment_keys"] = keys;
}

void MomentRecorder::restore(const std::map<std::string, std::vector<double>> &reals,
                             const std::map<std::string, std::vector<std::uint32_t>> &ids) {
    const auto get = [](const auto &m, const char *name) -> const auto & {
        const auto it = m.find(name);
        if (it == m.end())
            throw std::invalid_argument(std::string("moment recorder state: ") + name + " is missing");
        return it->second;
    };
    const auto &src_reals = get(reals, "moment_sources");
    const auto &breaks = get(reals, "moment_breaks");
    const auto &forces = get(reals, "moment_forces");
    const auto &centres = get(reals, "moment_centres");
    const auto &counts = get(ids, "moment_counts");
    const auto &members = get(ids, "moment_members");
    const auto &keys = get(ids, "moment_keys");
    const std::size_t n = counts.size() / 4;
    const auto bad = [] { return std::invalid_argument("moment recorder state: a source is malformed"); };
    if (counts.size() != 4 * n || src_reals.size() != 15 * n)
        throw bad();
    const auto finite = [](const auto &v) {
        return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    if (!finite(src_reals) || !finite(breaks) || !finite(forces) || !finite(centres))
        throw bad();
    sources_.clear();
    std::size_t b = 0, m = 0, f = 0, c = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t nrows = counts[4 * k], nids = counts[4 * k + 1], njoined = counts[4 * k + 2],
                          nforces = counts[4 * k + 3];
        if (nrows == 0 || 5 * (b + nrows) > breaks.size() || m + nids + njoined > members.size() ||
            3 * (c + nids) > centres.size() || 9 * (f + nforces) > forces.size() || 3 * (f + nforces) > keys.size())
            throw bad();
        Source src;
        const double *r = &src_reals[15 * k];
        src.peak_m0 = r[0];
        src.peak_time = r[1];
        src.last_break = r[2];
        std::copy(r + 3, r + 9, src.offset.begin());
        std::copy(r + 9, r + 15, src.peak.begin());
        for (std::size_t q = 0; q < nrows; ++q, ++b) {
            const double *e = &breaks[5 * b];
            if (!(e[0] >= 0.0 && e[0] < 1e15))
                throw bad();
            src.rows.push_back(static_cast<std::uint64_t>(e[0]));
            src.at.push_back({e[1], e[2], e[3]});
            src.times.push_back(e[4]);
        }
        src.ids.assign(members.begin() + static_cast<std::ptrdiff_t>(m),
                       members.begin() + static_cast<std::ptrdiff_t>(m + nids));
        src.joined.assign(members.begin() + static_cast<std::ptrdiff_t>(m + nids),
                          members.begin() + static_cast<std::ptrdiff_t>(m + nids + njoined));
        m += nids + njoined;
        for (std::size_t q = 0; q < nids; ++q, ++c)
            src.centre.push_back({centres[3 * c], centres[3 * c + 1], centres[3 * c + 2]});
        if (!std::is_sorted(src.ids.begin(), src.ids.end()) || !std::is_sorted(src.joined.begin(), src.joined.end()))
            throw bad();
        for (std::size_t q = 0; q < nforces; ++q, ++f) {
            const std::uint32_t *kk = &keys[3 * f];
            const double *v = &forces[9 * f];
            const Key key{(static_cast<std::uint64_t>(kk[0]) << 32) | kk[1], static_cast<std::uint8_t>(kk[2])};
            src.forces[key] = Force{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}};
        }
        sources_.push_back(std::move(src));
    }
    if (5 * b != breaks.size() || m != members.size() || 9 * f != forces.size() || 3 * f != keys.size() ||
        3 * c != centres.size())
        throw bad();
}

} // namespace aedem::ae
