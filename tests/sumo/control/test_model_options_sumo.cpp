// The options of issues 11 and 19 in real SUMO runs: each shows its effect in trajectories.csv (and
// the literal reading does not), and no run collides. The "braked" circuit: 6 robots, one
// (robot 0) braked at b from t = 20 s to 60 s, so it stands still from about t = 25 s and its
// followers close up on it.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/csv.hpp"
#include "support/jamlab_binary.hpp"
#include "support/summary.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;

constexpr double kStopped = 1e-3;  // m/s, damper.stopped_speed
constexpr double kDmin = 3.0;      // m

struct Row {
  double time, speed, stickiness, gap, leader_speed, command;
  int robot, mode, leader;
  std::string damper;
};

struct RunOutputs {
  std::vector<Row> rows;
  nlohmann::json results;
  // rows by robot, then by whole second
  std::map<int, std::map<long, const Row*>> by_robot;
};

RunOutputs readRun(const std::filesystem::path& out) {
  RunOutputs run;
  const CsvTable table(out / "trajectories.csv");
  for (std::size_t k = 0; k < table.size(); ++k) {
    // Empty cells (no D without a damper; no gap, leader or leader speed without a leader in the plant).
    run.rows.push_back({table.number(k, "time"), table.number(k, "speed"), table.number(k, "D", 0.0),
                        table.number(k, "gap", std::nan("")), table.number(k, "leader_speed", std::nan("")),
                        table.number(k, "command"), table.integer(k, "robot"), table.integer(k, "mode"),
                        table.integer(k, "leader", -1), table.text(k, "damper")});
  }
  for (const Row& r : run.rows) run.by_robot[r.robot][std::lround(r.time)] = &r;
  run.results = readRunSummary(out)["results"];
  return run;
}

// A circuit run from `base` (experiment text) and overrides; asserts it completed, no collision.
RunOutputs runCircuit(const ScratchDirectory& dir, const std::string& name, const std::string& base,
               const std::string& overrides) {
  writeFile(dir / (name + ".toml"), base);
  const auto out = dir / name;
  const auto outcome = runJamlab(dir, "run " + (dir / (name + ".toml")).string() + " " + overrides + " --out " + out.string());
  EXPECT_EQ(outcome.status, 0) << outcome.stderr_text;
  RunOutputs run = readRun(out);
  EXPECT_EQ(run.results["collisions"], 0) << name;
  return run;
}

std::string braked(const std::string& control) {
  return "control = \"" + control +
         "\"\n[circuit]\nrobots = 6\nlaps = 3\n[perturbation]\nrobot = 0\nstart = 20\nduration = 40\n";
}

// The first whole second after `after` at which robot 0 drives again.
long firstMoveAfter(const RunOutputs& run, long after) {
  for (const auto& [t, row] : run.by_robot.at(0)) {
    if (t > after && row->speed >= kStopped) return t;
  }
  return -1;
}

// Lengths in rows of every standing spell that ends in driving, after the robot first drove.
std::vector<int> standingSpells(const RunOutputs& run) {
  std::vector<int> spells;
  for (const auto& [robot, rows] : run.by_robot) {
    bool moved = false;
    int spell = 0;
    long last = -2;
    for (const auto& [t, row] : rows) {
      if (t != last + 1) spell = 0;  // a robot outside the plant has no rows
      last = t;
      if (row->speed < kStopped) {
        if (moved) ++spell;
      } else {
        if (spell > 0) spells.push_back(spell);
        spell = 0;
        moved = true;
      }
    }
  }
  return spells;
}

// Without the penalty robot 0 drives again one step after its braking ends (the law asks at
// t = 60, SUMO drives it from t = 61); with a 10 s restart wait ten steps later, and every
// robot's standing spell lasts at least the 10 held steps plus the one it stopped in.
TEST(ModelOptions, RestartWaitHoldsAStoppedRobotExactlyThatLong) {
  ScratchDirectory dir;
  const RunOutputs literal = runCircuit(dir, "literal", braked("previous"), "");
  const RunOutputs penalised = runCircuit(dir, "penalised", braked("previous"), "--set robot.restart_wait=10");
  EXPECT_EQ(firstMoveAfter(literal, 30), 61);
  EXPECT_EQ(firstMoveAfter(penalised, 30), 71);
  const std::vector<int> spells = standingSpells(penalised);
  ASSERT_FALSE(spells.empty());
  EXPECT_GE(*std::min_element(spells.begin(), spells.end()), 11);
  const std::vector<int> literal_spells = standingSpells(literal);
  ASSERT_FALSE(literal_spells.empty());
  EXPECT_LT(*std::min_element(literal_spells.begin(), literal_spells.end()), 11);
}

