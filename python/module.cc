// The compiled half of the Python module `gaitproof` (docs/python.md): the public C++ API
// (include/gaitproof/gaitproof.h) bound with pybind11. Episodes run with the GIL released; the
// results come back as columns (one Python list per field of the `gaitproof export` line,
// one entry per episode), which python/gaitproof/__init__.py turns into data frames.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstddef>
#include <cmath>
#include <exception>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gaitproof/gaitproof.h"

namespace py = pybind11;
namespace api = gaitproof::api;

namespace {

// ---- scenarios: Python objects (python/gaitproof/__init__.py Scenario, Fault, Push) ----

const char* ProfileName(api::PushProfile p) { return p == api::PushProfile::kHalfSine ? "half_sine" : "rect"; }

api::PushProfile ProfileOf(const std::string& name, const std::string& where) {
  if (name == "rect") return api::PushProfile::kRectangular;
  if (name == "half_sine") return api::PushProfile::kHalfSine;
  throw api::InputError(where + ".profile: expected 'rect' or 'half_sine', got '" + name + "'");
}

double Number(const py::handle& v, const std::string& where) {
  try {
    return v.cast<double>();
  } catch (const py::cast_error&) {
    throw api::InputError(where + ": expected a number, got " + std::string(py::str(py::type::of(v).attr("__name__"))));
  }
}

api::PushOccurrence PushFrom(const py::handle& p, const std::string& where) {
  api::PushOccurrence o;
  const py::object force = p.attr("force");
  if (!py::isinstance<py::sequence>(force) || py::len(force) != 3)
    throw api::InputError(where + ".force: expected three numbers (x, y, z) [N]");
  const py::sequence f = force.cast<py::sequence>();
  o.force_N = {Number(f[0], where + ".force[0]"), Number(f[1], where + ".force[1]"), Number(f[2], where + ".force[2]")};
  o.duration_s = Number(p.attr("pulse_s"), where + ".pulse_s");
  o.profile = ProfileOf(py::str(p.attr("profile")), where);
  const py::object phase = p.attr("phase"), t_s = p.attr("t_s"), step = p.attr("step");
  if (!t_s.is_none() && (!phase.is_none() || !step.is_none()))
    throw api::InputError(where + ": give t_s alone, or phase (with step or not), not both");
  if (!step.is_none() && phase.is_none()) throw api::InputError(where + ".step: needs a phase");
  if (!t_s.is_none()) {
    o.timing = api::PushTiming::kAtTime;
    o.t_s = Number(t_s, where + ".t_s");
  } else if (!phase.is_none()) {
    o.timing = step.is_none() ? api::PushTiming::kAtPhase : api::PushTiming::kAtStepPhase;
    o.phase = Number(phase, where + ".phase");
    if (!step.is_none()) o.step = step.cast<std::int64_t>();
  }
  return o;
}

api::Scenario ScenarioFrom(const py::handle& s, const std::string& where) {
  if (!py::hasattr(s, "faults") || !py::hasattr(s, "noise_seed"))
    throw api::InputError(where + ": expected a gaitproof.Scenario (session.empty_scenario())");
  api::Scenario out;
  out.noise_seed = s.attr("noise_seed").cast<std::uint64_t>();
  out.noise_index = s.attr("noise_index").cast<std::uint64_t>();
  std::size_t i = 0;
  for (const py::handle f : s.attr("faults")) {
    const std::string fw = where + ".faults[" + std::to_string(i++) + "]";
    api::FaultDraw d;
    d.present = f.attr("present").cast<bool>();
    std::size_t k = 0;
    for (const py::handle v : f.attr("value")) d.value.push_back(Number(v, fw + ".value[" + std::to_string(k++) + "]"));
    k = 0;
    for (const py::handle p : f.attr("pushes")) d.pushes.push_back(PushFrom(p, fw + ".pushes[" + std::to_string(k++) + "]"));
    out.faults.push_back(std::move(d));
  }
  return out;
}

/// Scenarios converted and validated once (Session.run's `_prepare`), run batch by batch.
struct ScenarioBatch {
  std::vector<api::Scenario> items;
};

std::vector<api::Scenario> ScenariosFrom(const py::iterable& scenarios) {
  std::vector<api::Scenario> out;
  for (const py::handle s : scenarios) out.push_back(ScenarioFrom(s, "scenario " + std::to_string(out.size())));
  return out;
}

// ---- outcomes as the export's fields ----

py::object Opt(const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::object(py::none()); }
py::object OptStr(const std::optional<std::string>& v) { return v ? py::object(py::str(*v)) : py::object(py::none()); }
double Nan() { return std::nan(""); }
py::list Triple(const api::Vec3& v) {
  py::list l;
  l.append(v.x);
  l.append(v.y);
  l.append(v.z);
  return l;
}

py::dict PushDict(const api::AppliedPush& p) {
  py::dict d;
  d["fault"] = p.fault;
  d["t_s"] = p.t_s;
  d["duration_s"] = p.duration_s;
  d["force_N"] = Triple(p.force_N);
  d["impulse_Ns"] = p.impulse_Ns;
  d["support"] = p.support;
  d["phase"] = p.phase;
  d["step"] = p.step;
  if (p.plant_support) d["plant_support"] = *p.plant_support;
  if (p.plant_step) d["plant_step"] = *p.plant_step;
  if (p.profile) d["profile"] = *p.profile;
  return d;
}

py::dict FaultDict(const api::FaultEffect& f) {
  py::dict d;
  d["fault"] = f.fault;
  d["channel"] = f.channel;
  d["type"] = f.type;
  d["present"] = f.present;
  if (f.value) d["value"] = py::cast(*f.value);
  d["t_open_s"] = Opt(f.t_open_s);
  d["t_active_s"] = Opt(f.t_active_s);
  const bool finite = std::isfinite(f.max_abs_effect);
  d["max_abs_effect"] = finite ? py::object(py::float_(f.max_abs_effect)) : py::object(py::none());
  if (!finite) d["non_finite"] = true;
  return d;
}

/// A scenario as the export writes it (engine/scenario.h ScenarioToJson's layout).
py::dict ScenarioDict(const api::Scenario& s) {
  py::list faults;
  for (const api::FaultDraw& f : s.faults) {
    py::dict d;
    d["present"] = f.present;
    if (!f.value.empty()) d["value"] = py::cast(f.value);
    if (!f.pushes.empty()) {
      py::list pushes;
      for (const api::PushOccurrence& o : f.pushes) {
        py::dict p;
        p["force_N"] = Triple(o.force_N);
        p["duration_s"] = o.duration_s;
        p["profile"] = ProfileName(o.profile);
        py::dict start;
        if (o.timing == api::PushTiming::kAtPhase) start["phase"] = o.phase;
        if (o.timing == api::PushTiming::kAtTime) start["at_s"] = o.t_s;
        if (o.timing == api::PushTiming::kAtStepPhase) {
          start["step"] = o.step;
          start["phase"] = o.phase;
        }
        if (o.timing != api::PushTiming::kAtTrigger) p["start"] = start;
        pushes.append(p);
      }
      d["pushes"] = pushes;
    }
    faults.append(d);
  }
  py::dict noise;
  noise["seed"] = s.noise_seed;
  noise["index"] = s.noise_index;
  py::dict out;
  out["noise"] = noise;
  out["faults"] = faults;
  return out;
}

const char* StatusName(api::EpisodeStatus s) {
  switch (s) {
    case api::EpisodeStatus::kOk: return "ok";
    case api::EpisodeStatus::kSolverFailure: return "solver_failure";
    case api::EpisodeStatus::kTimeout: return "timeout";
    case api::EpisodeStatus::kCrash: return "crash";
  }
  return "ok";
}

/// The columns of a batch of outcomes: name → list, one entry per outcome, in the order of
/// docs/python.md §3. `index_offset` is added to every index.
class Columns {
 public:
  void Add(const api::EpisodeOutcome& r, std::int64_t index_offset) {
    next_ = 0;
    Put("index", r.index + index_offset);
    Put("seed", r.seed);
    Put("fell", r.fell);
    Put("t_fall_s", r.t_fall_s ? *r.t_fall_s : Nan());
    Put("fall_reason", r.fall_reason);
    Put("status", StatusName(r.status));
    Put("steps", r.steps);
    Put("sim_time_s", r.sim_time_s);
    Put("terminated_early", r.terminated_early);
    const api::EpisodeFigures& f = r.figures;
    Put("figures.mean_step_time_s", f.measured && f.mean_step_time_s ? *f.mean_step_time_s : Nan());
    Put("figures.com_displacement_W_m[0]", f.measured ? f.com_displacement_x_W_m : Nan());
    Put("figures.com_displacement_W_m[1]", f.measured ? f.com_displacement_y_W_m : Nan());
    Put("figures.mean_speed_mps", f.measured ? f.mean_speed_mps : Nan());
    Put("figures.heading_change_rad", f.measured ? f.heading_change_rad : Nan());
    Put("figures.integrator_steps", f.measured ? py::object(py::int_(f.integrator_steps)) : py::object(py::none()));
    Put("figures.rhs_evaluations", f.measured ? py::object(py::int_(f.rhs_evaluations)) : py::object(py::none()));
    Put("figures.error", OptStr(f.error));
    for (const api::Verdict& v : r.verdicts) AddVerdict(v);
    py::list pushes;
    for (const api::AppliedPush& p : r.pushes) pushes.append(PushDict(p));
    Put("pushes", r.drawn || !r.pushes.empty() ? py::object(pushes) : py::object(py::none()));
    py::list faults;
    for (const api::FaultEffect& x : r.faults) faults.append(FaultDict(x));
    Put("faults", r.faults.empty() ? py::object(py::none()) : py::object(faults));
    if (r.sweep) Put("sweep", SweepDict(*r.sweep));
    if (r.origin && r.origin->kind != "sampled") {
      if (!json_loads_) json_loads_ = py::module_::import("json").attr("loads");  // once per batch
      py::dict o = json_loads_(r.origin->fields_json);
      o["kind"] = r.origin->kind;
      if (r.origin->index) o["index"] = *r.origin->index;
      Put("origin", o);
      Put("scenario", r.scenario ? py::object(ScenarioDict(*r.scenario)) : py::object(py::none()));
    }
    ++rows_;
  }

