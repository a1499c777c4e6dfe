#include "io/results_file.hpp"

#include "io/observable_columns.hpp"

#include <fmt/format.h>

#include <cmath>

namespace aedem {

namespace {

void write_parameters(H5File &f, const RunMetadata &m) {
    f.ensure_group("/h5md");
    f.set_attribute("/h5md", "version", "1.1");
    f.ensure_group("/h5md/creator");
    f.set_attribute("/h5md/creator", "name", "aedem");
    f.set_attribute("/h5md/creator", "version", m.version);
    f.ensure_group("/h5md/author");
    f.set_attribute("/h5md/author", "name", "aedem user");
    f.write_text("/parameters/case_file", m.case_path);
    f.write_text("/parameters/case_text", m.case_text);
    f.write_text("/parameters/case_sha256", m.case_sha256);
    f.write_text("/parameters/resolved_config", m.resolved_config);
    f.write_text("/parameters/version", m.version);
    f.write_text("/parameters/argv", m.argv);
    f.write_text("/parameters/kernel", m.kernel);
    f.write_text("/parameters/test_kind", m.test_kind);
    std::string warnings;
    for (const std::string &w : m.warnings)
        warnings += w + "\n";
    f.write_text("/parameters/warnings", warnings);
    f.write_array("/parameters/seed", std::vector<std::int64_t>{static_cast<std::int64_t>(m.seed)}, "1");
    f.write_array("/parameters/threads", std::vector<std::int64_t>{m.threads}, "1");
    for (const auto &[name, vu] : m.derived)
        f.write_array("/parameters/derived/" + name, std::vector<double>{vu.first}, vu.second);
}

void write_specimen(H5File &f, const Scene &s) {
    const ParticleStore &p = s.particles;
    std::vector<std::uint32_t> id(p.id.begin(), p.id.end());
    std::vector<double> radius(p.radius.begin(), p.radius.end()), mass(p.mass.begin(), p.mass.end());
    std::vector<double> pos;
    for (std::size_t i = 0; i < p.size(); ++i) {
        pos.push_back(p.x[i]);
        pos.push_back(p.y[i]);
        pos.push_back(p.z[i]);
    }
    std::vector<std::uint8_t> motion(p.motion.begin(), p.motion.end());
    f.write_array("/particles/specimen/id", id, "1");
    f.write_array("/particles/specimen/radius", radius, "m");
    f.write_array("/particles/specimen/mass", mass, "kg");
    f.write_array("/particles/specimen/initial_position", pos, "m", 3);
    f.write_array("/particles/specimen/motion", motion, "1");
    f.set_attribute("/particles/specimen/motion", "legend", "0 free, 1 fixed, 2 driven");
    const BondStore &b = s.bonds;
    std::vector<std::uint32_t> ends, bid(b.id.begin(), b.id.end());
    for (std::size_t k = 0; k < b.size(); ++k) {
        ends.push_back(p.id[b.i[k]]);
        ends.push_back(p.id[b.j[k]]);
    }
    f.write_array("/connectivity/bonds", ends, "1", 2);
    f.set_attribute("/connectivity/bonds", "meaning", "particle ids of each bond, row = bond id");
    f.write_array("/bonds/id", bid, "1");
    f.write_array("/bonds/tensile_strength", std::vector<double>(b.tensile_strength.begin(), b.tensile_strength.end()),
                  "Pa");
    f.write_array("/bonds/shear_strength", std::vector<double>(b.shear_strength.begin(), b.shear_strength.end()), "Pa");
    f.write_array("/bonds/disk_radius", std::vector<double>(b.disk_radius.begin(), b.disk_radius.end()), "m");
    f.write_array("/bonds/rest_distance", std::vector<double>(b.rest_distance.begin(), b.rest_distance.end()), "m");
}

} // namespace

ResultsFile::ResultsFile(const std::string &path, const RunMetadata &meta, const Scene &scene,
                         const OutputContent &content)
    : file_(path), content_(content) {
    write_parameters(file_, meta);
    write_specimen(file_, scene);
    particle_count_ = scene.particles.size();
    bond_count_ = scene.bonds.size() + scene.breaks.size();
    open_columns();
    set_status("running");
    file_.flush();
}

namespace {
H5File rebuilt(const std::string &path, const ColumnMarks &marks) {
    rebuild_cut_back(path, marks);
    return H5File::open_existing(path);
}
} // namespace

ResultsFile::ResultsFile(const std::string &path, const Scene &scene, const OutputContent &content,
                         const ColumnMarks &marks)
    : file_(rebuilt(path, marks)), content_(content), reopen_(&marks) {
    particle_count_ = file_.read<std::uint32_t>("/particles/specimen/id").size();
    bond_count_ = file_.read<std::uint32_t>("/bonds/id").size();
    if (particle_count_ != scene.particles.size())
        throw H5Error(
            fmt::format("{}: holds {} particles, the checkpoint {}", path, particle_count_, scene.particles.size()));
    open_columns();
    for (const auto &[name, mark] : marks)
        if (!registry_.count(name))
            throw H5Error(fmt::format("{}: the checkpoint names {}, which the run does not write", path, name));
    reopen_ = nullptr;
    breaks_written_ = b_step_.size();
    if (content_.enabled) {
        const auto step = file_.read<std::int64_t>("/particles/specimen/position/step");
        const auto time = file_.read<double>("/particles/specimen/position/time");
        const auto strain = file_.read<double>("/particles/specimen/strain/value");
        std::vector<std::uint32_t> count;
        if (content_.contacts)
            count = file_.read<std::uint32_t>("/contacts/count");
        std::size_t offset = 0;
        for (std::size_t k = 0; k < step.size(); ++k) {
            SnapshotEntry e{step[k], time[k], strain[k], offset, content_.contacts ? count.at(k) : 0};
            offset += e.contact_count;
            snapshots_.push_back(e);
        }
    }
    set_status("running (resumed)");
    file_.flush();
}

template <class T>
void ResultsFile::column(H5Column<T> &c, const std::string &path, const std::string &unit,
                         std::vector<std::size_t> row) {
    if (reopen_) {
        const auto it = reopen_->find(path);
        if (it == reopen_->end())
            throw H5Error(fmt::format("the checkpoint does not record the column {}", path));
        c = H5Column<T>::reopen(file_, path, it->second.rows, it->second.digest);
    } else {
        c = H5Column<T>(file_, path, unit, std::move(row));
    }
    registry_[path] = [&c] { return ColumnMark{c.size(), c.digest(), true}; };
}

template <class T>
void ResultsFile::series(Series<T> &s, const std::string &group, const std::string &unit,
                         std::vector<std::size_t> row) {
    column(s.step, group + "/step", "1");
    column(s.time, group + "/time", "s");
    column(s.value, group + "/value", unit, std::move(row));
}

// the recorders' columns are opened in io/results_recorders.cpp
template void ResultsFile::column(H5Column<std::int64_t> &, const std::string &, const std::string &,
                                  std::vector<std::size_t>);
template void ResultsFile::column(H5Column<double> &, const std::string &, const std::string &,
                                  std::vector<std::size_t>);
template void ResultsFile::column(H5Column<std::uint32_t> &, const std::string &, const std::string &,
                                  std::vector<std::size_t>);

void ResultsFile::open_sensor_columns() {
    const std::string g = "/sensors/";
    if (reopen_ && file_.exists(g + "particle")) {
        // the layout was chosen from the scene at the start, not from the restored one
        SensorLayout &l = content_.sensors;
        l.id = file_.read<std::uint32_t>(g + "particle");
        const std::vector<double> xyz = file_.read<double>(g + "position");
        l.position.clear();
        for (std::size_t k = 0; k + 2 < xyz.size(); k += 3)
            l.position.push_back({xyz[k], xyz[k + 1], xyz[k + 2]});
        if (file_.exists(g + "normal")) {
            const std::vector<double> n = file_.read<double>(g + "normal");
            l.normal.clear();
            for (std::size_t k = 0; k + 2 < n.size(); k += 3)
                l.normal.push_back({n[k], n[k + 1], n[k + 2]});
            l.face_start = file_.read<std::uint32_t>(g + "face_start");
            l.face_id = file_.read<std::uint32_t>(g + "face_particle");
        }
    }
    const SensorLayout &l = content_.sensors;
    if (l.id.empty())
        return;
    if (!reopen_) {
        file_.write_array(g + "particle", l.id, "1");
        std::vector<double> xyz;
        for (const Vec3d &x : l.position)
            xyz.insert(xyz.end(), {x.x, x.y, x.z});
        file_.write_array(g + "position", xyz, "m", 3);
        std::vector<double> normal;
        for (const Vec3d &x : l.normal)
            normal.insert(normal.end(), {x.x, x.y, x.z});
        file_.write_array(g + "normal", normal, "1", 3);
        file_.set_attribute(g + "normal", "meaning", "outward unit normal of the lateral face each sensor sits on");
        file_.write_array(g + "face_start", l.face_start, "1");
        file_.write_array(g + "face_particle", l.face_id, "1");
        file_.write_array(g + "face_diameter", std::vector<double>{l.face_diameter}, "m");
        file_.set_attribute(
            g + "face_particle", "meaning",
            "particle ids of sensor k's transducer face: rows face_start[k] to face_start[k + 1] - 1 (surface "
            "particles of its face within face_diameter / 2 in the face's plane)");
        file_.set_attribute(
            g + "particle", "rule",
            "free particles on the lateral faces (outer surface within half a mean radius of the bounding box), "
            "farthest-point order from the middle of the +x face: every prefix is spread out");
        const ae::PickerSettings &pk = content_.picker;
        file_.write_array(g + "picker/sta_samples", std::vector<std::int64_t>{pk.sta}, "1");
        file_.write_array(g + "picker/lta_samples", std::vector<std::int64_t>{pk.lta}, "1");
        file_.write_array(g + "picker/trigger_ratio", std::vector<double>{pk.trigger}, "1");
        file_.write_array(g + "picker/detrigger_ratio", std::vector<double>{pk.detrigger}, "1");
    }
    series(sensor_ke_, g + "kinetic_energy", "J", {l.id.size()});
    series(sensor_vn_, g + "normal_velocity", "m/s", {l.id.size()});
    if (!reopen_)
        file_.set_attribute(
            g + "normal_velocity/value", "meaning",
            "mass-weighted mean velocity of each sensor's face particles along the outward normal (/sensors/normal)");
}

void ResultsFile::append_sensors(std::int64_t step, double time, const std::vector<double> &kinetic_energy,
                                 const std::vector<double> &normal_velocity) {
    sensor_steps_.push_back(step);
    sensor_times_.push_back(time);
    sensor_rows_.insert(sensor_rows_.end(), kinetic_energy.begin(), kinetic_energy.end());
    sensor_vn_rows_.insert(sensor_vn_rows_.end(), normal_velocity.begin(), normal_velocity.end());
}

void ResultsFile::flush() {
    if (!sensor_steps_.empty()) {
        sensor_ke_.step.append(sensor_steps_.data(), sensor_steps_.size());
        sensor_ke_.time.append(sensor_times_.data(), sensor_times_.size());
        sensor_ke_.value.append(sensor_rows_.data(), sensor_steps_.size());
        sensor_vn_.step.append(sensor_steps_.data(), sensor_steps_.size());
        sensor_vn_.time.append(sensor_times_.data(), sensor_times_.size());
        sensor_vn_.value.append(sensor_vn_rows_.data(), sensor_steps_.size());
        sensor_steps_.clear();
        sensor_times_.clear();
        sensor_rows_.clear();
        sensor_vn_rows_.clear();
    }
    file_.flush();
}

void ResultsFile::open_columns() {
    content_.bonds = content_.bonds && bond_count_ > 0; // a granular scene has no bond series
    using When = ObservableColumn::When;
    for (const ObservableColumn *c : observable_columns) {
        const bool wanted = c->when == When::always || (c->when == When::budget && content_.energy_budget) ||
                            (c->when == When::gauges && content_.gauges) ||
                            (c->when == When::confined && content_.confined);
        if (wanted)
            series(observables_[std::string(c->name)], c->group(), std::string(c->unit));
    }
    if (content_.confined && !reopen_)
        file_.set_attribute(observable::stage.value(), "legend", "0 hydrostatic, 1 axial loading");
    const std::string e = "/events/breaks/";
    column(b_step_, e + "step", "1");
    column(b_time_, e + "time", "s");
    column(b_bond_, e + "bond", "1");
    column(b_i_, e + "i", "1");
    column(b_j_, e + "j", "1");
    column(b_x_, e + "x", "m");
    column(b_y_, e + "y", "m");
    column(b_z_, e + "z", "m");
    column(b_mode_, e + "mode", "1");
    if (!reopen_)
        file_.set_attribute(e + "mode", "legend", "0 tensile, 1 shear");
    column(b_sigma_, e + "sigma", "Pa");
    column(b_tau_, e + "tau", "Pa");
    column(b_energy_, e + "energy", "J");
    column(b_fx_, e + "force_x", "N");
    column(b_fy_, e + "force_y", "N");
    column(b_fz_, e + "force_z", "N");
    column(b_dx_, e + "branch_x", "m");
    column(b_dy_, e + "branch_y", "m");
    column(b_dz_, e + "branch_z", "m");
    if (!reopen_) {
        file_.set_attribute(e + "force_x", "meaning",
                            "force the bond exerted on particle j just before it broke (dashpots excluded)");
        file_.set_attribute(e + "branch_x", "meaning", "centre of j minus centre of i at the break");
    }
    open_sensor_columns();
    if (content_.kinetic_magnitude) {
        column(k_row_, "/events/breaks_kinetic/break", "1");
        column(k_energy_, "/events/breaks_kinetic/energy", "J");
        if (!reopen_)
            file_.set_attribute(
                "/events/breaks_kinetic/energy", "definition",
                "Hazzard & Young (2000): largest rise of the summed kinetic energy of the free particles within "
                "ae.kinetic_radius of the break, over ae.kinetic_window after it; rows in the order the watches ended");
    }
    if (content_.dynamic_moments)
        open_moment_columns();
    if (content_.softening)
        open_softening_columns();
    if (!content_.enabled)
        return;
    const std::size_t n = particle_count_, b = bond_count_;
    const std::string ps = "/particles/specimen/";
    series(s_position_, ps + "position", "m", {n, 3});
    series(s_velocity_, ps + "velocity", "m/s", {n, 3});
    series(s_spin_, ps + "angular_velocity", "rad/s", {n, 3});
    series(s_broken_bonds_, ps + "broken_bonds", "1", {n});
    series(s_damage_, ps + "damage", "1", {n});
    series(s_strain_, ps + "strain", "1");
    if (content_.bonds) {
        series(s_bond_fn_, "/bonds/normal_force", "N", {b});
        series(s_bond_fs_, "/bonds/shear_force", "N", {b});
        series(s_bond_damage_, "/bonds/damage", "1", {b});
        series(s_bond_broken_, "/bonds/broken", "1", {b});
    }
    if (content_.contacts) {
        column(c_step_, "/contacts/step", "1");
        column(c_time_, "/contacts/time", "s");
        column(c_count_, "/contacts/count", "1");
        column(c_pairs_, "/contacts/pairs", "1", {2});
        column(c_fn_, "/contacts/normal_force", "N");
        column(c_ft_, "/contacts/tangential_force", "N");
    }
    if (!reopen_) {
        file_.set_attribute(ps + "damage/value", "meaning", "broken bonds / bonds the particle had at the start");
        file_.set_attribute(ps + "strain/value", "meaning", "platen strain of each snapshot");
        if (content_.contacts) {
            file_.set_attribute("/contacts/pairs", "meaning",
                                "particle ids of the touching pairs of every snapshot, concatenated; snapshot k holds "
                                "rows sum(count[:k]) .. sum(count[:k+1])");
            file_.set_attribute("/contacts/normal_force", "meaning",
                                "elastic normal force kn x overlap (dashpot excluded)");
            file_.set_attribute("/contacts/tangential_force", "meaning", "magnitude of the tangential spring force");
        }
        if (content_.bonds) {
            file_.set_attribute("/bonds/normal_force/value", "meaning",
                                "transmitted normal force (1 - D) fn, compression positive; 0 once broken");
            file_.set_attribute("/bonds/shear_force/value", "meaning",
                                "magnitude of the transmitted shear force (1 - D) |fs|");
        }
    }
}

ColumnMarks ResultsFile::marks() const {
    ColumnMarks out;
    for (const auto &[path, mark] : registry_)
        out[path] = mark();
    return out;
}

template <class T>
void ResultsFile::append_frame(Series<T> &s, std::int64_t step, double time, const std::vector<T> &v) {
    s.step.append(step);
    s.time.append(time);
    s.value.append(v.data(), 1);
}

void ResultsFile::append_snapshot(const Scene &scene, double strain) {
    if (!content_.enabled)
        return;
    const ParticleStore &p = scene.particles;
    const std::size_t n = p.size();
    std::vector<std::size_t> index_of(n);
    for (std::size_t i = 0; i < n; ++i)
        index_of[p.id[i]] = i;
    std::vector<double> pos(3 * n), vel(3 * n), spin(3 * n), damage(n);
    for (std::size_t id = 0; id < n; ++id) {
        const std::size_t i = index_of[id];
        pos[3 * id] = p.x[i];
        pos[3 * id + 1] = p.y[i];
        pos[3 * id + 2] = p.z[i];
        vel[3 * id] = p.vx[i];
        vel[3 * id + 1] = p.vy[i];
        vel[3 * id + 2] = p.vz[i];
        spin[3 * id] = p.wx[i];
        spin[3 * id + 1] = p.wy[i];
        spin[3 * id + 2] = p.wz[i];
    }
    std::vector<std::uint32_t> broken(n, 0), live(n, 0);
    for (std::size_t k = 0; k < scene.breaks.size(); ++k) {
        ++broken[scene.breaks[k].i];
        ++broken[scene.breaks[k].j];
    }
    const BondStore &b = scene.bonds;
    for (std::size_t k = 0; k < b.size(); ++k) {
        ++live[p.id[b.i[k]]];
        ++live[p.id[b.j[k]]];
    }
    for (std::size_t id = 0; id < n; ++id)
        damage[id] = broken[id] ? static_cast<double>(broken[id]) / (broken[id] + live[id]) : 0.0;
    const std::int64_t step = scene.step;
    const double time = scene.time;
    append_frame(s_position_, step, time, pos);
    append_frame(s_velocity_, step, time, vel);
    append_frame(s_spin_, step, time, spin);
    append_frame(s_broken_bonds_, step, time, broken);
    append_frame(s_damage_, step, time, damage);
    append_frame(s_strain_, step, time, std::vector<double>{strain});
    if (content_.bonds) {
        // broken bonds have left the store: they stay at zero force, damage 1
        std::vector<double> fn(bond_count_, 0.0), fs(bond_count_, 0.0), d(bond_count_, 1.0);
        std::vector<std::uint8_t> gone(bond_count_, 1);
        for (std::size_t k = 0; k < b.size(); ++k) {
            const std::uint32_t id = b.id[k];
            const double dk = scene.damage.damage(b.kappa[k]);
            fn[id] = (1.0 - dk) * b.fn[k];
            fs[id] = (1.0 - dk) * std::sqrt(b.fsx[k] * b.fsx[k] + b.fsy[k] * b.fsy[k] + b.fsz[k] * b.fsz[k]);
            d[id] = dk;
            gone[id] = 0;
        }
        append_frame(s_bond_fn_, step, time, fn);
        append_frame(s_bond_fs_, step, time, fs);
        append_frame(s_bond_damage_, step, time, d);
        append_frame(s_bond_broken_, step, time, gone);
    }
    SnapshotEntry entry{step, time, strain,
                        snapshots_.empty() ? 0 : snapshots_.back().contact_offset + snapshots_.back().contact_count, 0};
    if (content_.contacts) {
        const ContactStore &c = scene.contacts;
        std::vector<std::uint32_t> pairs;
        std::vector<double> fn, ft;
        for (std::size_t k = 0; k < c.size(); ++k) {
            const std::size_t i = c.i[k], j = c.j[k];
            const double overlap = c.reach[k] - norm(p.position(j) - p.position(i));
            if (overlap <= 0.0)
                continue;
            pairs.push_back(p.id[i]);
            pairs.push_back(p.id[j]);
            fn.push_back(contact_normal_stiffness(scene.material, p.radius[i], p.radius[j]) * overlap);
            const double sx = c.column(0)[k], sy = c.column(1)[k], sz = c.column(2)[k]; // the shear spring
            ft.push_back(std::sqrt(sx * sx + sy * sy + sz * sz));
        }
        entry.contact_count = fn.size();
        c_step_.append(step);
        c_time_.append(time);
        c_count_.append(static_cast<std::uint32_t>(fn.size()));
        c_pairs_.append(pairs.data(), fn.size());
        c_fn_.append(fn.data(), fn.size());
        c_ft_.append(ft.data(), ft.size());
    }
    snapshots_.push_back(entry);
}

void ResultsFile::append(const Observables &o) {
    for (const ObservableColumn *c : observable_columns) {
        const auto it = observables_.find(std::string(c->name));
        if (it == observables_.end())
            continue; // not asked for
        Series<double> &s = it->second;
        s.step.append(o.step);
        s.time.append(o.time);
        s.value.append(c->read(o));
    }
}

void ResultsFile::append_breaks(const BreakLog &log) {
    const std::size_t end = log.size();
    if (end == breaks_written_)
        return;
    const std::size_t n = end - breaks_written_;
    std::vector<std::int64_t> step(n);
    std::vector<double> time(n), x(n), y(n), z(n), sigma(n), tau(n), energy(n), fx(n), fy(n), fz(n), dx(n), dy(n),
        dz(n);
    std::vector<std::uint32_t> bond(n), i(n), j(n);
    std::vector<std::uint8_t> mode(n);
    for (std::size_t k = 0; k < n; ++k) {
        const BreakRecord &r = log[breaks_written_ + k];
        step[k] = r.step;
        time[k] = r.time;
        bond[k] = r.bond;
        i[k] = r.i;
        j[k] = r.j;
        x[k] = r.x;
        y[k] = r.y;
        z[k] = r.z;
        mode[k] = static_cast<std::uint8_t>(r.mode);
        sigma[k] = r.sigma;
        tau[k] = r.tau;
        energy[k] = r.energy;
        fx[k] = r.force.x;
        fy[k] = r.force.y;
        fz[k] = r.force.z;
        dx[k] = r.branch.x;
        dy[k] = r.branch.y;
        dz[k] = r.branch.z;
    }
    b_step_.append(step.data(), n);
    b_time_.append(time.data(), n);
    b_bond_.append(bond.data(), n);
    b_i_.append(i.data(), n);
    b_j_.append(j.data(), n);
    b_x_.append(x.data(), n);
    b_y_.append(y.data(), n);
    b_z_.append(z.data(), n);
    b_mode_.append(mode.data(), n);
    b_sigma_.append(sigma.data(), n);
    b_tau_.append(tau.data(), n);
    b_energy_.append(energy.data(), n);
    b_fx_.append(fx.data(), n);
    b_fy_.append(fy.data(), n);
    b_fz_.append(fz.data(), n);
    b_dx_.append(dx.data(), n);
    b_dy_.append(dy.data(), n);
    b_dz_.append(dz.data(), n);
    breaks_written_ = end;
}

void ResultsFile::set_status(const std::string &status) {
    file_.set_attribute("/", "status", status);
    status_ = status;
}

} // namespace aedem
