#pragma once
// Jam metrics from a trajectory alone, for jamlab's own controls, SUMO's models and any
// other tool's CSV with the columns time [s], robot (any id), s [m along the loop, in
// [0, perimeter)] and speed [m/s], and optionally distance [m, odometer] and group (mixed
// traffic: the metrics then also per group), in any row order: jams as clusters of slow robots that
// persist over time, the speed of their downstream front, speed spread, stop and braking
// events, throughput past a point, and the flow-density pair of a fundamental diagram.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/jam_parameters.hpp"

namespace jamlab::analysis {

// One robot's state at one time: the columns the metrics need.
struct Sample {
  double time = 0.0;      // s
  int robot = 0;          // index into Trajectory::robot_ids when read from a file
  double s = 0.0;         // m along the loop, [0, perimeter)
  double speed = 0.0;     // m/s
  double distance = 0.0;  // m, odometer; NaN when the file has no distance column
};

// Samples grouped by time, in increasing time; a step holds each robot at most once.
struct Trajectory {
  std::vector<double> times;                // s
  std::vector<std::vector<Sample>> steps;   // per time, ordered by robot
  std::vector<std::string> robot_ids;       // as the file names them, in order of first appearance
  // Each robot's group (the `group` column of mixed traffic), parallel to robot_ids; empty
  // when the file has no such column.
  std::vector<std::string> robot_groups;
};

// Reads a trajectory CSV (rows in any order); throws InputError naming the file, and the
// line where there is one, for a missing column, a malformed or non-finite value, no rows,
// or a robot twice at one time. Robots may be missing at some times (they left the loop).
Trajectory readTrajectory(const std::filesystem::path& csv);

// What the data say of the loop's length: every time a robot passes s = 0, the distance it
// drove that step (its odometer's step, else speed × Δt) minus the fall in s is the loop.
struct LoopEvidence {
  double longest_position = 0.0;  // m, the largest s
  long long wraps = 0;            // passes of s = 0
  double implied = 0.0;           // m, the median loop length over the wraps (0 without any)
  double tolerance = 0.0;         // m within which a given loop length agrees with it
};
LoopEvidence loopEvidence(const Trajectory& trajectory);

// The loop length to analyze `trajectory` with: `given` (said by `given_by`, e.g.
// "--perimeter") if the data agree with it, else the one they imply; InputError if they
// disagree, or if nothing is given and no robot ever passes s = 0.
double checkedPerimeter(const Trajectory& trajectory, std::optional<double> given, std::string_view given_by);

// The steps of `trajectory` at times in [from, until] (s; either bound may be open), with
// its robots as they were: the metrics of a time window.
Trajectory timeWindow(const Trajectory& trajectory, std::optional<double> from, std::optional<double> until);

struct Jam {
  double start = 0.0;          // s
  double end = 0.0;            // s, last time seen
  int max_size = 0;            // robots
  double front_speed = 0.0;    // m/s of its downstream front (leaving robots); negative = upstream
};

struct JamMetrics {
  std::vector<Jam> jams;
  double jam_front_speed = 0.0;  // m/s, duration-weighted over jams; meaningless (null in JSON) without any
  bool jam_present = false;
  double jammed_fraction = 0.0;  // of robot-steps spent inside a jam
  double speed_stddev = 0.0;     // m/s over all robot-steps after the first
  double mean_speed = 0.0;       // m/s
  long long stop_events = 0;
  long long braking_events = 0;
  double throughput = 0.0;       // robots per hour passing s = 0
  double density = 0.0;          // robots per km of loop
  double flow = 0.0;             // robots per hour: density × mean speed
};

JamMetrics analyze(const Trajectory& trajectory, const JamParameters& parameters);

// The metrics of each group's robots alone (the trajectory filtered to them), in order of
// the groups' first appearance; empty without groups. A group's jams are the clusters its
// own robots form; its density, flow and throughput count its robots only, so the groups'
// throughputs add up to the whole flow's.
std::vector<std::pair<std::string, JamMetrics>> analyzeGroups(const Trajectory& trajectory, const JamParameters& parameters);

// The metrics as a summary.json section, with the front speed in m/s and km/h.
nlohmann::ordered_json toJson(const JamMetrics& metrics);

}  // namespace jamlab::analysis
