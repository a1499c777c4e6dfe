#include "io/checkpoint.hpp"

#include "io/h5_writer.hpp"

#include "core/cell_grid.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

namespace aedem {

namespace {

template <class V> std::vector<typename V::value_type> plain(const V &v) {
    return {v.begin(), v.end()};
}

template <class T, class V> void load(const H5File &f, const std::string &path, V &out, std::size_t expected) {
    const std::vector<T> data = f.read<T>(path);
    if (data.size() != expected)
        throw H5Error(fmt::format("checkpoint: {} holds {} values, {} expected", path, data.size(), expected));
    out.assign(data.begin(), data.end());
}

template <class T> T single(const H5File &f, const std::string &path) {
    const std::vector<T> v = f.read<T>(path);
    if (v.size() != 1)
        throw H5Error(fmt::format("checkpoint: {} is not a scalar", path));
    return v[0];
}
double scalar(const H5File &f, const std::string &path) {
    return single<double>(f, path);
}
std::int64_t integer(const H5File &f, const std::string &path) {
    return single<std::int64_t>(f, path);
}

std::vector<std::string> lines(const std::string &text) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t end = text.find('\n', start);
        if (end == std::string::npos)
            throw H5Error("checkpoint: a name list does not end with a newline");
        const std::string name = text.substr(start, end - start);
        if (name.empty() || name.find('/') != std::string::npos || name.find('.') == 0)
            throw H5Error("checkpoint: a name list holds an invalid name");
        out.push_back(name);
        start = end + 1;
    }
    return out;
}

void fsync_path(const std::string &path, bool directory) {
    const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd < 0)
        throw H5Error(fmt::format("{}: cannot open to sync", path));
    const int rc = ::fsync(fd);
    ::close(fd);
    if (rc != 0 && !directory)
        throw H5Error(fmt::format("{}: fsync failed", path));
}