// For 6 s after a decision in mode 1 or 2 no command exceeds the robot's speed; robot 0,
// in mode 1 under the perturbation until t = 59, first asks for more at t = 66.
TEST(ModelOptions, ReleaseDelayHoldsAccelerationAfterSafetyBraking) {
  ScratchDirectory dir;
  auto violations = [](const RunOutputs& run) {
    int count = 0;
    for (const auto& [robot, rows] : run.by_robot) {
      for (const auto& [t, row] : rows) {
        bool braked_recently = false;
        for (long k = 1; k <= 6; ++k) {
          const auto earlier = rows.find(t - k);
          braked_recently = braked_recently || (earlier != rows.end() && (earlier->second->mode == 1 || earlier->second->mode == 2));
        }
        if (braked_recently && row->command > row->speed + 1e-9) ++count;
      }
    }
    return count;
  };
  const RunOutputs literal = runCircuit(dir, "literal", braked("previous"), "");
  const RunOutputs held = runCircuit(dir, "held", braked("previous"), "--set robot.release_delay=6");
  EXPECT_GT(violations(literal), 0);
  EXPECT_EQ(violations(held), 0);
  EXPECT_EQ(firstMoveAfter(held, 30), 67);
}

// Halts of a run: the rows where a robot driving at >= stopped_speed is commanded below it.
// The trajectory rounds speeds to 1e-6 m/s, so rows within a factor 1.5 of the threshold
// (either side) are left out as undecidable.
struct Halt {
  int robot;
  long time;
  int mode;
};
std::vector<Halt> halts(const RunOutputs& run) {
  std::vector<Halt> out;
  for (const auto& [robot, rows] : run.by_robot) {
    for (const auto& [t, row] : rows) {
      if (row->speed >= 1.5 * kStopped && row->command < kStopped / 1.5) out.push_back({robot, t, row->mode});
    }
  }
  return out;
}

// Commands 0 in each of the `steps` rows after t.
bool heldAtZero(const RunOutputs& run, int robot, long t, int steps) {
  const auto& rows = run.by_robot.at(robot);
  for (long k = 1; k <= steps; ++k) {
    const auto row = rows.find(t + k);
    if (row == rows.end() || row->second->command != 0.0) return false;
  }
  return true;
}

// A 40 s dwell: robot 0, halted by the perturbation (mode 1) at t_h, commands 0 until
// t_h + 40 whatever its law asks, so it drives again at t_h + 42 instead of at 61 (the law asks
// at 60); every halt in mode 1 or 2, of any robot, is followed by 40 commands of 0. Under
// ACC (I) with the room reading and the objective area removed, followers creep to rest behind
// robot 0 (braked for 150 s) on their damper (mode 3) and are not held: they move on within
// the dwell.
TEST(ModelOptions, ProtectiveStopDwellHoldsOnlyAfterASafetyHalt) {
  ScratchDirectory dir;
  constexpr int kDwell = 40;
  const RunOutputs literal = runCircuit(dir, "literal", braked("previous"), "");
  const RunOutputs held = runCircuit(dir, "held", braked("previous"), "--set robot.protective_stop_dwell=40");
  long halted_at = -1;
  for (const Halt& h : halts(literal)) {
    if (h.robot == 0 && halted_at < 0) halted_at = h.time;
  }
  ASSERT_GT(halted_at, 20);
  ASSERT_LT(halted_at + kDwell + 2, 100);
  EXPECT_EQ(firstMoveAfter(literal, 30), 61);
  EXPECT_EQ(firstMoveAfter(held, 30), halted_at + kDwell + 2);
  const std::string creeping = " --set damper.stopped_reference=room --set damper.objective_area=removed";
  const RunOutputs damped = runCircuit(dir, "damped", braked("acc1"),
                                      "--set perturbation.duration=150 --set robot.protective_stop_dwell=40" + creeping);
  int safety_halts = 0;
  int damper_halts_released = 0;
  for (const RunOutputs* run : {&held, &damped}) {
    for (const Halt& h : halts(*run)) {
      if (h.mode == 1 || h.mode == 2) {
        ++safety_halts;
        EXPECT_TRUE(heldAtZero(*run, h.robot, h.time, kDwell)) << "robot " << h.robot << " halted at " << h.time;
      } else if (run == &damped && !heldAtZero(*run, h.robot, h.time, kDwell)) {
        ++damper_halts_released;
      }
    }
  }
  EXPECT_GT(safety_halts, 1);
  EXPECT_GT(damper_halts_released, 0);
}

