// The extension `jamlab._jamlab` (docs/python.md): the experiment loader, whole runs and the
// jam metrics of a trajectory, over the same code the jamlab program runs. The package's
// Python side (src/python/jamlab) turns what it returns into dicts, DataFrames and arrays.

#include <fmt/format.h>
#include <pybind11/pybind11.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <csignal>
#include <filesystem>
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/run_experiment.hpp"
#include "app/sweep_command.hpp"
#include "common/errors.hpp"
#include "config/experiment.hpp"
#include "sim/run.hpp"
#include "output/file_analysis.hpp"
#include "output/summary.hpp"
#include "sumo/session.hpp"
#include "sweep/sweep.hpp"

namespace {

namespace fs = std::filesystem;
namespace py = pybind11;
using namespace pybind11::literals;
using namespace jamlab;

// libsumo holds one simulation per process: a run or session while another is open would
// corrupt it, so it is refused.
class SimulationSlot {
 public:
  SimulationSlot() {
    if (taken_) {
      throw SimulationError(
          "a simulation is already open in this process (a jamlab.Session not closed yet): libsumo holds one per "
          "process; close it first, or run in another process");
    }
    taken_ = true;
  }
  ~SimulationSlot() { taken_ = false; }
  SimulationSlot(const SimulationSlot&) = delete;
  SimulationSlot& operator=(const SimulationSlot&) = delete;

 private:
  static inline bool taken_ = false;
};

std::string_view statusName(app::RunStatus status) {
  switch (status) {
    case app::RunStatus::completed: return "completed";
    case app::RunStatus::failed: return "failed";
    case app::RunStatus::interrupted: return "interrupted";
  }
  return "";
}

// How a run ended, for the package's Result; the summary itself is read from summary.json.
py::dict outcomeDict(const app::RunOutcome& outcome) {
  py::dict d;
  d["status"] = std::string(statusName(outcome.status));
  d["error"] = outcome.error;
  d["directory"] = outcome.directory.string();
  d["wall_time"] = outcome.wall_time;
  d["warnings"] = outcome.warnings;
  return d;
}

app::RunOutcome runWhole(const config::Experiment& experiment, const fs::path& destination) {
  app::checkDestination(destination, "out");
  const SimulationSlot slot;
  // Ctrl-C in Python: the run stops as interrupted between two steps, and the
  // KeyboardInterrupt Python's handler raised propagates.
  const app::RunOutcome outcome = app::runExperiment(experiment, destination, [] { return PyErr_CheckSignals() != 0; });
  if (outcome.status == app::RunStatus::interrupted) throw py::error_already_set();
  return outcome;
}

// The interpreter's SIGINT and SIGTERM handlers, put back when a sweep ends: while it runs,
// the sweep's own (common/interrupt) stop its workers and it.
class InterpreterSignals {
 public:
  InterpreterSignals() {
    sigaction(SIGINT, nullptr, &interrupt_);
    sigaction(SIGTERM, nullptr, &terminate_);
  }
  ~InterpreterSignals() {
    sigaction(SIGINT, &interrupt_, nullptr);
    sigaction(SIGTERM, &terminate_, nullptr);
  }
  InterpreterSignals(const InterpreterSignals&) = delete;
  InterpreterSignals& operator=(const InterpreterSignals&) = delete;