void write_scene(H5File &f, const Scene &s) {
    const ParticleStore &p = s.particles;
    p.for_each_named_real(
        [&f](const char *name, const auto &a) { f.write_array(std::string("/particles/") + name, plain(a), ""); });
    f.write_array("/particles/motion", plain(p.motion), "1");
    f.write_array("/particles/id", plain(p.id), "1");
    const BondStore &b = s.bonds;
    b.for_each_named_real(
        [&f](const char *name, const auto &a) { f.write_array(std::string("/bonds/") + name, plain(a), ""); });
    f.write_array("/bonds/i", plain(b.i), "1");
    f.write_array("/bonds/j", plain(b.j), "1");
    f.write_array("/bonds/id", plain(b.id), "1");
    const ContactStore &c = s.contacts;
    f.write_array("/contacts/i", plain(c.i), "1");
    f.write_array("/contacts/j", plain(c.j), "1");
    for (std::size_t h = 0; h < c.history.width(); ++h)
        f.write_array(fmt::format("/contacts/{}", c.history.columns[h].name), plain(c.column(h)),
                      std::string(c.history.columns[h].unit));
    for (std::size_t k = 0; k < s.platens.size(); ++k) {
        const Platen &pl = s.platens[k];
        const std::string g = fmt::format("/platens/{}/", k);
        f.write_array(g + "velocity", std::vector<double>{pl.velocity.x, pl.velocity.y, pl.velocity.z}, "m/s");
        f.write_array(g + "travel", std::vector<double>{pl.travel.x, pl.travel.y, pl.travel.z}, "m");
        f.write_array(g + "force",
                      std::vector<double>{pl.force_on_particles.x, pl.force_on_particles.y, pl.force_on_particles.z},
                      "N");
        f.write_array(g + "work", std::vector<double>{pl.work}, "J");
        f.write_array(g + "contact_particle", plain(pl.contacts.particle), "1");
        const ContactHistory &h = pl.contacts.history;
        for (std::size_t q = 0; q < h.width(); ++q)
            f.write_array(fmt::format("{}contact_{}", g, h.columns[q].name), plain(h.values[q]),
                          std::string(h.columns[q].unit));
    }
    f.write_array("/clock/step", std::vector<std::int64_t>{s.step}, "1");
    f.write_array("/clock/time", std::vector<double>{s.time}, "s");
    f.write_array("/clock/dt", std::vector<double>{s.dt}, "s");
    const std::size_t n = s.breaks.size();
    std::vector<std::int64_t> step(n);
    std::vector<double> time(n), x(n), y(n), z(n), sigma(n), tau(n), energy(n), force(3 * n), branch(3 * n);
    std::vector<std::uint32_t> bond(n), bi(n), bj(n);
    std::vector<std::uint8_t> mode(n);
    for (std::size_t k = 0; k < n; ++k) {
        const BreakRecord &r = s.breaks[k];
        step[k] = r.step;
        time[k] = r.time;
        bond[k] = r.bond;
        bi[k] = r.i;
        bj[k] = r.j;
        x[k] = r.x;
        y[k] = r.y;
        z[k] = r.z;
        mode[k] = static_cast<std::uint8_t>(r.mode);
        sigma[k] = r.sigma;
        tau[k] = r.tau;
        energy[k] = r.energy;
        force[3 * k] = r.force.x;
        force[3 * k + 1] = r.force.y;
        force[3 * k + 2] = r.force.z;
        branch[3 * k] = r.branch.x;
        branch[3 * k + 1] = r.branch.y;
        branch[3 * k + 2] = r.branch.z;
    }
    f.write_array("/breaks/step", step, "1");
    f.write_array("/breaks/time", time, "s");
    f.write_array("/breaks/bond", bond, "1");
    f.write_array("/breaks/i", bi, "1");
    f.write_array("/breaks/j", bj, "1");
    f.write_array("/breaks/x", x, "m");
    f.write_array("/breaks/y", y, "m");
    f.write_array("/breaks/z", z, "m");
    f.write_array("/breaks/mode", mode, "1");
    f.write_array("/breaks/sigma", sigma, "Pa");
    f.write_array("/breaks/tau", tau, "Pa");
    f.write_array("/breaks/energy", energy, "J");
    f.write_array("/breaks/force", force, "N");
    f.write_array("/breaks/branch", branch, "m");
}

// The particles; returns their count.
std::size_t read_particles(const H5File &f, Scene &s) {
    ParticleStore &p = s.particles;
    const std::size_t n = f.read<std::uint32_t>("/particles/id").size();
    if (n != p.size())
        throw H5Error(fmt::format("checkpoint: {} particles, the case builds {}", n, p.size()));
    p.for_each_named_real([&](const char *name, auto &a) { load<double>(f, std::string("/particles/") + name, a, n); });
    load<std::uint8_t>(f, "/particles/motion", p.motion, n);
    load<std::uint32_t>(f, "/particles/id", p.id, n);
    for (std::size_t i = 0; i < n; ++i) {
        const double values[] = {p.x[i],  p.y[i],  p.z[i],  p.vx[i],       p.vy[i],         p.vz[i],
                                 p.wx[i], p.wy[i], p.wz[i], p.fx[i],       p.fy[i],         p.fz[i],
                                 p.tx[i], p.ty[i], p.tz[i], p.inv_mass[i], p.inv_inertia[i]};
        for (double v : values)
            if (!std::isfinite(v))
                throw H5Error("checkpoint: a particle holds a non-finite value");
        if (!(p.radius[i] > 0.0 && std::isfinite(p.radius[i]) && p.mass[i] > 0.0 && std::isfinite(p.mass[i])) ||
            p.motion[i] > 2)
            throw H5Error("checkpoint: a particle has a non-positive radius or mass, or an unknown motion");
    }
    std::vector<char> seen(n, 0);
    for (std::uint32_t id : p.id) {
        if (id >= n || seen[id])
            throw H5Error("checkpoint: /particles/id is not a permutation of 0..N-1");
        seen[id] = 1;
    }
    return n;
}

