// The Python module's reading functions (docs/python.md §4): manifests, traces and formula
// robustness, over the public C++ API (include/gaitproof/gaitproof.h).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "gaitproof/gaitproof.h"

namespace py = pybind11;
namespace api = gaitproof::api;

void BindDatabase(py::module_& m) {
  m.def("_manifest", [](const std::string& db) {
    const api::Manifest x = api::ReadManifest(db);
    py::dict d;
    d["campaign_name"] = x.campaign_name;
    d["config_hash"] = x.config_hash;
    d["code_version"] = x.code_version;
    d["created_utc"] = x.created_utc;
    d["episodes"] = x.episodes;
    d["seed"] = x.seed;
    d["kind"] = x.kind;
    d["complete"] = x.complete;
    d["stored"] = x.stored;
    d["campaign_json"] = x.campaign_json;
    d["provenance_json"] = x.provenance_json;
    return d;
  });
  m.def("_read_trace", [](const std::string& csv) {
    const api::Trace t = api::ReadTrace(csv);
    return py::make_tuple(t.columns, t.values);
  });
  m.def("_stl_check", [](const std::vector<std::string>& columns, const std::vector<std::vector<double>>& values,
                         const std::string& formula, const std::string& origin) {
    const api::Trace t{columns, values};
    api::StlResult r;
    {
      py::gil_scoped_release release;
      r = api::StlCheck(t, formula, origin);
    }
    py::dict d;
    d["formula"] = r.formula;
    d["unit"] = r.unit;
    d["time_column"] = r.time_column;
    d["period_s"] = r.period_s;
    d["samples"] = r.samples;
    d["over_always_body"] = r.over_always_body;
    d["robustness"] = r.robustness;
    d["passed"] = r.passed;
    d["t_worst_s"] = r.t_worst_s ? py::object(py::float_(*r.t_worst_s)) : py::object(py::none());
    d["first_violation_s"] = r.first_violation_s ? py::object(py::float_(*r.first_violation_s)) : py::object(py::none());
    d["violation_duration_s"] = r.violation_duration_s;
    d["undefined_duration_s"] = r.undefined_duration_s;
    d["series"] = r.series;
    return d;
  });
}
