// run and run_batch: one scenario, or many on the C++ thread pool with the GIL released,
// into numpy arrays allocated before the runs start (batch dimension first).
#include <limits>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "python/src/array_trace.hpp"
#include "python/src/bindings.hpp"
#include "python/src/json_convert.hpp"
#include "python/src/py_scenario.hpp"
#include "sim/closed_loop.hpp"
#include "sim/sweep.hpp"

namespace py = pybind11;

namespace servopneu::python {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string failure_of(const nlohmann::json& summary) {
  return summary.contains("metrics") ? sim::failure_reason(summary["metrics"])
                                     : std::string("no positioning metrics");
}

py::dict run_one(const PyScenario& s) {
  const auto& columns = sim::trace_columns(s.scenario);
  const std::size_t capacity = row_capacity(s.scenario);
  py::array_t<double> data({capacity, columns.size()});
  ArrayTrace trace(columns, data.mutable_data(), capacity);
  nlohmann::json summary;
  {
    py::gil_scoped_release release;
    summary = sim::run_scenario(s.scenario, trace);
  }
  py::dict out;
  out["columns"] = columns;
  out["data"] = data[py::slice(0, static_cast<py::ssize_t>(trace.rows()), 1)];
  out["summary"] = to_python(summary);
  out["failure"] = failure_of(summary);
  return out;
}

struct BatchRun {
  std::size_t rows = 0;
  std::string failure;
  std::string error;
};

py::dict run_batch(const std::vector<const PyScenario*>& scenarios, unsigned threads,
                   bool keep_trace) {
  const std::size_t n = scenarios.size();
  if (n == 0) throw py::value_error("run_batch: no scenarios");
  const auto& columns = sim::trace_columns(scenarios[0]->scenario);
  std::size_t capacity = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (sim::trace_columns(scenarios[i]->scenario) != columns)
      throw py::value_error("run_batch: scenario " + std::to_string(i) + " (" +
                            scenarios[i]->source + ") is " +
                            (scenarios[i]->scenario.closed_loop ? "closed" : "open") +
                            " loop, scenario 0 is not; a batch has one kind of run (one set of "
                            "columns)");
    capacity = std::max(capacity, row_capacity(scenarios[i]->scenario));
  }
  const auto& keys = sim::metric_keys();
  const auto width = static_cast<py::ssize_t>(columns.size());
  py::array_t<double> trace_data(
      keep_trace ? std::vector<py::ssize_t>{static_cast<py::ssize_t>(n),
                                            static_cast<py::ssize_t>(capacity), width}
                 : std::vector<py::ssize_t>{0, 0, width});
  if (keep_trace) std::fill_n(trace_data.mutable_data(), trace_data.size(), kNaN);
  std::vector<py::array_t<double>> metric_arrays;
  std::vector<double*> metric_data;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    metric_arrays.emplace_back(static_cast<py::ssize_t>(n));
    std::fill_n(metric_arrays.back().mutable_data(), n, kNaN);
    metric_data.push_back(metric_arrays.back().mutable_data());
  }
  std::vector<BatchRun> runs(n);
  double* trace_base = keep_trace ? trace_data.mutable_data() : nullptr;
  {
    py::gil_scoped_release release;
    sim::run_in_parallel(n, threads, [&](std::size_t i) {
      const sim::Scenario& scenario = scenarios[i]->scenario;
      BatchRun& run = runs[i];
      try {
        nlohmann::json summary;
        if (keep_trace) {
          ArrayTrace trace(columns, trace_base + i * capacity * columns.size(), capacity);
          summary = sim::run_scenario(scenario, trace);
          run.rows = trace.rows();
        } else {
          sim::Trace trace(columns);  // the metrics read the rows back; dropped afterwards
          summary = sim::run_scenario(scenario, trace);
          run.rows = trace.rows();
        }
        run.failure = failure_of(summary);
        const auto metrics = summary.value("metrics", nlohmann::json::object());
        for (std::size_t k = 0; k < keys.size(); ++k) {
          const auto it = metrics.find(keys[k]);
          if (it == metrics.end()) continue;
          if (it->is_boolean()) metric_data[k][i] = it->get<bool>() ? 1.0 : 0.0;
          if (it->is_number()) metric_data[k][i] = it->get<double>();
        }
      } catch (const std::exception& e) {
        run.error = e.what();
        run.failure = std::string("run failed: ") + e.what();
      }
    });
  }
  py::array_t<std::int64_t> rows(static_cast<py::ssize_t>(n));
  py::array_t<bool> passed(static_cast<py::ssize_t>(n));
  py::list failure, error;
  for (std::size_t i = 0; i < n; ++i) {
    rows.mutable_data()[i] = static_cast<std::int64_t>(runs[i].rows);
    passed.mutable_data()[i] = runs[i].failure.empty();
    failure.append(runs[i].failure);
    error.append(runs[i].error.empty() ? py::object(py::none())
                                       : py::object(py::str(runs[i].error)));
  }
  py::dict metrics;
  for (std::size_t k = 0; k < keys.size(); ++k) metrics[py::str(keys[k])] = metric_arrays[k];
  py::dict out;
  out["columns"] = columns;
  out["trace"] = trace_data;
  out["rows"] = rows;
  out["metrics"] = metrics;
  out["passed"] = passed;
  out["failure"] = failure;
  out["error"] = error;
  return out;
}

}  // namespace

void bind_run(py::module_& m) {
  m.def("_run", &run_one, py::arg("scenario"));
  m.def("_run_batch", &run_batch, py::arg("scenarios"), py::arg("threads"), py::arg("trace"));
  m.def(
      "metric_keys", [] { return sim::metric_keys(); },
      "The metric keys (docs/metrics.md), in table order.");
  m.def("default_threads", &sim::default_jobs, "The threads a batch uses by default: all cores.");
  m.attr("PASS_CRITERION") = sim::kPassCriterion;
}

}  // namespace servopneu::python