// The intact bonds; returns the count of breaks the checkpoint holds.
std::size_t read_bonds(const H5File &f, Scene &s, std::size_t n) {
    BondStore &b = s.bonds;
    const std::size_t nb = f.read<std::uint32_t>("/bonds/id").size();
    const std::size_t breaks = f.read<std::int64_t>("/breaks/step").size();
    if (nb + breaks != s.breaks.capacity())
        throw H5Error(
            fmt::format("checkpoint: {} bonds + {} breaks, the case builds {} bonds", nb, breaks, s.breaks.capacity()));
    b.for_each_named_real([&](const char *name, auto &a) { load<double>(f, std::string("/bonds/") + name, a, nb); });
    load<std::uint32_t>(f, "/bonds/i", b.i, nb);
    load<std::uint32_t>(f, "/bonds/j", b.j, nb);
    load<std::uint32_t>(f, "/bonds/id", b.id, nb);
    for (std::size_t k = 0; k < nb; ++k) {
        if (b.i[k] >= n || b.j[k] >= n || b.i[k] == b.j[k] || b.id[k] >= s.breaks.capacity())
            throw H5Error("checkpoint: a bond refers to a particle or id out of range");
        const double values[] = {b.rest_distance[k],
                                 b.disk_radius[k],
                                 b.kn[k],
                                 b.ks[k],
                                 b.k_twist[k],
                                 b.k_bend[k],
                                 b.tensile_strength[k],
                                 b.shear_strength[k],
                                 b.fn[k],
                                 b.fsx[k],
                                 b.fsy[k],
                                 b.fsz[k],
                                 b.mn[k],
                                 b.msx[k],
                                 b.msy[k],
                                 b.msz[k],
                                 b.kappa[k]};
        for (double v : values)
            if (!std::isfinite(v))
                throw H5Error("checkpoint: a bond holds a non-finite value");
    }
    return breaks;
}

void read_contacts(const H5File &f, Scene &s, std::size_t n) {
    ContactStore &c = s.contacts;
    const std::size_t nc = f.read<std::uint32_t>("/contacts/i").size();
    load<std::uint32_t>(f, "/contacts/i", c.i, nc);
    load<std::uint32_t>(f, "/contacts/j", c.j, nc);
    // the case's laws decide the history columns; each must be in the file
    for (std::size_t h = 0; h < c.history.width(); ++h)
        load<double>(f, fmt::format("/contacts/{}", c.history.columns[h].name), c.column(h), nc);
    for (std::size_t k = 0; k < nc; ++k) {
        if (c.i[k] >= n || c.j[k] >= n || c.i[k] >= c.j[k])
            throw H5Error("checkpoint: a contact pair is out of range or unordered");
        for (std::size_t h = 0; h < c.history.width(); ++h)
            if (!std::isfinite(c.column(h)[k]))
                throw H5Error(fmt::format("checkpoint: a contact's {} is non-finite", c.history.columns[h].name));
    }
    set_reach(c, s.particles, s.bonded_rest); // a constant of the case, rebuilt with the scene
}

