// Real SUMO runs of the plant, checked from their output files alone: SUMO's own
// stop-output (stops.xml) against the tasks jamlab handed out (tasks.csv), the trajectory
// for the lanes driven, the summary for safety and completion.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/csv.hpp"
#include "support/jamlab_binary.hpp"
#include "support/summary.hpp"
#include "plant/layout.hpp"

namespace jamlab::plant {
namespace {

using namespace jamlab::testing;

struct StopRecord {
  int robot;
  std::string place;
  double started, ended;
};

std::vector<StopRecord> readStopOutput(const std::filesystem::path& path) {
  const std::regex stopinfo(R"re(<stopinfo id="r(\d+)".*?started="([0-9.]+)" ended="([0-9.]+)".*?busStop="([^"]+)")re");
  std::vector<StopRecord> stops;
  std::istringstream in(readFile(path));
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, stopinfo)) {
      stops.push_back({std::stoi(m[1]), m[4], std::stod(m[2]), std::stod(m[3])});
    }
  }
  return stops;
}

struct TaskRecord {
  int task, robot;
  std::vector<int> stations;
  std::vector<double> dwell;
  double discharge_dwell, initial_dwell, assigned_at, discharged_at;
};

std::vector<TaskRecord> readTasks(const std::filesystem::path& path) {
  std::vector<TaskRecord> tasks;
  const CsvTable table(path);
  EXPECT_EQ(table.header(), "task,robot,stations,station_dwells,discharge_dwell,initial_dwell,assigned_at,discharged_at");
  for (std::size_t k = 0; k < table.size(); ++k) {
    EXPECT_EQ(table.cells(k).size(), 8u) << k;
    TaskRecord t{table.integer(k, "task"), table.integer(k, "robot"), {}, {}, table.number(k, "discharge_dwell"),
                 table.number(k, "initial_dwell"), table.number(k, "assigned_at"), table.number(k, "discharged_at")};
    for (const auto& s : splitOn(table.text(k, "stations"), ' ')) {
      if (!s.empty()) t.stations.push_back(std::stoi(s));
    }
    for (const auto& s : splitOn(table.text(k, "station_dwells"), ' ')) {
      if (!s.empty()) t.dwell.push_back(std::stod(s));
    }
    tasks.push_back(t);
  }
  return tasks;
}

class PlantPerControl : public ::testing::TestWithParam<std::string> {};

TEST_P(PlantPerControl, EveryProductDischargedEveryStationVisitedWithItsFullDwell) {
  ScratchDirectory dir;
  const auto file = dir / "plant.toml";
  writeFile(file, "scenario = \"plant\"\ncontrol = \"" + GetParam() +
                      "\"\nseed = 4\n[plant]\nrobots = 6\nproducts = 24\nprobability = 0.6\n");
  const auto out = dir / "run";
  const auto run = runJamlab(dir, "run " + file.string() + " --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;

  const auto summary = readRunSummary(out);
  const auto& results = summary["results"];
  EXPECT_EQ(results["products"], 24);
  EXPECT_EQ(results["collisions"], 0);
  EXPECT_EQ(results["teleports"], 0);
  EXPECT_GT(results["operation_time"].get<double>(), 0.0);
  EXPECT_EQ(results["stations"].size(), 14u);

  const auto tasks = readTasks(out / "tasks.csv");
  const auto stops = readStopOutput(out / "stops.xml");
  ASSERT_EQ(tasks.size(), 24u);
  const double step = 1.0;
  double last_discharge = 0.0;
  for (const TaskRecord& t : tasks) {
    ASSERT_GE(t.discharged_at, t.assigned_at) << "task " << t.task;
    last_discharge = std::max(last_discharge, t.discharged_at);
    // The robot's stops from its arrival at the initial station to the end of discharging.
    std::vector<StopRecord> mine;
    for (const StopRecord& s : stops) {
      if (s.robot == t.robot && s.started >= t.assigned_at - 1e-9 && s.ended <= t.discharged_at + step + 1e-9) {
        mine.push_back(s);
      }
    }
    ASSERT_EQ(mine.size(), t.stations.size() + 2) << "task " << t.task;
    EXPECT_EQ(mine.front().place, "initial");
    EXPECT_GE(mine.front().ended - mine.front().started, t.initial_dwell - 1e-6);
    for (std::size_t k = 0; k < t.stations.size(); ++k) {
      const StopRecord& s = mine[k + 1];
      EXPECT_EQ(s.place, "station_" + std::to_string(t.stations[k])) << "task " << t.task;
      EXPECT_GE(s.ended - s.started, t.dwell[k] - 1e-6) << "task " << t.task << " " << s.place;
      EXPECT_LE(s.ended - s.started, t.dwell[k] + 2 * step) << "task " << t.task << " " << s.place;
    }
    EXPECT_EQ(mine.back().place, "discharge");
    EXPECT_GE(mine.back().ended - mine.back().started, t.discharge_dwell - 1e-6);
  }
  EXPECT_NEAR(results["operation_time"].get<double>(), last_discharge, step);

  // Route choice: a task with no station on a side bypasses it on the passing lane.
  std::map<int, std::vector<std::pair<double, std::string>>> edges_by_robot;
  const CsvTable trajectory(out / "trajectories.csv");
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    edges_by_robot[trajectory.integer(k, "robot")].emplace_back(trajectory.number(k, "time"), trajectory.text(k, "edge"));
  }
  int bypasses = 0;
  for (const TaskRecord& t : tasks) {
    const bool visits_right = std::any_of(t.stations.begin(), t.stations.end(), [](int s) { return s <= 4; });
    bool on_right = false, on_pass_right = false;
    for (const auto& [time, edge] : edges_by_robot[t.robot]) {
      if (time < t.assigned_at || time > t.discharged_at) continue;
      on_right |= edge == "right";
      on_pass_right |= edge == "pass_right";
    }
    EXPECT_EQ(on_right, visits_right) << "task " << t.task;
    EXPECT_EQ(on_pass_right, !visits_right) << "task " << t.task;
    bypasses += visits_right ? 0 : 1;
  }
  RecordProperty("bypasses_of_the_right_side", bypasses);
}

INSTANTIATE_TEST_SUITE_P(Controls, PlantPerControl, ::testing::Values("previous", "acc1", "acc2"));

TEST(PlantRouteChoice, LightTasksUseThePassingLanes) {
  // p = 0.1: most tasks skip whole sides, so the passing lanes carry traffic.
  ScratchDirectory dir;
  const auto file = dir / "plant.toml";
  writeFile(file, "scenario = \"plant\"\n[plant]\nrobots = 4\nproducts = 12\nprobability = 0.1\n");
  ASSERT_EQ(runJamlab(dir, "run " + file.string() + " --out " + (dir / "run").string()).status, 0);
  const std::string trajectory = readFile(dir / "run" / "trajectories.csv");
  for (const char* edge : {",pass_right,", ",pass_bottom,", ",pass_left,", ",link_nw_in,"}) {
    EXPECT_NE(trajectory.find(edge), std::string::npos) << edge;
  }
  const auto summary = readRunSummary(dir / "run");
  EXPECT_EQ(summary["results"]["collisions"], 0);
  EXPECT_EQ(summary["results"]["products"], 12);
}

// A robot stopped just past a diverge, its back still over the end of the lane it left, is
// an obstacle to a robot behind it bound for the other branch: SUMO counts the two as
// colliding at the junction. Dense light traffic under the paper preset (20 robots, p = 0.3)
// queued robots there; these seeds collided before the plant sensed that overhang.
TEST(PlantDiverge, ARobotWhoseBackOverhangsTheDivergeIsSeenFromTheOtherBranch) {
  const std::string preset = std::string(JAMLAB_SOURCE_DIR) + "/experiments/paper/plant-acc1-10.toml";
  for (const auto& [control, seed] : {std::pair{"acc1", 4}, {"previous", 1}, {"acc2", 1}}) {
    ScratchDirectory dir;
    const std::string out = (dir / "run").string();
    const auto result = runJamlab(dir, fmt::format("run {} --set control={} --set seed={} --set plant.robots=20 "
                                                   "--set plant.probability=0.3 --set allow_collisions=true "
                                                   "--set output.trajectory=false --out {}",
                                                   preset, control, seed, out));
    ASSERT_EQ(result.status, 0) << control << " " << result.stderr_text;
    const auto summary = readRunSummary(dir / "run");
    EXPECT_EQ(summary["results"]["collisions"], 0) << control << " seed " << seed;
    EXPECT_EQ(summary["results"]["products"], 200) << control << " seed " << seed;
  }
}

// One row of the plant's trajectory, the columns the kernel's checks need.
struct PlantRow {
  double time, s, speed, gap, command;
  int robot, mode, leader, products;  // products: its `lap`, the products it has discharged
  std::string edge;
};

std::vector<PlantRow> readPlantTrajectory(const std::filesystem::path& path) {
  std::vector<PlantRow> rows;
  const CsvTable table(path);
  for (std::size_t k = 0; k < table.size(); ++k) {
    rows.push_back({table.number(k, "time"), table.number(k, "s"), table.number(k, "speed"),
                    table.number(k, "gap", std::nan("")), table.number(k, "command"), table.integer(k, "robot"),
                    table.integer(k, "mode", 0),
                    table.integer(k, "leader", -1), table.integer(k, "lap"), table.text(k, "edge")});
  }
  return rows;
}

// A small plant run with `overrides` (and `fleets`, [[fleet]] tables); asserts it completed
// safely with every product.
std::filesystem::path runSmallPlant(const ScratchDirectory& dir, const std::string& name, const std::string& overrides,
                                    const std::string& fleets = "") {
  const auto file = dir / "plant.toml";
  writeFile(file, "scenario = \"plant\"\n[plant]\nrobots = 4\nproducts = 6\n" + fleets);
  const auto out = dir / name;
  const auto run = runJamlab(dir, "run " + file.string() + " " + overrides + " --out " + out.string());
  EXPECT_EQ(run.status, 0) << run.stderr_text;
  const auto summary = readRunSummary(out);
  EXPECT_EQ(summary["results"]["collisions"], 0) << overrides;
  EXPECT_EQ(summary["results"]["products"], 6) << overrides;
  return out;
}

// The stepping kernel's step features reach the plant as they reach the circuit. The
// perturbation brakes its robot at b = 0.2 m/s² in mode 1 for its duration, whatever the law says.
TEST(PlantKernel, ThePerturbationBrakesItsRobotAtB) {
  ScratchDirectory dir;
  const auto out = runSmallPlant(dir, "run", "--set perturbation.robot=1 --set perturbation.start=40 "
                                             "--set perturbation.duration=20");
  int braked = 0;
  for (const PlantRow& r : readPlantTrajectory(out / "trajectories.csv")) {
    if (r.robot != 1 || r.time < 40.0 || r.time >= 60.0) continue;
    EXPECT_EQ(r.mode, 1) << r.time;
    EXPECT_NEAR(r.command, std::max(0.0, r.speed - 0.2), 1e-6) << r.time;
    ++braked;
  }
  EXPECT_EQ(braked, 20);
}

// Speed noise moves the plant's free-driving commands, and the same seed gives the same bytes.
TEST(PlantKernel, SpeedNoiseChangesTheRunAndFollowsTheSeed) {
  ScratchDirectory dir;
  const auto quiet = runSmallPlant(dir, "quiet", "");
  const auto noisy = runSmallPlant(dir, "noisy", "--set noise.sigma=0.05");
  const auto again = runSmallPlant(dir, "again", "--set noise.sigma=0.05");
  const auto reseeded = runSmallPlant(dir, "reseeded", "--set noise.sigma=0.05 --set seed=2");
  EXPECT_NE(readFile(noisy / "trajectories.csv"), readFile(quiet / "trajectories.csv"));
  EXPECT_EQ(readFile(noisy / "trajectories.csv"), readFile(again / "trajectories.csv"));
  EXPECT_NE(readFile(noisy / "trajectories.csv"), readFile(reseeded / "trajectories.csv"));
}

// With robot.sensing_delay = 3 s (three steps) the law sees, and the trajectory records, the
// gap of three steps ago: where a robot and its leader then drove on one main-lane side (s
// runs along it), that gap is the leader's s less the robot's less a robot length.
TEST(PlantKernel, TheLawSeesTheGapOfThreeStepsAgo) {
  ScratchDirectory dir;
  const auto out = runSmallPlant(dir, "run", "--set robot.sensing_delay=3");
  std::map<double, std::map<int, PlantRow>> at;
  const auto rows = readPlantTrajectory(out / "trajectories.csv");
  for (const PlantRow& r : rows) at[r.time][r.robot] = r;
  // The gap between a robot and its leader on one main-lane side, from their rows at one time.
  const auto sideGap = [](const std::map<int, PlantRow>& rows_then, const PlantRow& robot) -> std::optional<double> {
    const bool main_side = robot.edge == "top" || robot.edge == "right" || robot.edge == "bottom" || robot.edge == "left";
    const auto leader = rows_then.find(robot.leader);
    if (!main_side || leader == rows_then.end() || leader->second.edge != robot.edge || leader->second.s < robot.s) {
      return std::nullopt;
    }
    return leader->second.s - robot.s - 0.5;
  };
  int checked = 0, told_apart = 0;  // told apart: the gap of now would differ
  for (const PlantRow& r : rows) {
    const auto before = at.find(r.time - 3.0);
    if (before == at.end() || before->second.count(r.robot) == 0) continue;
    const std::optional<double> then = sideGap(before->second, before->second.at(r.robot));
    if (!then) continue;
    EXPECT_NEAR(r.gap, *then, 2e-4) << "robot " << r.robot << " at " << r.time;
    ++checked;
    const std::optional<double> now = sideGap(at[r.time], r);
    told_apart += now && std::abs(*now - *then) > 1e-3 ? 1 : 0;
  }
  EXPECT_GT(checked, 20);
  EXPECT_GT(told_apart, 5);
}

// The trajectory's rows less their last column (a fleet run's `group`), and that column.
std::pair<std::string, std::vector<std::string>> splitOffLastColumn(const std::string& csv) {
  std::string rest;
  std::vector<std::string> last;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    const auto comma = line.rfind(',');
    rest += line.substr(0, comma) + "\n";
    last.push_back(line.substr(comma + 1));
  }
  return {rest, last};
}

