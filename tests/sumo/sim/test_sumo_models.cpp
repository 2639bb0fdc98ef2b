// SUMO's own car-following models as controls: no speed override, the same trajectory and
// summary files, and a trajectory that agrees with SUMO's own --fcd-output of the run.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>
#include <regex>
#include <sstream>

#include "support/csv.hpp"
#include "support/jamlab_binary.hpp"
#include "support/summary.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;

struct State {
  double s = 0.0;
  double speed = 0.0;
};

// fcd.xml as (time, robot) → loop position and speed; the circuit's edges are 30 m each.
std::map<std::pair<double, int>, State> readFcd(const std::filesystem::path& path) {
  const std::map<std::string, double> edge_start{{"top", 0.0}, {"right", 30.0}, {"bottom", 60.0}, {"left", 90.0}};
  const std::regex timestep(R"re(<timestep time="([0-9.]+)")re");
  const std::regex vehicle(R"re(<vehicle id="r(\d+)".*?speed="([0-9.]+)" pos="([0-9.]+)" lane="([a-z]+)_0")re");
  std::map<std::pair<double, int>, State> states;
  std::istringstream in(readFile(path));
  double time = -1.0;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, timestep)) {
      time = std::stod(m[1]);
    } else if (std::regex_search(line, m, vehicle)) {
      states[{time, std::stoi(m[1])}] = {std::fmod(edge_start.at(m[4]) + std::stod(m[3]), 120.0), std::stod(m[2])};
    }
  }
  return states;
}

class SumoModel : public ::testing::TestWithParam<std::string> {};

TEST_P(SumoModel, TrajectoryAgreesWithSumosFcdOutput) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "control = \"sumo:" + GetParam() +
                                  "\"\n[sumo]\nsigma = 0.0\n[circuit]\nlaps = 3\n[output]\nfcd = true\n");
  const auto run = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;

  const auto summary = readRunSummary(dir / "run");
  EXPECT_EQ(summary["configuration"]["control"], "sumo:" + GetParam());
  EXPECT_EQ(summary["results"]["collisions"], 0);
  EXPECT_GE(summary["results"]["laps"]["min"].get<int>(), 3);
  EXPECT_NE(readFile(dir / "run" / "circuit.rou.xml").find("carFollowModel=\"" + GetParam() + "\""), std::string::npos);

  const auto fcd = readFcd(dir / "run" / "fcd.xml");
  const CsvTable trajectory(dir / "run" / "trajectories.csv");
  std::size_t compared = 0;
  double worst_s = 0.0, worst_speed = 0.0;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    ASSERT_EQ(trajectory.cells(k).size(), 17u) << k;
    EXPECT_EQ(trajectory.text(k, "mode") + trajectory.text(k, "damper") + trajectory.text(k, "D") +
                  trajectory.text(k, "command"),
              "")
        << "mode, damper, D and command are ours only: row " << k;
    const auto it = fcd.find({trajectory.number(k, "time"), trajectory.integer(k, "robot")});
    ASSERT_NE(it, fcd.end()) << k;
    double ds = std::abs(trajectory.number(k, "s") - it->second.s);
    ds = std::min(ds, 120.0 - ds);  // across the wrap
    worst_s = std::max(worst_s, ds);
    worst_speed = std::max(worst_speed, std::abs(trajectory.number(k, "speed") - it->second.speed));
    ++compared;
  }
  EXPECT_GT(compared, 20u * 100u);
  // fcd.xml rounds to 0.01: positions and speeds agree to that rounding.
  EXPECT_LT(worst_s, 0.0051);
  EXPECT_LT(worst_speed, 0.0051);
}

INSTANTIATE_TEST_SUITE_P(Models, SumoModel, ::testing::Values("Krauss", "IDM"));

class SugiyamaPreset : public ::testing::TestWithParam<std::string> {};