// robot.protective_stop = mode_one, the braked previous control: robot 0's halt in mode 1 is
// held for the 40 s dwell, while the followers' halts in mode 2 (stopping d_min short) are
// released as soon as the law asks; with a spread of 0.5 every safety halt is held at least
// 20 s (the spread's upper end is the unit test's), and the run is the same for the same seed.
TEST(ModelOptions, ProtectiveStopModeOneHoldsOnlyModeOneHalts) {
  ScratchDirectory dir;
  constexpr int kDwell = 40;
  const RunOutputs run = runCircuit(dir, "mode-one", braked("previous"),
                                    "--set robot.protective_stop_dwell=40 --set robot.protective_stop=mode_one");
  int mode_one = 0;
  int mode_two_released = 0;
  for (const Halt& h : halts(run)) {
    if (h.mode == 1) {
      ++mode_one;
      EXPECT_TRUE(heldAtZero(run, h.robot, h.time, kDwell)) << "robot " << h.robot << " halted at " << h.time;
    } else if (h.mode == 2 && !heldAtZero(run, h.robot, h.time, kDwell)) {
      ++mode_two_released;
    }
  }
  EXPECT_GT(mode_one, 0);
  EXPECT_GT(mode_two_released, 0);

  const std::string spread = "--set robot.protective_stop_dwell=40 --set robot.protective_stop_dwell_spread=0.5";
  const RunOutputs spread_run = runCircuit(dir, "spread", braked("previous"), spread);
  const RunOutputs again = runCircuit(dir, "again", braked("previous"), spread);
  EXPECT_EQ(readFile(dir / "spread" / "trajectories.csv"), readFile(dir / "again" / "trajectories.csv"));
  int safety_halts = 0;
  for (const Halt& h : halts(spread_run)) {
    const auto& rows = spread_run.by_robot.at(h.robot);
    // A halt in the run's last 20 s has no 20 rows after it to look at.
    if ((h.mode != 1 && h.mode != 2) || rows.find(h.time + kDwell / 2) == rows.end()) continue;
    ++safety_halts;
    EXPECT_TRUE(heldAtZero(spread_run, h.robot, h.time, kDwell / 2)) << "robot " << h.robot << " at " << h.time;
  }
  EXPECT_GT(safety_halts, 1);
}

// robot.sensing_range = 17 m, three robots: ACC (I) behind the stopped robot 0 damps from
// 33 m on in the literal reading, and only within 17 m with the range (above the end of the
// objective control area at the speed limit, 16.1 m, so nobody meets a stopped robot too fast
// to stop); none collides.
TEST(ModelOptions, SensingRangeHidesLeadersFartherAway) {
  ScratchDirectory dir;
  auto farthest_damped = [](const RunOutputs& run) {
    double farthest = 0.0;
    for (const Row& r : run.rows) {
      if (r.damper == "stopped" || r.damper == "moving") farthest = std::max(farthest, r.gap);
    }
    return farthest;
  };
  const RunOutputs literal = runCircuit(dir, "literal", braked("acc1"), "--set circuit.robots=3");
  const RunOutputs ranged = runCircuit(dir, "ranged", braked("acc1"), "--set circuit.robots=3 --set robot.sensing_range=17");
  EXPECT_GT(farthest_damped(literal), 17.0);
  EXPECT_GT(farthest_damped(ranged), 3.0);
  EXPECT_LE(farthest_damped(ranged), 17.0);
}

