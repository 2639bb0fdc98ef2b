#include "laws/python_law.hpp"

#include <fmt/format.h>
#include <pybind11/embed.h>
#include <pybind11/numpy.h>

#include <algorithm>
#include <cctype>
#include <iterator>
#include <memory>
#include <set>

#include "common/crash_report.hpp"
#include "common/errors.hpp"
#include "common/format_time.hpp"

namespace jamlab::laws {
namespace {

namespace py = pybind11;
using namespace pybind11::literals;

// Loading a script as a module and saying what went wrong in one line, in Python: the
// traceback module knows the frames. Errors point at the script's own innermost line.
constexpr const char* kHelpers = R"py(
import importlib.util
import os
import sys
import traceback

sys.dont_write_bytecode = True  # no __pycache__ beside the user's script, and no stale one read

def load(path, module_name):
    directory = os.path.dirname(path)
    if directory not in sys.path:
        sys.path.insert(0, directory)
    spec = importlib.util.spec_from_file_location(module_name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[module_name]
        raise
    return module

def describe(exception, trace, path):
    message = " ".join(str(exception).split())
    text = f"{type(exception).__name__}: {message}" if message else type(exception).__name__
    frames = [f for f in traceback.extract_tb(trace or exception.__traceback__) if not f.filename.startswith("<")]
    own = [f for f in frames if os.path.abspath(f.filename) == path]
    if own or frames:
        frame = (own or frames)[-1]
        text += f" ({os.path.basename(frame.filename)}, line {frame.lineno}, in {frame.name})"
    return text

def report_exit(report):
    # A law's os._exit ends the run as a crash would: said first (common/crash_report.hpp).
    real_exit = os._exit
    def _exit(status):
        report(status)
        real_exit(status)
    os._exit = _exit
)py";

// The interpreter and the helpers. In jamlab's programs the interpreter is started on first
// use and held until the process ends, with Python's own signal handlers off (jamlab's
// SIGINT/SIGTERM handling stops a run cleanly); inside the jamlab Python module it is the one
// already running. The helpers are never freed: in the module, Python finalizes before this
// library's static objects would be destroyed.
py::dict& helpers() {
  static const std::unique_ptr<py::scoped_interpreter> interpreter =
      Py_IsInitialized() ? nullptr
                         : std::make_unique<py::scoped_interpreter>(/*init_signals=*/false, 0, nullptr,
                                                                    /*add_program_dir_to_path=*/false);
  static py::dict& scope = *[] {
    auto* d = new py::dict();
    (*d)["__builtins__"] = py::module_::import("builtins");
    py::exec(kHelpers, *d);
    // In jamlab's own interpreter only: inside a user's python3 (the jamlab module), os._exit is theirs.
    if (interpreter) {
      (*d)["report_exit"](py::cpp_function([](int status) {
        crash::reportEnd(fmt::format("exited with status {} (os._exit in the law)", status).c_str());
      }));
    }
    return d;
  }();
  return scope;
}

// The exception being handled as one line; its first line if even that fails.
std::string describe(py::error_already_set& error, const std::filesystem::path& script) {
  try {
    const py::object trace = error.trace() ? error.trace() : py::none();
    return helpers()["describe"](error.value(), trace, script.string()).cast<std::string>();
  } catch (const std::exception&) {
    const std::string what = error.what();
    return what.substr(0, what.find('\n'));
  }
}

// A module name of the script's own that shadows no module it might import.
std::string moduleName(const std::filesystem::path& script) {
  std::string name = "_jamlab_law_" + script.stem().string();
  const auto foreign = [](char c) { return !(std::isalnum(static_cast<unsigned char>(c)) || c == '_'); };
  std::replace_if(name.begin(), name.end(), foreign, '_');
  return name;
}

// A read-only numpy view of `values`, without copying; `owner` stands in as the memory's
// owner, so that after a call an extra reference to a view is one the law kept.
template <class Scalar>
py::array view(const Eigen::Array<Scalar, Eigen::Dynamic, 1>& values, const py::handle& owner) {
  py::array_t<Scalar> array({static_cast<py::ssize_t>(values.size())}, {static_cast<py::ssize_t>(sizeof(Scalar))},
                            values.data(), owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

std::string shapeText(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t k = 0; k < array.ndim(); ++k) text += (k > 0 ? ", " : "") + std::to_string(array.shape(k));
  return text + (array.ndim() == 1 ? ",)" : ")");
}

}  // namespace

// Hidden like pybind11's own types, which it holds.
struct __attribute__((visibility("hidden"))) PythonLaw::Instance {
  std::filesystem::path script;
  py::object law;      // the user's object
  py::object decide;   // its bound decide()
  py::capsule owner;   // the base of the views handed to decide()
};

PythonLaw::PythonLaw(const config::LawChoice& choice, const PythonLawRun& run)
    : instance_(std::make_unique<Instance>()), name_(choice.name()) {
  const std::string& class_name = choice.python_class;
  const std::string script = choice.python_script.string();
  const auto fail = [&](const std::string& problem) {
    return InputError(fmt::format("{}: control: python law {} in {}: {}", run.experiment.string(), class_name, script,
                                  problem));
  };
  py::dict& python = helpers();
  instance_->script = choice.python_script;
  try {
    py::module_::import("numpy");
  } catch (py::error_already_set& error) {
    throw fail("numpy, which the law's arrays are, cannot be imported: " + describe(error, choice.python_script));
  }
  std::error_code missing;
  if (!std::filesystem::is_regular_file(choice.python_script, missing)) throw fail("no such file");

  py::object module;
  try {
    module = python["load"](script, moduleName(choice.python_script));
  } catch (py::error_already_set& error) {
    throw fail("the script does not load: " + describe(error, choice.python_script));
  }
  if (!py::hasattr(module, class_name.c_str())) throw fail(fmt::format("the script defines no {}", class_name));
  const py::object law_class = module.attr(class_name.c_str());
  if (!PyType_Check(law_class.ptr())) throw fail(fmt::format("{} is not a class", class_name));

  // The declared parameters with their defaults, then the experiment's [law] table over them.
  py::dict parameters;
  std::set<std::string> declared;
  if (py::hasattr(law_class, "parameters")) {
    const py::object defaults = law_class.attr("parameters");
    if (!py::isinstance<py::dict>(defaults)) {
      throw fail("its `parameters` must be a dict of parameter names to default numbers");
    }
    for (const auto& [key, value] : defaults.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key)) throw fail("its `parameters` has a key that is not a string");
      const std::string parameter = key.cast<std::string>();
      try {
        parameters[key] = py::float_(py::reinterpret_borrow<py::object>(value));
      } catch (py::error_already_set&) {
        throw fail(fmt::format("its parameter '{}' has a default that is not a number", parameter));
      }
      declared.insert(parameter);
    }
  }
  for (const auto& [key, value] : choice.parameters) {
    if (declared.count(key) == 0) {
      std::string known;
      for (const std::string& d : declared) known += (known.empty() ? "" : ", ") + d;
      throw InputError(fmt::format("{}: law.{}: python law {} in {} declares no parameter '{}' ({})",
                                   run.experiment.string(), key, class_name, script, key,
                                   known.empty() ? "it declares none" : "it declares " + known));
    }
    parameters[py::str(key)] = value;
  }
  const py::dict run_facts("speed_limit"_a = run.speed_limit, "step_length"_a = run.step_length, "seed"_a = run.seed);
  try {
    instance_->law = law_class(parameters, run_facts);
  } catch (py::error_already_set& error) {
    throw fail("its constructor raised " + describe(error, choice.python_script));
  }
  if (!py::hasattr(instance_->law, "decide") || !PyCallable_Check(instance_->law.attr("decide").ptr())) {
    throw fail("it has no decide() method");
  }
  instance_->decide = instance_->law.attr("decide");
  instance_->owner = py::capsule(this, "jamlab observations");
}

