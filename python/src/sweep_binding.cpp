// The C++ side of servopneu.dask_sweep: a grid checked and expanded on the client
// (SweepPlan), chunks of points run on a worker from the base scenario's text and the
// points' overrides (no shared file system needed), and the results written by the same
// runs.csv / summary.json writer as `servopneu sweep`.
#include <fstream>
#include <sstream>

#include <pybind11/stl.h>

#include "python/src/bindings.hpp"
#include "python/src/json_convert.hpp"
#include "sim/scenario_error.hpp"
#include "sim/scenario_table.hpp"
#include "sim/sweep.hpp"
#include "sim/toml_file.hpp"

namespace py = pybind11;

namespace servopneu::python {

namespace {

struct SweepPlan {
  sim::Grid grid;
  std::vector<sim::SweepPoint> points;
  std::string base_text;  // the base scenario file as the workers parse it

  explicit SweepPlan(const std::string& grid_path) {
    grid = sim::load_grid(grid_path);
    points = sim::expand_grid(grid);  // every point checked here, before any chunk runs
    std::ifstream in(grid.base_path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    base_text = text.str();
  }

  std::vector<std::vector<std::string>> overrides(std::size_t begin, std::size_t end) const {
    if (begin > end || end > points.size()) throw py::index_error("SweepPlan.overrides: bad range");
    std::vector<std::vector<std::string>> out;
    for (std::size_t i = begin; i < end; ++i) out.push_back(points[i].overrides);
    return out;
  }

  // The local sweep of `servopneu sweep` (sim::run_sweep on `jobs` threads, GIL released),
  // written to DIR; returns the summary.
  py::object run_local(const std::string& dir, unsigned jobs) const {
    sim::SweepResult result;
    {
      py::gil_scoped_release release;
      result = sim::run_sweep(grid, points, jobs);
      sim::write_sweep(dir, result);
    }
    return to_python(sim::sweep_summary(result));
  }

  // Each chunk's result (run_chunk's bytes) in point order; writes DIR/runs.csv and
  // DIR/summary.json; returns the summary.
  py::object write(const std::string& dir, const std::vector<py::bytes>& chunks, double wall_s,
                   unsigned jobs) const {
    sim::SweepResult result;
    result.grid = grid;
    result.points = points;
    result.wall_s = wall_s;
    result.jobs = jobs;
    for (const auto& chunk : chunks) {
      const auto runs = nlohmann::json::from_cbor(std::string(chunk));
      for (const auto& r : runs) {
        sim::SweepRun run;
        run.metrics = r.at("metrics");
        run.failure = r.at("failure").get<std::string>();
        run.run_error = r.at("run_error").get<bool>();
        result.runs.push_back(std::move(run));
      }
    }
    if (result.runs.size() != points.size())
      throw py::value_error("SweepPlan.write: " + std::to_string(result.runs.size()) +
                            " runs for " + std::to_string(points.size()) + " points");
    sim::write_sweep(dir, result);
    return to_python(sim::sweep_summary(result));
  }
};

// On a worker: the points of one chunk, on `threads` C++ threads with the GIL released.
// CBOR keeps every double (NaN, infinities) exactly as the local sweep holds it.
py::bytes run_chunk(const std::string& source, const std::string& base_text,
                    const std::vector<std::vector<std::string>>& overrides, unsigned threads) {
  std::string out;
  {
    py::gil_scoped_release release;
    const toml::table root = sim::parse_toml_text(base_text, source, "scenario");
    std::vector<sim::SweepRun> runs(overrides.size());
    sim::run_in_parallel(overrides.size(), threads, [&](std::size_t i) {
      runs[i] = sim::run_sweep_point(sim::scenario_from_table(source, root, overrides[i]));
    });
    nlohmann::json list = nlohmann::json::array();
    for (const auto& run : runs)
      list.push_back(
          {{"metrics", run.metrics}, {"failure", run.failure}, {"run_error", run.run_error}});
    const auto bytes = nlohmann::json::to_cbor(list);
    out.assign(bytes.begin(), bytes.end());
  }
  return py::bytes(out);
}

}  // namespace

void bind_sweep(py::module_& m) {
  py::class_<SweepPlan>(m, "SweepPlan", "A grid file checked and expanded (sim/sweep.hpp).")
      .def(py::init<const std::string&>(), py::arg("grid"))
      .def("__len__", [](const SweepPlan& p) { return p.points.size(); })
      .def_property_readonly("base_path", [](const SweepPlan& p) { return p.grid.base_path; })
      .def_property_readonly("base_text", [](const SweepPlan& p) { return p.base_text; })
      .def("overrides", &SweepPlan::overrides, py::arg("begin"), py::arg("end"))
      .def("run_local", &SweepPlan::run_local, py::arg("out"), py::arg("jobs") = 0)
      .def("write", &SweepPlan::write, py::arg("out"), py::arg("chunks"), py::arg("wall_s"),
           py::arg("jobs"));
  m.def("_run_chunk", &run_chunk, py::arg("source"), py::arg("base_text"), py::arg("overrides"),
        py::arg("threads"));
}

}  // namespace servopneu::python