// circuit.placement = "insert": 20 robots enter one after another at s = 0 under each
// control. Robot 0 stands there at t = 0; robot k's first row is at t >= 8k s, after robot
// k - 1's, at rest at s = 0, with at least d_min free ahead and behind; every robot does its
// laps from its entry, none collides; the same seed gives the same bytes.
TEST(ModelOptions, InsertPlacementEntersRobotsOneAfterAnother) {
  ScratchDirectory dir;
  constexpr int kRobots = 20;
  const std::string insert = " --set circuit.robots=20 --set circuit.laps=3 --set circuit.placement=insert";
  for (const char* control : {"previous", "acc1", "acc2"}) {
    const RunOutputs run = runCircuit(dir, control, braked(control), "--set perturbation.duration=0" + insert);
    ASSERT_EQ(run.by_robot.size(), static_cast<std::size_t>(kRobots)) << control;
    long entered_before = -1;
    for (int k = 0; k < kRobots; ++k) {
      const auto& rows = run.by_robot.at(k);
      const long entry = rows.begin()->first;
      const Row& first = *rows.begin()->second;
      if (k == 0) {
        EXPECT_EQ(entry, 0) << control;
      } else {
        EXPECT_GE(entry, 8L * k) << control << " robot " << k;
        EXPECT_GT(entry, entered_before) << control << " robot " << k;
      }
      EXPECT_EQ(first.speed, 0.0) << control << " robot " << k;
      EXPECT_EQ(static_cast<long>(rows.size()), rows.rbegin()->first - entry + 1) << "rows from its entry on, every step";
      if (k > 0) {
        EXPECT_GE(first.gap, kDmin - 1e-6) << control << " robot " << k << " room ahead";
      }
      // The robot behind it at its entry: its gap to the newcomer.
      for (const auto& [robot, by_time] : run.by_robot) {
        const auto at = by_time.find(entry);
        if (robot != k && at != by_time.end() && at->second->leader == k) {
          EXPECT_GE(at->second->gap, kDmin - 1e-6) << control << " robot " << k << " room behind";
        }
      }
      entered_before = entry;
    }
    EXPECT_GE(run.results["laps"]["min"].get<int>(), 3) << control;
  }
  const RunOutputs again = runCircuit(dir, "acc1-again", braked("acc1"), "--set perturbation.duration=0" + insert);
  EXPECT_EQ(readFile(dir / "acc1" / "trajectories.csv"), readFile(dir / "acc1-again" / "trajectories.csv"));
}

// circuit.insert_room_behind: with the room behind the insert gap alone, a robot can enter in
// front of one coming round too fast to brake to rest d_min short of it, which then decides in
// mode 1 (d_min breached: 8 robots under the previous control, as at 84-90 s of the mechanism
// preset); with the braking distance of the robot behind added, v²/(2b), no robot ever comes
// closer than d_min, and every robot still enters and drives its laps.
TEST(ModelOptions, InsertRoomBehindWithTheBrakingDistanceNeverBreachesDMin) {
  ScratchDirectory dir;
  const std::string base = "control = \"previous\"\n[circuit]\nrobots = 8\nlaps = 3\nplacement = \"insert\"\n";
  const auto closest = [](const RunOutputs& run) {
    double gap = 1e9;  // m
    int mode_one = 0;  // robot-steps
    for (const Row& r : run.rows) {
      if (r.leader >= 0) gap = std::min(gap, r.gap);
      mode_one += r.mode == 1;
    }
    return std::pair{gap, mode_one};
  };
  const RunOutputs gap_only = runCircuit(dir, "gap", base, "");
  const RunOutputs braking = runCircuit(dir, "braking", base, "--set circuit.insert_room_behind=braking");
  EXPECT_LT(closest(gap_only).first, kDmin - 0.1);
  EXPECT_GT(closest(gap_only).second, 0);
  EXPECT_GE(closest(braking).first, kDmin - 1e-6);
  EXPECT_EQ(closest(braking).second, 0);
  ASSERT_EQ(braking.by_robot.size(), 8u);
  EXPECT_GE(braking.results["laps"]["min"].get<int>(), 3);
}