  /// name → list; a column some outcome lacks holds None there.
  py::dict Done() {
    py::dict out;
    for (Column& c : columns_) {
      while (static_cast<std::size_t>(py::len(c.values)) < rows_) c.values.append(py::none());
      out[py::str(c.name)] = c.values;
    }
    return out;
  }

 private:
  struct Column {
    std::string name;
    py::list values;
  };

  /// Appends `value` to column `name`. Every outcome puts its columns in the same order, so the
  /// column after the previous one is tried first.
  template <class T>
  void Put(const std::string& name, T&& value) {
    std::size_t at = next_;
    if (at >= columns_.size() || columns_[at].name != name) {
      at = 0;
      while (at < columns_.size() && columns_[at].name != name) ++at;
      if (at == columns_.size()) columns_.push_back({name, py::list()});
    }
    next_ = at + 1;
    py::list& c = columns_[at].values;
    while (static_cast<std::size_t>(py::len(c)) < rows_) c.append(py::none());
    c.append(std::forward<T>(value));
  }

  /// The verdict columns' names of requirement `id`, built once.
  const std::vector<std::string>& VerdictNames(const std::string& id) {
    auto it = verdict_names_.find(id);
    if (it == verdict_names_.end()) {
      std::vector<std::string> names;
      for (const char* field : {"passed", "worst_margin", "unit", "monitor", "t_worst_s", "first_violation_s",
                                "violation_duration_s", "undefined_duration_s", "char_scale", "n_samples", "reason"})
        names.push_back(id + "." + field);
      it = verdict_names_.emplace(id, std::move(names)).first;
    }
    return it->second;
  }