PythonLaw::~PythonLaw() = default;

std::string PythonLaw::name() const { return name_; }

void PythonLaw::decide(const control::Observations& observations, control::Decisions& decisions) {
  const Eigen::Index n = observations.speed.size();
  const auto fail = [&](const std::string& problem) {
    return SimulationError(
        fmt::format("python law {}: decide() at t = {} s: {}", name_, formatNumber(observations.time), problem));
  };
  const py::handle owner = instance_->owner;
  const py::array views[] = {view(observations.speed, owner), view(observations.gap, owner),
                             view(observations.leader_speed, owner), view(observations.leader, owner),
                             view(observations.destination, owner)};
  static constexpr const char* kViewNames[] = {"speed", "gap", "leader_speed", "leader", "destination"};
  {
    py::object result;
    try {
      result = instance_->decide(observations.time, observations.step_length, views[0], views[1], views[2], views[3],
                                 views[4]);
    } catch (py::error_already_set& error) {
      throw fail("raised " + describe(error, instance_->script));
    }
    if (result.is_none()) throw fail("returned None, not the commanded speeds");

    // Copies one returned array into a column of the decisions.
    const auto take = [&](const py::handle& value, const char* what, auto& column) {
      using Scalar = typename std::decay_t<decltype(column)>::Scalar;
      const auto array = py::array_t<Scalar, py::array::c_style | py::array::forcecast>::ensure(value);
      if (!array) throw fail(fmt::format("its {} is not a sequence of numbers", what));
      if (array.ndim() != 1 || array.shape(0) != n) {
        throw fail(fmt::format("its {} has shape {}, expected ({},) for the {} vehicles it drives", what,
                               shapeText(array), n, n));
      }
      std::copy(array.data(), array.data() + n, column.data());
    };
    if (py::isinstance<py::dict>(result)) {
      const py::dict parts = result.cast<py::dict>();
      if (!parts.contains("command")) throw fail("returned a dict without \"command\"");
      for (const auto& [key, value] : parts) {
        const std::string part = py::str(key).cast<std::string>();
        if (part == "command") {
          take(value, "command", decisions.command);
        } else if (part == "mode") {
          take(value, "mode", decisions.mode);
        } else if (part == "stickiness") {
          take(value, "stickiness", decisions.stickiness);
        } else if (part == "damper") {
          take(value, "damper", decisions.damper);
          for (Eigen::Index k = 0; k < n; ++k) {
            if (decisions.damper[k] < -1 || decisions.damper[k] > 2) {
              throw fail(fmt::format("its damper[{}] is {}; a damper is -1 (none shown), 0 (none), 1 (stopped) or "
                                     "2 (moving)",
                                     k, decisions.damper[k]));
            }
          }
        } else {
          throw fail(fmt::format("returned a dict with \"{}\" (known: command, mode, damper, stickiness)", part));
        }
      }
    } else {
      take(result, "result", decisions.command);
    }
  }
  // The result is gone: any reference to a view beyond ours is one the law kept.
  for (std::size_t k = 0; k < std::size(views); ++k) {
    if (views[k].ref_count() > 1) {
      throw fail(fmt::format("it kept the `{}` array (or a slice of it) past the call; the arrays are views of "
                             "jamlab's memory, valid during the call only: keep a copy ({}.copy())",
                             kViewNames[k], kViewNames[k]));
    }
  }
}

}  // namespace jamlab::laws
