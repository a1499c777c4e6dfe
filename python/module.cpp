// aedem._core: the engine for Python. A case, a run stepped in parts through
// the command line's own CaseRun, zero-copy views of the scene, and the AE
// statistics on a script's arrays. The pure-Python package around it
// (python/aedem/__init__.py) adds the run loop with callbacks and results
// reading; everything here is what needs the C++ side.
#include "ae/gutenberg_richter.hpp"
#include "app/case_run.hpp"
#include "app/figures.hpp"
#include "app/run_driver.hpp"
#include "app/stop_signal.hpp"
#include "core/break_log.hpp"
#include "core/version.hpp"
#include "io/ae_analysis.hpp"
#include "io/case_spec.hpp"
#include "io/csv_reader.hpp"
#include "io/h5_writer.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace py = pybind11;
using namespace aedem;

namespace {

// A read-only array over `n` values of the store, kept alive by `owner` (the
// simulation): valid until the next step, which may reorder or shrink it.
template <class T> py::array_t<T> view(const T *data, std::size_t n, py::handle owner) {
    py::array_t<T> a({static_cast<py::ssize_t>(n)}, {static_cast<py::ssize_t>(sizeof(T))}, data, owner);
    a.attr("setflags")(py::arg("write") = false);
    return a;
}

// The store's real array `name` (ParticleStore, BondStore: their named_reals lists).
template <class Store>
py::array named_real(const Store &store, const std::string &name, py::handle owner, const char *what) {
    py::array found;
    store.for_each_named_real([&](const char *n, const auto &a) {
        if (name == n)
            found = view(a.data(), a.size(), owner);
    });
    if (!found)
        throw py::key_error(std::string("no ") + what + " array '" + name + "'");
    return found;
}

template <class Store> std::vector<std::string> names_of(const Store &store, std::vector<std::string> names) {
    store.for_each_named_real([&](const char *n, const auto &) { names.emplace_back(n); });
    return names;
}

py::dtype break_dtype() {
    using R = BreakRecord;
    py::list names, formats, offsets;
    const auto field = [&](const char *name, const char *format, std::size_t offset) {
        names.append(name);
        formats.append(format);
        offsets.append(offset);
    };
    field("step", "<i8", offsetof(R, step));
    field("time", "<f8", offsetof(R, time));
    field("bond", "<u4", offsetof(R, bond));
    field("i", "<u4", offsetof(R, i));
    field("j", "<u4", offsetof(R, j));
    field("x", "<f8", offsetof(R, x));
    field("y", "<f8", offsetof(R, y));
    field("z", "<f8", offsetof(R, z));
    field("mode", "u1", offsetof(R, mode));
    field("sigma", "<f8", offsetof(R, sigma));
    field("tau", "<f8", offsetof(R, tau));
    field("energy", "<f8", offsetof(R, energy));
    field("force", "(3,)<f8", offsetof(R, force));
    field("branch", "(3,)<f8", offsetof(R, branch));
    py::dict d;
    d["names"] = names;
    d["formats"] = formats;
    d["offsets"] = offsets;
    d["itemsize"] = sizeof(R);
    return py::dtype::from_args(d);
}

struct PyCase {
    std::string path; // the file, or "<dict>" for a script's case
    std::string text; // set for a script's case
    std::vector<std::string> sets;

