// The example Python laws driving real SUMO runs through `jamlab run`: the car ring of
// experiments/sugiyama-ring.toml completes its laps without a collision, the same seed gives
// the same bytes, and a law that fails to load or to decide fails the way bad input and a
// failed run do (exit 2 with nothing written; exit 1 with the summary saying why).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <ostream>
#include <string>

#include "support/jamlab_binary.hpp"
#include "support/summary.hpp"

namespace {

namespace fs = std::filesystem;
using namespace jamlab::testing;

const std::string kRing = std::string(JAMLAB_SOURCE_DIR) + "/experiments/sugiyama-ring.toml";
const std::string kLaws = std::string(JAMLAB_SOURCE_DIR) + "/examples/laws/";

struct RingCase {
  std::string law;        // python:<file>:<class>
  std::string overrides;  // --set ... for this law
  int laps;
};

// gtest prints the law, not the struct's bytes.
void PrintTo(const RingCase& c, std::ostream* out) { *out << c.law << " " << c.overrides; }

class PythonLawRing : public ::testing::TestWithParam<RingCase> {};

TEST_P(PythonLawRing, CompletesItsLapsWithoutCollisionAndRepeatsByteForByte) {
  ScratchDirectory dir;
  const RingCase& c = GetParam();
  const std::string arguments = "run " + kRing + " --set control=" + c.law + " --set sumo.sigma=0 --set circuit.laps=" +
                                std::to_string(c.laps) + " " + c.overrides + " --out ";
  const auto first = runJamlab(dir, arguments + (dir / "first").string());
  ASSERT_EQ(first.status, 0) << first.stderr_text;
  const auto summary = readRunSummary(dir / "first");
  const auto& results = summary["results"];
  EXPECT_EQ(results["status"], "completed");
  EXPECT_EQ(results["collisions"], 0);
  EXPECT_EQ(results["teleports"], 0);
  EXPECT_GE(results["laps"]["min"].get<int>(), c.laps);
  EXPECT_GT(results["mean_velocity"].get<double>(), 1.0);  // m/s: the cars drive, they do not creep
  EXPECT_EQ(summary["configuration"]["python_law"]["sha256"].get<std::string>().size(), 64u);

  const auto second = runJamlab(dir, arguments + (dir / "second").string());
  ASSERT_EQ(second.status, 0) << second.stderr_text;
  const std::string trajectory = readFile(dir / "first" / "trajectories.csv");
  EXPECT_GT(trajectory.size(), 1000u);
  EXPECT_EQ(trajectory, readFile(dir / "second" / "trajectories.csv"));
}

INSTANTIATE_TEST_SUITE_P(
    Examples, PythonLawRing,
    ::testing::Values(
        // 22 cars of 4 m on 230 m: 6.45 m gaps, beyond dx_3 at equal speeds, so the ring runs at U.
        RingCase{"python:" + kLaws + "follower_stopper.py:FollowerStopper", "--set law.v_des=6", 3},
        // PI with saturation starts from rest only where gaps exceed g_l = 7 m (its catch-up
        // speed): 8 cars, 24.75 m gaps.
        RingCase{"python:" + kLaws + "pi_saturation.py:PISaturation", "--set circuit.robots=8", 2}),
    [](const ::testing::TestParamInfo<RingCase>& param_info) {
      return param_info.param.law.find("follower") != std::string::npos ? "FollowerStopper" : "PISaturation";
    });

TEST(PythonLawRun, FollowerStopperDrivesTheRingAtItsTargetSpeed) {
  ScratchDirectory dir;
  const auto run = runJamlab(dir, "run " + kRing + " --set control=python:" + kLaws +
                                      "follower_stopper.py:FollowerStopper --set law.v_des=6 --set sumo.sigma=0 "
                                      "--set circuit.laps=3 --out " + (dir / "run").string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const auto results = readRunSummary(dir / "run")["results"];
  EXPECT_LE(results["mean_velocity"].get<double>(), 6.0 + 1e-9);
  EXPECT_GT(results["mean_velocity"].get<double>(), 5.0);
}

TEST(PythonLawRun, AClassWhoseConstructorRaisesIsBadInputAndNothingIsWritten) {
  ScratchDirectory dir;
  writeFile(dir / "law.py", "class Law:\n    def __init__(self, parameters, run):\n        raise RuntimeError('no')\n");
  const auto run = runJamlab(dir, "run " + kRing + " --set control=python:" + (dir / "law.py").string() +
                                      ":Law --out " + (dir / "run").string());
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.stderr_text, "jamlab: error: " + kRing + ": control: python law Law in " + (dir / "law.py").string() +
                                 ": its constructor raised RuntimeError: no (law.py, line 3, in __init__)\n");
  EXPECT_FALSE(fs::exists(dir / "run"));
}

TEST(PythonLawRun, AnUnknownLawParameterIsBadInputNamingTheKey) {
  ScratchDirectory dir;
  const auto run = runJamlab(dir, "run " + kRing + " --set control=python:" + kLaws +
                                      "pi_saturation.py:PISaturation --set law.v_max=3 --out " + (dir / "run").string());
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.stderr_text.find(": law.v_max: python law PISaturation in "), std::string::npos) << run.stderr_text;
  EXPECT_EQ(run.stderr_text.find('\n'), run.stderr_text.size() - 1);
  EXPECT_FALSE(fs::exists(dir / "run"));
}