// A robot that cannot enter fails the run as soon as every robot on the loop has driven its
// laps, naming the robot and the gap, not after max_time: under the literal reading, 20 robots
// of 0.5 m entering 5.5 m apart bumper to bumper need all of the 120 m loop, and the robots on
// it never leave 5.5 m free on both sides of s = 0 once about half have entered.
TEST(ModelOptions, InsertPlacementFailsOnceTheOthersAreDoneIfARobotCannotEnter) {
  ScratchDirectory dir;
  const auto out = dir / "stuck";
  const auto outcome = runJamlab(dir, "run " + std::string(JAMLAB_SOURCE_DIR) + "/experiments/circuit-acc1-20.toml" +
                                          " --set circuit.laps=3 --set circuit.placement=insert"
                                          " --set circuit.insert_gap=5.5 --out " + out.string());
  EXPECT_EQ(outcome.status, 1) << outcome.stderr_text;
  EXPECT_NE(outcome.stderr_text.find(" of 20 had not entered when every robot on the loop had driven its 3 laps"),
            std::string::npos)
      << outcome.stderr_text;
  EXPECT_NE(outcome.stderr_text.find("circuit.insert_gap = 5.5 m was not free"), std::string::npos) << outcome.stderr_text;
  const auto summary = readRunSummary(out);
  EXPECT_EQ(summary["results"]["status"], "failed");
  EXPECT_LT(summary["results"]["steps"].get<long>(), 10000) << "failed once the others were done, not at max_time";
}

// Bad insert settings are refused before anything is written: one line, exit 2.
TEST(ModelOptions, InsertPlacementRefusesBadSettings) {
  ScratchDirectory dir;
  writeFile(dir / "x.toml", "[circuit]\nplacement = \"insert\"\n");
  for (const char* bad : {"--set circuit.insert_interval=-1", "--set circuit.insert_gap=6"}) {
    const auto out = dir / "out";
    const auto outcome = runJamlab(dir, "run " + (dir / "x.toml").string() + " " + bad + " --out " + out.string());
    EXPECT_EQ(outcome.status, 2) << bad;
    EXPECT_EQ(std::count(outcome.stderr_text.begin(), outcome.stderr_text.end(), '\n'), 1) << outcome.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(out)) << bad;
  }
}

// A 3 s lag: the increase robot 0's law asks for at t = 60 is driven from t = 64; the
// increases asked at t = 57-59 (none, it stood) are what t = 60-62 may apply.
TEST(ModelOptions, ActuationDelayDelaysTheRestart) {
  ScratchDirectory dir;
  const RunOutputs lagged = runCircuit(dir, "lagged", braked("previous"), "--set robot.actuation_delay=3");
  EXPECT_EQ(firstMoveAfter(lagged, 30), 64);
}

// The previous control in mode 3 never commands less than its speed; sporadic braking does,
// from braking_from on only.
TEST(ModelOptions, SporadicBrakingAppearsOnlyWithTheOptionAndFromItsStart) {
  ScratchDirectory dir;
  const std::string base = "control = \"previous\"\n[circuit]\nrobots = 10\nlaps = 3\n";
  auto brakings = [](const RunOutputs& run, double from, double until) {
    int count = 0;
    for (const Row& r : run.rows) {
      if (r.time >= from && r.time < until && r.mode == 3 && r.command < r.speed - 1e-9) ++count;
    }
    return count;
  };
  const RunOutputs literal = runCircuit(dir, "literal", base, "");
  const RunOutputs noisy = runCircuit(dir, "noisy", base,
                               "--set noise.braking_probability=0.05 --set noise.braking_step=0.2 --set noise.braking_from=100");
  EXPECT_EQ(brakings(literal, 0, 1e9), 0);
  EXPECT_EQ(brakings(noisy, 0, 100), 0);
  EXPECT_GT(brakings(noisy, 100, 1e9), 10);
}