    CaseSpec spec() const { return text.empty() ? CaseSpec::load(path, sets) : CaseSpec::parse(text, path, sets); }
    RunOptions options() const {
        RunOptions o;
        o.case_path = path;
        o.case_text = text;
        o.sets = sets;
        return o;
    }
};

// One run; the run is made lazily so that a Simulation can be described before it is claimed.
// Closing releases the folder but keeps the scene's memory until the object
// goes: a view a script still holds reads stale values, never freed memory.
struct PySimulation {
    std::unique_ptr<CaseRun> run;
    bool closed = false;
    int exit_code = -1;
    CaseRun &s() {
        if (closed)
            throw std::runtime_error("the simulation was closed");
        return *run;
    }
};

const char *end_name(LoopEnd e) {
    switch (e) {
    case LoopEnd::completed:
        return "completed";
    case LoopEnd::instability:
        return "instability";
    case LoopEnd::interrupted:
        return "interrupted";
    case LoopEnd::paused:
        return "paused";
    }
    return "?";
}

py::dict gutenberg_richter_dict(const ae::GutenbergRichter &g) {
    py::dict d;
    d["bin_width"] = g.bin_width;
    d["magnitude"] = py::array(py::cast(g.magnitude));
    d["count"] = py::array(py::cast(g.count));
    d["cumulative"] = py::array(py::cast(g.cumulative));
    d["mc"] = g.mc;
    d["mc_max_curvature"] = g.mc_max_curvature;
    d["mc_goodness_of_fit"] = g.mc_goodness_of_fit;
    d["goodness_of_fit"] = g.goodness_of_fit;
    d["goodness_of_fit_valid"] = g.goodness_of_fit_valid;
    d["events_above_mc"] = g.events_above_mc;
    d["b_mle"] = g.b_mle;
    d["a_mle"] = g.a_mle;
    d["b_mle_shi_bolt_sigma"] = g.b_shi_bolt;
    d["b_mle_bootstrap_low"] = g.b_bootstrap_low;
    d["b_mle_bootstrap_high"] = g.b_bootstrap_high;
    d["b_lsq"] = g.b_lsq;
    d["a_lsq"] = g.a_lsq;
    d["lsq_from"] = g.lsq_from;
    d["lsq_to"] = g.lsq_to;
    d["valid"] = g.valid;
    return d;
}

} // namespace

