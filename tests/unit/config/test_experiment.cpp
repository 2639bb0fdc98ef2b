// Loading experiment files: defaults, overrides, and bad input naming file and key.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "config/experiment.hpp"
#include "config/law_contexts.hpp"
#include "support/experiment_text.hpp"
#include "support/files.hpp"

namespace jamlab::config {
namespace {

using namespace jamlab::testing;

TEST(Experiment, DefaultsAreThoseOfTheDesign) {
  ScratchDirectory dir;
  writeFile(dir / "x.toml", "scenario = \"circuit\"\n");
  const Experiment e = loadExperiment(dir / "x.toml");
  EXPECT_EQ(e.name, "x");
  EXPECT_EQ(e.run.control.law, control::Law::acc1);
  EXPECT_EQ(e.run.step_length, 1.0);
  EXPECT_EQ(e.circuit.robots, 20);
  EXPECT_EQ(e.robots, 20);
  EXPECT_EQ(e.circuit.laps, 200);
  EXPECT_FALSE(e.circuit.perimeter);  // not written: the loop read from the net has it
  EXPECT_EQ(e.loop.perimeter, 120.0);
  EXPECT_EQ(e.circuit.placement, Placement::even);
  EXPECT_EQ(e.robot.length, 0.5);
  EXPECT_EQ(e.control.min_safety_distance, 3.0);
  EXPECT_EQ(e.control.response_time, 1.0);
  EXPECT_EQ(e.control.braking_rate, 0.2);
  EXPECT_EQ(e.control.speed_limit, 2.1);
  EXPECT_EQ(e.control.acceleration.band_speeds, (std::vector<double>{0.7, 1.4}));
  EXPECT_EQ(e.control.acceleration.accelerations, (std::vector<double>{0.05, 0.08, 0.12}));
  EXPECT_EQ(e.control.stopped_damper_gain, 1.0);
  EXPECT_EQ(e.control.moving_damper, 1.0);
  EXPECT_EQ(e.control.stopped_speed, 1e-3);
  EXPECT_EQ(e.perturbation.duration, 0.0);
  EXPECT_EQ(e.noise.sigma, 0.0);
  EXPECT_EQ(e.jam.slow_speed, 0.1);
  EXPECT_EQ(e.jam.cluster_gap, 5.0);
  EXPECT_EQ(e.jam.min_size, 2);
  EXPECT_EQ(e.jam.min_duration, 20.0);
  EXPECT_TRUE(e.output.trajectory);
  EXPECT_TRUE(std::filesystem::exists(e.circuit.net));
}

TEST(Experiment, FileValuesAndOverrides) {
  ScratchDirectory dir;
  writeFile(dir / "x.toml", "control = \"previous\"\n[circuit]\nrobots = 12\nlaps = 3\n[noise]\nsigma = 0.01\n");
  const Experiment e =
      loadExperiment(dir / "x.toml", {"circuit.robots=14", "control=acc2", "robot.length=0.4", "output.trajectory=false",
                                      "jam.slow_speed=2", "jam.min_size=3"});
  EXPECT_EQ(e.circuit.robots, 14);
  EXPECT_EQ(e.robots, 14);
  EXPECT_EQ(e.circuit.laps, 3);
  EXPECT_EQ(e.run.control.law, control::Law::acc2);
  EXPECT_EQ(e.robot.length, 0.4);
  EXPECT_EQ(e.noise.sigma, 0.01);
  EXPECT_EQ(e.jam.slow_speed, 2.0);
  EXPECT_EQ(e.jam.min_size, 3);
  EXPECT_FALSE(e.output.trajectory);
}

// include: the ring's keys come from the included file, its paths resolve against that
// file's directory, and the including file's own keys win.
TEST(Experiment, IncludedFileKeysAndPathsAndTheIncludingFileWins) {
  ScratchDirectory dir;
  std::filesystem::create_directories(dir / "rings");
  std::filesystem::create_directories(dir / "studies");
  std::filesystem::copy_file(std::string(JAMLAB_SOURCE_DIR) + "/net/circuit.net.xml", dir / "rings" / "square.net.xml");
  writeFile(dir / "rings" / "ring.toml",
            "[circuit]\nnet = \"square.net.xml\"\nperimeter = 120.0\nedges = [\"right\", \"bottom\", \"left\", \"top\"]\n"
            "robots = 3\n");
  writeFile(dir / "studies" / "exp.toml", "include = \"../rings/ring.toml\"\n[circuit]\nrobots = 7\n");
  const Experiment e = loadExperiment(dir / "studies" / "exp.toml");
  EXPECT_EQ(e.circuit.net, dir / "rings" / "square.net.xml");
  EXPECT_EQ(e.loop.edges, (std::vector<std::string>{"right", "bottom", "left", "top"}));
  EXPECT_EQ(e.circuit.perimeter, 120.0);
  EXPECT_EQ(e.loop.perimeter, 120.0);
  EXPECT_EQ(e.robots, 7);
  // A net given without edges that has the loop top, right, bottom, left keeps it, so the
  // loop position keeps its origin at the start of top.
  writeFile(dir / "studies" / "own.toml", "[circuit]\nnet = \"../rings/square.net.xml\"\n");
  const Experiment own = loadExperiment(dir / "studies" / "own.toml");
  EXPECT_EQ(own.loop.edges, (std::vector<std::string>{"top", "right", "bottom", "left"}));
  EXPECT_EQ(own.loop.segments.size(), 4u);
  EXPECT_FALSE(own.loop.internal_lanes);
  EXPECT_EQ(own.loop.segments[2].offset, 60.0);
  // A net without those edges: its one loop, from its first edge in the file.
  const auto renamed = [&](const std::string& net, const std::string& name) {
    std::string text = jamlab::testing::readFile(net);
    for (const std::string edge : {"top", "right", "bottom", "left"}) {
      for (const std::string& quoted : {"\"" + edge + "\"", "\"" + edge + "_0\""}) {
        const std::string replacement = "\"side_" + quoted.substr(1);
        for (auto at = text.find(quoted); at != std::string::npos; at = text.find(quoted, at + replacement.size())) {
          text.replace(at, quoted.size(), replacement);
        }
      }
    }
    writeFile(dir / "rings" / name, text);
  };
  renamed((dir / "rings" / "square.net.xml").string(), "sides.net.xml");
  writeFile(dir / "studies" / "sides.toml", "[circuit]\nnet = \"../rings/sides.net.xml\"\n");
  const Experiment sides = loadExperiment(dir / "studies" / "sides.toml");
  EXPECT_EQ(sides.loop.edges, (std::vector<std::string>{"side_bottom", "side_left", "side_top", "side_right"}));
  EXPECT_EQ(sides.loop.perimeter, 120.0);
  // What the user wrote stays as written: the default edges, no perimeter.
  EXPECT_EQ(sides.circuit.edges, (std::vector<std::string>{"top", "right", "bottom", "left"}));
  EXPECT_FALSE(sides.circuit.perimeter);
  EXPECT_EQ(config::resolvedConfiguration(sides)["circuit"]["edges"][0], "side_bottom");
  // The plant's net so renamed is no one loop (its main lane branches to the passing lanes).
  renamed(std::string(JAMLAB_SOURCE_DIR) + "/net/plant.net.xml", "branching.net.xml");
  const std::string branching = (dir / "rings" / "branching.net.xml").string();
  EXPECT_EQ(loadError(dir, "[circuit]\nnet = \"" + branching + "\"\n"),
            (dir / "x.toml").string() + ": circuit.edges: " + branching +
                " is not one loop (edge 'side_bottom' leads on to 3 edges); list the loop's edges in driving order");
}

TEST(Experiment, ListPlacementTakesOnePositionPerRobot) {
  ScratchDirectory dir;
  writeFile(dir / "x.toml", "[circuit]\nrobots = 3\nplacement = \"list\"\npositions = [0, 10, 20.5]\n");
  const Experiment e = loadExperiment(dir / "x.toml");
  EXPECT_EQ(e.circuit.positions, (std::vector<double>{0.0, 10.0, 20.5}));
}

TEST(Experiment, ResolvedConfigurationHoldsEveryKey) {
  ScratchDirectory dir;
  writeFile(dir / "x.toml", "[circuit]\nrobots = 7\n");
  const auto json = resolvedConfiguration(loadExperiment(dir / "x.toml"));
  EXPECT_EQ(json["circuit"]["robots"], 7);
  EXPECT_EQ(json["control"], "acc1");
  EXPECT_EQ(json["robot"]["accelerations"].size(), 3u);
  EXPECT_EQ(json["output"]["trajectory_until"], "inf");
  EXPECT_EQ(json["damper"]["stopped_speed"], 1e-3);
}

TEST(ExperimentErrors, UnknownKeySuggestsTheNearest) {
  ScratchDirectory dir;
  const std::string file = (dir / "x.toml").string();
  EXPECT_EQ(loadError(dir, "[circuit]\nrobts = 3\n"),
            file + ": unknown key 'circuit.robts' (did you mean 'circuit.robots'?)");
  EXPECT_EQ(loadError(dir, "colour = 3\n"), file + ": unknown key 'colour'");
}

TEST(ExperimentErrors, LawParametersNeedAUserLaw) {
  ScratchDirectory dir;
  EXPECT_NE(loadError(dir, "control = 'acc2'\n[law]\ngain = 0.5\n")
                .find("law.gain: the control acc2 takes no [law] parameters (only a user law does)"),
            std::string::npos);
  EXPECT_NE(loadError(dir, "control = 'sumo:IDM'\n", {"law.v_target=7"}).find("law.v_target: the control sumo:IDM"),
            std::string::npos);
  EXPECT_NE(loadError(dir, "[law]\ngain = 'high'\n").find("law.gain: expected a number"), std::string::npos);
}

// A [law] table an override's control takes no part of is left out of the law the run takes,
// not of what the user wrote; likewise a user law's digest is the resolved law's.
TEST(Experiment, TheLawAsTheRunTakesItIsDerivedBesideTheSpec) {
  ScratchDirectory dir;
  writeFile(dir / "law.py", "class Law:\n    pass\n");
  const std::string text = "control = 'python:law.py:Law'\n[law]\ngain = 0.5\nwindow = 3\n";
  const Experiment swept = loadText(dir, text, {"control=acc2"});
  EXPECT_EQ(swept.run.control.parameters, (std::map<std::string, double>{{"gain", 0.5}, {"window", 3.0}}));
  EXPECT_EQ(swept.law.law, control::Law::acc2);
  EXPECT_TRUE(swept.law.parameters.empty());
  EXPECT_EQ(swept.law.left_out, (std::vector<std::string>{"gain", "window"}));
  EXPECT_TRUE(swept.law.sha256.empty());

  const Experiment user = loadText(dir, text);
  EXPECT_EQ(user.law.parameters, user.run.control.parameters);
  EXPECT_TRUE(user.law.left_out.empty());
  // sha256sum of "class Law:\n    pass\n"
  EXPECT_EQ(user.law.sha256, "2c42c991f9d6a1a32a8df720e84a8bb547b543fc137dd40a1863eba1406f606e");
}

TEST(ExperimentErrors, WrongTypeNamesKeyAndType) {
  ScratchDirectory dir;
  EXPECT_EQ(loadError(dir, "[circuit]\nrobots = \"many\"\n"),
            (dir / "x.toml").string() + ": circuit.robots: expected an integer, got a string");
  EXPECT_EQ(loadError(dir, "step_length = true\n"),
            (dir / "x.toml").string() + ": step_length: expected a number, got a boolean");
}

TEST(ExperimentErrors, BadValues) {
  ScratchDirectory dir;
  const std::string file = (dir / "x.toml").string();
  EXPECT_EQ(loadError(dir, "control = \"pid\"\n"), file + ": control: unknown control 'pid' (known: previous, acc1, acc2, sumo:<model>, plugin:<file>, python:<file.py>:<class>)");
  EXPECT_EQ(loadError(dir, "[circuit]\nrobots = 0\n"), file + ": circuit.robots: must be at least 1, got 0");
  EXPECT_EQ(loadError(dir, "step_length = 0\n"), file + ": step_length: must be positive, got 0");
  EXPECT_EQ(loadError(dir, "step_length = -0.5\n"), file + ": step_length: must be positive, got -0.5");
  EXPECT_EQ(loadError(dir, "[robot]\naccelerations = [0.1, -1]\n"),
            file + ": robot.accelerations[1]: must be positive, got -1");
}

TEST(ExperimentErrors, SensingDelayIsWholeSteps) {
  ScratchDirectory dir;
  EXPECT_EQ(loadError(dir, "step_length = 0.5\n[robot]\nsensing_delay = 1.5\n"), "");
  EXPECT_EQ(loadError(dir, "[robot]\nsensing_delay = 0.5\n"),
            (dir / "x.toml").string() + ": robot.sensing_delay: must be a whole number of steps of 1 s, got 0.5");
}

// The options of issue 11: off by default (the literal reading), each in the resolved
// configuration, each bad value an error naming its key.
TEST(Experiment, LawReadingsAndRobotBehaviourDefaultToTheLiteralReading) {
  ScratchDirectory dir;
  writeFile(dir / "x.toml", "scenario = \"circuit\"\n");
  const Experiment e = loadExperiment(dir / "x.toml");
  EXPECT_EQ(e.control.inter_robot_distance, control::InterRobotDistance::bumper);
  EXPECT_EQ(e.control.trigger, control::DamperTrigger::stopped_leader);
  EXPECT_EQ(e.control.stopped_reference, control::StoppedReference::gap);
  EXPECT_EQ(e.control.objective_area, control::ObjectiveArea::kept);
  EXPECT_EQ(e.control.moving_damper_modes, control::MovingDamperModes::mode_three);
  EXPECT_EQ(config::lawContext(e).robot_length, 0.5);
  EXPECT_EQ(e.behaviour.restart_wait, 0.0);
  EXPECT_EQ(e.behaviour.restart_probability, 0.0);
  EXPECT_FALSE(e.behaviour.restart_at_start);
  EXPECT_EQ(e.behaviour.braking_probability, 0.0);
  EXPECT_EQ(e.behaviour.braking_step, 0.2);
  EXPECT_EQ(e.behaviour.braking_min_speed, 0.0);
  EXPECT_TRUE(std::isinf(e.behaviour.braking_range));
  EXPECT_TRUE(std::isinf(e.behaviour.braking_area_factor));
  EXPECT_EQ(e.behaviour.braking_from, 0.0);
  EXPECT_EQ(e.behaviour.release_delay, 0.0);
  EXPECT_EQ(e.behaviour.protective_stop_dwell, 0.0);
  EXPECT_EQ(e.behaviour.protective_stop, control::ProtectiveStop::safety_modes);
  EXPECT_EQ(e.behaviour.protective_stop_dwell_spread, 0.0);
  EXPECT_EQ(e.behaviour.protective_stop_dwell_from, control::DwellFrom::halt);
  EXPECT_EQ(e.behaviour.actuation_delay, 0.0);
  const auto json = resolvedConfiguration(e);
  EXPECT_EQ(json["robot"]["inter_robot_distance"], "bumper");
  EXPECT_EQ(json["damper"]["trigger"], "stopped_leader");
  EXPECT_EQ(json["damper"]["stopped_reference"], "gap");
  EXPECT_EQ(json["damper"]["objective_area"], "kept");
  EXPECT_EQ(json["damper"]["moving_modes"], "mode_three");
  EXPECT_EQ(json["noise"]["braking_range"], "inf");
  EXPECT_TRUE(std::isinf(e.control.sensing_range));
  EXPECT_EQ(json["robot"]["sensing_range"], "inf");
  EXPECT_EQ(json["noise"]["braking_area_factor"], "inf");
  EXPECT_EQ(json["robot"]["protective_stop"], "safety_modes");
  EXPECT_EQ(json["robot"]["protective_stop_dwell_from"], "halt");
  for (const char* key : {"restart_wait", "restart_probability", "restart_at_start", "release_delay",
                          "protective_stop_dwell", "protective_stop_dwell_spread", "actuation_delay"}) {
    EXPECT_TRUE(json["robot"].contains(key)) << key;
  }
  for (const char* key : {"braking_probability", "braking_step", "braking_min_speed", "braking_from"}) {
    EXPECT_TRUE(json["noise"].contains(key)) << key;
  }
}

TEST(Experiment, LawReadingsAndRobotBehaviourAreRead) {
  ScratchDirectory dir;
  writeFile(dir / "x.toml",
            "[robot]\ninter_robot_distance = \"centre\"\nlength = 0.4\nrestart_wait = 18\nrestart_probability = 0.1\n"
            "restart_at_start = true\nrelease_delay = 6\nprotective_stop_dwell = 22\nactuation_delay = 2\n"
            "protective_stop = \"mode_one\"\nprotective_stop_dwell_spread = 0.25\nprotective_stop_dwell_from = \"clear\"\n"
            "sensing_range = 16\n"
            "[damper]\ntrigger = \"congested_leader\"\nstopped_reference = \"room\"\nobjective_area = \"removed\"\n"
            "[noise]\nbraking_probability = 0.03\nbraking_step = 0.25\nbraking_min_speed = 0.12\nbraking_range = 12\n"
            "braking_area_factor = 1.1\nbraking_from = 100\n");
  const Experiment e = loadExperiment(dir / "x.toml");
  EXPECT_EQ(e.control.inter_robot_distance, control::InterRobotDistance::centre);
  EXPECT_EQ(config::lawContext(e).robot_length, 0.4);
  EXPECT_EQ(e.control.trigger, control::DamperTrigger::congested_leader);
  EXPECT_EQ(e.control.stopped_reference, control::StoppedReference::room);
  EXPECT_EQ(e.control.objective_area, control::ObjectiveArea::removed);
  EXPECT_EQ(e.behaviour.restart_wait, 18.0);
  EXPECT_EQ(e.behaviour.restart_probability, 0.1);
  EXPECT_TRUE(e.behaviour.restart_at_start);
  EXPECT_EQ(e.behaviour.release_delay, 6.0);
  EXPECT_EQ(e.behaviour.protective_stop_dwell, 22.0);
  EXPECT_EQ(e.behaviour.protective_stop, control::ProtectiveStop::mode_one);
  EXPECT_EQ(e.behaviour.protective_stop_dwell_spread, 0.25);
  EXPECT_EQ(e.behaviour.protective_stop_dwell_from, control::DwellFrom::clear);
  EXPECT_EQ(e.control.sensing_range, 16.0);
  EXPECT_EQ(e.behaviour.actuation_delay, 2.0);
  EXPECT_EQ(e.behaviour.braking_probability, 0.03);
  EXPECT_EQ(e.behaviour.braking_step, 0.25);
  EXPECT_EQ(e.behaviour.braking_min_speed, 0.12);
  EXPECT_EQ(e.behaviour.braking_range, 12.0);
  EXPECT_EQ(e.behaviour.braking_area_factor, 1.1);
  EXPECT_EQ(e.behaviour.braking_from, 100.0);
  EXPECT_EQ(resolvedConfiguration(e)["damper"]["trigger"], "congested_leader");
}

TEST(ExperimentErrors, LawReadingsAndRobotBehaviourNameTheKey) {
  ScratchDirectory dir;
  const std::string file = (dir / "x.toml").string();
  EXPECT_EQ(loadError(dir, "[damper]\ntrigger = \"ahead\"\n"),
            file + ": damper.trigger: unknown reading 'ahead' (known: stopped_leader, stopped_ahead, congested_leader, braking_leader)");
  EXPECT_EQ(loadError(dir, "[damper]\nbraking_deceleration = 0\n"),
            file + ": damper.braking_deceleration: must be positive, got 0");
  EXPECT_EQ(loadError(dir, "[robot]\ninter_robot_distance = \"axle\"\n"),
            file + ": robot.inter_robot_distance: unknown reading 'axle' (known: bumper, centre)");
  EXPECT_EQ(loadError(dir, "[robot]\ninter_robot_distance = \"centre\"\nlength = 3\n"),
            file + ": robot.inter_robot_distance: centre needs robot.length (3 m) below robot.min_safety_distance (3 m), "
                   "or robots could touch before mode 1 brakes");
  EXPECT_EQ(loadError(dir, "[robot]\nrestart_probability = 1\n"),
            file + ": robot.restart_probability: must lie in [0, 1), got 1 (1 would hold a standing robot for good)");
  EXPECT_EQ(loadError(dir, "[noise]\nbraking_probability = 1.5\n"),
            file + ": noise.braking_probability: must lie in [0, 1], got 1.5");
  EXPECT_EQ(loadError(dir, "[noise]\nbraking_range = 0\n"),
            file + ": noise.braking_range: must be positive (inf: any distance), got 0");
  EXPECT_EQ(loadError(dir, "[noise]\nbraking_area_factor = -1\n"),
            file + ": noise.braking_area_factor: must be positive (inf: no limit), got -1");
  EXPECT_EQ(loadError(dir, "[noise]\nbraking_step = -0.1\n"), file + ": noise.braking_step: must not be negative, got -0.1");
  for (const char* key : {"restart_wait", "release_delay", "protective_stop_dwell", "actuation_delay"}) {
    EXPECT_EQ(loadError(dir, std::string("[robot]\n") + key + " = 2.5\n"),
              file + ": robot." + key + ": must be a whole number of steps of 1 s, got 2.5");
  }
  EXPECT_EQ(loadError(dir, "step_length = 0.5\n[robot]\nrestart_wait = 2.5\n"), "");
  EXPECT_EQ(loadError(dir, "scenario = \"plant\"\n[damper]\ntrigger = \"stopped_ahead\"\n"),
            file + ": damper.trigger: stopped_ahead is for the circuit only (the plant senses no path to the first "
                   "stopped robot ahead)");
  EXPECT_EQ(loadError(dir, "scenario = \"plant\"\n[damper]\ntrigger = \"congested_leader\"\n"), "");
  // The step features of the kernel reach the plant; SUMO's models do not fit it.
  EXPECT_EQ(loadError(dir, "scenario = \"plant\"\n[robot]\nsensing_delay = 2\n[noise]\nsigma = 0.05\n"
                           "[perturbation]\nrobot = 9\nstart = 10\nduration = 5\n"),
            "");
  EXPECT_EQ(loadError(dir, "scenario = \"plant\"\n[perturbation]\nrobot = 10\nduration = 5\n"),
            file + ": perturbation.robot: there is no robot 10 among 10 (robots count from 0)");
  EXPECT_EQ(loadError(dir, "scenario = \"plant\"\ncontrol = \"sumo:IDM\"\n"),
            file + ": control: the plant's merges are jamlab's own (its net has no junction logic), so SUMO's models "
                   "would drive through them, and its stations need a law that brakes to stop on them");
  EXPECT_EQ(loadError(dir, "control = \"sumo:IDM\"\n[robot]\nrestart_wait = 5\n"),
            file + ": robot.restart_wait: applies to jamlab's controls only");
  EXPECT_EQ(loadError(dir, "control = \"sumo:IDM\"\n[robot]\nprotective_stop_dwell = 5\n"),
            file + ": robot.protective_stop_dwell: applies to jamlab's controls only");
  EXPECT_EQ(loadError(dir, "[robot]\nprotective_stop_dwell = -1\n"),
            file + ": robot.protective_stop_dwell: must not be negative, got -1");
  EXPECT_EQ(loadError(dir, "[robot]\nprotective_stop = \"mode_two\"\n"),
            file + ": robot.protective_stop: unknown reading 'mode_two' (known: safety_modes, mode_one)");
  EXPECT_EQ(loadError(dir, "[robot]\nprotective_stop = \"mode_one\"\n"),
            file + ": robot.protective_stop: needs robot.protective_stop_dwell > 0 (there is no dwell to assign)");
  EXPECT_EQ(loadError(dir, "[robot]\nprotective_stop_dwell_spread = 0.2\n"),
            file + ": robot.protective_stop_dwell_spread: needs robot.protective_stop_dwell > 0 (there is no dwell to "
                   "spread)");
  EXPECT_EQ(loadError(dir, "[robot]\nprotective_stop_dwell_from = \"clear\"\n"),
            file + ": robot.protective_stop_dwell_from: needs robot.protective_stop_dwell > 0 (there is no dwell to start)");
  EXPECT_EQ(loadError(dir, "[robot]\nprotective_stop_dwell = 20\nprotective_stop_dwell_from = \"leave\"\n"),
            file + ": robot.protective_stop_dwell_from: unknown reading 'leave' (known: halt, clear)");
  EXPECT_EQ(loadError(dir, "[robot]\nprotective_stop_dwell = 20\nprotective_stop_dwell_spread = 1\n"),
            file + ": robot.protective_stop_dwell_spread: must lie in [0, 1) (a fraction of the dwell), got 1");
  EXPECT_EQ(loadError(dir, "[robot]\nsensing_range = 0\n"),
            file + ": robot.sensing_range: must be positive (inf: any distance), got 0");
  EXPECT_EQ(loadError(dir, "[robot]\nsensing_range = 2.5\n"),
            file + ": robot.sensing_range: 2.5 m lies below robot.min_safety_distance (3 m): mode 1 could never see the "
                   "robot it must brake for");
  EXPECT_EQ(loadError(dir, "[robot]\nsensing_range = 3\n"), "");
  EXPECT_EQ(loadError(dir, "control = \"sumo:IDM\"\n[robot]\nsensing_range = 16\n"),
            file + ": robot.sensing_range: applies to jamlab's controls only");
  writeFile(dir / "law.py", "class Law:\n    pass\n");
  EXPECT_EQ(loadError(dir, "control = \"python:law.py:Law\"\n[robot]\nsensing_range = 16\n"),
            file + ": robot.sensing_range: applies to jamlab's built-in laws (previous, acc1, acc2) only");
}

TEST(ExperimentErrors, InsertPlacement) {
  ScratchDirectory dir;
  const std::string file = (dir / "x.toml").string();
  const std::string insert = "[circuit]\nplacement = \"insert\"\n";
  EXPECT_EQ(loadError(dir, insert), "");
  EXPECT_EQ(loadError(dir, insert + "insert_interval = -1\n"),
            file + ": circuit.insert_interval: must not be negative, got -1");
  EXPECT_EQ(loadError(dir, insert + "insert_gap = 2\n"), file + ": circuit.insert_gap: must be at least d_min = 3 m, got 2");
  // 20 robots of 0.5 m at 6 m gaps need 130 m of the 120 m loop; 5.5 m fit (120 m).
  EXPECT_EQ(loadError(dir, insert + "insert_gap = 6\n"),
            file + ": circuit.insert_gap: 20 robots of 0.5 m entering 6 m apart need 130 m, more than the 120 m loop");
  EXPECT_EQ(loadError(dir, insert + "insert_gap = 5.5\n"), "");
  EXPECT_EQ(loadError(dir, insert + "insert_position = 120\n"), file + ": circuit.insert_position: must lie on the loop [0, 120)");
  EXPECT_EQ(loadError(dir, "scenario = \"plant\"\n" + insert),
            file + ": circuit.placement: insert is for the circuit; the plant's robots start queued at the initial station "
                   "and leave it one by one with their tasks");
  writeFile(dir / "x.toml", insert + "insert_position = 30\n");
  const Experiment e = loadExperiment(dir / "x.toml");
  const auto json = resolvedConfiguration(e);
  EXPECT_EQ(json["circuit"]["placement"], "insert");
  EXPECT_EQ(json["circuit"]["insert_interval"], 8.0);
  EXPECT_EQ(json["circuit"]["insert_gap"], 3.0);  // d_min when not given
  EXPECT_EQ(json["circuit"]["insert_position"], 30.0);
  EXPECT_EQ(json["circuit"]["insert_room_behind"], "gap");
  EXPECT_EQ(loadError(dir, insert + "insert_room_behind = \"braking\"\n"), "");
  EXPECT_EQ(loadError(dir, insert + "insert_room_behind = \"stopping\"\n"),
            file + ": circuit.insert_room_behind: unknown room behind 'stopping' (known: gap, braking)");
}

TEST(ExperimentErrors, TooManyRobotsToFitAtTheMinimumSafetyDistance) {
  ScratchDirectory dir;
  // Each robot needs 0.5 + 3.0 m: 34 fit on 120 m, 35 do not.
  EXPECT_EQ(loadError(dir, "[circuit]\nrobots = 34\n"), "");
  EXPECT_EQ(loadError(dir, "[circuit]\nrobots = 35\n"),
            (dir / "x.toml").string() +
                ": circuit.robots: 35 robots of 0.5 m do not fit on the 120 m loop at d_min = 3 m (at most 34)");
}

TEST(ExperimentErrors, OverridesAreCheckedLikeTheFile) {
  ScratchDirectory dir;
  const std::string file = (dir / "x.toml").string();
  EXPECT_EQ(loadError(dir, "", {"circuit.robts=3"}),
            file + " (--set circuit.robts=3): unknown key 'circuit.robts' (did you mean 'circuit.robots'?)");
  EXPECT_EQ(loadError(dir, "", {"control=pid"}),
            file + " (--set control=pid): control: unknown control 'pid' (known: previous, acc1, acc2, sumo:<model>, plugin:<file>, python:<file.py>:<class>)");
  EXPECT_EQ(loadError(dir, "", {"robots"}), file + " (--set robots): expected key=value");
}

TEST(ExperimentErrors, InconsistentPlacements) {
  ScratchDirectory dir;
  const std::string file = (dir / "x.toml").string();
  EXPECT_EQ(loadError(dir, "[circuit]\nrobots = 2\nplacement = \"list\"\npositions = [0]\n"),
            file + ": circuit.positions: lists 1 positions for 2 robots");
  EXPECT_EQ(loadError(dir, "[circuit]\nrobots = 2\nplacement = \"list\"\npositions = [0, 3]\n"),
            file + ": circuit.positions: robots at 0 m and 3 m are closer than d_min = 3 m");
  EXPECT_EQ(loadError(dir, "[circuit]\nrobots = 2\nplacement = \"list\"\npositions = [0, 130]\n"),
            file + ": circuit.positions: position 130 lies off the loop [0, 120)");
  EXPECT_EQ(loadError(dir, "[circuit]\nplacement = \"queue\"\nplacement_jitter = 0.3\n"),
            file + ": circuit.placement_jitter: applies to the even placement only, not to 'queue'");
  // 20 robots on 120 m: 6 m apart, 5.5 m bumper gaps; jitter 1.3 m can close one to 2.9 m < d_min.
  EXPECT_EQ(loadError(dir, "[circuit]\nplacement_jitter = 1.3\n"),
            file + ": circuit.placement_jitter: 1.3 m could bring two of 20 robots to a gap of 2.9 m, less than d_min = 3 m");
  EXPECT_EQ(loadError(dir, "[circuit]\nplacement_jitter = -0.1\n"),
            file + ": circuit.placement_jitter: must not be negative, got -0.1");
  EXPECT_EQ(loadError(dir, "[perturbation]\nrobot = 20\nduration = 5\n"),
            file + ": perturbation.robot: there is no robot 20 among 20 (robots count from 0)");
}

TEST(ExperimentErrors, MissingFiles) {
  ScratchDirectory dir;
  const auto missing = dir / "absent.toml";
  try {
    loadExperiment(missing);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), missing.string() + ": no such experiment file");
  }
  EXPECT_EQ(loadError(dir, "[circuit]\nnet = \"nowhere.net.xml\"\n"),
            (dir / "x.toml").string() + ": circuit.net: no network file " +
                (dir / "nowhere.net.xml").string());
}

TEST(ExperimentErrors, SyntaxErrorGivesLineAndColumn) {
  ScratchDirectory dir;
  const std::string message = loadError(dir, "[circuit]\nrobots = = 3\n");
  EXPECT_EQ(message.rfind((dir / "x.toml").string() + ":2:", 0), 0u) << message;
}

}  // namespace
}  // namespace jamlab::config
