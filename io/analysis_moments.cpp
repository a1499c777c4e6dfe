#include "io/analysis_parts.hpp"

#include "ae/moment_tensor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace aedem::analysis {

namespace {

// The events' tensors decomposed, under /events/ae/<name><suffix>; the source
// types counted into `types` (events whose tensor is finite).
std::vector<double> write_tensors(H5File &f, const std::vector<ae::MomentTensor> &tensor, const std::string &suffix,
                                  const std::string &rule, std::array<std::size_t, 4> &types) {
    std::vector<double> flat, m0, mw, iso, clvd, dc, t_axis, b_axis, p_axis, eigen, finite;
    std::vector<std::uint8_t> type;
    types = {};
    for (const ae::MomentTensor &m : tensor) {
        const ae::SourceDecomposition d = ae::decompose(m);
        flat.insert(flat.end(), m.begin(), m.end());
        m0.push_back(d.m0);
        mw.push_back(d.mw);
        iso.push_back(d.iso);
        clvd.push_back(d.clvd);
        dc.push_back(d.dc);
        t_axis.insert(t_axis.end(), {d.t_axis.x, d.t_axis.y, d.t_axis.z});
        b_axis.insert(b_axis.end(), {d.b_axis.x, d.b_axis.y, d.b_axis.z});
        p_axis.insert(p_axis.end(), {d.p_axis.x, d.p_axis.y, d.p_axis.z});
        eigen.insert(eigen.end(), d.eigenvalue.begin(), d.eigenvalue.end());
        type.push_back(static_cast<std::uint8_t>(d.type));
        if (std::isfinite(d.mw) && std::isfinite(d.dc)) {
            finite.push_back(d.mw);
            ++types[static_cast<std::size_t>(d.type)];
        }
    }
    const std::string e = "/events/ae/";
    const auto name = [&](const char *n) { return e + n + suffix; };
    f.write_array(name("moment_tensor"), flat, "N m", 6);
    f.set_attribute(name("moment_tensor"), "components", "xx, yy, zz, xy, xz, yz");
    f.set_attribute(name("moment_tensor"), "rule", rule);
    f.write_array(name("m0"), m0, "N m");
    f.set_attribute(name("m0"), "rule", "|M_ISO| + |M_CLVD| + M_DC (Vavrycuk 2015)");
    f.write_array(name("mw"), mw, "1");
    f.set_attribute(name("mw"), "rule", "Hanks & Kanamori: 2/3 (log10 M0 - 9.1), M0 in N m");
    f.write_array(name("iso"), iso, "%");
    f.write_array(name("clvd"), clvd, "%");
    f.write_array(name("dc"), dc, "%");
    f.set_attribute(name("iso"), "rule",
                    "Vavrycuk (2015): 100 M_ISO / M0, signed (opening positive); |iso| + |clvd| + dc = 100");
    f.write_array(name("eigenvalues"), eigen, "N m", 3);
    f.set_attribute(name("eigenvalues"), "order", "descending");
    f.write_array(name("t_axis"), t_axis, "1", 3);
    f.write_array(name("b_axis"), b_axis, "1", 3);
    f.write_array(name("p_axis"), p_axis, "1", 3);
    f.set_attribute(name("t_axis"), "meaning",
                    "unit eigenvector of the largest eigenvalue (tension axis), largest component positive");
    f.write_array(name("source_type"), type, "1");
    f.set_attribute(name("source_type"), "legend", ae::source_type_legend());
    f.set_attribute(name("source_type"), "rule",
                    "Ohtsu (1991): dc >= 60 % shear, dc <= 40 % tensile (closing when iso < 0), mixed between");
    return finite;
}

const char *static_rule = "sum over the event's breaks of -sym(F (x) d): F the force the bond exerted on j just before "
                          "it broke, d = x_j - x_i (the force dipole the break removes, applied at the sphere "
                          "centres; bond moments and the redistribution of the neighbouring forces are not part of it)";

// Per event the sum of the tensors of the recorder's sources whose first break is in it (NaN: none).
std::vector<ae::MomentTensor> dynamic_tensors(H5File &f, const ae::EventCatalog &events) {
    const std::string g = "/events/sources/";
    const std::vector<std::int64_t> first = f.read<std::int64_t>(g + "first_break");
    const std::vector<double> flat = f.read<double>(g + "moment_tensor");
    if (flat.size() != 6 * first.size())
        throw H5Error(g + "moment_tensor: not 6 components per source");
    const double nan = std::nan("");
    std::vector<ae::MomentTensor> tensor(events.events.size(), {nan, nan, nan, nan, nan, nan});
    for (std::size_t k = 0; k < first.size(); ++k) {
        if (first[k] < 0 || static_cast<std::size_t>(first[k]) >= events.event_of_break.size())
            throw H5Error(fmt::format("{}first_break: row {} is not in the break log", g, first[k]));
        const std::int64_t e = events.event_of_break[static_cast<std::size_t>(first[k])];
        if (e < 0)
            continue;
        ae::MomentTensor &t = tensor[static_cast<std::size_t>(e)];
        if (std::isnan(t[0]))
            t = {};
        for (std::size_t c = 0; c < 6; ++c)
            t[c] += flat[6 * k + c];
    }
    return tensor;
}

} // namespace