 private:
  struct sigaction interrupt_ {};
  struct sigaction terminate_ {};
};

// `jamlab sweep` in this process (app::sweepHere): its workers are forked from the interpreter,
// which keeps the GIL meanwhile, so that a worker's `python:` law finds it held by its thread.
// They inherit this process's libsumo, so no simulation may be open. Returns runSweeps's status.
int sweepHere(const sweep::SweepPlan& plan, int jobs) {
  const SimulationSlot slot;
  const InterpreterSignals kept;
  return app::sweepHere(plan, jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

// A run driven step by step from Python (the package's jamlab.Session). Each step is the
// kernel's two halves: between them (after construction and after every step) the
// observations and the laws' decisions of the step about to be taken stand ready, and
// command() replaces the decisions of the vehicles the user drives; the step then takes
// every command, a law's or the user's, the same way (sim::Run::completeStep).
class Session {
 public:
  Session(std::shared_ptr<config::Experiment> experiment, const std::string& destination)
      : experiment_(std::move(experiment)), slot_(std::make_unique<SimulationSlot>()) {
    app::checkDestination(destination, "out");
    run_ = std::make_unique<app::ExperimentRun>(*experiment_, destination);
    if (run_->started()) {
      const auto n = static_cast<py::ssize_t>(run_->run().present().size());
      py::list groups;
      for (py::ssize_t i = 0; i < n; ++i) groups.append(run_->run().groups().groupName(static_cast<std::size_t>(i)));
      groups_ = py::module_::import("numpy").attr("array")(groups, "dtype"_a = "str");
      run_->decideStep();
    }
  }

  // Completes the step and prepares the next; false once the run has ended.
  bool step() {
    open();
    return run_->completeStep() && run_->decideStep();
  }

  bool ended() const { return !run_ || run_->ended(); }
  double time() {
    open();
    return run_->started() ? run_->run().time() : 0.0;
  }

  py::dict observations() {
    open();
    const sim::Run& run = running();
    const control::Observations& o = run.step().observations;
    const control::Decisions& d = run.step().decisions;
    const std::vector<bool>& present = run.present();
    const auto n = static_cast<py::ssize_t>(present.size());
    py::array_t<bool> on_road(n);
    py::array_t<bool> law_driven(n);
    auto on = on_road.mutable_unchecked<1>();
    auto law = law_driven.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) {
      on(i) = present[static_cast<std::size_t>(i)];
      law(i) = run.groups().lawDriven(static_cast<std::size_t>(i));
    }
    py::dict result;
    result["time"] = o.time;
    result["speed"] = copy(o.speed);
    result["gap"] = copy(o.gap);
    result["leader_speed"] = copy(o.leader_speed);
    result["leader"] = copy(o.leader);
    result["destination"] = copy(o.destination);
    result["group"] = groups_;
    result["present"] = on_road;
    result["law_driven"] = law_driven;
    result["command"] = copy(d.command);
    result["collisions"] = run.step().collisions;  // so far, as SUMO counts them
    return result;
  }

  void command(const std::vector<int>& vehicles, const std::vector<double>& speeds) {
    open();
    running().command(vehicles, speeds);
  }

  // Ends the session: a run at its end is finished (summary.json, the directory committed)
  // and its outcome returned; one before its end is dropped, nothing written, and None returned.
  py::object close() {
    if (!run_) return py::none();
    py::object outcome = py::none();
    if (run_->ended()) {
      outcome = outcomeDict(run_->finish());
    } else {
      run_->interrupt();
    }
    run_.reset();  // SUMO closed, a partial directory removed
    slot_.reset();
    return outcome;
  }

 private:
  template <class Scalar>
  static py::array_t<Scalar> copy(const Eigen::Array<Scalar, Eigen::Dynamic, 1>& values) {
    py::array_t<Scalar> array(values.size());
    std::copy(values.data(), values.data() + values.size(), array.mutable_data());
    return array;
  }

  void open() const {
    if (!run_) throw SimulationError("the session is closed");
  }
  sim::Run& running() {
    if (run_->ended()) throw SimulationError("the run has ended; close the session for its result");
    return run_->run();
  }

  std::shared_ptr<config::Experiment> experiment_;  // the run holds a reference to it
  std::unique_ptr<SimulationSlot> slot_;
  std::unique_ptr<app::ExperimentRun> run_;
  py::object groups_;  // each vehicle's [[fleet]] group, "" without fleets
};

}  // namespace

#ifndef JAMLAB_DATA_DIR
#error "JAMLAB_DATA_DIR must name the checkout"
#endif

PYBIND11_MODULE(_jamlab, m) {
  m.doc() = "jamlab's C++ core: the experiment loader, runs and jam metrics (use the jamlab package)";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);

