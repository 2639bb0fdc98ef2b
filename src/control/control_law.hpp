#pragma once
// The control laws of the paper, free of any simulator: the forward control area (Fig. 1),
// the three modes of the previous positional control (section II), the piecewise
// acceleration profile (IV-A) and the virtual damper of ACC (I), eq. (1), and ACC (II),
// eq. (2), with the non-negativity bounds (3) and (4). All speeds in m/s, distances in m,
// accelerations in m/s², times in s, the stickiness D in 1/s.

#include <Eigen/Core>

#include <limits>
#include <string_view>
#include <vector>

namespace jamlab::control {

enum class Law {
  previous,  // three-mode positional control (section II)
  acc1,      // damper only behind a stopped robot, eq. (1)
  acc2,      // damper behind any robot ahead, eq. (2); eq. (1) behind a stopped one
};

// Parses "previous", "acc1" or "acc2"; returns false for anything else.
bool parseLaw(std::string_view name, Law& law);
std::string_view lawName(Law law);

// Maximum acceleration as a function of the current speed (IV-A): accelerations[k] applies
// from band_speeds[k-1] (inclusive) up to band_speeds[k] (exclusive).
struct AccelerationProfile {
  std::vector<double> band_speeds{0.7, 1.4};            // m/s, increasing
  std::vector<double> accelerations{0.05, 0.08, 0.12};  // m/s², one more than band_speeds

