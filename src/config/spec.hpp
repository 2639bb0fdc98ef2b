#pragma once
// What the user wrote: every parameter of a run as an experiment file (TOML) and `--set
// key=value` overrides give it, with its default and unit, read through the one table of
// keys (key_table.cpp). Nothing here is derived: what the net, the fleets and the placement
// decide is the resolved experiment's (config::Experiment, experiment.hpp), and the loader
// never writes it back here.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/jam_thresholds.hpp"
#include "config/law_choice.hpp"
#include "control/control_law.hpp"
#include "control/robot_behaviour.hpp"
#include "plant/tasks.hpp"

namespace jamlab::config {

enum class Placement {
  even,   // evenly spaced around the loop, at rest
  queue,  // one queue at rest, bumper gaps of circuit.queue_gap behind circuit.queue_head
  list,   // circuit.positions, one front-bumper position per robot
  insert,  // one after another at circuit.insert_position, as SUMO inserts a flow (issue 19)
};

// The insert placement's room behind the entry (CircuitSettings::insert_room_behind).
enum class InsertRoomBehind {
  gap,      // the insert gap
  braking,  // the insert gap plus the braking distance of the robot behind
};

// What the vehicles do (sim/scenarios.hpp makes the class that runs it).
enum class ScenarioKind {
  circuit,  // circulate a closed one-lane loop (IV-B)
  plant,    // the manufacturing-transportation plant (IV-A, IV-C)
};
std::string_view scenarioName(ScenarioKind kind);

struct RunSettings {
  ScenarioKind scenario = ScenarioKind::circuit;
  // What drives the robots: a built-in law (default acc1), `sumo:<model>` (SUMO's own
  // car-following model, no speed override) or a user law; law_choice.hpp.
  LawChoice control;
  double sumo_sigma = 0.0;  // driver imperfection of Krauss-type models (vType sigma)
  // Further vType attributes of the model (`sumo.parameters.delta = 4`); SUMO checks them.
  std::map<std::string, double> sumo_parameters;
  std::uint64_t seed = 1;   // seeds SUMO and the speed noise
  double step_length = 1.0; // s; also the control's sampling time Δt (III-C)
  double max_time = 1e6;    // s; a run still going then fails rather than run forever
  double stall_time = 600.0;  // s; a circuit run whose robots all stand still this long fails (a deadlock)
  bool allow_collisions = false;  // a run with a collision otherwise counts as failed
  bool allow_teleports = false;   // likewise for a teleport
  // s; the run ends here, completed, even with robots short of their laps (fixed-length runs
  // such as benchmarks); infinite: only the laps end it
  double duration = std::numeric_limits<double>::infinity();
};

struct CircuitSettings {
  int robots = 20;                      // as written; with [[fleet]] groups their counts decide (Experiment::robots)
  int laps = 200;                       // laps every robot must complete (IV-B)
  std::filesystem::path net;            // default: net/circuit.net.xml of this checkout
  // The loop's edges in driving order, as written. Default: top, right, bottom, left where the
  // net has that loop (the circuit's nets); otherwise the net's one loop, from its first edge
  // in the file (Experiment::loop holds the edges found).
  std::vector<std::string> edges{"top", "right", "bottom", "left"};
  // m, circuit.perimeter as written: the loop read from the net must be this long.
  std::optional<double> perimeter;
  Placement placement = Placement::even;
  double queue_head = 0.0;              // m, front bumper of the first robot of a queue
  double queue_gap = 3.0;               // m, bumper gap between queued robots
  std::vector<double> positions;        // m, front bumpers for the list placement
  // m; the even placement's error: each robot is displaced from its even position by a
  // uniform draw in [-jitter, +jitter], from run.seed. 0: exactly even (the default).
  double placement_jitter = 0.0;
  // The insert placement: robot k enters at rest at insert_position [m along the loop] at the
  // first step t >= k * insert_interval [s] at which robot k-1 has entered and the loop holds
  // at least the insert gap (an inter-robot distance, as the laws measure it) free ahead of
  // and behind that point. insert_gap as written; insertGap() gives d_min without it.
  double insert_interval = 8.0;
  std::optional<double> insert_gap;
  double insert_position = 0.0;
  // The room behind: the insert gap whatever the robot behind does (a depot that releases a
  // robot without looking upstream), or the gap plus the braking distance of the robot behind
  // at its speed, v²/(2b), so that it can brake to rest the insert gap short of the robot entering.
  InsertRoomBehind insert_room_behind = InsertRoomBehind::gap;
};

// The manufacturing-transportation plant (IV-A, IV-C; docs/plant.md).
struct PlantSettings {
  int robots = 10;                     // queued at rest behind the initial station at the start
  std::filesystem::path net;           // default: net/plant.net.xml of this checkout
  std::filesystem::path stations;      // SUMO busStops; default: additional/plant.add.xml
  plant::TaskParameters tasks;         // products, p, dwell ranges [s], stations tasks may list
  plant::AssignmentRule assignment = plant::AssignmentRule::even;
  bool passing_lanes = true;           // bypass sides without stations on the passing lane
};

struct RobotSettings {
  double length = 0.5;          // m, front to back bumper (docs/model.md)
  // s; the law sees the gap and the leader's speed as they were this long ago (a whole
  // number of steps). 0: the current state, as docs/model.md reads the paper.
  double sensing_delay = 0.0;
  // m/s²; a law's command is raised to at least speed − max_deceleration · Δt (sim::
  // DecelerationBound). inf: as the law commands it.
  double max_deceleration = std::numeric_limits<double>::infinity();
};

// Brakes one robot at b for a while, overriding its control, to seed a jam.
struct PerturbationSettings {
  int robot = 0;          // index of the robot
  double start = 0.0;     // s
  double duration = 0.0;  // s; 0 means no perturbation
};

// Gaussian noise on the commanded speed in free driving (mode 3), to seed jams; never
// in modes 1 and 2, so noise cannot defeat the safety layer.
struct NoiseSettings {
  double sigma = 0.0;  // m/s
};

struct OutputSettings {
  bool trajectory = true;                                             // write trajectories.csv
  bool fcd = false;  // also SUMO's own --fcd-output (fcd.xml), e.g. to check the trajectory against
  // SUMO's other standard outputs by name ("summary", "tripinfo", "emission", ...), each into
  // <name>.xml in the run directory (config/sumo_vocabulary.hpp).
  std::vector<std::string> sumo;
  double trajectory_from = 0.0;                                       // s, first time written
  double trajectory_until = std::numeric_limits<double>::infinity();  // s, last time written
};

// A group of the circuit's vehicles with a driver and a vehicle type of its own (`[[fleet]]`,
// docs/experiments.md "Mixed traffic"): every setting not given is the experiment's.
struct FleetSettings {
  std::string name;  // the trajectory's `group`; letters, digits, '_' and '-'
  int count = 0;     // vehicles
  LawChoice control; // what drives the group (after human_until); default: the experiment's `control`
  // s; before it SUMO's human_model drives the group, from it `control` (Stern et al.'s AV
  // driving as a human first). 0: `control` from the start.
  double human_until = 0.0;
  LawChoice human_model;  // kind sumo, given with human_until
  std::vector<int> indices;  // the vehicles it holds; empty: the next free ones in declaration order
  // Its vehicle type and its law's car parameters: robot.length, robot.speed_limit,
  // robot.accelerations, robot.acceleration_band_speeds, robot.braking_rate,
  // robot.min_safety_distance, robot.response_time, damper.* (but damper.trigger).
  RobotSettings robot;
  // Its law's car parameters as written (lawContext, law_contexts.hpp, gives the law them with
  // robot.length).
  control::ControlParameters parameters;
  double sumo_sigma = 0.0;                        // vType sigma (Krauss)
  std::map<std::string, double> sumo_parameters;  // further vType attributes

  // The model SUMO drives the group with at the start, if any (then nullptr-free): the
  // human model before human_until, else `control` when it is a SUMO model.
  const LawChoice* sumoModelAtStart() const;
  bool lawDriven() const { return !control.drivenBySumo(); }  // ever driven by a jamlab law
};

struct ExperimentSpec {
  std::filesystem::path source;  // the experiment file
  std::string name;              // its stem
  RunSettings run;
  CircuitSettings circuit;
  PlantSettings plant;
  RobotSettings robot;
  // The law's car parameters as written (robot.*, damper.*); what reads the distance between
  // robots takes them with robot.length through lawContext (law_contexts.hpp).
  control::ControlParameters control;
  // Restart penalty, sporadic braking, release delay, actuation lag: all off by default.
  control::RobotBehaviourParameters behaviour;
  PerturbationSettings perturbation;
  NoiseSettings noise;
  JamThresholds jam;  // the [jam] table
  OutputSettings output;
  // Mixed traffic on the circuit; empty: every vehicle drives by `control` (the default).
  std::vector<FleetSettings> fleets;
};

// The control as the experiment names it: "previous", "acc1", "acc2", "sumo:<model>", ...
std::string controlName(const RunSettings& run);

}  // namespace jamlab::config