TEST_P(SugiyamaPreset, TwentyTwoCarsCirculateSafely) {
  ScratchDirectory dir;
  const auto run = runJamlab(dir, "run " + std::string(JAMLAB_SOURCE_DIR) + "/experiments/sugiyama-ring.toml --set control=" +
                                      GetParam() + " --set circuit.laps=2 --out " + (dir / "run").string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const auto summary = readRunSummary(dir / "run");
  EXPECT_EQ(summary["configuration"]["circuit"]["robots"], 22);
  EXPECT_EQ(summary["configuration"]["circuit"]["perimeter"], 230.0);
  EXPECT_EQ(summary["results"]["collisions"], 0);
  EXPECT_EQ(summary["results"]["laps"]["min"], 2);
}

// Sugiyama et al. saw the jam move upstream at about 20 km/h; SUMO's Krauss with driver
// imperfection (sigma 0.5) forms one on the preset that the jam metrics find (by the
// preset's [jam] definition, from the summary) and time at -15 to -25 km/h.
TEST(SugiyamaJam, KraussFormsAJamThatMovesUpstreamAtAboutTwentyKmPerHour) {
  ScratchDirectory dir;
  const auto run = runJamlab(dir, "run " + std::string(JAMLAB_SOURCE_DIR) + "/experiments/sugiyama-ring.toml --out " +
                                      (dir / "run").string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const auto jam = readRunSummary(dir / "run")["results"]["jam_metrics"];
  EXPECT_TRUE(jam["jam_present"].get<bool>());
  const double front = jam["jam_front_speed_kmh"].get<double>();
  EXPECT_LT(front, -15.0);
  EXPECT_GT(front, -25.0);
}

INSTANTIATE_TEST_SUITE_P(Controls, SugiyamaPreset, ::testing::Values("sumo:Krauss", "sumo:IDM", "acc1"),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           return param.param == "acc1" ? std::string("acc1") : param.param.substr(5);
                         });

// The perturbation seeds SUMO's models too: robot 0 brakes at b for its duration through
// libsumo, then its model drives it again.
TEST(SumoModelPerturbation, BrakesTheRobotThenHandsItBack) {
  ScratchDirectory dir;
  const std::string preset = std::string(JAMLAB_SOURCE_DIR) + "/experiments/sugiyama-ring.toml";
  const auto run = runJamlab(dir, "run " + preset + " --set control=sumo:IDM --set sumo.sigma=0.0 --set duration=120"
                                      " --set perturbation.start=60 --set perturbation.duration=10 --out " +
                                      (dir / "run").string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  std::map<double, double> speed;  // robot 0's, by time
  std::map<double, std::string> command;
  const CsvTable trajectory(dir / "run" / "trajectories.csv");
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    if (trajectory.text(k, "robot") != "0") continue;
    speed[trajectory.number(k, "time")] = trajectory.number(k, "speed");
    command[trajectory.number(k, "time")] = trajectory.text(k, "command");
  }
  ASSERT_GT(speed.at(60.0), 1.0);
  // Commanded at 60..69 s, driven a step later: at most b = 4.5 m/s² less each step, to a stop.
  for (double t = 61.0; t <= 70.0; t += 1.0) {
    EXPECT_NEAR(speed.at(t), std::max(0.0, speed.at(t - 1.0) - 4.5), 1e-5) << t;
    EXPECT_FALSE(command.at(t - 1.0).empty()) << t;
  }
  EXPECT_EQ(speed.at(70.0), 0.0);
  EXPECT_TRUE(command.at(70.0).empty());  // handed back
  EXPECT_GT(speed.at(80.0), 1.0);         // and IDM drives it off again
}

// sumo.sigma is Krauss's alone: under IDM or jamlab's laws it does nothing, and the run says
// so on stderr and in its summary; the trajectory is the noise-free one.
TEST(SumoModelSigma, WhereSigmaDoesNothingTheRunSaysSo) {
  ScratchDirectory dir;
  const std::string preset = std::string(JAMLAB_SOURCE_DIR) + "/experiments/sugiyama-ring.toml";
  const auto run = [&](const std::string& control, const std::string& sigma) {
    return runJamlab(dir, "run " + preset + " --set control=" + control + " --set sumo.sigma=" + sigma +
                              " --set circuit.laps=2 --out " + (dir / (control.substr(control.find(':') + 1) + sigma)).string());
  };
  auto idm = run("sumo:IDM", "0.5");
  ASSERT_EQ(idm.status, 0) << idm.stderr_text;
  const std::string warning = "sumo.sigma = 0.5 does nothing: SUMO's IDM model has no driver imperfection (only Krauss "
                              "uses sigma); the run is noise-free";
  EXPECT_NE(idm.stderr_text.find("jamlab: warning: " + warning + "\n"), std::string::npos) << idm.stderr_text;
  EXPECT_EQ(readRunSummary(dir / "IDM0.5")["results"]["warnings"],
            nlohmann::json::array({warning}));
  ASSERT_EQ(run("sumo:IDM", "0.0").status, 0);
  EXPECT_EQ(readFile(dir / "IDM0.5" / "trajectories.csv"), readFile(dir / "IDM0.0" / "trajectories.csv"));

  const auto acc1 = run("acc1", "0.5");
  ASSERT_EQ(acc1.status, 0) << acc1.stderr_text;
  EXPECT_NE(acc1.stderr_text.find("jamlab: warning: sumo.sigma = 0.5 does nothing: jamlab's law acc1 drives"),
            std::string::npos)
      << acc1.stderr_text;
  const auto krauss = run("sumo:Krauss", "0.5");
  ASSERT_EQ(krauss.status, 0) << krauss.stderr_text;
  EXPECT_EQ(krauss.stderr_text.find("warning"), std::string::npos) << krauss.stderr_text;
  EXPECT_TRUE(readRunSummary(dir / "Krauss0.5")["results"]["warnings"].empty());
}

// Car parameters at Δt = 1 s make jamlab's laws alternate between two speeds each step: the
// run says so (stderr, summary); at Δt = 0.2 s the oscillation is gone and so is the warning.
TEST(StepOscillation, ACoarseStepIsReportedAndAFineOneIsNot) {
  ScratchDirectory dir;
  const std::string preset = std::string(JAMLAB_SOURCE_DIR) + "/experiments/sugiyama-ring.toml";
  const auto run = [&](const std::string& step) {
    return runJamlab(dir, "run " + preset + " --set control=acc1 --set sumo.sigma=0.0 --set circuit.laps=2 --set step_length=" +
                              step + " --set output.trajectory=false --out " + (dir / ("dt" + step)).string());
  };
  const auto coarse = run("1.0");
  ASSERT_EQ(coarse.status, 0) << coarse.stderr_text;
  EXPECT_NE(coarse.stderr_text.find("jamlab: warning: speeds oscillate from step to step in "), std::string::npos)
      << coarse.stderr_text;
  EXPECT_NE(coarse.stderr_text.find("Δt = 1 s is too coarse"), std::string::npos) << coarse.stderr_text;
  const auto coarse_results = readRunSummary(dir / "dt1.0")["results"];
  EXPECT_GT(coarse_results["step_oscillation"]["fraction"].get<double>(), 0.5);
  EXPECT_EQ(coarse_results["warnings"].size(), 1u);

  const auto fine = run("0.2");
  ASSERT_EQ(fine.status, 0) << fine.stderr_text;
  EXPECT_EQ(fine.stderr_text, "");
  const auto fine_results = readRunSummary(dir / "dt0.2")["results"];
  EXPECT_EQ(fine_results["step_oscillation"]["robot_steps"], 0);
  EXPECT_TRUE(fine_results["warnings"].empty());
}

TEST(SumoModelInput, OutputDirectoryWithAColonIsBadInput) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "[circuit]\nrobots = 2\nlaps = 1\n");
  const auto run = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "a:b").string());
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.stderr_text.find("SUMO reads a ':' in a file name as host:port"), std::string::npos) << run.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(dir / "a:b"));
}

TEST(SumoModelInput, UnknownModelAndSpeedNoiseAreBadInput) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "control = \"sumo:Gipps\"\n");
  auto run = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.stderr_text, "jamlab: error: " + (dir / "exp.toml").string() +
                                 ": control: unknown SUMO model 'Gipps' (known: Krauss, IDM, EIDM, ACC, CACC, W99)\n");
  writeFile(dir / "exp.toml", "control = \"sumo:IDM\"\n[noise]\nsigma = 0.1\n");
  run = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.stderr_text.find("noise.sigma: applies to jamlab's controls only"), std::string::npos) << run.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
}

}  // namespace
}  // namespace jamlab