  void AddVerdict(const api::Verdict& v) {
    const std::vector<std::string>& n = VerdictNames(v.requirement_id);
    Put(n[0], v.passed);
    Put(n[1], std::isfinite(v.worst_margin) ? v.worst_margin : Nan());
    Put(n[2], v.unit);
    Put(n[3], v.monitor);
    Put(n[4], v.t_worst_s);
    Put(n[5], v.first_violation_s ? *v.first_violation_s : Nan());
    Put(n[6], v.violation_duration_s);
    Put(n[7], v.undefined_duration_s);
    Put(n[8], v.char_scale);
    Put(n[9], v.n_samples);
    Put(n[10], v.reason);
  }

  static py::dict SweepDict(const api::SweepPlace& s) {
    py::dict values;
    for (const auto& [name, v] : s.values) values[py::str(name)] = v;
    py::dict d;
    d["point"] = s.point;
    d["episode"] = s.episode;
    d["values"] = values;
    return d;
  }

  std::vector<Column> columns_;
  py::object json_loads_;
  std::size_t next_{0};
  std::map<std::string, std::vector<std::string>> verdict_names_;
  std::size_t rows_{0};
};

py::dict ColumnsOf(const std::vector<api::EpisodeOutcome>& outcomes, std::int64_t index_offset = 0) {
  Columns c;
  for (const api::EpisodeOutcome& r : outcomes) c.Add(r, index_offset);
  return c.Done();
}

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The process's CPU time over all its threads [s].
double CpuNow() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

/// Runs `f` without the GIL; returns its result and the interval it ran in (steady clock, s).
template <class F>
auto WithoutGil(F f, std::pair<double, double>* interval) -> decltype(f()) {
  py::gil_scoped_release release;
  interval->first = Now();
  auto r = f();
  interval->second = Now();
  return r;
}

}  // namespace