  double at(double speed) const;
};

// How mode 2 ("deceleration", section II) brakes; the paper says only that it aims to stop
// d_min short of the leader.
enum class ModeTwo {
  stop_short,  // the deceleration that stops d_min short of the leader, v²/(2(gap − d_min)), at most b
  brake,       // the braking rate b, as mode 1 (the harshest reading)
};
bool parseModeTwo(std::string_view name, ModeTwo& mode);
std::string_view modeTwoName(ModeTwo mode);

// What "inter-robot distance" the laws measure (modes 1-3 and the dampers' D).
enum class InterRobotDistance {
  bumper,  // bumper to bumper, the sensed gap (the literal reading)
  centre,  // centre to centre: the gap plus the robot's length
};
bool parseInterRobotDistance(std::string_view name, InterRobotDistance& reading);
std::string_view interRobotDistanceName(InterRobotDistance reading);

// When ACC (I)'s damper acts ("the preceding robot(s) stopping or being congested", III-A).
// ACC (II) keeps its own rule (eq. (1) behind a stopped leader, eq. (2) behind a slower one).
enum class DamperTrigger {
  stopped_leader,    // eq. (1) behind a stopped immediate leader (the literal reading)
  stopped_ahead,     // eq. (1) behind the first stopped robot anywhere ahead, D from the path distance
  congested_leader,  // stopped_leader, and eq. (2) with D = moving_damper behind a moving leader
                     // that decided in mode 1 or 2 last step, when the robot is the faster
  braking_leader,    // stopped_leader, and eq. (2) with D = moving_damper behind a moving leader
                     // whose speed fell by at least braking_deceleration·Δt over the last step,
                     // when the robot is the faster
};
bool parseDamperTrigger(std::string_view name, DamperTrigger& trigger);
std::string_view damperTriggerName(DamperTrigger trigger);

// What eq. (1)'s D = gain / reference measures behind a stopped robot.
enum class StoppedReference {
  gap,   // the inter-robot distance (the literal reading)
  room,  // the room left to d_min, distance − d_min; D is the bound (3) when none is left
};
bool parseStoppedReference(std::string_view name, StoppedReference& reference);
std::string_view stoppedReferenceName(StoppedReference reference);

// "The objective control area removed for the meantime" (III-A): while ACC's stopped-leader
// damper (or ACC (I)'s congested-leader damper) acts, a robot that mode 2 would brake stays
// in mode 3 with the damper instead; mode 1 always keeps precedence.
enum class ObjectiveArea {
  kept,     // mode 2 as in the previous control (the literal reading)
  removed,  // mode 2 skipped while such a damper acts
};
bool parseObjectiveArea(std::string_view name, ObjectiveArea& area);
std::string_view objectiveAreaName(ObjectiveArea area);

// Which modes eq. (2)'s damper behind a slower moving robot acts in. III-B inserts it
// "whenever a robot (R 2) exists in front", and eq. (2)'s a is "the acceleration of the
// robot": in mode 2 that is mode 2's deceleration, so the damping adds to the braking.
enum class MovingDamperModes {
  mode_three,           // on top of mode 3's acceleration only (the literal reading)
  modes_two_and_three,  // also on top of mode 2's braking, a = −deceleration, bounded by (4)
};
bool parseMovingDamperModes(std::string_view name, MovingDamperModes& modes);
std::string_view movingDamperModesName(MovingDamperModes modes);

struct ControlParameters {
  double min_safety_distance = 3.0;  // d_min [m] (IV-A)
  double response_time = 1.0;        // t_r [s] in the stopping distance (section II); docs/model.md
  double braking_rate = 0.2;         // b [m/s²], maximum deceleration (IV-A)
  double speed_limit = 2.1;          // limiting velocity [m/s] (IV-A)
  ModeTwo mode_two = ModeTwo::stop_short;
  AccelerationProfile acceleration;
  double stopped_damper_gain = 1.0;  // [m/s]: D = gain / gap behind a stopped robot (IV-A)
  double moving_damper = 1.0;        // D [1/s] behind a moving robot, ACC (II) (IV-A)
  double stopped_speed = 1e-3;       // [m/s]: a leader slower than this counts as stopped
  // Readings of the law; each default is the literal one.
  InterRobotDistance inter_robot_distance = InterRobotDistance::bumper;
  // [m] the farthest inter-robot distance at which a robot sees another, like a range
  // finder's range: a leader (or stopped robot ahead) farther away is not seen. inf: any.
  double sensing_range = std::numeric_limits<double>::infinity();
  DamperTrigger trigger = DamperTrigger::stopped_leader;
  StoppedReference stopped_reference = StoppedReference::gap;
  ObjectiveArea objective_area = ObjectiveArea::kept;
  MovingDamperModes moving_damper_modes = MovingDamperModes::mode_three;
  // [m/s²] the deceleration of the leader from which damper.trigger = braking_leader counts it
  // as braking, i.e. as the first sign of congestion ahead
  double braking_deceleration = 1e-3;
};

// The distance the laws measure to a robot whose back bumper is `gap` m ahead of the front of
// a robot `robot_length` m long (front to back bumper), the centre reading adding the length.
inline double interRobotDistance(const ControlParameters& parameters, double robot_length, double gap) {
  return parameters.inter_robot_distance == InterRobotDistance::centre ? gap + robot_length : gap;
}

// The bumper gap as the laws see it: `gap` where its inter-robot distance lies within the
// sensing range, +inf (nothing seen) beyond it.
inline double seenGap(const ControlParameters& parameters, double robot_length, double gap) {
  return interRobotDistance(parameters, robot_length, gap) > parameters.sensing_range
             ? std::numeric_limits<double>::infinity()
             : gap;
}

// Braking distance v²/(2b) [m] at `speed` [m/s], stopping distance v·t_r + v²/(2b) (section II)
// and the outer edge of the objective control area, measured as a distance: d_min + stopping
// distance.
inline double brakingDistance(const ControlParameters& parameters, double speed) {
  return speed * speed / (2.0 * parameters.braking_rate);
}
inline double stoppingDistance(const ControlParameters& parameters, double speed) {
  return speed * parameters.response_time + brakingDistance(parameters, speed);
}
inline double objectiveAreaEnd(const ControlParameters& parameters, double speed) {
  return parameters.min_safety_distance + stoppingDistance(parameters, speed);
}

// Which virtual damper acted on a robot in a step (docs/file-formats.md, column `damper`).
enum class Damper : int { none = 0, stopped = 1, moving = 2 };
std::string_view damperName(Damper damper);

// What each robot senses, one entry per robot. A robot with no robot ahead has gap = +inf.
struct Observations {
  double time = 0.0;         // t [s] since the robots were inserted
  double step_length = 1.0;  // Δt [s], the time to the next decision
  Eigen::ArrayXd speed;         // v_R(t)
  Eigen::ArrayXd gap;           // bumper-to-bumper distance to the preceding robot
  Eigen::ArrayXd leader_speed;  // v_R'(t); ignored where gap is infinite
  // The preceding vehicle's index among all the run's vehicles (the trajectory's `robot`), -1
  // where there is none.
  Eigen::ArrayXi leader;
  // Distance the front may still travel before the robot must stand still (its station,
  // or a merge it has to yield at); +inf on the circuit, where robots never stop.
  Eigen::ArrayXd destination;
  // Bumper distance along the path to the back of the first stopped robot ahead (the
  // immediate leader if it stands), +inf if none; read only by damper.trigger = stopped_ahead.
  Eigen::ArrayXd stopped_ahead;
  // The leader's mode at its last decision, 0 when there is none or it is unknown; read only
  // by damper.trigger = congested_leader.
  Eigen::ArrayXi leader_mode;
  // How much the leader's speed fell over the last step [m/s] (negative: it rose), 0 when
  // there is none or it is unknown; read only by damper.trigger = braking_leader.
  Eigen::ArrayXd leader_speed_drop;

