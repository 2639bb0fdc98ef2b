// Python laws through the embedded interpreter: the example laws' numbers worked by hand at
// a few states, the contract (parameters, the run's facts, what decide() may return), and
// every way a script can fail, each a one-line error naming the script and class.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "common/errors.hpp"
#include "config/experiment.hpp"
#include "config/law_contexts.hpp"
#include "control/speed_law.hpp"
#include "laws/make_law.hpp"
#include "laws/python_law.hpp"
#include "output/summary.hpp"
#include "sumo/session.hpp"
#include "sweep/run_reuse.hpp"
#include "support/files.hpp"

namespace jamlab::laws {
namespace {

using jamlab::testing::ScratchDirectory;
using jamlab::testing::writeFile;

constexpr double kInf = std::numeric_limits<double>::infinity();

const std::filesystem::path kExamples = std::filesystem::path(JAMLAB_SOURCE_DIR) / "examples" / "laws";

config::LawChoice pythonChoice(const std::filesystem::path& script, const std::string& class_name,
                               std::map<std::string, double> parameters = {}) {
  config::LawChoice choice;
  choice.kind = config::LawChoice::Kind::python;
  choice.python_script = script;
  choice.python_class = class_name;
  choice.parameters = std::move(parameters);
  return choice;
}

PythonLawRun runFacts(double speed_limit, double step_length) {
  return {speed_limit, step_length, 7, "exp.toml"};
}

control::Observations observations(std::initializer_list<double> speed, std::initializer_list<double> gap,
                                   std::initializer_list<double> leader_speed, double time = 0.0, double step = 0.5) {
  control::Observations o;
  o.resize(static_cast<Eigen::Index>(speed.size()));
  o.time = time;
  o.step_length = step;
  Eigen::Index k = 0;
  for (double v : speed) o.speed[k++] = v;
  k = 0;
  for (double g : gap) o.gap[k++] = g;
  k = 0;
  for (double v : leader_speed) o.leader_speed[k++] = v;
  for (k = 0; k < o.speed.size(); ++k) o.leader[k] = std::isfinite(o.gap[k]) ? static_cast<int>((k + 1) % o.speed.size()) : -1;
  o.destination.setConstant(control::kNoDestination);
  return o;
}

// The message of the InputError making the law throws, "" if none.
std::string makeError(const config::LawChoice& choice) {
  try {
    PythonLaw law(choice, runFacts(8.0, 0.5));
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// The message of the SimulationError deciding throws, "" if none.
std::string decideError(PythonLaw& law, const control::Observations& o) {
  control::Decisions d;
  try {
    control::decideWith(law, o, d);
  } catch (const SimulationError& error) {
    return error.what();
  }
  return "";
}

// A script in `dir` holding `source`.
std::filesystem::path script(const ScratchDirectory& dir, const std::string& source, const std::string& name = "law.py") {
  writeFile(dir / name, source);
  return dir / name;
}

TEST(PythonLaw, FollowerStopperCommandsTheSpeedOfEachRegionWorkedByHand) {
  PythonLaw law(pythonChoice(kExamples / "follower_stopper.py", "FollowerStopper"), runFacts(8.0, 0.5));
  EXPECT_EQ(law.name(), "python:" + (kExamples / "follower_stopper.py").string() + ":FollowerStopper");
  // Behind a leader at 3 m/s, own speed 5 m/s: dv- = -2, dx_1 = 4.5 + 4/3, dx_2 = 5.25 + 2,
  // dx_3 = 6 + 4; v~ = 3, U = 7.
  const auto o = observations({5, 5, 5, 5, 5}, {5.0, 6.5, 8.5, 12.0, kInf}, {3, 3, 3, 3, 0});
  control::Decisions d;
  control::decideWith(law, o, d);
  EXPECT_DOUBLE_EQ(d.command[0], 0.0);                                      // dx <= dx_1: stop
  EXPECT_DOUBLE_EQ(d.command[1], 3.0 * (6.5 - (4.5 + 4.0 / 3.0)) / (7.25 - (4.5 + 4.0 / 3.0)));  // 24/17
  EXPECT_NEAR(d.command[1], 24.0 / 17.0, 1e-12);
  EXPECT_NEAR(d.command[2], 3.0 + 4.0 * 1.25 / 2.75, 1e-12);                  // 3 + 20/11
  EXPECT_DOUBLE_EQ(d.command[3], 7.0);                                      // beyond dx_3: U
  EXPECT_DOUBLE_EQ(d.command[4], 7.0);                                      // no leader: U
  EXPECT_EQ(d.mode[0], 0);                                                  // the law shows no mode
  EXPECT_EQ(d.damper[0], -1);
}

TEST(PythonLaw, FollowerStopperKeepsToTheSpeedLimitAndItsTargetSpeedParameter) {
  const auto o = observations({5, 5}, {12.0, kInf}, {3, 0});
  control::Decisions d;
  PythonLaw limited(pythonChoice(kExamples / "follower_stopper.py", "FollowerStopper"), runFacts(2.1, 0.5));
  control::decideWith(limited, o, d);
  EXPECT_DOUBLE_EQ(d.command[0], 2.1);  // U = 7 capped at the run's speed limit
  EXPECT_DOUBLE_EQ(d.command[1], 2.1);
  PythonLaw slower(pythonChoice(kExamples / "follower_stopper.py", "FollowerStopper", {{"v_des", 4.0}}),
                   runFacts(8.0, 0.5));
  control::decideWith(slower, o, d);
  EXPECT_DOUBLE_EQ(d.command[0], 4.0);  // [law] v_des = 4
}

TEST(PythonLaw, FollowerStopperStopsForADestinationNearerThanItsLeader) {
  auto o = observations({2, 2}, {20.0, 20.0}, {2, 2});
  o.destination << 4.0, kInf;  // 4 m to a station: below dx_1 (dv- = -2 against a standing point)
  control::Decisions d;
  PythonLaw law(pythonChoice(kExamples / "follower_stopper.py", "FollowerStopper"), runFacts(8.0, 0.5));
  control::decideWith(law, o, d);
  EXPECT_DOUBLE_EQ(d.command[0], 0.0);
  EXPECT_DOUBLE_EQ(d.command[1], 7.0);
}

TEST(PythonLaw, PISaturationBlendsItsAverageAndTheLeaderOverTwoStepsWorkedByHand) {
  PythonLaw law(pythonChoice(kExamples / "pi_saturation.py", "PISaturation"), runFacts(8.0, 0.5));
  control::Decisions d;
  // Step 1, own speed 5 (U = 5, the last command = 5):
  //   0: gap 20, lead 5: alpha 1, beta 1/2, v_target = 5 + 13/23 -> (5 + 13/23)/2 + 5/2
  //   1: gap 5, lead 4: dx_s = 4, alpha 1/2, beta 3/4, v_target = 5 -> 3/4 (5/2 + 2) + 5/4
  //   2: gap 40, lead 6: alpha 1, v_target = 5 + 1 -> 6/2 + 5/2
  control::decideWith(law, observations({5, 5, 5}, {20, 5, 40}, {5, 4, 6}), d);
  const double first = 0.5 * (5.0 + 13.0 / 23.0) + 2.5;
  EXPECT_NEAR(d.command[0], first, 1e-12);
  EXPECT_NEAR(d.command[1], 4.625, 1e-12);
  EXPECT_NEAR(d.command[2], 5.5, 1e-12);
  // Step 2, own speed 6: U = (5 + 6)/2 = 5.5.
  control::decideWith(law, observations({6, 6, 6}, {20, 5, 40}, {6, 4, 6}, 0.5), d);
  EXPECT_NEAR(d.command[0], 0.5 * (5.5 + 13.0 / 23.0) + 0.5 * first, 1e-12);
  EXPECT_NEAR(d.command[1], 0.75 * (0.5 * 5.5 + 0.5 * 4.0) + 0.25 * 4.625, 1e-12);  // 4.71875
  EXPECT_NEAR(d.command[2], 0.5 * 6.5 + 0.5 * 5.5, 1e-12);
}

TEST(PythonLaw, PISaturationAveragesOverItsWindowOnlyAndSaturatesAtTheSpeedLimit) {
  // window 1 s at 0.5 s steps: two samples. Free road (alpha 1, beta 1/2, v_target = U + 1).
  PythonLaw law(pythonChoice(kExamples / "pi_saturation.py", "PISaturation", {{"window", 1.0}}), runFacts(3.0, 0.5));
  control::Decisions d;
  control::decideWith(law, observations({1}, {kInf}, {0}), d);  // U = 1: (2 + 1)/2
  EXPECT_NEAR(d.command[0], 1.5, 1e-12);
  control::decideWith(law, observations({2}, {kInf}, {0}), d);  // U = 1.5: (2.5 + 1.5)/2
  EXPECT_NEAR(d.command[0], 2.0, 1e-12);
  control::decideWith(law, observations({3}, {kInf}, {0}), d);  // U = 2.5 (1 m/s left the window)
  EXPECT_NEAR(d.command[0], 2.75, 1e-12);                        // (3.5 + 2)/2
  control::decideWith(law, observations({3}, {kInf}, {0}), d);  // U = 3: (4 + 2.75)/2 = 3.375, saturated
  EXPECT_DOUBLE_EQ(d.command[0], 3.0);
}

TEST(PythonLaw, TheClassGetsItsParametersTheRunsFactsAndReadOnlyArrays) {
  ScratchDirectory dir;
  const auto file = script(dir, R"(
import numpy as np
class Echo:
    parameters = {"gain": 2.0, "offset": 0.5}
    def __init__(self, parameters, run):
        self.parameters, self.run = parameters, run
    def decide(self, time, step_length, speed, gap, leader_speed, leader, destination):
        assert isinstance(time, float) and isinstance(step_length, float)
        assert all(a.ndim == 1 and not a.flags.writeable for a in (speed, gap, leader_speed, leader, destination))
        assert leader.dtype == np.int32 and speed.dtype == np.float64
        assert self.run == {"speed_limit": 8.0, "step_length": 0.5, "seed": 7}, self.run
        return {"command": self.parameters["gain"] * speed + self.parameters["offset"] + time,
                "mode": [3] * speed.size, "damper": np.full(speed.size, 2), "stickiness": leader + 0.25}
)");
  PythonLaw law(pythonChoice(file, "Echo", {{"gain", 3.0}}), runFacts(8.0, 0.5));
  control::Decisions d;
  const auto o = observations({1.0, 2.0}, {4.0, 5.0}, {2.0, 1.0}, 10.0);
  control::decideWith(law, o, d);
  EXPECT_DOUBLE_EQ(d.command[0], 3.0 * 1.0 + 0.5 + 10.0);
  EXPECT_DOUBLE_EQ(d.command[1], 3.0 * 2.0 + 0.5 + 10.0);
  EXPECT_EQ(d.mode[1], 3);
  EXPECT_EQ(d.damper[0], 2);
  EXPECT_DOUBLE_EQ(d.stickiness[0], 1.25);  // leader 1
  EXPECT_DOUBLE_EQ(d.stickiness[1], 0.25);  // leader 0
}

TEST(PythonLaw, AnUndeclaredParameterIsAnInputErrorNamingTheKeyAndTheClass) {
  const auto choice = pythonChoice(kExamples / "follower_stopper.py", "FollowerStopper", {{"v_dez", 7.0}});
  EXPECT_EQ(makeError(choice), "exp.toml: law.v_dez: python law FollowerStopper in " +
                                   (kExamples / "follower_stopper.py").string() +
                                   " declares no parameter 'v_dez' (it declares d1, d2, d3, dx1_0, dx2_0, dx3_0, v_des)");
  ScratchDirectory dir;
  const auto none = script(dir, "class Bare:\n    def __init__(self, p, r): pass\n    def decide(self, *a): return a[2]\n");
  EXPECT_EQ(makeError(pythonChoice(none, "Bare", {{"gain", 1.0}})),
            "exp.toml: law.gain: python law Bare in " + none.string() + " declares no parameter 'gain' (it declares none)");
}

TEST(PythonLaw, EveryWayTheScriptCannotBeMadeIsOneLineNamingScriptAndClass) {
  ScratchDirectory dir;
  const std::string prefix = "exp.toml: control: python law ";
  const auto missing = dir / "missing.py";
  EXPECT_EQ(makeError(pythonChoice(missing, "Law")), prefix + "Law in " + missing.string() + ": no such file");

  const auto syntax = script(dir, "class Law:\n    def decide(self\n", "syntax.py");
  EXPECT_EQ(makeError(pythonChoice(syntax, "Law")),
            prefix + "Law in " + syntax.string() +
                ": the script does not load: SyntaxError: '(' was never closed (syntax.py, line 2)");

  const auto importing = script(dir, "import no_such_module_anywhere\n", "importing.py");
  EXPECT_EQ(makeError(pythonChoice(importing, "Law")),
            prefix + "Law in " + importing.string() +
                ": the script does not load: ModuleNotFoundError: No module named 'no_such_module_anywhere' "
                "(importing.py, line 1, in <module>)");

  const auto other = script(dir, "class Other:\n    pass\n", "other.py");
  EXPECT_EQ(makeError(pythonChoice(other, "Law")), prefix + "Law in " + other.string() + ": the script defines no Law");

  const auto function = script(dir, "def Law(p, r):\n    return None\n", "function.py");
  EXPECT_EQ(makeError(pythonChoice(function, "Law")), prefix + "Law in " + function.string() + ": Law is not a class");

  const auto raising = script(dir, R"(
class Law:
    parameters = {"gain": 1.0}
    def __init__(self, parameters, run):
        if parameters["gain"] < 0:
            raise ValueError(f"gain must not be negative,\n got {parameters['gain']}")
    def decide(self, *arrays):
        return arrays[2]
)",
                              "raising.py");
  EXPECT_EQ(makeError(pythonChoice(raising, "Law", {{"gain", -1.0}})),
            prefix + "Law in " + raising.string() +
                ": its constructor raised ValueError: gain must not be negative, got -1.0 (raising.py, line 6, in "
                "__init__)");

  const auto no_decide = script(dir, "class Law:\n    def __init__(self, p, r): pass\n", "no_decide.py");
  EXPECT_EQ(makeError(pythonChoice(no_decide, "Law")), prefix + "Law in " + no_decide.string() + ": it has no decide() method");

  const auto bad_parameters = script(dir, "class Law:\n    parameters = {'gain': 'high'}\n", "bad_parameters.py");
  EXPECT_EQ(makeError(pythonChoice(bad_parameters, "Law")),
            prefix + "Law in " + bad_parameters.string() + ": its parameter 'gain' has a default that is not a number");
}

TEST(PythonLaw, ADecisionThatRaisesOrReturnsTheWrongThingIsASimulationErrorNamingTheLaw) {
  ScratchDirectory dir;
  const auto file = script(dir, R"(
import numpy as np
class Law:
    kept = None
    def __init__(self, parameters, run):
        pass
    def decide(self, time, step_length, speed, gap, leader_speed, leader, destination):
        if time == 1.0:
            return speed / 0.0 if False else 1.0 / (time - 1.0)
        if time == 2.0:
            return np.zeros((speed.size, 2))
        if time == 3.0:
            return np.full(speed.size, np.nan)
        if time == 4.0:
            Law.kept = speed[1:]
            return np.ones(speed.size)
        if time == 5.0:
            return None
        if time == 6.0:
            return {"speed": speed}
        if time == 7.0:
            return {"command": speed, "damper": [5] * speed.size}
        if time == 8.0:
            return "fast"
        return speed
)");
  PythonLaw law(pythonChoice(file, "Law"), runFacts(8.0, 0.5));
  const std::string at = "python law " + law.name() + ": decide() at t = ";
  EXPECT_EQ(decideError(law, observations({1, 2}, {3, 4}, {2, 1}, 0.0)), "");
  EXPECT_EQ(decideError(law, observations({1, 2}, {3, 4}, {2, 1}, 1.0)),
            at + "1 s: raised ZeroDivisionError: float division by zero (law.py, line 9, in decide)");
  EXPECT_EQ(decideError(law, observations({1, 2}, {3, 4}, {2, 1}, 2.0)),
            at + "2 s: its result has shape (2, 2), expected (2,) for the 2 vehicles it drives");
  EXPECT_EQ(decideError(law, observations({1, 2}, {3, 4}, {2, 1}, 3.0)),
            "law " + law.name() + " commanded nan m/s to robot 0 at t = 3 s (a command must be a finite speed >= 0)");
  EXPECT_EQ(decideError(law, observations({1, 2}, {3, 4}, {2, 1}, 4.0)),
            at + "4 s: it kept the `speed` array (or a slice of it) past the call; the arrays are views of jamlab's "
                 "memory, valid during the call only: keep a copy (speed.copy())");
  EXPECT_EQ(decideError(law, observations({1, 2}, {3, 4}, {2, 1}, 5.0)), at + "5 s: returned None, not the commanded speeds");
  EXPECT_EQ(decideError(law, observations({1, 2}, {3, 4}, {2, 1}, 6.0)), at + "6 s: returned a dict without \"command\"");
  EXPECT_EQ(decideError(law, observations({1, 2}, {3, 4}, {2, 1}, 7.0)),
            at + "7 s: its damper[0] is 5; a damper is -1 (none shown), 0 (none), 1 (stopped) or 2 (moving)");
  EXPECT_EQ(decideError(law, observations({1, 2}, {3, 4}, {2, 1}, 8.0)), at + "8 s: its result is not a sequence of numbers");
}

TEST(PythonLaw, TheExperimentResolvesTheScriptBesideItAndRecordsItsHash) {
  ScratchDirectory dir;
  std::filesystem::create_directories(dir / "laws");
  const auto file = script(dir, "class Law:\n    parameters = {'gain': 1.0}\n    def __init__(self, p, r): pass\n"
                                "    def decide(self, t, dt, speed, *rest): return speed\n", "laws/law.py");
  writeFile(dir / "exp.toml", "control = \"python:laws/law.py:Law\"\n[law]\ngain = 2.5\n");
  const config::Experiment e = config::loadExperiment(dir / "exp.toml");
  EXPECT_EQ(e.run.control.kind, config::LawChoice::Kind::python);
  EXPECT_EQ(e.run.control.python_script, file);
  EXPECT_EQ(e.run.control.python_class, "Law");
  EXPECT_EQ(e.run.control.parameters.at("gain"), 2.5);
  const auto configuration = config::resolvedConfiguration(e);
  EXPECT_EQ(configuration["control"], "python:" + file.string() + ":Law");
  EXPECT_EQ(configuration["law"]["gain"], 2.5);
  // sha256 of the script's bytes (as `sha256sum` prints it).
  EXPECT_EQ(configuration["python_law"]["sha256"].get<std::string>().size(), 64u);
  EXPECT_NE(makeLaw(e.law, config::lawContext(e)), nullptr);

  // A sweep reuses a run only while the script is the same.
  output::writeSummary(dir.path(), output::runSummary(e, sumo::version(), "libsumo", {{"status", "completed"}}));
  EXPECT_TRUE(sweep::mayReuse(dir.path(), sweep::identityNow(config::loadExperiment(dir / "exp.toml"))).reuse);
  writeFile(file, jamlab::testing::readFile(file) + "# changed\n");
  const auto verdict = sweep::mayReuse(dir.path(), sweep::identityNow(config::loadExperiment(dir / "exp.toml")));
  EXPECT_FALSE(verdict.reuse);
  EXPECT_EQ(verdict.reason, "configuration changed: python_law.sha256");
}

TEST(PythonLaw, AMissingScriptOrABadChoiceIsRefusedWhenTheExperimentLoads) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "control = \"python:nowhere.py:Law\"\n");
  try {
    config::loadExperiment(dir / "exp.toml");
    ADD_FAILURE() << "loaded";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), (dir / "exp.toml").string() + ": control: python law script " +
                                             (dir / "nowhere.py").string() + ": no such readable file");
  }
  writeFile(dir / "exp.toml", "control = \"python:law.py\"\n");
  try {
    config::loadExperiment(dir / "exp.toml");
    ADD_FAILURE() << "loaded";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), (dir / "exp.toml").string() +
                                             ": control: 'python:law.py' names no class: write python:<file.py>:<ClassName>");
  }
}

}  // namespace
}  // namespace jamlab::laws