void BindDatabase(py::module_& m);

PYBIND11_MODULE(_gaitproof, m) {
  m.doc() = "gaitproof's compiled core (docs/python.md); use the package gaitproof";
  static py::exception<api::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<api::RuntimeFailure> runtime_failure(m, "RuntimeFailure", PyExc_RuntimeError);
  static py::exception<std::exception> internal_error(m, "InternalError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const py::error_already_set&) {
      throw;
    } catch (const api::InputError& e) {
      input_error(e.what());
    } catch (const api::RuntimeFailure& e) {
      runtime_failure(e.what());
    } catch (const std::bad_alloc&) {
      PyErr_SetString(PyExc_MemoryError, "out of memory");
    } catch (const std::exception& e) {
      internal_error(e.what());
    } catch (...) {
      internal_error("an unknown C++ exception");
    }
  });

  py::class_<ScenarioBatch>(m, "_ScenarioBatch").def("__len__", [](const ScenarioBatch& b) { return b.items.size(); });

  py::class_<api::Session>(m, "Session")
      .def(py::init([](const std::string& path, int threads, const std::string& db_path, const std::string& label) {
             api::SessionOptions o;
             o.threads = threads;
             o.db_path = db_path;
             o.label = label;
             py::gil_scoped_release release;
             return std::make_unique<api::Session>(api::Session::Load(path, o));
           }),
           py::arg("path"), py::arg("threads") = 0, py::arg("db_path") = "", py::arg("label") = "explicit")
      .def_property_readonly("campaign_name", &api::Session::CampaignName)
      .def("box", [](const api::Session& s) {
        py::list out;
        for (const api::FaultBox& b : s.Box()) {
          const char* form = b.push_form == api::PushForm::kCartesian ? "cartesian"
                             : b.push_form == api::PushForm::kPolar   ? "polar"
                                                                      : "";
          for (const api::Range& r : b.ranges) {
            const char* dist = r.distribution == api::Distribution::kUniform  ? "uniform"
                               : r.distribution == api::Distribution::kNormal ? "normal"
                               : r.distribution == api::Distribution::kChoice ? "choice"
                                                                              : "fixed";
            out.append(py::make_tuple(b.fault, b.channel, b.optional, b.push, form, r.key, r.unit, r.lo, r.hi,
                                      py::cast(r.choices), dist));
          }
        }
        return out;
      })
      .def("empty_scenario", [](const api::Session& s) {
        const api::Scenario sc = s.EmptyScenario();
        py::list faults;
        for (const api::FaultDraw& f : sc.faults) faults.append(py::make_tuple(f.present, py::cast(f.value)));
        return py::make_tuple(sc.noise_seed, sc.noise_index, faults);
      })
      .def("validate", [](const api::Session& s, const py::handle& scenario) {
        s.Validate(ScenarioFrom(scenario, "scenario"));
      })
      // Converts and validates every scenario (InputError "scenario i: ..." for the first that is
      // not valid), so that no batch runs when one scenario is invalid and each is converted once.
      .def("prepare", [](const api::Session& s, const py::iterable& scenarios) {
        ScenarioBatch b;
        for (const py::handle h : scenarios) {
          const std::string where = "scenario " + std::to_string(b.items.size());
          try {
            b.items.push_back(ScenarioFrom(h, "scenario"));
            s.Validate(b.items.back());
          } catch (const api::InputError& e) {
            throw api::InputError(where + ": " + e.what());
          }
        }
        return b;
      })
      .def("run_prepared", [](api::Session& s, const ScenarioBatch& b, std::size_t begin, std::size_t end,
                              std::int64_t index_offset) {
        end = std::min(end, b.items.size());
        const std::vector<api::Scenario> sc(b.items.begin() + static_cast<std::ptrdiff_t>(std::min(begin, end)),
                                            b.items.begin() + static_cast<std::ptrdiff_t>(end));
        std::pair<double, double> interval;
        const auto r = WithoutGil([&] { return s.Run(sc); }, &interval);
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        return py::make_tuple(ColumnsOf(r, index_offset), interval);
      }, py::arg("batch"), py::arg("begin"), py::arg("end"), py::arg("index_offset") = 0)
      .def("run", [](api::Session& s, const py::iterable& scenarios, std::int64_t index_offset) {
        const std::vector<api::Scenario> sc = ScenariosFrom(scenarios);
        std::pair<double, double> interval;
        const auto r = WithoutGil([&] { return s.Run(sc); }, &interval);
        // Ctrl-C during the batch stops the run here, the batch stored (docs/python.md §5).
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        return py::make_tuple(ColumnsOf(r, index_offset), interval);
      }, py::arg("scenarios"), py::arg("index_offset") = 0)
      .def("run_sampled", [](api::Session& s, const std::vector<std::int64_t>& indices, const std::string& db_path) {
        std::pair<double, double> interval;
        const auto r = WithoutGil([&] { return db_path.empty() ? s.RunSampled(indices) : s.RunSampled(indices, db_path); },
                                  &interval);
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        return py::make_tuple(ColumnsOf(r), interval);
      }, py::arg("indices"), py::arg("db_path") = "");

  // The C++ API's own cost, for the binding's overhead benchmark (tests/python/bench_overhead.py):
  // the same batches through the API alone, timed in C++, nothing converted to Python.
  m.def("_time_api_run", [](api::Session& s, const py::iterable& scenarios, std::size_t batch) {
    const std::vector<api::Scenario> sc = ScenariosFrom(scenarios);
    double seconds = 0.0, cpu_seconds = 0.0;
    std::size_t n = 0;
    {
      py::gil_scoped_release release;
      const double t0 = Now(), c0 = CpuNow();
      for (std::size_t i = 0; i < sc.size(); i += batch) {
        const std::vector<api::Scenario> part(sc.begin() + static_cast<std::ptrdiff_t>(i),
                                              sc.begin() + static_cast<std::ptrdiff_t>(std::min(sc.size(), i + batch)));
        n += s.Run(part).size();
      }
      seconds = Now() - t0;
      cpu_seconds = CpuNow() - c0;
    }
    return py::make_tuple(seconds, cpu_seconds, n);
  });
  m.def("_time_api_run_sampled", [](api::Session& s, const std::vector<std::int64_t>& indices, std::size_t batch) {
    double seconds = 0.0, cpu_seconds = 0.0;
    std::size_t n = 0;
    {
      py::gil_scoped_release release;
      const double t0 = Now(), c0 = CpuNow();
      for (std::size_t i = 0; i < indices.size(); i += batch) {
        const std::vector<std::int64_t> part(indices.begin() + static_cast<std::ptrdiff_t>(i),
                                             indices.begin() + static_cast<std::ptrdiff_t>(std::min(indices.size(), i + batch)));
        n += s.RunSampled(part).size();
      }
      seconds = Now() - t0;
      cpu_seconds = CpuNow() - c0;
    }
    return py::make_tuple(seconds, cpu_seconds, n);
  });

  BindDatabase(m);
  m.def("_columns_of_db", [](const std::string& db) {
    std::vector<api::EpisodeOutcome> r;
    {
      py::gil_scoped_release release;
      r = api::ReadEpisodes(db);
    }
    return ColumnsOf(r);
  });
  m.def("_replay", [](const std::string& db, std::int64_t episode) {
    api::Replay r;
    {
      py::gil_scoped_release release;
      r = api::ReplayEpisode(db, episode);
    }
    return py::make_tuple(r.trace.columns, r.trace.values, r.reproduces, ColumnsOf({r.stored}), ColumnsOf({r.replayed}));
  });
}
