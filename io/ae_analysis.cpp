#include "io/ae_analysis.hpp"

#include "ae/moment_tensor.hpp"
#include "core/version.hpp"
#include "io/analysis_parts.hpp"
#include "io/case_config.hpp"
#include "io/csv_reader.hpp"
#include "io/h5_writer.hpp"
#include "io/observable_columns.hpp"
#include "sim/measurements.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>

namespace aedem {

using namespace analysis;

static void stop_if_asked(const AnalysisSettings &s, const std::string &path, const char *where) {
    if (s.cancel && s.cancel->load())
        throw AnalysisInterrupted(
            fmt::format("{}: the AE analysis was stopped {}; the run's data are intact, redo it with: "
                        "aedem analyze {}",
                        path, where, path));
}

namespace {

// The run data the analysis needs, read and checked.
struct RunData {
    ae::BreakCatalog b;
    Series series;
    double density = 0.0, solid = 1.0, mean_diameter = 0.0;
};

RunData read_run_data(const H5File &f) {
    RunData d;
    ae::BreakCatalog &b = d.b;
    Series &series = d.series;
    const std::string br = "/events/breaks/";
    b.time = f.read<double>(br + "time");
    b.x = f.read<double>(br + "x");
    b.y = f.read<double>(br + "y");
    b.z = f.read<double>(br + "z");
    b.energy = f.read<double>(br + "energy");
    b.mode = f.read<std::uint8_t>(br + "mode");
    b.i = f.read<std::uint32_t>(br + "i");
    b.j = f.read<std::uint32_t>(br + "j");
    if (f.exists(br + "force_x")) {
        b.fx = f.read<double>(br + "force_x");
        b.fy = f.read<double>(br + "force_y");
        b.fz = f.read<double>(br + "force_z");
        b.dx = f.read<double>(br + "branch_x");
        b.dy = f.read<double>(br + "branch_y");
        b.dz = f.read<double>(br + "branch_z");
        for (const auto &[name, n] : {std::pair<const char *, std::size_t>{"force_x", b.fx.size()},
                                      {"force_y", b.fy.size()},
                                      {"force_z", b.fz.size()},
                                      {"branch_x", b.dx.size()},
                                      {"branch_y", b.dy.size()},
                                      {"branch_z", b.dz.size()}})
            if (n != b.time.size())
                throw H5Error(fmt::format("{}{} holds {} rows, {}time {}: the break columns must be equally long", br,
                                          name, n, br, b.time.size()));
    }
    for (const auto &[name, n] : {std::pair<const char *, std::size_t>{"x", b.x.size()},
                                  {"y", b.y.size()},
                                  {"z", b.z.size()},
                                  {"energy", b.energy.size()},
                                  {"mode", b.mode.size()},
                                  {"i", b.i.size()},
                                  {"j", b.j.size()}})
        if (n != b.time.size())
            throw H5Error(fmt::format("{}{} holds {} rows, {}time {}: the break columns must be equally long", br, name,
                                      n, br, b.time.size()));
    for (std::size_t k = 0; k < b.time.size(); ++k)
        if (!std::isfinite(b.time[k]) || !std::isfinite(b.energy[k]) || !(b.energy[k] >= 0.0) ||
            !std::isfinite(b.x[k]) || !std::isfinite(b.y[k]) || !std::isfinite(b.z[k]))
            throw H5Error(fmt::format("{}: row {} is not finite (or its energy is negative)", br, k));
    series.time = f.read<double>(observable::strain.time());
    series.strain = f.read<double>(observable::strain.value());
    const std::vector<double> top = f.read<double>(observable::stress_top.value());
    const std::vector<double> bottom = f.read<double>(observable::stress_bottom.value());
    series.stress.resize(top.size());
    for (std::size_t k = 0; k < top.size(); ++k)
        series.stress[k] = 0.5 * (top[k] + bottom[k]);
    if (f.exists(observable::cycle.value())) {
        series.cycle = f.read<double>(observable::cycle.value());
        series.loading = f.read<double>(observable::loading.value());
    }
    if (f.exists(observable::gauge_axial_strain.value())) {
        series.gauge_axial = f.read<double>(observable::gauge_axial_strain.value());
        const std::vector<double> lx = f.read<double>(observable::lateral_strain_x.value());
        const std::vector<double> ly = f.read<double>(observable::lateral_strain_y.value());
        series.volumetric = f.read<double>(observable::volumetric_strain.value());
        series.lateral.resize(std::min(lx.size(), ly.size()));
        for (std::size_t k = 0; k < series.lateral.size(); ++k)
            series.lateral[k] = 0.5 * (lx[k] + ly[k]);
    }
    // the test as the run named it; files written before it was named: from the quantities only that test derives
    const std::string kind = f.exists("/parameters/test_kind") ? f.read_text("/parameters/test_kind") : std::string();
    if (kind == "brazilian" || (kind.empty() && f.exists("/parameters/derived/disc_diameter"))) {
        series.disc_diameter = f.read_scalar("/parameters/derived/disc_diameter");
        series.disc_thickness = f.read_scalar("/parameters/derived/disc_thickness");
        series.loaded_area = f.read_scalar("/parameters/derived/loaded_area");
    }
    series.tension = kind == "direct_tension" || (kind.empty() && f.exists("/parameters/derived/direct_tension") &&
                                                  f.read_scalar("/parameters/derived/direct_tension") != 0.0);
    if (f.exists(observable::confining_stress_x.value())) {
        series.confining_x = f.read<double>(observable::confining_stress_x.value());
        series.confining_y = f.read<double>(observable::confining_stress_y.value());
        series.stage = f.read<double>(observable::stage.value());
        if (!f.exists("/parameters/derived/confining_pressure"))
            throw H5Error(observable::confining_stress_x.group() +
                          " exists but /parameters/derived/confining_pressure does not");
        series.pressure = f.read_scalar("/parameters/derived/confining_pressure");
    }
    std::size_t n = std::min({series.time.size(), series.strain.size(), series.stress.size()});
    if (!series.cycle.empty())
        n = std::min({n, series.cycle.size(), series.loading.size()});
    if (!series.gauge_axial.empty())
        n = std::min({n, series.gauge_axial.size(), series.lateral.size(), series.volumetric.size()});
    if (!series.confining_x.empty())
        n = std::min({n, series.confining_x.size(), series.confining_y.size(), series.stage.size()});
    for (std::vector<double> *v :
         {&series.time, &series.strain, &series.stress, &series.cycle, &series.loading, &series.gauge_axial,
          &series.lateral, &series.volumetric, &series.confining_x, &series.confining_y, &series.stage})
        if (!v->empty())
            v->resize(n);
    if (!series.confining_x.empty()) {
        // the deviator: what a triaxial test's curves, modulus and onset are read on
        series.axial = series.stress;
        for (std::size_t k = 0; k < n; ++k)
            series.stress[k] -= 0.5 * (series.confining_x[k] + series.confining_y[k]);
    }

    // sphere density from the stored specimen (mass / volume of the first sphere)
    const std::vector<double> masses = f.read<double>("/particles/specimen/mass"),
                              radii = f.read<double>("/particles/specimen/radius");
    if (masses.empty() || radii.empty())
        throw H5Error("/particles/specimen/mass and radius must hold the specimen's spheres");
    const double mass0 = masses[0], r0 = radii[0];
    if (!(mass0 > 0.0) || !(r0 > 0.0) || !std::isfinite(mass0) || !std::isfinite(r0))
        throw H5Error(fmt::format(
            "/particles/specimen: the first sphere's mass {} kg and radius {} m must be finite and > 0", mass0, r0));
    d.density = mass0 / (4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0);
    d.solid =
        f.exists("/parameters/derived/solid_fraction") ? f.read_scalar("/parameters/derived/solid_fraction") : 1.0;
    d.mean_diameter = f.read_scalar("/parameters/derived/mean_diameter");
    return d;
}

} // namespace

namespace {

// The first sample of a confined test's axial stage (the series' length if the hydrostatic stage never
// ended); 0 for a test without confinement.
std::size_t axial_stage_start(const Series &series) {
    std::size_t start = 0;
    if (!series.confining_x.empty())
        while (start < series.stress.size() && series.stage[start] < 0.5)
            ++start;
    return start;
}

// `start` from axial_stage_start, `peak` the deviator's peak read from it.
AnalysisSummary::Confinement confinement_summary(const Series &series, std::size_t start, const PeakReading &peak_at) {
    AnalysisSummary::Confinement c;
    if (series.confining_x.empty() || series.stress.empty())
        return c;
    c.present = true;
    c.pressure = series.pressure;
    const std::size_t n = series.stress.size();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (start == n) { // the hydrostatic stage never ended
        c.hydrostatic_end_time = c.peak_axial_stress = c.peak_deviator = c.peak_strain = c.confining_at_peak = nan;
        c.deviation_p95 = c.deviation_max = nan;
        return c;
    }
    c.hydrostatic_end_time = series.time[start];
    const std::size_t peak = peak_at.sample;
    c.peak_deviator = series.stress[peak];
    c.peak_axial_stress = series.axial[peak];
    c.peak_strain = series.strain[peak];
    c.confining_at_peak = 0.5 * (series.confining_x[peak] + series.confining_y[peak]);
    std::vector<double> dev;
    for (std::size_t k = start; k <= peak; ++k)
        for (double v : {series.confining_x[k], series.confining_y[k]})
            dev.push_back(std::abs(v - c.pressure) / c.pressure);
    std::sort(dev.begin(), dev.end());
    c.deviation_max = dev.back();
    c.deviation_p95 = dev[static_cast<std::size_t>(std::floor(0.95 * static_cast<double>(dev.size() - 1)))];
    return c;
}

} // namespace

AnalysisSummary analyze_results_file(const std::string &path, const AnalysisSettings &settings) {
    stop_if_asked(settings, path, "before it began");
    // What is read is checked: a damaged or truncated file is bad input (exit 1) naming the dataset, not an
    // output error and never a read past the end of a column.
    const auto damaged = [&](const H5Error &e) {
        return CaseError(fmt::format("{}: damaged or incomplete results file: {}", path, e.what()));
    };
    std::optional<H5File> opened;
    RunData d;
    try {
        opened.emplace(H5File::open_existing(path));
        d = read_run_data(*opened);
    } catch (const H5Error &e) {
        throw damaged(e);
    }
    H5File &f = *opened;
    const ae::BreakCatalog &b = d.b;
    const Series &series = d.series;
    // A kill during the analysis leaves it half written: the attribute says
    // so, and `aedem analyze` redoes it from the intact run data.
    f.set_attribute("/", "analysis", "running (interrupted if it stays so: rerun aedem analyze)");
    f.flush();
    AnalysisSettings s = settings;
    const double modulus = elastic_modulus(series.strain, series.stress);
    const double density = d.density, solid = d.solid;
    const GaugeReadings gauges = read_gauges(series.strain, series.stress, series.gauge_axial, series.lateral,
                                             series.volumetric, series.tension);
    std::string poisson_source = "given";
    if (!std::isfinite(s.poisson)) {
        const bool measured = gauges.poisson_ratio > 0.0 && gauges.poisson_ratio < 0.5;
        s.poisson = measured ? gauges.poisson_ratio : assumed_poisson_ratio;
        poisson_source = measured ? "measured" : "assumed";
    }
    // model.md §6: Vs = sqrt(G / rho_bulk), G from the measured modulus and the Poisson ratio.
    const double vs = std::sqrt(modulus / (2.0 * (1.0 + s.poisson)) / (density * solid)); // NaN without E
    if (s.lc <= 0.0)
        s.lc = d.mean_diameter;
    if (s.tc <= 0.0)
        s.tc = vs > 0.0 ? s.lc / (0.5 * vs) : 0.0; // no Vs: breaks of one step only (the summary says so)
    ae::EventCatalog events;
    stop_if_asked(s, path, "after reading the break log");
    AnalysisSummary a = analyse(b, series, s, events);
    a.modulus = modulus;
    a.shear_wave_speed = vs;
    a.gauges = gauges;
    a.tension = series.tension;
    // a confined test's peak is the deviator's over the axial stage (over every sample if that never began)
    const std::size_t start = axial_stage_start(series);
    a.peak = read_peak(series.time, series.strain, series.stress, start < series.stress.size() ? start : 0);
    a.confinement = confinement_summary(series, start, a.peak);
    if (std::isfinite(a.peak.stress) && (series.disc_diameter > 0.0 || a.tension)) {
        if (a.tension) {
            a.tensile_strength = a.peak.stress;
            a.tensile_peak_strain = a.peak.strain;
        } else {
            a.brazilian = true;
            a.brazilian_force = a.peak.stress * series.loaded_area;
            a.brazilian_strength =
                2.0 * a.brazilian_force / (std::numbers::pi * series.disc_diameter * series.disc_thickness);
            a.brazilian_strain = a.peak.strain;
        }
    }
    a.poisson_used = s.poisson;
    a.poisson_source = poisson_source;
    stop_if_asked(s, path, "after the event clustering");
    write_analysis(f, a, events, series);
    stop_if_asked(s, path, "after writing the events");
    analyse_moment_tensors(f, a, b, events, s.bin_width);
    stop_if_asked(s, path, "after the moment tensors");
    // model.md §6: the P-wave speed of an isotropic solid from E, nu and the bulk density
    const double vp =
        modulus > 0.0
            ? std::sqrt(modulus * (1.0 - s.poisson) / ((1.0 + s.poisson) * (1.0 - 2.0 * s.poisson)) / (density * solid))
            : 0.0; // no location without a wave speed
    analyse_sensors(f, a, events, vp);
    stop_if_asked(s, path, "after the sensors");
    analyse_kinetic(f, a, events, s.bin_width);
    stop_if_asked(s, path, "after the kinetic magnitudes");
    analyse_magnitude_readings(f, a, events, s.bin_width);
    f.set_attribute("/", "analysis", "complete");
    f.flush();
    write_event_csv((std::filesystem::path(path).parent_path() / "ae_events.csv").string(), events, series,
                    a.magnitude_energy);
    return a;
}

AnalysisSummary analyze_catalogue(const std::string &csv, const std::string &out_dir,
                                  const AnalysisSettings &settings) {
    const CsvTable t = read_csv(csv, {}, {}, ExtraColumns::keep);
    const CatalogueLayout L = map_catalogue_columns(t, settings.magnitude_source);
    using F = CatalogueField;
    const auto value = [&](std::size_t r, F f) { return L[f].scale * t.number(r, L[f].column); };
    const int ce = L[F::energy].column, cs = L[F::strain].column, cst = L[F::stress].column;
    // an energy in a system's own units cannot cross-check magnitudes in eq. 5's joules
    const bool cross_check = L.source == MagnitudeSource::magnitude && ce >= 0 && !L[F::energy].relative;
    const F from = L.source_field;
    ae::BreakCatalog b;
    Series series;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    double difference = 0.0;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        b.time.push_back(value(r, F::time));
        b.x.push_back(value(r, F::x));
        b.y.push_back(value(r, F::y));
        b.z.push_back(value(r, F::z));
        // magnitudes (given, or A_dB / 20) enter the pipeline as eq. 5's energy 10^(1.5 M + 4.8): its magnitudes
        // are then the catalogue's exactly; the energies written are 10^(1.5 M), relative, never joules
        const double m = from == F::amplitude ? value(r, from) / 20.0 : from == F::magnitude ? value(r, from) : nan;
        const double e = from == F::energy ? value(r, from) : std::pow(10.0, 1.5 * m + 4.8);
        const int c = L[from].column;
        if (!(e > 0.0) || !std::isfinite(e))
            throw CsvError(from == F::energy
                               ? fmt::format("{}: energy must be finite and > 0", t.where(r, c))
                               : fmt::format("{}: magnitude {} gives the energy 10^(1.5 M + 4.8) = {} J, outside the "
                                             "range of a double",
                                             t.where(r, c), m, e));
        if (cross_check) { // both: the energy column cross-checks the magnitudes
            const double given = value(r, F::energy);
            if (!(given > 0.0))
                throw CsvError(fmt::format("{}: energy must be finite and > 0", t.where(r, ce)));
            difference = std::max(difference, std::abs(ae::magnitude_from_energy(given) - m));
        }
        if (r > 0 && b.time[r] < b.time[r - 1])
            throw CsvError(fmt::format("{}: times must not decrease", t.where(r, L[F::time].column)));
        b.energy.push_back(e);
        series.time.push_back(b.time.back());
        // a catalogue without strain or stress has none: NaN, never a 0 that reads like a value
        series.strain.push_back(cs >= 0 ? value(r, F::strain) : nan);
        series.stress.push_back(cst >= 0 ? value(r, F::stress) : nan);
    }
    // A laboratory catalogue lists events already: cluster only when asked.
    AnalysisSettings s = settings;
    ae::EventCatalog events;
    AnalysisSummary a = analyse(b, series, s, events);
    a.catalogue = true;
    a.catalogue_strain = cs >= 0;
    a.catalogue_stress = cst >= 0;
    const CatalogueColumn &source = L[from];
    a.magnitude_source = t.header[static_cast<std::size_t>(source.column)];
    a.magnitude_rule = L.source == MagnitudeSource::magnitude   ? "as given"
                       : L.source == MagnitudeSource::amplitude ? "M = A / 20 (A the amplitude in dB)"
                       : source.relative ? fmt::format("eq. 5 of energies in the system's own unit ({}): relative "
                                                       "magnitudes, b unaffected",
                                                       source.unit)
                                         : "eq. 5 of the energy in J";
    if (L.source != MagnitudeSource::energy) {
        a.energy_scale = std::pow(10.0, -4.8);
        a.energy_unit.assign(1, '1'); // (GCC 12 mistakes `= "1"` here for an overlapping copy: -Wrestrict)
        a.energy_meaning = "10^(1.5 M) of the catalogue's magnitudes: relative, not joules";
    } else if (source.relative) {
        a.energy_unit = source.unit;
        a.energy_meaning =
            fmt::format("energies as the catalogue gave them, in the system's own unit ({})", source.unit);
    }
    a.energy_magnitude_difference = cross_check ? difference : nan;
    a.extra_columns = L.kept;
    a.modulus = a.shear_wave_speed = nan;
    namespace fs = std::filesystem;
    if (!fs::is_directory(out_dir))
        throw CaseError(fmt::format("--out {}: the folder does not exist", out_dir));
    const std::string target = (fs::path(out_dir) / "analysis.h5").string();
    if (fs::exists(target) && !settings.overwrite)
        throw CaseError(fmt::format("{}: exists; pass --overwrite to replace it (or --out another folder)", target));
    H5File f(target);
    f.write_text("/parameters/catalogue", csv);
    f.write_text("/parameters/version", version_string);
    f.write_text("/parameters/magnitude_source", a.magnitude_source);
    f.write_text("/parameters/magnitude_rule", a.magnitude_rule);
    write_analysis(f, a, events, series);
    if (cross_check) {
        write_scalar(f, "/catalogue/energy_magnitude_difference", difference, "1");
        f.set_attribute(
            "/catalogue/energy_magnitude_difference", "rule",
            "largest |2/3 (log10 energy - 4.8) - magnitude| over the rows: how far the energy column is from "
            "the magnitudes used");
    }
    for (std::size_t k = 0; k < L.kept.size(); ++k) {
        const std::string &name = L.kept[k];
        std::vector<std::string> cells;
        const int c = t.column(name);
        for (const auto &row : t.rows)
            cells.push_back(row[static_cast<std::size_t>(c)]);
        // an HDF5 name of its own: what is not a letter, digit, '_', '-' or '.' becomes '_', and a
        // name taken already (or a leading '.') gets the column's number
        std::string safe;
        for (char ch : name)
            safe += std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.' ? ch : '_';
        if (safe.empty() || safe[0] == '.' || f.exists("/catalogue/" + safe))
            safe = fmt::format("column_{}_{}", c + 1, safe);
        f.write_text_list("/catalogue/" + safe, cells);
        f.set_attribute("/catalogue/" + safe, "meaning",
                        "a column of the catalogue aedem does not read, kept as given (text)");
        f.set_attribute("/catalogue/" + safe, "column", name);
    }
    return a;
}

} // namespace aedem