  // Sizes every array; stopped_ahead starts at +inf, leader at -1, leader_mode and
  // leader_speed_drop at 0, so a scenario that does not sense them reads the literal law.
  void resize(Eigen::Index robots);
};

// The decision for each robot: the speed to hold during the next step and why.
struct Decisions {
  Eigen::ArrayXd command;     // v_R(t + Δt)
  Eigen::ArrayXi mode;        // 1, 2 or 3 (section II)
  Eigen::ArrayXi damper;      // a Damper value
  Eigen::ArrayXd stickiness;  // D actually applied, after bounds (3)/(4); 0 without damper

  void resize(Eigen::Index robots);
};

inline constexpr double kNoLeader = std::numeric_limits<double>::infinity();       // gap
inline constexpr double kNoDestination = std::numeric_limits<double>::infinity();  // destination

class ControlLaw {
 public:
  // robot_length [m] is the robots' own, front to back bumper (the centre reading of the
  // inter-robot distance adds it); step is the sampling ("derivative") time Δt [s], the
  // simulation step.
  ControlLaw(Law law, ControlParameters parameters, double robot_length, double step);

  // Stopping distance v·t_r + v²/(2b) (section II).
  double stoppingDistance(double speed) const;
  // Outer edge of the objective control area, measured as a gap: d_min + stopping distance.
  double objectiveAreaEnd(double speed) const;
  // The acceleration mode 3 applies: a(v), cut so the speed lands on the limit.
  double freeAcceleration(double speed) const;
  // The highest speed to drive next step from which braking at b, step by step, still
  // stops within `distance` [m]: v·Δt + Δt·Σ_j max(0, v − j·b·Δt) ≤ distance. Landing
  // exactly: after it, the same rule gives v − b·Δt each step down to 0 at the point.
  double speedToStopWithin(double distance) const;

  // Decides every robot at once; `decisions` is resized to match.
  void decide(const Observations& observations, Decisions& decisions) const;

  Law law() const { return law_; }
  const ControlParameters& parameters() const { return parameters_; }
  double robotLength() const { return robot_length_; }
  double step() const { return step_; }

 private:
  struct Decision {
    double command;
    int mode;
    Damper damper;
    double stickiness;
  };
  // The decision of robot i from its observations.
  Decision decideOne(const Observations& observations, Eigen::Index i) const;

  Law law_;
  ControlParameters parameters_;
  double robot_length_;  // m
  double step_;
};

}  // namespace jamlab::control
