// The C++ side of servopneu.tune (python/servopneu/dask_tune.py): the request checked on the
// client exactly as `servopneu tune` checks it (TunePlan), the genetic algorithm run in C++
// with each generation handed to a Python callable (the Dask client) or evaluated on local
// threads, and the files written by the CLI's writer (sim/tune_run.hpp). A candidate's
// evaluation on a worker is sim::candidate_cost from the base scenario's text, the same
// function the local tuner calls.
#include <fstream>
#include <sstream>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "python/src/bindings.hpp"
#include "python/src/json_convert.hpp"
#include "sim/toml_file.hpp"
#include "sim/tune_run.hpp"

namespace py = pybind11;

namespace servopneu::python {

namespace {

sim::RobustCostOptions cost_options(double quantile_percent, double quantile_weight,
                                    double fail_weight_s) {
  sim::RobustCostOptions o;
  o.quantile_percent = quantile_percent;
  o.quantile_weight = quantile_weight;
  o.fail_weight_s = fail_weight_s;
  return o;
}

py::dict cost_dict(const sim::RobustCostOptions& o) {
  py::dict d;
  d["quantile_percent"] = o.quantile_percent;
  d["quantile_weight"] = o.quantile_weight;
  d["fail_weight_s"] = o.fail_weight_s;
  return d;
}

struct TunePlan {
  sim::PreparedTune prepared;
  std::string base_text;  // the base scenario file as the workers parse it

  TunePlan(const std::string& cases, const std::vector<std::string>& params,
           const std::vector<std::string>& overrides, const std::string& holdout,
           std::size_t generations, std::size_t population, std::uint64_t seed,
           double quantile_percent, double quantile_weight, double fail_weight_s,
           unsigned threads) {
    sim::TuneRequest request;
    request.cases_file = cases;
    request.params = params;
    request.overrides = overrides;
    request.holdout_file = holdout;
    request.tune.ga.generations = generations;
    request.tune.ga.population = population;
    request.tune.ga.seed = seed;
    request.tune.cost = cost_options(quantile_percent, quantile_weight, fail_weight_s);
    request.tune.jobs = threads;
    {
      py::gil_scoped_release release;  // check_parameters_act runs the cases
      prepared = sim::prepare_tune(request);
    }
    std::ifstream in(prepared.cases.grid.base_path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    base_text = text.str();
  }

  std::vector<std::vector<std::string>> candidate_overrides(
      const std::vector<double>& values) const {
    if (values.size() != prepared.parameters.size())
      throw py::value_error("TunePlan.candidate_overrides: " + std::to_string(values.size()) +
                            " values for " + std::to_string(prepared.parameters.size()) +
                            " parameters");
    return sim::candidate_overrides(prepared.cases, prepared.parameters, values);
  }

  // Tunes, writes DIR's files when `out` is not empty; returns {"summary", "report"}.
  // evaluate: None (local threads) or a callable list of candidates -> list of costs;
  // progress: "bar", "lines" or "" (none); on_generation: None or a callable(dict).
  py::dict tune(const std::string& out, const py::object& evaluate, const std::string& progress,
                const py::object& on_generation, unsigned reported_threads) const {
    sim::BatchCostFunction batch;
    if (!evaluate.is_none())
      batch = [&evaluate](const std::vector<std::vector<double>>& candidates) {
        py::gil_scoped_acquire acquire;
        return evaluate(candidates).cast<std::vector<double>>();
      };
    sim::GenerationCallback report;
    if (progress == "bar" || progress == "lines") report = sim::tune_progress(progress == "bar");
    sim::GenerationCallback callback = [&](const sim::GenerationReport& g) {
      if (report) report(g);
      if (on_generation.is_none()) return;
      py::gil_scoped_acquire acquire;
      py::dict d;
      d["generation"] = g.generation;
      d["generations"] = g.generations;
      d["best_cost_s"] = g.best_cost;
      d["evaluations"] = g.evaluations;
      on_generation(d);
    };
    sim::TuneOutcome outcome;
    {
      py::gil_scoped_release release;
      outcome = sim::run_tune(prepared, callback, batch, reported_threads);
      if (!out.empty()) sim::write_tune(out, prepared, outcome);
    }
    py::dict result;
    result["summary"] = to_python(sim::tune_summary(prepared, outcome));
    result["report"] = sim::tune_report(out, prepared, outcome);
    return result;
  }
};

// On a worker: one candidate's robust cost over its cases, on `threads` C++ threads with
// the GIL released (+inf when the unit refuses the values in a case).
double candidate_cost(const std::string& source, const std::string& base_text,
                      const std::vector<std::vector<std::string>>& case_overrides,
                      const py::dict& cost, unsigned threads) {
  const auto options =
      cost_options(cost["quantile_percent"].cast<double>(), cost["quantile_weight"].cast<double>(),
                   cost["fail_weight_s"].cast<double>());
  py::gil_scoped_release release;
  const toml::table base = sim::parse_toml_text(base_text, source, "scenario");
  return sim::candidate_cost(source, base, case_overrides, options, threads);
}

}  // namespace

void bind_tune(py::module_& m) {
  py::class_<TunePlan>(m, "TunePlan",
                       "A tune request checked as `servopneu tune` checks it (sim/tune_run.hpp).")
      .def(py::init<const std::string&, const std::vector<std::string>&,
                    const std::vector<std::string>&, const std::string&, std::size_t, std::size_t,
                    std::uint64_t, double, double, double, unsigned>(),
           py::arg("cases"), py::arg("params"), py::arg("overrides"), py::arg("holdout"),
           py::arg("generations"), py::arg("population"), py::arg("seed"),
           py::arg("quantile_percent"), py::arg("quantile_weight"), py::arg("fail_weight_s"),
           py::arg("threads"))
      .def_property_readonly("base_path",
                             [](const TunePlan& p) { return p.prepared.cases.grid.base_path; })
      .def_property_readonly("base_text", [](const TunePlan& p) { return p.base_text; })
      .def_property_readonly("cases",
                             [](const TunePlan& p) { return p.prepared.cases.points.size(); })
      .def_property_readonly(
          "cost_options", [](const TunePlan& p) { return cost_dict(p.prepared.request.tune.cost); })
      .def("candidate_overrides", &TunePlan::candidate_overrides, py::arg("values"))
      .def("tune", &TunePlan::tune, py::arg("out"), py::arg("evaluate"), py::arg("progress"),
           py::arg("on_generation"), py::arg("reported_threads"));
  m.def("_candidate_cost", &candidate_cost, py::arg("source"), py::arg("base_text"),
        py::arg("case_overrides"), py::arg("cost"), py::arg("threads"));
}

}  // namespace servopneu::python