void read_platens(const H5File &f, Scene &s, std::size_t n) {
    for (std::size_t k = 0; k < s.platens.size(); ++k) {
        Platen &pl = s.platens[k];
        const std::string g = fmt::format("/platens/{}/", k);
        std::vector<double> v;
        load<double>(f, g + "velocity", v, 3);
        pl.velocity = {v[0], v[1], v[2]};
        load<double>(f, g + "travel", v, 3);
        pl.travel = {v[0], v[1], v[2]};
        load<double>(f, g + "force", v, 3);
        pl.force_on_particles = {v[0], v[1], v[2]};
        pl.work = scalar(f, g + "work");
        const double values[] = {pl.velocity.x,
                                 pl.velocity.y,
                                 pl.velocity.z,
                                 pl.travel.x,
                                 pl.travel.y,
                                 pl.travel.z,
                                 pl.force_on_particles.x,
                                 pl.force_on_particles.y,
                                 pl.force_on_particles.z,
                                 pl.work};
        for (double x : values)
            if (!std::isfinite(x))
                throw H5Error("checkpoint: a platen holds a non-finite value");
        const std::size_t m = f.read<std::uint32_t>(g + "contact_particle").size();
        load<std::uint32_t>(f, g + "contact_particle", pl.contacts.particle, m);
        for (std::size_t h = 0; h < pl.contacts.history.width(); ++h)
            load<double>(f, fmt::format("{}contact_{}", g, pl.contacts.history.columns[h].name), pl.contacts.column(h),
                         m);
        for (std::uint32_t q : pl.contacts.particle)
            if (q >= n)
                throw H5Error("checkpoint: a platen contact refers to a particle out of range");
    }
    if (f.exists(fmt::format("/platens/{}", s.platens.size())))
        throw H5Error("checkpoint: more platens than the case builds");
}

void read_breaks(const H5File &f, Scene &s, std::size_t n, std::size_t breaks) {
    std::vector<std::int64_t> step;
    std::vector<double> time, x, y, z, sigma, tau, energy;
    std::vector<std::uint32_t> bond, bi, bj;
    std::vector<std::uint8_t> mode;
    load<std::int64_t>(f, "/breaks/step", step, breaks);
    load<double>(f, "/breaks/time", time, breaks);
    load<std::uint32_t>(f, "/breaks/bond", bond, breaks);
    load<std::uint32_t>(f, "/breaks/i", bi, breaks);
    load<std::uint32_t>(f, "/breaks/j", bj, breaks);
    load<double>(f, "/breaks/x", x, breaks);
    load<double>(f, "/breaks/y", y, breaks);
    load<double>(f, "/breaks/z", z, breaks);
    load<std::uint8_t>(f, "/breaks/mode", mode, breaks);
    load<double>(f, "/breaks/sigma", sigma, breaks);
    load<double>(f, "/breaks/tau", tau, breaks);
    load<double>(f, "/breaks/energy", energy, breaks);
    // checkpoints of earlier versions have no released forces: NaN, and the
    // moment tensors of their breaks' events are NaN
    std::vector<double> force(3 * breaks, std::nan("")), branch(3 * breaks, std::nan(""));
    if (f.exists("/breaks/force")) {
        load<double>(f, "/breaks/force", force, 3 * breaks);
        load<double>(f, "/breaks/branch", branch, 3 * breaks);
    }
    std::vector<BreakRecord> records(breaks);
    for (std::size_t k = 0; k < breaks; ++k) {
        if (bi[k] >= n || bj[k] >= n || mode[k] > 1)
            throw H5Error("checkpoint: a break record is out of range");
        records[k] = BreakRecord{step[k],
                                 time[k],
                                 bond[k],
                                 bi[k],
                                 bj[k],
                                 x[k],
                                 y[k],
                                 z[k],
                                 static_cast<BreakMode>(mode[k]),
                                 sigma[k],
                                 tau[k],
                                 energy[k],
                                 {force[3 * k], force[3 * k + 1], force[3 * k + 2]},
                                 {branch[3 * k], branch[3 * k + 1], branch[3 * k + 2]}};
    }
    s.breaks.restore(records);
}

void read_scene(const H5File &f, Scene &s) {
    const std::size_t n = read_particles(f, s);
    const std::size_t breaks = read_bonds(f, s, n);
    read_contacts(f, s, n);
    read_platens(f, s, n);
    s.step = integer(f, "/clock/step");
    s.time = scalar(f, "/clock/time");
    if (s.step < 0 || !std::isfinite(s.time))
        throw H5Error("checkpoint: the clock is invalid");
    if (scalar(f, "/clock/dt") != s.dt)
        throw H5Error("checkpoint: the time step differs from the case's");
    read_breaks(f, s, n, breaks);
}

} // namespace