// [[fleet]] groups reach the plant through the kernel's law groups: one fleet of every robot
// under the experiment's control runs the same plant, to the byte, as no fleet; two fleets each
// drive by their own law and car parameters.
TEST(PlantKernel, FleetsDriveTheirGroupsByTheirOwnLaws) {
  ScratchDirectory dir;
  const auto plain = runSmallPlant(dir, "plain", "");
  const auto one = runSmallPlant(dir, "one", "", "[[fleet]]\nname = \"all\"\ncount = 4\ncontrol = \"acc1\"\n");
  const auto [rows, groups] = splitOffLastColumn(readFile(one / "trajectories.csv"));
  EXPECT_EQ(rows, readFile(plain / "trajectories.csv"));
  EXPECT_EQ(readFile(one / "tasks.csv"), readFile(plain / "tasks.csv"));
  ASSERT_GT(groups.size(), 100u);
  EXPECT_EQ(groups.front(), "group");
  EXPECT_EQ(std::count(groups.begin(), groups.end(), "all"), static_cast<long>(groups.size() - 1));

  const auto two = runSmallPlant(dir, "two", "",
                                 "[[fleet]]\nname = \"fast\"\ncount = 2\ncontrol = \"acc1\"\n"
                                 "[[fleet]]\nname = \"slow\"\ncount = 2\ncontrol = \"acc2\"\n[fleet.robot]\nspeed_limit = 0.9\n"
                                 "acceleration_band_speeds = [0.5]\naccelerations = [0.05, 0.08]\n");
  const auto [two_rows, two_groups] = splitOffLastColumn(readFile(two / "trajectories.csv"));
  const auto plant_rows = readPlantTrajectory(two / "trajectories.csv");
  ASSERT_EQ(plant_rows.size() + 1, two_groups.size());
  double fastest_fast = 0.0, fastest_slow = 0.0;
  for (std::size_t k = 0; k < plant_rows.size(); ++k) {
    const PlantRow& r = plant_rows[k];
    EXPECT_EQ(two_groups[k + 1], r.robot < 2 ? "fast" : "slow") << r.robot;  // the next free vehicles, in order
    (r.robot < 2 ? fastest_fast : fastest_slow) = std::max(r.robot < 2 ? fastest_fast : fastest_slow, r.command);
  }
  EXPECT_LE(fastest_slow, 0.9 + 1e-9);  // its own robot.speed_limit, reached
  EXPECT_GT(fastest_slow, 0.85);
  EXPECT_GT(fastest_fast, 2.0);  // the experiment's 2.1 m/s
  const auto summary = readRunSummary(two);
  EXPECT_EQ(summary["configuration"]["plant"]["robots"], 4);
  EXPECT_EQ(summary["configuration"]["fleet"][1]["control"], "acc2");
}