// With noise.braking_area_factor = 1.05 a robot brakes sporadically only while its leader is
// within 1.05 times the end of its objective control area, 3 + v + v²/0.4 m at its speed v
// (bumper reading here); without it, robots farther away brake as well. In mode 3 the leader
// lies beyond the area's end, so the brakings seen there lie between 1 and 1.05 times it.
TEST(ModelOptions, SporadicBrakingAreaFactorKeepsItWithinTheScaledArea) {
  ScratchDirectory dir;
  const std::string base =
      "control = \"previous\"\n[circuit]\nrobots = 10\nlaps = 3\n[noise]\nbraking_probability = 0.05\n"
      "braking_min_speed = 0.25\n";
  auto fieldEnd = [](const Row& r) { return 1.05 * (kDmin + r.speed + r.speed * r.speed / 0.4); };
  auto brakings = [](const RunOutputs& run, const std::function<bool(const Row&)>& where) {
    int count = 0;
    for (const Row& r : run.rows) count += r.mode == 3 && r.command < r.speed - 1e-9 && where(r) ? 1 : 0;
    return count;
  };
  const RunOutputs anywhere = runCircuit(dir, "anywhere", base, "");
  const RunOutputs scaled = runCircuit(dir, "scaled", base, "--set noise.braking_area_factor=1.05");
  EXPECT_GT(brakings(anywhere, [&](const Row& r) { return r.gap >= fieldEnd(r); }), 10);
  EXPECT_EQ(brakings(scaled, [&](const Row& r) { return r.gap >= fieldEnd(r); }), 0);
  EXPECT_GT(brakings(scaled, [&](const Row& r) { return r.gap < fieldEnd(r); }), 0);
}

// The behaviour's draws depend on the seed alone: the same seed gives the same bytes, another
// seed others, and ACC (I), which is the previous control while nobody stands (braking only
// from 0.5 m/s here), gives the previous control's bytes under the same draws.
TEST(ModelOptions, RandomBehaviourIsDeterministicAndTheSameForEveryControl) {
  ScratchDirectory dir;
  const std::string base =
      "[circuit]\nrobots = 10\nlaps = 3\n[noise]\nbraking_probability = 0.05\nbraking_min_speed = 0.5\n"
      "[robot]\nrestart_probability = 0.3\n";
  const RunOutputs previous = runCircuit(dir, "previous", base, "--set control=previous");
  runCircuit(dir, "again", base, "--set control=previous");
  runCircuit(dir, "acc1", base, "--set control=acc1");
  runCircuit(dir, "seed2", base, "--set control=previous --set seed=2");
  const std::string bytes = readFile(dir / "previous" / "trajectories.csv");
  EXPECT_EQ(readFile(dir / "again" / "trajectories.csv"), bytes);
  EXPECT_EQ(readFile(dir / "acc1" / "trajectories.csv"), bytes);
  EXPECT_NE(readFile(dir / "seed2" / "trajectories.csv"), bytes);
  int brakings = 0;
  for (const Row& r : previous.rows) brakings += r.mode == 3 && r.command < r.speed - 1e-9 ? 1 : 0;
  EXPECT_GT(brakings, 0);
}

// Centre-to-centre distance lets 20 robots run closer (bumper gaps down to 2.5 m in mode 1's
// reading), so faster: 0.79 m/s bumper to bumper, about 0.88 centre to centre.
TEST(ModelOptions, CentreDistanceRunsTheCircuitFasterWithoutCollision) {
  ScratchDirectory dir;
  const std::string base = "control = \"acc1\"\n[circuit]\nrobots = 20\nlaps = 10\n";
  const RunOutputs bumper = runCircuit(dir, "bumper", base, "");
  const RunOutputs centre = runCircuit(dir, "centre", base, "--set robot.inter_robot_distance=centre");
  EXPECT_GT(centre.results["mean_velocity"].get<double>(), bumper.results["mean_velocity"].get<double>() + 0.05);
  double min_gap = 1e9;
  for (const Row& r : centre.rows) min_gap = std::min(min_gap, r.gap);
  EXPECT_GT(min_gap, 2.0);
}

