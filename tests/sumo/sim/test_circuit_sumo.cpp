// Real SUMO runs of the circuit: safety, lap counts, odometers against SUMO's own, the
// trajectory's consistency with the commands and the summary, and determinism.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "common/errors.hpp"
#include "config/experiment.hpp"
#include "config/law_contexts.hpp"
#include "sim/circuit_scenario.hpp"
#include "sim/run.hpp"
#include "support/csv.hpp"
#include "support/files.hpp"

namespace jamlab::circuit {
namespace {

using namespace jamlab::testing;

using sim::CircuitResults;

// The stepping kernel on the circuit, as jamlab runs one: the scenario and the run over it.
struct CircuitRun {
  CircuitRun(const config::Experiment& e, const std::filesystem::path& directory) : scenario(e), steps(e, scenario, directory) {}
  bool advance() { return steps.advance(); }
  void run() { steps.run(); }
  void finish() { steps.finish(); }
  const Ring& ring() const { return scenario.ring(); }
  const sumo::Session& session() const { return scenario.session(); }
  CircuitResults results() const { return scenario.circuitResults(steps.step()); }

  sim::CircuitScenario scenario;
  sim::Run steps;
};

config::Experiment experiment(const ScratchDirectory& dir, const std::vector<std::string>& overrides) {
  writeFile(dir / "circuit.toml", "scenario = \"circuit\"\n");
  return config::loadExperiment(dir / "circuit.toml", overrides);
}

// One parsed row of trajectories.csv, the columns the checks need.
struct Row {
  double time, s, distance, speed, command;
  int robot, lap, mode;
  std::string damper;
  double stickiness, gap;  // NaN where the cell is empty
};

std::vector<Row> readTrajectory(const std::filesystem::path& path) {
  const CsvTable table(path);
  EXPECT_EQ(table.header() + "\n", output::TrajectoryWriter::kHeader);
  std::vector<Row> rows;
  for (std::size_t k = 0; k < table.size(); ++k) {
    EXPECT_EQ(table.cells(k).size(), 17u) << k;
    rows.push_back({table.number(k, "time"), table.number(k, "s"), table.number(k, "distance"),
                    table.number(k, "speed"), table.number(k, "command"), table.integer(k, "robot"),
                    table.integer(k, "lap"), table.integer(k, "mode", 0), table.text(k, "damper"),
                    table.number(k, "D", std::nan("")), table.number(k, "gap", std::nan(""))});
  }
  return rows;
}

class CircuitPerControl : public ::testing::TestWithParam<std::string> {};

// 20 robots, 3 laps, one robot braked for 20 s at t = 60 s so that every mode and damper
// has something to do.
TEST_P(CircuitPerControl, TwentyRobotsSafeAndConsistentWithSumo) {
  ScratchDirectory dir;
  const config::Experiment e =
      experiment(dir, {"control=" + GetParam(), "circuit.laps=3", "perturbation.robot=5", "perturbation.start=60",
                       "perturbation.duration=20"});
  CircuitRun run(e, dir.path());
  double worst_odometer_error = 0.0;
  double worst_position_error = 0.0;
  while (run.advance()) {
    for (Eigen::Index i = 0; i < run.ring().size(); ++i) {
      const auto robot = static_cast<std::size_t>(i);
      worst_odometer_error =
          std::max(worst_odometer_error, std::abs(run.ring().distance()[i] - run.session().odometer(robot)));
      // The run follows each robot's edge itself; check it against the edge SUMO reports
      // (the default loop: four 30 m edges in driving order).
      const sumo::RobotPlace place = run.session().place(robot);
      ASSERT_GE(place.edge, 0);
      const double off = std::abs(30.0 * place.edge + place.lane_position - run.ring().position()[i]);
      worst_position_error = std::max(worst_position_error, std::min(off, 120.0 - off));
    }
  }
  run.finish();
  const CircuitResults results = run.results();

  EXPECT_EQ(results.collisions, 0);
  EXPECT_EQ(results.teleports, 0);
  EXPECT_LT(worst_odometer_error, 1e-6);
  EXPECT_LT(worst_position_error, 1e-6);
  EXPECT_EQ(results.min_laps, 3);
  EXPECT_LE(results.max_laps, 4);
  for (Eigen::Index i = 0; i < run.ring().size(); ++i) {
    EXPECT_GE(run.ring().distance()[i], 3 * 120.0 - 1e-6);
  }

  const auto rows = readTrajectory(dir / "trajectories.csv");
  ASSERT_EQ(rows.size(), 20u * static_cast<std::size_t>(results.steps + 1));
  // Rows come robot by robot within each time: row k + 20 is the same robot one step later.
  std::size_t checked = 0;
  for (std::size_t k = 0; k + 20 < rows.size(); ++k) {
    ASSERT_EQ(rows[k + 20].robot, rows[k].robot);
    ASSERT_DOUBLE_EQ(rows[k + 20].time, rows[k].time + 1.0);
    EXPECT_NEAR(rows[k + 20].speed, rows[k].command, 1e-6) << "robot " << rows[k].robot << " at " << rows[k].time;
    ++checked;
  }
  EXPECT_GT(checked, 0u);
  EXPECT_DOUBLE_EQ(rows.back().time, results.circulating_time.value());

  // The summary's mean velocity follows from the final odometers in the trajectory.
  double total = 0.0;
  for (std::size_t k = rows.size() - 20; k < rows.size(); ++k) total += rows[k].distance;
  EXPECT_NEAR(results.mean_velocity, total / (20.0 * results.circulating_time.value()), 1e-5);

  std::map<int, int> modes;
  std::map<std::string, int> dampers;
  for (const Row& r : rows) {
    ++modes[r.mode];
    ++dampers[r.damper];
  }
  EXPECT_GT(modes[1], 0);  // at least the perturbed robot
  EXPECT_GT(modes[3], 0);
  if (GetParam() == "previous") {
    EXPECT_EQ(dampers["stopped"] + dampers["moving"], 0);
  }
  if (GetParam() == "acc2") {
    EXPECT_GT(dampers["moving"], 0);
  }
  if (GetParam() == "acc1") {
    EXPECT_EQ(dampers["moving"], 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Controls, CircuitPerControl, ::testing::Values("previous", "acc1", "acc2"));

class CircuitStoppedDamper : public ::testing::TestWithParam<std::string> {};

// Two robots; the one ahead is braked to a stop for 100 s, far ahead of the other, which
// drives in mode 3 and so feels the damper of eq. (1) with D = 1 / gap.
TEST_P(CircuitStoppedDamper, FollowsEquationOne) {
  ScratchDirectory dir;
  const config::Experiment e = experiment(dir, {"control=" + GetParam(), "circuit.robots=2", "circuit.laps=3",
                                                "perturbation.robot=1", "perturbation.start=60",
                                                "perturbation.duration=100"});
  CircuitRun run(e, dir.path());
  run.run();
  run.finish();
  EXPECT_EQ(run.results().collisions, 0);
  const control::ControlLaw law(e.run.control.law, config::lawContext(e).parameters, config::lawContext(e).robot_length,
                                e.run.step_length);
  int damped = 0;
  for (const Row& r : readTrajectory(dir / "trajectories.csv")) {
    if (r.damper != "stopped") continue;
    ++damped;
    EXPECT_EQ(r.mode, 3);
    EXPECT_NEAR(r.stickiness, 1.0 / r.gap, 1e-6);
    EXPECT_NEAR(r.command, r.speed + law.freeAcceleration(r.speed) - r.stickiness * r.speed, 1e-5) << r.time;
  }
  EXPECT_GT(damped, 5);
}

INSTANTIATE_TEST_SUITE_P(Controls, CircuitStoppedDamper, ::testing::Values("acc1", "acc2"));

TEST(CircuitSensingDelay, TheLawSeesTheGapOfOneStepAgo) {
  ScratchDirectory dir;
  const config::Experiment e = experiment(dir, {"robot.sensing_delay=1.0", "circuit.laps=2", "perturbation.robot=0",
                                                "perturbation.start=30", "perturbation.duration=10"});
  CircuitRun run(e, dir.path());
  run.run();
  run.finish();
  EXPECT_EQ(run.results().collisions, 0);
  const auto rows = readTrajectory(dir / "trajectories.csv");
  // Robot 0's leader is robot 1 (even placement). Its recorded gap at t is the true gap at t − 1.
  std::map<double, std::map<int, double>> s_at;
  for (const Row& r : rows) s_at[r.time][r.robot] = r.s;
  int checked = 0;
  for (const Row& r : rows) {
    if (r.robot != 0 || r.time < 1.0) continue;
    const auto& before = s_at[r.time - 1.0];
    const double true_gap = std::fmod(before.at(1) - before.at(0) + 120.0, 120.0) - 0.5;
    EXPECT_NEAR(r.gap, true_gap, 2e-4) << r.time;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(CircuitAlone, OneRobotDoesTwoHundredLapsInTheHandComputedTime) {
  // 29 s to reach 2.1 m/s covering 26.15 m, then 2.1 m per step: 24000 m are passed after
  // 29 + ceil((24000 − 26.15) / 2.1) = 29 + 11417 = 11446 s.
  ScratchDirectory dir;
  const config::Experiment e = experiment(dir, {"circuit.robots=1", "output.trajectory_until=40"});
  CircuitRun run(e, dir.path());
  run.run();
  run.finish();
  const CircuitResults results = run.results();
  EXPECT_EQ(results.circulating_time, 11446.0);
  EXPECT_EQ(results.collisions, 0);
  EXPECT_EQ(results.min_laps, 200);
  const auto rows = readTrajectory(dir / "trajectories.csv");
  ASSERT_EQ(rows.size(), 41u);
  EXPECT_NEAR(rows[14].speed, 0.70, 1e-9);
  EXPECT_NEAR(rows[28].speed, 2.02, 1e-9);
  EXPECT_NEAR(rows[29].speed, 2.1, 1e-9);
  EXPECT_NEAR(rows[29].distance, 26.15, 1e-4);
  EXPECT_EQ(rows[0].mode, 3);
}

TEST(CircuitPlacement, QueueStartsAtRestAndDissolves) {
  ScratchDirectory dir;
  const config::Experiment e = experiment(dir, {"circuit.placement=\"queue\"", "circuit.queue_head=10", "circuit.laps=2"});
  CircuitRun run(e, dir.path());
  EXPECT_NEAR(run.ring().position()[0], 10.0, 1e-9);
  EXPECT_NEAR(run.ring().position()[1], 10.0 - 3.5, 1e-9);
  EXPECT_NEAR(run.ring().position()[19], std::fmod(10.0 - 19 * 3.5 + 120.0, 120.0), 1e-9);
  EXPECT_EQ(run.ring().leader(1), 0);
  run.run();
  run.finish();
  EXPECT_EQ(run.results().collisions, 0);
  EXPECT_EQ(run.results().min_laps, 2);
}

// circuit.placement_jitter: each robot lies within the jitter of its even position (SUMO
// placed it there: the run checks that), the draws follow the seed, and the run is safe.
TEST(CircuitPlacement, JitterDisplacesEachRobotWithinItsBoundBySeed) {
  ScratchDirectory dir;
  const auto positions = [&](const char* seed) {
    const config::Experiment e = experiment(dir, {"circuit.placement_jitter=0.3", std::string("seed=") + seed});
    CircuitRun run(e, dir.path());
    std::vector<double> s(run.ring().position().begin(), run.ring().position().end());
    run.finish();
    return s;
  };
  const auto first = positions("1");
  double largest = 0.0;
  for (std::size_t k = 0; k < first.size(); ++k) {
    const double even = 6.0 * static_cast<double>(k);
    const double error = std::remainder(first[k] - even, 120.0);
    EXPECT_LE(std::abs(error), 0.3 + 1e-9) << "robot " << k;
    largest = std::max(largest, std::abs(error));
  }
  EXPECT_GT(largest, 0.1);  // displaced, not even
  EXPECT_EQ(positions("1"), first);
  EXPECT_NE(positions("2"), first);

  const config::Experiment e = experiment(dir, {"circuit.placement_jitter=0.3", "circuit.laps=3"});
  CircuitRun run(e, dir.path());
  run.run();
  run.finish();
  EXPECT_EQ(run.results().collisions, 0);
  EXPECT_EQ(run.results().min_laps, 3);
}

// Edges shorter than a robot drives in a step (2 m against 2.1 m): the loop tracker follows
// robots over whole edges within a step, and the odometer stays SUMO's.
TEST(CircuitRing, EdgesShorterThanOneStepAreFollowed) {
  ScratchDirectory dir;
  const std::string make_ring = std::string(JAMLAB_SOURCE_DIR) + "/scripts/make-ring --perimeter 8 --edges 4 --out " +
                                dir.path().string() + " > /dev/null";
  ASSERT_EQ(std::system(make_ring.c_str()), 0);
  const config::Experiment e = config::loadExperiment(dir / "ring.toml", {"circuit.robots=1", "circuit.laps=20"});
  CircuitRun run(e, dir.path());
  double worst_odometer_error = 0.0;
  while (run.advance()) {
    worst_odometer_error = std::max(worst_odometer_error, std::abs(run.ring().distance()[0] - run.session().odometer(0)));
  }
  run.finish();
  EXPECT_EQ(run.results().min_laps, 20);
  EXPECT_LT(worst_odometer_error, 1e-6);
}

// A ring from scripts/make-ring drives like the circuit: every robot does its laps.
TEST(CircuitRing, MakeRingNetsRun) {
  ScratchDirectory dir;
  const std::string make_ring = std::string(JAMLAB_SOURCE_DIR) + "/scripts/make-ring --perimeter 300 --edges 5 --out " +
                                dir.path().string() + " > /dev/null";
  ASSERT_EQ(std::system(make_ring.c_str()), 0);
  const config::Experiment e = config::loadExperiment(dir / "ring.toml", {"circuit.robots=50", "circuit.laps=2"});
  CircuitRun run(e, dir.path());
  run.run();
  run.finish();
  EXPECT_EQ(run.results().collisions, 0);
  EXPECT_EQ(run.results().min_laps, 2);
}

TEST(CircuitDuration, StopsAtTheDurationShortOfTheLaps) {
  ScratchDirectory dir;
  const config::Experiment e = experiment(dir, {"duration=50"});
  CircuitRun run(e, dir.path());
  run.run();
  run.finish();
  EXPECT_EQ(run.results().steps, 50);
  EXPECT_FALSE(run.results().circulating_time.has_value()) << "cut short of its laps: no circulating time";
  EXPECT_EQ(run.results().cut_at, 50.0);
  EXPECT_LT(run.results().max_laps, 200);
  EXPECT_EQ(readTrajectory(dir / "trajectories.csv").size(), 20u * 51u);
}

TEST(CircuitDeterminism, SameSeedSameBytesOtherSeedOtherBytes) {
  const std::vector<std::string> noisy = {"circuit.laps=2", "noise.sigma=0.05", "control=acc2"};
  auto trajectory = [&](std::uint64_t seed) {
    ScratchDirectory dir;
    auto overrides = noisy;
    overrides.push_back("seed=" + std::to_string(seed));
    const config::Experiment e = experiment(dir, overrides);
    CircuitRun run(e, dir.path());
    run.run();
    run.finish();
    EXPECT_EQ(run.results().collisions, 0);
    return readFile(dir / "trajectories.csv");
  };
  const std::string first = trajectory(7);
  EXPECT_GT(first.size(), 1000u);
  EXPECT_EQ(first, trajectory(7));
  EXPECT_NE(first, trajectory(8));
}

}  // namespace
}  // namespace jamlab::circuit

namespace jamlab::circuit {
namespace {

// What is written must not change what is simulated: the trajectory window only selects
// rows, and switching the trajectory off leaves the results as they were.
TEST(CircuitDeterminism, OutputSettingsDoNotChangeTheRun) {
  const std::vector<std::string> perturbed = {"circuit.laps=2", "noise.sigma=0.05", "perturbation.robot=3",
                                              "perturbation.start=20", "perturbation.duration=10"};
  auto simulate = [&](const std::vector<std::string>& output) {
    ScratchDirectory dir;
    auto overrides = perturbed;
    overrides.insert(overrides.end(), output.begin(), output.end());
    const config::Experiment e = experiment(dir, overrides);
    CircuitRun run(e, dir.path());
    run.run();
    run.finish();
    const std::string trajectory = e.output.trajectory ? readFile(dir / "trajectories.csv") : "";
    return std::make_pair(trajectory, run.results().toJson().dump());
  };
  const auto [full, full_results] = simulate({});
  const auto [window, window_results] = simulate({"output.trajectory_from=30", "output.trajectory_until=60"});
  const auto [none, no_trajectory_results] = simulate({"output.trajectory=false"});

  std::istringstream rows(full);
  std::string line;
  std::getline(rows, line);
  std::string expected_window = line + "\n";
  while (std::getline(rows, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    if (t >= 30.0 && t <= 60.0) expected_window += line + "\n";
  }
  EXPECT_EQ(window, expected_window);
  EXPECT_EQ(std::count(window.begin(), window.end(), '\n'), 1 + 31 * 20);
  EXPECT_EQ(window_results, full_results);
  EXPECT_EQ(no_trajectory_results, full_results);
  EXPECT_EQ(none, "");
}

}  // namespace
}  // namespace jamlab::circuit