TEST(PythonLawRun, ADecisionThatRaisesMidRunFailsTheRunWithThePythonError) {
  ScratchDirectory dir;
  writeFile(dir / "law.py", R"(class Law:
    def __init__(self, parameters, run):
        pass
    def decide(self, time, step_length, speed, gap, leader_speed, leader, destination):
        if time >= 5.0:
            raise KeyError("lost")
        return speed + 1.0
)");
  const auto run = runJamlab(dir, "run " + kRing + " --set control=python:" + (dir / "law.py").string() +
                                      ":Law --set sumo.sigma=0 --out " + (dir / "run").string());
  EXPECT_EQ(run.status, 1);
  const std::string error = "python law python:" + (dir / "law.py").string() +
                            ":Law: decide() at t = 5 s: raised KeyError: 'lost' (law.py, line 6, in decide)";
  EXPECT_NE(run.stderr_text.find("jamlab: run failed: " + error), std::string::npos) << run.stderr_text;
  const auto summary = readRunSummary(dir / "run");
  EXPECT_EQ(summary["results"]["status"], "failed");
  EXPECT_EQ(summary["results"]["error"], error);
}

// A law's bad command in a fleet names the robot as the trajectory numbers it (the law's own
// vehicle index beside it), at a time written as the step's time (0.1 s steps: "5.1").
TEST(PythonLawRun, ABadCommandInAFleetNamesTheTrajectorysRobot) {
  ScratchDirectory dir;
  writeFile(dir / "law.py", R"(import math
class Law:
    def __init__(self, parameters, run):
        pass
    def decide(self, time, step_length, speed, gap, leader_speed, leader, destination):
        out = speed + 0.1
        if time > 5.05:
            out[1] = math.nan
        return out
)");
  writeFile(dir / "mixed.toml", "include = \"" + std::string(JAMLAB_SOURCE_DIR) +
                                    "/experiments/stern-ring/ring.toml\"\nduration = 10.0\n"
                                    "[[fleet]]\nname = \"human\"\ncount = 20\ncontrol = \"sumo:Krauss\"\n"
                                    "[[fleet]]\nname = \"av\"\ncount = 2\ncontrol = \"python:" +
                                    (dir / "law.py").string() + ":Law\"\nindices = [3, 14]\n");
  const auto run = runJamlab(dir, "run " + (dir / "mixed.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.stderr_text.find(":Law commanded nan m/s to robot 14 (its vehicle 1) at t = 5.1 s (a command must be "
                                 "a finite speed >= 0)"),
            std::string::npos)
      << run.stderr_text;
}

}  // namespace