PYBIND11_MODULE(_core, m) {
    m.doc() = "aedem engine: cases, runs in parts, views of the scene, AE statistics";
    m.attr("__version__") = version_string;
    static py::exception<CaseError> case_error(m, "CaseError", PyExc_ValueError);
    static py::exception<H5Error> output_error(m, "OutputError", PyExc_OSError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p)
                std::rethrow_exception(p);
        } catch (const CaseError &e) {
            case_error(e.what());
        } catch (const CsvError &e) {
            case_error(e.what());
        } catch (const H5Error &e) {
            output_error(e.what());
        }
    });

    py::class_<PyCase>(m, "_Case")
        .def_static("load",
                    [](const std::string &path) {
                        PyCase c{path, {}, {}};
                        (void)c.spec(); // every key checked now, errors naming file:line
                        return c;
                    })
        .def_static("parse",
                    [](const std::string &text, const std::string &label) {
                        PyCase c{label, text, {}};
                        (void)c.spec();
                        return c;
                    })
        .def("set",
             [](PyCase &c, const std::string &key, const std::string &value_toml) {
                 c.sets.push_back(key + "=" + value_toml);
                 try {
                     (void)c.spec();
                 } catch (...) {
                     c.sets.pop_back();
                     throw;
                 }
             })
        .def_readonly("path", &PyCase::path)
        .def_readonly("text", &PyCase::text)
        .def_readonly("overrides", &PyCase::sets)
        .def_property_readonly("name", [](const PyCase &c) { return c.spec().case_.name; })
        .def_property_readonly("resolved_toml", [](const PyCase &c) { return c.spec().config().resolved_toml(); })
        .def("validate", [](const PyCase &c) {
            RunOptions o = c.options();
            CaseReport r;
            {
                py::gil_scoped_release unlocked;
                r = check_case(o, false);
            }
            py::dict d;
            for (const auto &[name, q] : r.derived)
                d[py::str(name)] = py::make_tuple(q.value, q.unit);
            d["dt_error"] = r.dt_error;
            return d;
        });

    py::class_<PySimulation>(m, "_Simulation")
        .def(py::init([](const PyCase &c, const std::string &out, int threads, bool fixed_threads, bool overwrite,
                         bool force, const std::string &python, const std::string &tools, const std::string &argv) {
                 RunOptions o = c.options();
                 o.out_dir = out;
                 o.threads = threads;
                 o.fixed_threads = fixed_threads;
                 o.overwrite = overwrite;
                 o.force = force;
                 o.own_signals = false;
                 o.scripts = ScriptHost{python, tools};
                 o.argv = argv;
                 auto sim = std::make_unique<PySimulation>();
                 py::gil_scoped_release unlocked;
                 ScopedStopHandlers handlers;
                 sim->run = CaseRun::start(o);
                 std::fflush(stdout);
                 if (!sim->run) {
                     clear_stop_request();
                     throw CaseError("stopped before the run began; nothing written");
                 }
                 return sim;
             }),
             py::arg("case"), py::arg("out"), py::arg("threads"), py::arg("fixed_threads"), py::arg("overwrite"),
             py::arg("force"), py::arg("python"), py::arg("tools"), py::arg("argv"))
        .def_static("_resume",
                    [](const std::string &folder, int threads, bool fixed_threads, const std::string &python,
                       const std::string &tools) {
                        auto sim = std::make_unique<PySimulation>();
                        py::gil_scoped_release unlocked;
                        ScopedStopHandlers handlers;
                        sim->run = CaseRun::resume(folder, threads, fixed_threads, false, ScriptHost{python, tools});
                        return sim;
                    })
        // Steps; returns (how it ended, whether a stop signal ended it). The
        // signals are aedem's while it steps (a stop writes a checkpoint), the
        // host's again after.
        .def("advance",
             [](PySimulation &sim, std::int64_t steps, double strain, double time) {
                 AdvanceLimits limits;
                 if (steps >= 0)
                     limits.steps = steps;
                 limits.strain = strain;
                 limits.time = time;
                 LoopEnd end;
                 bool signalled = false;
                 {
                     py::gil_scoped_release unlocked;
                     ScopedStopHandlers handlers;
                     end = sim.s().advance(limits);
                     std::fflush(stdout);
                     signalled = stop_requested();
                     clear_stop_request();
                 }
                 return py::make_tuple(end_name(end), signalled);
             })
        .def("finish",
             [](PySimulation &sim) {
                 bool signalled = false;
                 {
                     py::gil_scoped_release unlocked;
                     ScopedStopHandlers handlers;
                     sim.exit_code = sim.s().finish();
                     std::fflush(stdout);
                     signalled = stop_requested();
                     clear_stop_request();
                 }
                 return py::make_tuple(sim.exit_code, signalled);
             })
        .def("interrupt",
             [](PySimulation &sim) {
                 py::gil_scoped_release unlocked;
                 sim.s().interrupt();
             })
        .def("close",
             [](PySimulation &sim) {
                 if (sim.closed)
                     return;
                 sim.run->release();
                 sim.closed = true;
             })
        .def_property_readonly("closed", [](const PySimulation &sim) { return sim.closed; })
        .def_property_readonly("ended", [](PySimulation &sim) { return sim.s().ended(); })
        .def_property_readonly("exit_code", [](const PySimulation &sim) { return sim.exit_code; })
        .def_property_readonly("folder", [](PySimulation &sim) { return sim.s().folder(); })
        .def_property_readonly("kernel", [](PySimulation &sim) { return sim.s().kernel_name(); })
        .def_property_readonly("step", [](PySimulation &sim) { return sim.s().scene().step; })
        .def_property_readonly("time", [](PySimulation &sim) { return sim.s().scene().time; })
        .def_property_readonly("dt", [](PySimulation &sim) { return sim.s().scene().dt; })
        .def_property_readonly("strain", [](PySimulation &sim) { return sim.s().strain(); })
        .def_property_readonly("steps_to_end", [](PySimulation &sim) { return sim.s().steps_to_end(); })
        .def_property_readonly("breaks_count", [](PySimulation &sim) { return sim.s().scene().breaks.size(); })
        .def("platen_names",
             [](PySimulation &sim) {
                 std::vector<std::string> names;
                 for (const Platen &p : sim.s().scene().platens)
                     names.push_back(p.name);
                 return names;
             })
        .def("platen_velocity",
             [](PySimulation &sim, std::size_t k) {
                 const Vec3d v = sim.s().scene().platens.at(k).velocity;
                 return py::make_tuple(v.x, v.y, v.z);
             })
        .def("set_platen_velocity",
             [](PySimulation &sim, std::size_t k, double x, double y, double z) {
                 sim.s().scene().platens.at(k).velocity = Vec3d{x, y, z};
             })
        .def("platen_force",
             [](PySimulation &sim, std::size_t k) {
                 const Vec3d f = sim.s().scene().platens.at(k).force_on_particles;
                 return py::make_tuple(f.x, f.y, f.z);
             })
        .def_property_readonly("top_platen", [](PySimulation &sim) { return sim.s().frame().top; })
        .def_property_readonly("bottom_platen", [](PySimulation &sim) { return sim.s().frame().bottom; })
        .def("particle_array",
             [](py::object self, const std::string &name) -> py::array {
                 PySimulation &sim = self.cast<PySimulation &>();
                 const ParticleStore &p = sim.s().scene().particles;
                 if (name == "id")
                     return view(p.id.data(), p.size(), self);
                 if (name == "motion")
                     return view(p.motion.data(), p.size(), self);
                 return named_real(p, name, self, "particle");
             })
        .def("particle_names",
             [](PySimulation &sim) {
                 return names_of(sim.s().scene().particles, {"id", "motion"});
             })
        .def("bond_array",
             [](py::object self, const std::string &name) -> py::array {
                 PySimulation &sim = self.cast<PySimulation &>();
                 const BondStore &b = sim.s().scene().bonds;
                 if (name == "id")
                     return view(b.id.data(), b.size(), self);
                 if (name == "i")
                     return view(b.i.data(), b.size(), self);
                 if (name == "j")
                     return view(b.j.data(), b.size(), self);
                 return named_real(b, name, self, "bond");
             })
        .def("bond_names",
             [](PySimulation &sim) {
                 return names_of(sim.s().scene().bonds, {"id", "i", "j"});
             })
        // the damage law's D of each bond's history kappa (a new array)
        .def("bond_damage",
             [](PySimulation &sim) {
                 const Scene &s = sim.s().scene();
                 py::array_t<double> d(static_cast<py::ssize_t>(s.bonds.size()));
                 auto w = d.mutable_unchecked<1>();
                 for (std::size_t k = 0; k < s.bonds.size(); ++k)
                     w(static_cast<py::ssize_t>(k)) = s.damage.damage(s.bonds.kappa[k]);
                 return d;
             })
        .def("breaks", [](py::object self) {
            PySimulation &sim = self.cast<PySimulation &>();
            const BreakLog &log = sim.s().scene().breaks;
            const std::size_t n = log.size();
            const void *data = n ? static_cast<const void *>(&log[0]) : nullptr;
            py::array a(break_dtype(), {static_cast<py::ssize_t>(n)}, {static_cast<py::ssize_t>(sizeof(BreakRecord))},
                        data, self);
            a.attr("setflags")(py::arg("write") = false);
            return a;
        });

    m.def(
        "gutenberg_richter",
        [](const std::vector<double> &magnitudes, double bin_width, int bootstrap, std::uint64_t seed) {
            ae::GutenbergRichter g;
            {
                py::gil_scoped_release unlocked;
                g = ae::gutenberg_richter(magnitudes, bin_width, bootstrap, seed);
            }
            return gutenberg_richter_dict(g);
        },
        py::arg("magnitudes"), py::arg("bin_width") = 0.1, py::arg("bootstrap") = 1000, py::arg("seed") = 1);

    m.def("analyze_catalogue", [](const std::string &csv, const std::string &out, double lc, double tc,
                                  double onset_fraction, bool overwrite) {
        AnalysisSettings settings;
        settings.lc = lc;
        settings.tc = tc;
        settings.onset_fraction = onset_fraction;
        settings.overwrite = overwrite;
        py::gil_scoped_release unlocked;
        (void)create_out_folder(out);
        const AnalysisSummary summary = analyze_catalogue(csv, out, settings);
        (void)summary;
    });
    m.def("scripts_folder", [] { return scripts_folder(); });
}