// The plant's results per [[fleet]] group, as the circuit's: none without fleets; one group of
// every robot has the whole run's results; two groups' products, stop events and congestion
// stops add up to the whole's, each group's products are its robots' (the `lap` of their last
// trajectory rows), and the whole's mean velocity, the groups' weighted by their time in the
// plant, lies between theirs, the slow group's within its speed limit.
TEST(PlantKernel, EachFleetHasItsOwnResultsAndTheyAddUpToTheWhole) {
  ScratchDirectory dir;
  const auto results = [](const std::filesystem::path& run) {
    return readRunSummary(run)["results"];
  };
  EXPECT_FALSE(results(runSmallPlant(dir, "plain", "")).contains("groups"));

  const auto one = results(runSmallPlant(dir, "one", "", "[[fleet]]\nname = \"all\"\ncount = 4\ncontrol = \"acc1\"\n"));
  ASSERT_EQ(one["groups"].size(), 1u);
  const auto& all = one["groups"]["all"];
  EXPECT_EQ(all["vehicles"], 4);
  for (const char* field : {"mean_velocity", "products", "stop_events", "congestion_stop_events"}) {
    EXPECT_EQ(all[field], one[field]) << field;
  }

  const auto two_run = runSmallPlant(dir, "two", "",
                                     "[[fleet]]\nname = \"fast\"\ncount = 2\ncontrol = \"acc1\"\n"
                                     "[[fleet]]\nname = \"slow\"\ncount = 2\ncontrol = \"acc2\"\n[fleet.robot]\n"
                                     "speed_limit = 0.9\nacceleration_band_speeds = [0.5]\naccelerations = [0.05, 0.08]\n");
  const auto two = results(two_run);
  const auto& fast = two["groups"]["fast"];
  const auto& slow = two["groups"]["slow"];
  EXPECT_EQ(fast["vehicles"], 2);
  EXPECT_EQ(slow["vehicles"], 2);
  for (const char* field : {"products", "stop_events", "congestion_stop_events"}) {
    EXPECT_EQ(fast[field].get<long long>() + slow[field].get<long long>(), two[field].get<long long>()) << field;
  }
  std::map<int, int> products_of;  // robot → products, from its last row
  for (const PlantRow& r : readPlantTrajectory(two_run / "trajectories.csv")) products_of[r.robot] = r.products;
  EXPECT_EQ(fast["products"], products_of[0] + products_of[1]);  // the fleets' vehicles in declaration order
  EXPECT_EQ(slow["products"], products_of[2] + products_of[3]);
  EXPECT_GT(fast["products"], 0);
  EXPECT_GT(slow["products"], 0);
  const double whole = two["mean_velocity"], of_fast = fast["mean_velocity"], of_slow = slow["mean_velocity"];
  EXPECT_GT(of_slow, 0.0);
  EXPECT_LE(of_slow, 0.9);
  EXPECT_GT(of_fast, of_slow);
  EXPECT_GT(whole, of_slow);
  EXPECT_LT(whole, of_fast);
}