namespace {

// Named arrays (a kernel's or a recorder's state) under `group`, with the
// list of names, since HDF5 has no cheap way to enumerate them back.
void write_named_arrays(H5File &f, const std::string &group, const KernelState &k) {
    std::string reals, indices;
    for (const auto &[name, v] : k.reals) {
        reals += name + "\n";
        f.write_array(group + "/reals/" + name, v, "");
    }
    for (const auto &[name, v] : k.indices) {
        indices += name + "\n";
        f.write_array(group + "/indices/" + name, v, "1");
    }
    f.write_text(group + "/real_names", reals);
    f.write_text(group + "/index_names", indices);
}

KernelState read_named_arrays(const H5File &f, const std::string &group) {
    KernelState k;
    for (const std::string &name : lines(f.read_text(group + "/real_names")))
        k.reals[name] = f.read<double>(group + "/reals/" + name);
    for (const std::string &name : lines(f.read_text(group + "/index_names")))
        k.indices[name] = f.read<std::uint32_t>(group + "/indices/" + name);
    return k;
}

// The load protocol's named state (sim/protocols/; each protocol checks its own
// arrays when the run is resumed). Checkpoints written before protocols named
// their state kept the cyclic controller and the confinement under /driver.
KernelState read_protocol_state(const H5File &f) {
    if (f.exists("/protocol/real_names"))
        return read_named_arrays(f, "/protocol");
    KernelState k;
    if (f.exists("/driver/controller"))
        k.reals["controller"] = f.read<double>("/driver/controller");
    if (f.exists("/driver/confinement")) {
        const std::vector<std::int64_t> conf = f.read<std::int64_t>("/driver/confinement");
        k.reals["confinement"] = std::vector<double>(conf.begin(), conf.end());
    }
    return k;
}

} // namespace

void write_checkpoint(const std::string &path, const Scene &scene, const Checkpoint &c) {
    const std::string tmp = path + ".tmp";
    // a failed write leaves the previous checkpoint as it was, and no partial file beside it
    struct RemoveOnFailure {
        const std::string &tmp;
        bool done = false;
        ~RemoveOnFailure() {
            std::error_code ec;
            if (!done)
                std::filesystem::remove(tmp, ec);
        }
    } guard{tmp};
    {
        H5File f(tmp);
        const CheckpointIdentity &id = c.identity;
        f.write_text("/identity/version", id.version);
        f.write_text("/identity/case_path", id.case_path);
        f.write_text("/identity/case_sha256", id.case_sha256);
        f.write_text_list("/identity/overrides", id.overrides);
        f.write_text_list("/identity/inputs", id.inputs);
        f.write_text_list("/identity/input_sha256", id.input_sha256);
        f.write_text("/identity/kernel", id.kernel);
        f.write_array("/identity/threads", std::vector<std::int64_t>{id.threads}, "1");
        f.write_array("/identity/seed", std::vector<std::int64_t>{static_cast<std::int64_t>(id.seed)}, "1");
        f.write_array("/identity/step", std::vector<std::int64_t>{scene.step}, "1");
        f.write_array("/identity/wall_seconds", std::vector<double>{id.wall_seconds}, "s");
        const DriverState &d = c.state;
        f.write_array("/driver/energy", d.energy.values(), "J");
        f.write_array("/driver/next_snapshot", std::vector<std::int64_t>{static_cast<std::int64_t>(d.next_snapshot)},
                      "1");
        std::string names;
        std::vector<std::int64_t> rows, digests;
        for (const auto &[name, mark] : d.columns) {
            names += name + "\n";
            rows.push_back(static_cast<std::int64_t>(mark.rows));
            digests.push_back(static_cast<std::int64_t>(mark.digest)); // the bits, as HDF5 has no unsigned 64 here
        }
        f.write_text("/driver/column_names", names);
        f.write_array("/driver/column_rows", rows, "1");
        f.write_array("/driver/column_digests", digests, "1");
        f.set_attribute("/driver/column_digests", "meaning",
                        "digest of each column's rows (io/row_digest.hpp), bits of a uint64");
        write_scene(f, scene);
        write_named_arrays(f, "/kernel", c.kernel);
        write_named_arrays(f, "/recorder", c.state.recorder);
        write_named_arrays(f, "/protocol", c.state.protocol);
        f.flush();
    }
    fsync_path(tmp, false);
    std::filesystem::rename(tmp, path);
    guard.done = true;
    fsync_path(std::filesystem::path(path).parent_path().empty() ? "."
                                                                 : std::filesystem::path(path).parent_path().string(),
               true);
}