  m.def("version", [] { return output::jamlabVersion(); });
  m.def("build", [] { return output::jamlabBuild(); });
  m.def("sumo_version", [] { return sumo::version(); });
  m.def("data_dir", [] { return std::string(JAMLAB_DATA_DIR); }, "The checkout this module was built from (experiments/, net/)");

  py::class_<config::Experiment, std::shared_ptr<config::Experiment>>(m, "Experiment")
      .def_property_readonly("name", [](const config::Experiment& e) { return e.name; })
      .def_property_readonly("source", [](const config::Experiment& e) { return e.source.string(); })
      .def("configuration_json", [](const config::Experiment& e) { return config::resolvedConfiguration(e).dump(); },
           "Every parameter as resolved, keyed as in the experiment file (JSON text)");

  m.def(
      "load",
      [](const std::string& path, const std::vector<std::string>& overrides) {
        return std::make_shared<config::Experiment>(config::loadExperiment(path, overrides));
      },
      py::arg("path"), py::arg("overrides") = std::vector<std::string>{});

  m.def(
      "run",
      [](const std::shared_ptr<config::Experiment>& experiment, const std::string& destination) {
        return outcomeDict(runWhole(*experiment, destination));
      },
      py::arg("experiment"), py::arg("destination"));

  m.def(
      "summary_json",
      [](const std::string& run_directory) {
        const std::optional<output::RunSummary> summary = output::readSummary(run_directory);
        if (!summary) {
          throw InputError(fmt::format("{}: no summary jamlab wrote (missing, not JSON, or without its configuration "
                                       "and results)",
                                       output::summaryPath(run_directory).string()));
        }
        return output::toJson(*summary).dump();
      },
      py::arg("run_directory"), "A run's summary.json as output::RunSummary reads it (JSON text)");

  m.def(
      "analyze_json",
      [](const std::string& trajectory, std::optional<double> perimeter, std::optional<double> slow_speed,
         std::optional<double> cluster_gap, std::optional<double> min_duration, std::optional<int> min_size,
         std::optional<double> braking, std::optional<double> from, std::optional<double> until) {
        output::AnalyzeRequest request;
        request.trajectory = trajectory;
        request.perimeter = perimeter;
        request.slow_speed = slow_speed;
        request.cluster_gap = cluster_gap;
        request.min_duration = min_duration;
        request.min_size = min_size;
        request.braking = braking;
        request.from = from;
        request.until = until;
        return output::toJson(output::analyzeFile(request)).dump(2);
      },
      py::arg("trajectory"), py::arg("perimeter") = py::none(), py::arg("slow_speed") = py::none(),
      py::arg("cluster_gap") = py::none(), py::arg("min_duration") = py::none(), py::arg("min_size") = py::none(),
      py::arg("braking") = py::none(), py::arg("from_time") = py::none(), py::arg("until") = py::none());

  m.def(
      "sweep",
      [](const std::string& file, const std::optional<std::string>& text, const std::string& out, int jobs,
         const std::vector<std::string>& set) {
        const sweep::SweepPlan plan = text ? sweep::loadSweepText(*text, file, out, sweep::RunCheck::every_run, set)
                                           : sweep::loadSweep(file, out, sweep::RunCheck::every_run, set);
        const int status = sweepHere(plan, jobs);
        if (status == 130) {  // interrupted: the runs under way stopped, the finished ones kept
          PyErr_SetNone(PyExc_KeyboardInterrupt);
          throw py::error_already_set();
        }
        py::dict d;
        d["directory"] = plan.out.string();
        d["status"] = status;
        return d;
      },
      py::arg("file"), py::arg("text"), py::arg("out"), py::arg("jobs"), py::arg("set"));

  py::class_<Session>(m, "Session")
      .def(py::init<std::shared_ptr<config::Experiment>, const std::string&>(), py::arg("experiment"), py::arg("destination"))
      .def("step", &Session::step)
      .def("observations", &Session::observations)
      .def("command", &Session::command, py::arg("vehicles"), py::arg("speeds"))
      .def("close", &Session::close)
      .def_property_readonly("ended", &Session::ended)
      .def_property_readonly("time", &Session::time);
}
