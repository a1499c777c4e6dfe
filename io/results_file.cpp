#include "io/results_file.hpp"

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
    f.write_text("/parameters/resolved_config", m.resolved_config);
    f.write_text("/parameters/version", m.version);
    f.write_text("/parameters/argv", m.argv);
    f.write_text("/parameters/kernel", m.kernel);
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
    f.write_array("/bonds/tensile_strength", std::vector<double>(b.tensile_strength.begin(), b.tensile_strength.end()), "Pa");
    f.write_array("/bonds/shear_strength", std::vector<double>(b.shear_strength.begin(), b.shear_strength.end()), "Pa");
    f.write_array("/bonds/disk_radius", std::vector<double>(b.disk_radius.begin(), b.disk_radius.end()), "m");
    f.write_array("/bonds/rest_distance", std::vector<double>(b.rest_distance.begin(), b.rest_distance.end()), "m");
}

} // namespace

ResultsFile::ResultsFile(const std::string &path, const RunMetadata &meta, const Scene &scene) : file_(path) {
    write_parameters(file_, meta);
    write_specimen(file_, scene);
    const std::pair<const char *, const char *> names[] = {
        {"strain", "1"}, {"stress_top", "Pa"}, {"stress_bottom", "Pa"}, {"bonds_broken", "1"},
        {"bond_strain_energy", "J"}, {"contact_strain_energy", "J"}, {"kinetic_energy", "J"},
        {"platen_work", "J"}, {"bond_count", "1"}, {"contact_count", "1"}, {"cycle", "1"}, {"loading", "1"}};
    for (const auto &[n, u] : names) add_series(n, u);
    const std::string e = "/events/breaks/";
    b_step_ = H5Column<std::int64_t>(file_, e + "step", "1");
    b_time_ = H5Column<double>(file_, e + "time", "s");
    b_bond_ = H5Column<std::uint32_t>(file_, e + "bond", "1");
    b_i_ = H5Column<std::uint32_t>(file_, e + "i", "1");
    b_j_ = H5Column<std::uint32_t>(file_, e + "j", "1");
    b_x_ = H5Column<double>(file_, e + "x", "m");
    b_y_ = H5Column<double>(file_, e + "y", "m");
    b_z_ = H5Column<double>(file_, e + "z", "m");
    b_mode_ = H5Column<std::uint8_t>(file_, e + "mode", "1");
    file_.set_attribute(e + "mode", "legend", "0 tensile, 1 shear");
    b_sigma_ = H5Column<double>(file_, e + "sigma", "Pa");
    b_tau_ = H5Column<double>(file_, e + "tau", "Pa");
    b_energy_ = H5Column<double>(file_, e + "energy", "J");
    set_status("running");
    file_.flush();
}

void ResultsFile::add_series(const std::string &name, const std::string &unit) {
    const std::string g = "/observables/" + name + "/";
    Series s{H5Column<std::int64_t>(file_, g + "step", "1"), H5Column<double>(file_, g + "time", "s"),
             H5Column<double>(file_, g + "value", unit)};
    series_.emplace(name, std::move(s));
}

void ResultsFile::append(const Observables &o) {
    const std::pair<const char *, double> values[] = {
        {"strain", o.strain}, {"stress_top", o.stress_top}, {"stress_bottom", o.stress_bottom},
        {"bonds_broken", o.bonds_broken}, {"bond_strain_energy", o.bond_strain_energy},
        {"contact_strain_energy", o.contact_strain_energy}, {"kinetic_energy", o.kinetic_energy},
        {"platen_work", o.platen_work}, {"bond_count", o.bond_count}, {"contact_count", o.contact_count},
        {"cycle", o.cycle}, {"loading", o.loading}};
    for (const auto &[n, v] : values) {
        Series &s = series_.at(n);
        s.step.append(o.step);
        s.time.append(o.time);
        s.value.append(v);
    }
}

void ResultsFile::append_breaks(const BreakLog &log) {
    const std::size_t end = log.size();
    if (end == breaks_written_) return;
    const std::size_t n = end - breaks_written_;
    std::vector<std::int64_t> step(n);
    std::vector<double> time(n), x(n), y(n), z(n), sigma(n), tau(n), energy(n);
    std::vector<std::uint32_t> bond(n), i(n), j(n);
    std::vector<std::uint8_t> mode(n);
    for (std::size_t k = 0; k < n; ++k) {
        const BreakRecord &r = log[breaks_written_ + k];
        step[k] = r.step; time[k] = r.time; bond[k] = r.bond; i[k] = r.i; j[k] = r.j;
        x[k] = r.x; y[k] = r.y; z[k] = r.z; mode[k] = static_cast<std::uint8_t>(r.mode);
        sigma[k] = r.sigma; tau[k] = r.tau; energy[k] = r.energy;
    }
    b_step_.append(step.data(), n); b_time_.append(time.data(), n);
    b_bond_.append(bond.data(), n); b_i_.append(i.data(), n); b_j_.append(j.data(), n);
    b_x_.append(x.data(), n); b_y_.append(y.data(), n); b_z_.append(z.data(), n);
    b_mode_.append(mode.data(), n); b_sigma_.append(sigma.data(), n); b_tau_.append(tau.data(), n);
    b_energy_.append(energy.data(), n);
    breaks_written_ = end;
}

void ResultsFile::set_status(const std::string &status) { file_.set_attribute("/", "status", status); }

} // namespace aedem