Checkpoint read_checkpoint(const std::string &path, Scene *scene) {
    const H5File f = H5File::open_read_only(path);
    Checkpoint c;
    CheckpointIdentity &id = c.identity;
    id.version = f.read_text("/identity/version");
    id.case_path = f.read_text("/identity/case_path");
    id.case_sha256 = f.read_text("/identity/case_sha256");
    id.overrides = f.read_text_list("/identity/overrides");
    id.inputs = f.read_text_list("/identity/inputs");
    id.input_sha256 = f.read_text_list("/identity/input_sha256");
    if (id.inputs.size() != id.input_sha256.size())
        throw H5Error("checkpoint: /identity/inputs and input_sha256 differ in length");
    id.kernel = f.read_text("/identity/kernel");
    id.threads = integer(f, "/identity/threads");
    if (id.threads < 1 || id.threads > 4096)
        throw H5Error("checkpoint: /identity/threads is out of range");
    id.seed = static_cast<std::uint64_t>(integer(f, "/identity/seed"));
    id.step = integer(f, "/identity/step");
    id.wall_seconds = scalar(f, "/identity/wall_seconds");
    DriverState &d = c.state;
    const std::vector<double> ledger = f.read<double>("/driver/energy");
    // fewer values: written before an add-on's term existed (it was 0)
    if (ledger.size() < EnergyLedger::fixed_terms || ledger.size() > EnergyLedger::fixed_terms + addon_count)
        throw H5Error("checkpoint: /driver is malformed");
    for (double v : ledger)
        if (!std::isfinite(v))
            throw H5Error("checkpoint: /driver/energy is non-finite");
    d.energy = EnergyLedger::from(ledger);
    d.protocol = read_protocol_state(f);
    d.next_snapshot = static_cast<std::uint64_t>(integer(f, "/driver/next_snapshot"));
    const std::string names = f.read_text("/driver/column_names");
    const std::vector<std::int64_t> rows = f.read<std::int64_t>("/driver/column_rows");
    // checkpoints written before digests existed have none: their rows are kept unchecked
    const bool digests_known = f.exists("/driver/column_digests");
    const std::vector<std::int64_t> digests =
        digests_known ? f.read<std::int64_t>("/driver/column_digests") : std::vector<std::int64_t>(rows.size(), 0);
    if (digests.size() != rows.size())
        throw H5Error("checkpoint: /driver/column_* are malformed");
    std::size_t start = 0, k = 0;
    while (start < names.size()) {
        const std::size_t end = names.find('\n', start);
        if (end == std::string::npos || k >= rows.size() || rows[k] < 0)
            throw H5Error("checkpoint: /driver/column_* are malformed");
        d.columns[names.substr(start, end - start)] =
            ColumnMark{static_cast<std::size_t>(rows[k]), static_cast<std::uint64_t>(digests[k]), digests_known};
        ++k;
        start = end + 1;
    }
    if (k != rows.size())
        throw H5Error("checkpoint: /driver/column_* are malformed");
    c.kernel = read_named_arrays(f, "/kernel");
    c.state.recorder = read_named_arrays(f, "/recorder");
    if (scene)
        read_scene(f, *scene);
    return c;
}

} // namespace aedem
