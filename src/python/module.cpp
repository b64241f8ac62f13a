// pistongap._core: the compiled half of the Python package (python/pistongap, docs/python.md).
// It holds no physics of its own: cases load through io::load_case*, film solves and runs go
// through film::FilmSolver and sim::Simulation, files through the same writers as the CLI
// (app/api.hpp), and every quantity's name and unit come from the output table
// (sim/outputs.hpp). The GIL is released while C++ computes; callbacks take it back.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "app/api.hpp"
#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "io/fields.hpp"
#include "io/loader.hpp"
#include "io/pose.hpp"
#include "io/schema.hpp"
#include "pistongap/version.hpp"
#include "sim/outputs.hpp"
#include "sim/recorder.hpp"
#include "sim/simulation.hpp"
#include "study/runner.hpp"

namespace py = pybind11;

namespace pg::python {

namespace {

// A loaded, checked case: immutable, shared by every film solve and run made from it.
struct CaseHandle {
  std::shared_ptr<const io::LoadedCase> loaded;
  const io::Case& value() const { return loaded->value; }
};

const char* origin_name(io::Origin o) {
  switch (o) {
    case io::Origin::kFile:
      return "file";
    case io::Origin::kOverride:
      return "override";
    case io::Origin::kDefault:
      return "default";
    case io::Origin::kDerived:
      return "derived";
  }
  return "";
}

CaseHandle checked(io::LoadedCase&& loaded) {
  app::check_case(loaded.value);
  return CaseHandle{std::make_shared<const io::LoadedCase>(std::move(loaded))};
}

// Every resolved key: its value in SI (a float, int, str or list), SI unit, display text
// (the case file's unit) and where it came from.
py::dict case_values(const CaseHandle& h) {
  py::dict out;
  const io::Case& c = h.value();
  for (const auto& f : io::case_schema()) {
    const auto v = f.get(c);
    if (!v) continue;
    py::dict entry;
    std::string display;
    switch (f.kind) {
      case io::Kind::kQuantity:
        entry["value"] = v->number;
        entry["unit"] = units::si_symbol(f.dimension);
        display = units::format(v->number, f.unit, f.dimension);
        break;
      case io::Kind::kNumber:
        entry["value"] = v->number;
        entry["unit"] = "1";
        display = fmt::format("{:.6g}", v->number);
        break;
      case io::Kind::kInteger:
        entry["value"] = v->integer;
        entry["unit"] = "1";
        display = fmt::format("{}", v->integer);
        break;
      case io::Kind::kChoice:
      case io::Kind::kString:
      case io::Kind::kPath:
        entry["value"] = v->text;
        entry["unit"] = "";
        display = v->text;
        break;
      case io::Kind::kQuantityList:
      case io::Kind::kVector3: {
        entry["value"] = v->list;
        entry["unit"] = units::si_symbol(f.dimension);
        display = "[";
        for (std::size_t i = 0; i < v->list.size(); ++i) {
          if (i > 0) display += ", ";
          display += units::format(v->list[i], f.unit, f.dimension);
        }
        display += "]";
        break;
      }
    }
    entry["display"] = display;
    const auto it = h.loaded->origin.find(f.key);
    entry["origin"] = it == h.loaded->origin.end() ? "" : origin_name(it->second);
    out[py::str(f.key)] = entry;
  }
  return out;
}

py::list case_schema() {
  py::list out;
  for (const auto& f : io::case_schema()) {
    py::dict d;
    d["key"] = f.key;
    d["unit"] = f.unit;
    d["si_unit"] = (f.kind == io::Kind::kQuantity || f.kind == io::Kind::kQuantityList ||
                    f.kind == io::Kind::kVector3)
                       ? units::si_symbol(f.dimension)
                       : std::string();
    d["required"] = f.presence == io::Presence::kRequired;
    d["default"] = f.default_toml;
    d["example"] = f.example;
    d["choices"] = f.choices;
    d["doc"] = f.doc;
    out.append(d);
  }
  return out;
}

py::list derived(const CaseHandle& h) {
  py::list out;
  for (const auto& d : app::derived_quantities(h.value())) {
    py::list values;
    for (const auto& [key, vu] : d.values) values.append(py::make_tuple(key, vu.first, vu.second));
    out.append(py::make_tuple(d.label, d.text, values));
  }
  return out;
}

py::array_t<double> to_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<double> to_grid(const std::vector<double>& v, int rows, int cols) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  if (!v.empty()) std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// The fields of a film solve as numpy arrays: node coordinates theta [n_theta], zeta
// [n_rows], and each field [n_rows, n_theta].
py::dict fields_dict(const film::FilmFields& f) {
  py::dict d;
  d["theta"] = to_array(f.theta);
  d["zeta"] = to_array(f.zeta);
  d["h"] = to_grid(f.h, f.n_rows, f.n_theta);
  d["p"] = to_grid(f.p, f.n_rows, f.n_theta);
  d["p_contact"] = to_grid(f.p_contact, f.n_rows, f.n_theta);
  d["cavitated"] = to_grid(f.cavitated, f.n_rows, f.n_theta);
  if (!f.delta_bore.empty()) d["delta_bore"] = to_grid(f.delta_bore, f.n_rows, f.n_theta);
  if (!f.delta_piston.empty()) d["delta_piston"] = to_grid(f.delta_piston, f.n_rows, f.n_theta);
  return d;
}

// With elastic.model = "finite_element", the operators the case needs, built by the
// pistongap-solid helper if the cache lacks them. The helper reads a case file: the
// resolved case, written to a temporary file.
void ensure_operators(const io::Case& c, bool quiet) {
  if (c.elastic.model != io::ElasticModel::kFiniteElement) return;
  char name[] = "/tmp/pistongap-case-XXXXXX";
  const int fd = ::mkstemp(name);
  if (fd < 0) throw SolverError("cannot create a temporary case file in /tmp");
  ::close(fd);
  const std::filesystem::path tmp(name);
  try {
    io::write_text_atomically(tmp, io::resolved_case_toml(c));
    app::ensure_elastic_operators(tmp.string(), {}, c, quiet);
  } catch (...) {
    std::filesystem::remove(tmp);
    throw;
  }
  std::filesystem::remove(tmp);
}

std::pair<std::string, py::dict> film_solution(const film::FilmSolver& solver,
                                               const film::FilmState& state,
                                               const film::FilmLoads& loads, double wall) {
  return {app::film_results_json(solver, state, loads, wall).dump(), fields_dict(solver.fields())};
}

std::pair<std::string, py::dict> solve_film(const CaseHandle& h, const std::string& pose_toml,
                                            const std::string& pose_name) {
  const io::Pose pose = io::read_pose_text(pose_toml, pose_name);
  std::optional<film::FilmSolver> solver;
  film::FilmState state;
  double wall = 0;
  {
    py::gil_scoped_release release;
    ensure_operators(h.value(), true);
    solver.emplace(h.value());
    state = app::film_state_for_pose(*solver, pose, pose_name);
    const auto t0 = std::chrono::steady_clock::now();
    (void)solver->solve(state);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return film_solution(*solver, state, solver->loads(), wall);
}

// A finished (or stopped) run: its result, and what re-solves its snapshots.
struct RunHandle {
  CaseHandle case_handle;
  sim::RunResult result;
  std::shared_ptr<const film::FilmModel> film_model;
  std::string summary;  // summary.json's text (with the snapshot list when a folder was written)
  std::string folder;   // the result folder written ("" = none)

  py::dict columns() const {
    py::dict d;
    for (const auto& q : sim::output_quantities()) {
      if (!(q.uses & sim::kTimeSeries)) continue;
      py::array_t<double> a(static_cast<py::ssize_t>(result.samples.size()));
      double* out = a.mutable_data();
      for (std::size_t k = 0; k < result.samples.size(); ++k) out[k] = q.value(result.samples[k]);
      d[py::str(std::string(q.name))] = a;
    }
    return d;
  }

  std::pair<std::string, py::dict> snapshot(std::size_t k) const {
    if (k >= result.samples.size()) {
      throw py::index_error(fmt::format("sample {} of {}", k, result.samples.size()));
    }
    std::optional<film::FilmSolver> solver;
    double wall = 0;
    {
      py::gil_scoped_release release;
      solver.emplace(film_model);
      const auto t0 = std::chrono::steady_clock::now();
      (void)solver->solve(result.samples[k].film);
      wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return film_solution(*solver, result.samples[k].film, solver->loads(), wall);
  }
};

// Runs revolutions until periodic with the GIL released. `progress(p)` is called with the
// GIL at every sample; `stop()` likewise, and a truthy string it returns stops the run
// ("interrupted", with that reason). SIGINT in the main thread (KeyboardInterrupt) stops it
// too. An exception raised by a callback stops the run and is raised again afterwards.
std::unique_ptr<RunHandle> run(const CaseHandle& h, const py::object& progress,
                               const py::object& stop, const std::string& out_dir, bool overwrite,
                               const std::string& case_path, const std::string& command_line,
                               bool quiet) {
  auto handle = std::make_unique<RunHandle>();
  handle->case_handle = h;
  const io::Case& c = h.value();
  std::optional<io::ResultFolder> folder;
  if (!out_dir.empty()) {
    folder.emplace(out_dir, io::ResultFolderOptions{"out", overwrite, "summary.json",
                                                    sim::estimated_run_folder_bytes(c)});
  }
  std::optional<py::error_already_set> callback_error;
  bool interrupted = false;
  const bool has_progress = !progress.is_none();
  const bool has_stop = !stop.is_none();
  {
    py::gil_scoped_release release;
    ensure_operators(c, quiet);
    sim::Simulation simulation(c);
    handle->film_model = simulation.film_model();
    auto on_progress = [&](const sim::Progress& p) {
      if (!has_progress || callback_error) return;
      py::gil_scoped_acquire gil;
      try {
        progress(p);
      } catch (py::error_already_set& e) {
        callback_error.emplace(std::move(e));
      }
    };
    auto ask_stop = [&]() -> std::string {
      py::gil_scoped_acquire gil;
      if (callback_error) return "a Python callback raised an exception";
      if (PyErr_CheckSignals() != 0) {
        py::error_already_set e;
        if (e.matches(PyExc_KeyboardInterrupt)) {
          interrupted = true;
          return "interrupted by KeyboardInterrupt (SIGINT)";
        }
        callback_error.emplace(std::move(e));
        return "a signal handler raised an exception";
      }
      if (has_stop) {
        try {
          const py::object answer = stop();
          if (py::bool_(answer)) {
            return py::isinstance<py::str>(answer) ? answer.cast<std::string>()
                                                   : std::string("stopped by the stop callback");
          }
        } catch (py::error_already_set& e) {
          callback_error.emplace(std::move(e));
          return "the stop callback raised an exception";
        }
      }
      return "";
    };
    handle->result = simulation.run(on_progress, ask_stop);
    const sim::RunInfo info{case_path, command_line};
    if (folder) {
      handle->summary =
          app::commit_run_folder(*folder, c, handle->result, handle->film_model, info).dump();
      handle->folder = folder->target().string();
    } else {
      handle->summary = sim::run_summary(c, handle->result, info).dump();
    }
  }
  if (callback_error && !interrupted) throw std::move(*callback_error);
  return handle;
}

py::list quantities() {
  py::list out;
  for (const auto& q : sim::output_quantities()) {
    py::list uses;
    const std::pair<unsigned, const char*> flags[] = {
        {sim::kTimeSeries, "timeseries"}, {sim::kFilmResult, "film_result"},
        {sim::kFilmState, "film_state"},  {sim::kIndexMin, "index_min"},
        {sim::kIndexMean, "index_mean"},  {sim::kIndexMax, "index_max"}};
    for (const auto& [bit, name] : flags) {
      if (q.uses & bit) uses.append(name);
    }
    out.append(
        py::make_tuple(std::string(q.name), std::string(q.unit), std::string(q.description), uses));
  }
  return out;
}

}  // namespace

}  // namespace pg::python

PYBIND11_MODULE(_core, m) {
  using namespace pg::python;
  namespace io = pg::io;
  m.doc() = "pistongap's compiled core (use the pistongap package, docs/python.md).";
  m.attr("version") = pg::kVersion;
  m.attr("commit") = pg::kGitCommit;

  // C++ errors become the package's exceptions (python/pistongap/errors.py), which parse
  // the keys out of the message.
  // pybind11's translator type takes the pointer by value.
  // NOLINTNEXTLINE(performance-unnecessary-value-param)
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pg::InputError& e) {
      const py::object cls = py::module_::import("pistongap.errors").attr("InputError");
      PyErr_SetObject(cls.ptr(), py::str(e.what()).ptr());
    } catch (const pg::SolverError& e) {
      const py::object cls = py::module_::import("pistongap.errors").attr("SolverError");
      PyErr_SetObject(cls.ptr(), py::str(e.what()).ptr());
    }
  });

  py::class_<CaseHandle>(m, "Case")
      .def_property_readonly("name", [](const CaseHandle& h) { return h.value().name; })
      .def_property_readonly("source", [](const CaseHandle& h) { return h.value().source_path; })
      .def("values", &case_values)
      .def("derived", &derived)
      .def("toml", [](const CaseHandle& h) { return io::resolved_case_toml(h.value()); })
      .def("hash", [](const CaseHandle& h) { return io::case_hash(h.value()); });

  m.def(
      "load_case_file",
      [](const std::string& path, const std::vector<std::string>& overrides) {
        return checked(io::load_case(path, overrides));
      },
      py::arg("path"), py::arg("overrides"));
  m.def(
      "load_case_text",
      [](const std::string& text, const std::string& source, const std::string& base_dir,
         const std::vector<std::string>& overrides) {
        return checked(io::load_case_text(text, source, base_dir, overrides));
      },
      py::arg("text"), py::arg("source"), py::arg("base_dir"), py::arg("overrides"));
  m.def("case_schema", &case_schema);
  m.def("solve_film", &solve_film, py::arg("case"), py::arg("pose_toml"), py::arg("pose_name"));

  py::class_<pg::sim::Progress>(m, "Progress")
      .def_readonly("coarse_start", &pg::sim::Progress::coarse_start)
      .def_readonly("revolution", &pg::sim::Progress::revolution)
      .def_readonly("max_revolutions", &pg::sim::Progress::max_revolutions)
      .def_readonly("shaft_angle_deg", &pg::sim::Progress::shaft_angle_deg)
      .def_readonly("elapsed_s", &pg::sim::Progress::elapsed_s)
      .def_readonly("last_change", &pg::sim::Progress::last_change)
      .def_readonly("message", &pg::sim::Progress::message)
      .def("__repr__", [](const pg::sim::Progress& p) {
        return fmt::format("Progress(revolution={}/{}, shaft_angle_deg={:.1f}, elapsed_s={:.2f})",
                           p.revolution, p.max_revolutions, p.shaft_angle_deg, p.elapsed_s);
      });

  py::class_<RunHandle>(m, "Run")
      .def_property_readonly("status",
                             [](const RunHandle& r) { return pg::to_string(r.result.status); })
      .def_property_readonly("failure", [](const RunHandle& r) { return r.result.failure; })
      .def_property_readonly("revolutions", [](const RunHandle& r) { return r.result.revolutions; })
      .def_property_readonly("wall_time_s", [](const RunHandle& r) { return r.result.wall_time_s; })
      .def_property_readonly("summary", [](const RunHandle& r) { return r.summary; })
      .def_property_readonly("folder", [](const RunHandle& r) { return r.folder; })
      .def_property_readonly("samples", [](const RunHandle& r) { return r.result.samples.size(); })
      .def_property_readonly("case", [](const RunHandle& r) { return r.case_handle; })
      .def("columns", &RunHandle::columns)
      .def("snapshot", &RunHandle::snapshot, py::arg("index"));

  m.def("run", &run, py::arg("case"), py::arg("progress"), py::arg("stop"), py::arg("out"),
        py::arg("overwrite"), py::arg("case_path"), py::arg("command_line"), py::arg("quiet"));
  m.def("quantities", &quantities);
  m.def("index_row", [](const std::string& summary) {
    return pg::study::index_row_from_summary(nlohmann::ordered_json::parse(summary)).dump();
  });
  m.def("parse_quantity", [](const std::string& text) {
    try {
      const pg::units::Quantity q = pg::units::parse_quantity(text);
      return py::make_tuple(q.value_si, pg::units::si_symbol(q.dimension), q.has_unit);
    } catch (const std::invalid_argument& e) {
      throw pg::InputError(fmt::format("{:?}: {}", text, e.what()));
    }
  });
}