// stopped_ahead: robots damp behind a moving leader when a robot further ahead stands, with
// D = 1/path distance, less than 1/gap. The literal trigger never damps behind a moving leader.
TEST(ModelOptions, StoppedAheadDampsThroughMovingRobots) {
  ScratchDirectory dir;
  // Where the robot two ahead is the stopped one, the path is gap + robot.length + the
  // leader's gap, so D = 1/(gap + 0.5 + leader's gap) (unless the bound (3) cuts it).
  int two_ahead = 0;
  auto through_moving = [&two_ahead](const RunOutputs& run) {
    int count = 0;
    for (const Row& r : run.rows) {
      if (r.damper == "stopped" && r.leader_speed >= kStopped) {
        ++count;
        EXPECT_LT(r.stickiness, 1.0 / r.gap) << "t = " << r.time << " robot " << r.robot;
        const Row* leader = run.by_robot.at(r.leader).at(std::lround(r.time));
        if (leader->leader_speed < kStopped) {
          ++two_ahead;
          EXPECT_NEAR(r.stickiness * (r.gap + 0.5 + leader->gap), 1.0, 1e-3) << "t = " << r.time << " robot " << r.robot;
        }
      }
    }
    return count;
  };
  const RunOutputs literal = runCircuit(dir, "literal", braked("acc1"), "");
  const RunOutputs ahead = runCircuit(dir, "ahead", braked("acc1"), "--set damper.trigger=stopped_ahead");
  EXPECT_EQ(through_moving(literal), 0);
  EXPECT_GT(through_moving(ahead), 0);
  EXPECT_GT(two_ahead, 0);
}

// The rows where ACC (I)'s moving-leader damper acted (eq. (2), D = 1 unless bound (4) is
// lower), each checked by `why` (its trigger) and for the robot being the faster.
int movingDamperRows(const RunOutputs& run, const std::function<void(const RunOutputs&, const Row&)>& why) {
  int count = 0;
  for (const Row& r : run.rows) {
    if (r.damper != "moving") continue;
    ++count;
    why(run, r);
    EXPECT_GE(r.speed, r.leader_speed);  // faster, to the trajectory's printed precision
    EXPECT_LE(r.stickiness, 1.0);
  }
  return count;
}

// congested_leader: behind a slower moving leader that decided in mode 1 or 2 the step before.
TEST(ModelOptions, CongestedLeaderAppliesEquationTwo) {
  ScratchDirectory dir;
  const RunOutputs literal = runCircuit(dir, "literal", braked("acc1"), "");
  const RunOutputs congested = runCircuit(dir, "congested", braked("acc1"), "--set damper.trigger=congested_leader");
  const auto leader_braked = [](const RunOutputs& run, const Row& r) {
    const Row* leader_before = run.by_robot.at(r.leader).at(std::lround(r.time) - 1);
    EXPECT_TRUE(leader_before->mode == 1 || leader_before->mode == 2) << "t = " << r.time << " robot " << r.robot;
  };
  EXPECT_EQ(movingDamperRows(literal, leader_braked), 0);
  EXPECT_GT(movingDamperRows(congested, leader_braked), 0);
}

// braking_leader: behind a slower leader whose speed the robot saw fall by at least
// 0.001 m/s over the last step (the trajectory's leader_speed of the row before).
TEST(ModelOptions, BrakingLeaderAppliesEquationTwo) {
  ScratchDirectory dir;
  const RunOutputs literal = runCircuit(dir, "literal", braked("acc1"), "");
  const RunOutputs braking = runCircuit(dir, "braking", braked("acc1"), "--set damper.trigger=braking_leader");
  const auto leader_slowed = [](const RunOutputs& run, const Row& r) {
    const Row* before = run.by_robot.at(r.robot).at(std::lround(r.time) - 1);
    EXPECT_EQ(before->leader, r.leader);
    EXPECT_GE(before->leader_speed - r.leader_speed, 0.001 - 1e-6) << "t = " << r.time << " robot " << r.robot;
  };
  EXPECT_EQ(movingDamperRows(literal, leader_slowed), 0);
  EXPECT_GT(movingDamperRows(braking, leader_slowed), 0);
}