// Moment tensors: per event the static sum of its breaks' force dipoles
// (ae/moment_tensor.hpp) under /events/ae/*_static, and the main datasets from
// the recorder's dynamic tensors where the run recorded them, else the static
// ones; Mw and its own Gutenberg-Richter fit from the main ones.
void analyse_moment_tensors(H5File &f, AnalysisSummary &a, const ae::BreakCatalog &b, const ae::EventCatalog &events,
                            double bin_width) {
    if (b.fx.size() != b.size())
        return;
    const std::size_t ne = events.events.size();
    std::vector<ae::MomentTensor> tensor(ne, ae::MomentTensor{});
    for (std::size_t k = 0; k < b.size(); ++k) {
        const std::int64_t e = events.event_of_break[k];
        if (e < 0)
            continue;
        ae::accumulate(tensor[static_cast<std::size_t>(e)],
                       ae::break_moment_tensor({b.fx[k], b.fy[k], b.fz[k]}, {b.dx[k], b.dy[k], b.dz[k]}));
    }
    std::vector<double> finite = write_tensors(f, tensor, "_static", static_rule, a.source_types_static);
    a.dynamic_moments = f.exists("/events/sources/first_break");
    if (a.dynamic_moments)
        finite = write_tensors(f, dynamic_tensors(f, events), "",
                               "dynamic (Hazzard & Young 2002): the sum of the event's sources' tensors at their "
                               "largest scalar moment (/events/sources)",
                               a.source_types);
    else
        finite = write_tensors(f, tensor, "", std::string("static, as moment_tensor_static: ") + static_rule,
                               a.source_types);
    a.moment_tensors = true;
    a.gr_mw = ae::gutenberg_richter(finite, bin_width);
    a.mw_min = finite.empty() ? std::nan("") : *std::min_element(finite.begin(), finite.end());
    a.mw_max = finite.empty() ? std::nan("") : *std::max_element(finite.begin(), finite.end());
    write_gutenberg_richter(f, a.gr_mw, "/analysis/gutenberg_richter_mw/",
                            a.dynamic_moments ? "moment magnitudes of the dynamic tensors: /events/ae/mw"
                                              : "moment magnitudes of the static tensors: /events/ae/mw");
    const std::string st = "/analysis/source_types/";
    std::vector<std::int64_t> counts(a.source_types.begin(), a.source_types.end());
    f.write_array(st + "count", counts, "1");
    f.set_attribute(st + "count", "legend", ae::source_type_legend());
    std::vector<std::int64_t> counts_static(a.source_types_static.begin(), a.source_types_static.end());
    f.write_array(st + "count_static", counts_static, "1");
    f.set_attribute(st + "count_static", "legend", ae::source_type_legend());
}

// Kinetic-energy magnitudes: an event's kinetic energy is the largest rise
// recorded after any of its breaks.
void analyse_kinetic(H5File &f, AnalysisSummary &a, const ae::EventCatalog &events, double bin_width) {
    if (!f.exists("/events/breaks_kinetic/energy"))
        return;
    const std::vector<std::int64_t> row = f.read<std::int64_t>("/events/breaks_kinetic/break");
    const std::vector<double> energy = f.read<double>("/events/breaks_kinetic/energy");
    std::vector<double> ek(events.events.size(), 0.0);
    for (std::size_t q = 0; q < std::min(row.size(), energy.size()); ++q) {
        if (row[q] < 0 || static_cast<std::size_t>(row[q]) >= events.event_of_break.size())
            continue;
        const std::int64_t e = events.event_of_break[static_cast<std::size_t>(row[q])];
        ek[static_cast<std::size_t>(e)] = std::max(ek[static_cast<std::size_t>(e)], energy[q]);
    }
    std::vector<double> magnitude, positive;
    for (double e : ek) {
        magnitude.push_back(e > 0.0 ? ae::magnitude_from_energy(e) : std::nan(""));
        if (e > 0.0)
            positive.push_back(magnitude.back());
    }
    f.write_array("/events/ae/kinetic_energy", ek, "J");
    f.write_array("/events/ae/magnitude_kinetic", magnitude, "1");
    f.set_attribute(
        "/events/ae/magnitude_kinetic", "definition",
        "eq. 5 with E = the event's kinetic energy (Hazzard & Young 2000: the largest rise of the kinetic energy "
        "of the particles around any of its breaks, /events/breaks_kinetic); NaN where the energy did not rise");
    a.kinetic = true;
    a.gr_kinetic = ae::gutenberg_richter(positive, bin_width);
    write_gutenberg_richter(f, a.gr_kinetic, "/analysis/gutenberg_richter_kinetic/",
                            "kinetic-energy magnitudes: /events/ae/magnitude_kinetic (Hazzard & Young)");
}

// The event catalogue as CSV, for spreadsheets and other codes.
void write_event_csv(const std::string &path, const ae::EventCatalog &events, const Series &series,
                     ae::MagnitudeEnergy magnitude_energy) {
    std::ofstream out(path);
    out << "id,start_time_s,end_time_s,start_strain,break_count,particle_count,x_m,y_m,z_m,energy_J,energy_max_J,"
           "tensile,shear,magnitude\n";
    for (const ae::AeEvent &e : events.events)
        out << fmt::format("{},{:.9g},{:.9g},{:.9g},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{:.6f}\n", e.id,
                           e.start_time, e.end_time, ae::interpolate(series.time, series.strain, e.start_time),
                           e.break_count, e.particle_count, e.x, e.y, e.z, e.energy, e.energy_max, e.tensile, e.shear,
                           ae::magnitude_from_energy(ae::magnitude_energy(e, magnitude_energy)));
    if (!out)
        throw H5Error(fmt::format("{}: could not be written", path));
}

} // namespace aedem::analysis