struct BadPlantInput {
  const char* name;
  const char* plant_table;
  const char* message;
};

void PrintTo(const BadPlantInput& bad, std::ostream* out) { *out << bad.name; }

class PlantBadInput : public ::testing::TestWithParam<BadPlantInput> {};

TEST_P(PlantBadInput, OneLineExitTwoNoRunDirectory) {
  ScratchDirectory dir;
  const auto file = dir / "plant.toml";
  writeFile(file, std::string("scenario = \"plant\"\n[plant]\n") + GetParam().plant_table);
  const auto run = runJamlab(dir, "run " + file.string() + " --out " + (dir / "run").string());
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.stderr_text, "jamlab: error: " + file.string() + GetParam().message + "\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run.partial"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PlantBadInput,
    ::testing::Values(
        BadPlantInput{"probability_above_one", "probability = 1.5\n", ": plant.probability: must lie in [0, 1], got 1.5"},
        BadPlantInput{"probability_negative", "probability = -0.1\n", ": plant.probability: must lie in [0, 1], got -0.1"},
        BadPlantInput{"zero_products", "products = 0\n", ": plant.products: must be at least 1, got 0"},
        BadPlantInput{"negative_dwell", "station_dwell = [-5, 80]\n",
                      ": plant.station_dwell: needs 0 <= min <= max, got [-5, 80]"},
        BadPlantInput{"inverted_dwell", "discharge_dwell = [40, 10]\n",
                      ": plant.discharge_dwell: needs 0 <= min <= max, got [40, 10]"},
        BadPlantInput{"dwell_not_a_range", "initial_dwell = [20]\n",
                      ": plant.initial_dwell: expected [min, max] in s, got 1 numbers"},
        BadPlantInput{"unknown_station", "stations = [1, 13]\n", ": plant.stations: unknown station 13 (stations are 1 to 12)"},
        BadPlantInput{"station_twice", "stations = [2, 2]\n", ": plant.stations: lists station 2 twice"},
        BadPlantInput{"unknown_assignment", "assignment = \"random\"\n",
                      ": plant.assignment: unknown assignment 'random' (known: even, fifo)"},
        BadPlantInput{"too_many_robots", "robots = 40\n",
                      ": plant.robots: 40 robots of 0.5 m do not fit on the 120 m loop at d_min = 3 m (at most 34)"}),
    [](const ::testing::TestParamInfo<BadPlantInput>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace jamlab::plant