// Behind a stopped leader eq. (1) gives D = 1/gap literally, D = 1/(gap − d_min) with the
// room reference (where the bound (3), at least 1/s, does not cut it). Three robots, so the
// follower meets the stopped one in mode 3.
TEST(ModelOptions, RoomReferenceGivesOneOverGapMinusDmin) {
  ScratchDirectory dir;
  const std::string base =
      "control = \"acc1\"\n[circuit]\nrobots = 3\nlaps = 3\n[perturbation]\nrobot = 1\nstart = 60\nduration = 60\n";
  auto check = [](const RunOutputs& run, double offset) {
    int count = 0;
    for (const Row& r : run.rows) {
      if (r.damper != "stopped" || r.stickiness >= 0.99 || r.gap - offset < 0.5) continue;  // gaps have 4 decimals
      ++count;
      EXPECT_NEAR(r.stickiness * (r.gap - offset), 1.0, 1e-3) << "t = " << r.time << " robot " << r.robot;
    }
    return count;
  };
  EXPECT_GT(check(runCircuit(dir, "gap", base, ""), 0.0), 0);
  EXPECT_GT(check(runCircuit(dir, "room", base, "--set damper.stopped_reference=room"), kDmin), 0);
}

// With the objective area removed, no robot behind a stopped leader is in mode 2: it creeps
// in mode 3 with the damper inside what would be the area (d_min + v·t_r + v²/2b), which
// the literal reading never does.
TEST(ModelOptions, ObjectiveAreaRemovedSkipsModeTwoBehindAStoppedLeader) {
  ScratchDirectory dir;
  auto mode_two_behind_stopped = [](const RunOutputs& run) {
    int count = 0;
    for (const Row& r : run.rows) count += r.mode == 2 && r.leader_speed < kStopped && r.speed > 0.0 ? 1 : 0;
    return count;
  };
  auto damped_inside_area = [](const RunOutputs& run) {
    int count = 0;
    for (const Row& r : run.rows) {
      const double area_end = kDmin + r.speed + r.speed * r.speed / 0.4 - 1e-3;  // less the CSV's rounding
      count += r.mode == 3 && r.damper == "stopped" && r.gap < area_end ? 1 : 0;
    }
    return count;
  };
  const RunOutputs literal = runCircuit(dir, "literal", braked("acc1"), "");
  const RunOutputs removed =
      runCircuit(dir, "removed", braked("acc1"), "--set damper.objective_area=removed --set damper.stopped_reference=room");
  EXPECT_GT(mode_two_behind_stopped(literal), 0);
  EXPECT_EQ(damped_inside_area(literal), 0);
  EXPECT_EQ(mode_two_behind_stopped(removed), 0);
  EXPECT_GT(damped_inside_area(removed), 0);
}

// The plant applies the same robot behaviour: with a 20 s restart wait every standing spell
// (at a station or in a queue) lasts at least 21 steps; literally some last one step.
TEST(ModelOptions, PlantAppliesTheRestartWaitToo) {
  ScratchDirectory dir;
  const std::string plant = std::string(JAMLAB_SOURCE_DIR) + "/experiments/plant-acc1-10.toml --set plant.products=20";
  const auto literal_out = dir / "literal";
  const auto penalised_out = dir / "penalised";
  ASSERT_EQ(runJamlab(dir, "run " + plant + " --out " + literal_out.string()).status, 0);
  ASSERT_EQ(runJamlab(dir, "run " + plant + " --set robot.restart_wait=20 --out " + penalised_out.string()).status, 0);
  const RunOutputs literal = readRun(literal_out);
  const RunOutputs penalised = readRun(penalised_out);
  EXPECT_EQ(penalised.results["collisions"], 0);
  const std::vector<int> spells = standingSpells(penalised);
  ASSERT_FALSE(spells.empty());
  EXPECT_GE(*std::min_element(spells.begin(), spells.end()), 21);
  const std::vector<int> literal_spells = standingSpells(literal);
  EXPECT_LT(*std::min_element(literal_spells.begin(), literal_spells.end()), 21);
  EXPECT_GT(penalised.results["operation_time"].get<double>(), literal.results["operation_time"].get<double>());
}

}  // namespace
}  // namespace jamlab
