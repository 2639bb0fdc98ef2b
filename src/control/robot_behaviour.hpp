#pragma once
// Properties of the robot rather than of the law, applied to the law's commands after it
// decides (and after the run's noise and perturbation), in this order each step:
// sporadic braking → restart penalty → release delay → protective-stop dwell → actuation lag. Free of any simulator,
// so the circuit and the plant apply the same behaviour. Every default is off: with them the
// commands pass through unchanged and no random number is drawn.

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <random>
#include <string_view>
#include <vector>

#include "control/control_law.hpp"

namespace jamlab::control {

// Which safety halts cost the protective-stop dwell.
enum class ProtectiveStop {
  safety_modes,  // a halt in mode 1 or 2
  mode_one,      // a halt in mode 1 only
};
bool parseProtectiveStop(std::string_view name, ProtectiveStop& stop);
std::string_view protectiveStopName(ProtectiveStop stop);

// When the protective-stop dwell starts.
enum class DwellFrom {
  halt,   // at the halt: a robot that has stood longer than the dwell restarts at once
  clear,  // once the field is clear, the first step the law asks the halted robot to move
};
bool parseDwellFrom(std::string_view name, DwellFrom& from);
std::string_view dwellFromName(DwellFrom from);

struct RobotBehaviourParameters {
  // Restart penalty: a robot standing still (speed < stopped_speed) that is commanded to move
  // first waits restart_wait [s, whole steps], and each step such a robot stays standing with
  // restart_probability [0, 1). Robots that have not moved yet are exempt unless
  // restart_at_start. The wait counter resets once the robot moves.
  double restart_wait = 0.0;
  double restart_probability = 0.0;
  bool restart_at_start = false;
  // Sporadic braking: with braking_probability per robot and step, the command is reduced by
  // braking_step [m/s] (never below 0), only for robots at speed >= braking_min_speed [m/s]
  // whose inter-robot distance to the leader is below braking_range [m] (inf: any robot, even
  // one with no leader) and below braking_area_factor times the end of its objective control
  // area at its current speed, d_min + v·t_r + v²/(2b) (a warning field that grows with speed;
  // inf: no such limit), from braking_from [s].
  double braking_probability = 0.0;
  double braking_step = 0.2;
  double braking_min_speed = 0.0;
  double braking_range = std::numeric_limits<double>::infinity();
  double braking_area_factor = std::numeric_limits<double>::infinity();
  double braking_from = 0.0;
  // Release delay [s, whole steps]: after a decision in mode 1 or 2 the robot may not command
  // more than its current speed for this long; braking is never held back.
  double release_delay = 0.0;
  // Protective-stop dwell [s, whole steps]: a robot that has moved and is brought to rest by a
  // safety halt (its command falls below stopped_speed from a speed at or above it, in a
  // decision of mode 1 or 2) is held at 0 for this many steps after the halt, as an AGV's
  // safety field releases only after a dwell. A robot its own damper (mode 3) slowed to rest
  // is not held, nor is one that stops at its destination (a station) with no robot sensed
  // ahead: that is a planned stop, not a safety field tripping.
  double protective_stop_dwell = 0.0;
  // Which halts are protective: both safety modes (the robot braked to rest in mode 1 or 2), or
  // only mode 1, the robot's minimum safety distance breached (a safety scanner's protective
  // field proper; mode 2's planned stop d_min short then costs nothing).
  ProtectiveStop protective_stop = ProtectiveStop::safety_modes;
  // Counted from the halt, or from the field clearing: a safety scanner can be reset only once
  // its protective field is clear (its restart interlock), so a robot queued behind a stopped
  // one pays the whole dwell after its leader leaves, not while it queues.
  DwellFrom protective_stop_dwell_from = DwellFrom::halt;
  // Each dwell is drawn uniformly in protective_stop_dwell·(1 ± spread) (then whole steps), as
  // a real field's reset time varies; 0: every dwell the same, and nothing drawn. In [0, 1).
  double protective_stop_dwell_spread = 0.0;
  // Actuation lag [s, whole steps]: a speed increase takes effect only this long after it was
  // commanded (the applied increase is the smaller of now's and the one commanded that long
  // ago, at least 0); decreases act at once. Before the run has this much history, increases
  // act at once.
  double actuation_delay = 0.0;

  // Whether any behaviour draws random numbers (then two uniforms per robot per step).
  bool random() const { return braking_probability > 0.0 || restart_probability > 0.0; }
};

class RobotBehaviour {
 public:
  // control gives the stopped speed, the speed limit and the inter-robot distance reading,
  // robot_length [m] the robots' length it reads distances with; step is Δt [s]; seed seeds
  // the behaviour's own generator.
  RobotBehaviour(RobotBehaviourParameters parameters, const ControlParameters& control, double robot_length,
                 double step, std::uint64_t seed, Eigen::Index robots);

  // Changes `decisions.command` of every robot at time [s], from what it senses
  // (speed, gap) and the law's mode.
  void apply(double time, const Observations& observations, Decisions& decisions);

  // The next uniform in [0, 1) of the behaviour's generator (53 random bits); apply draws
  // two per robot per step, braking's first, when parameters().random().
  double uniform();

  const RobotBehaviourParameters& parameters() const { return parameters_; }

 private:
  // The next dwell [whole steps]: protective_stop_dwell, or drawn within its spread.
  int dwellSteps();

  RobotBehaviourParameters parameters_;
  ControlParameters control_;
  double robot_length_;  // m
  double step_;  // Δt [s]
  int restart_wait_steps_;
  int release_delay_steps_;
  int protective_stop_dwell_steps_;
  int actuation_delay_steps_;
  std::mt19937_64 source_;
  std::mt19937_64 dwell_source_;  // the dwells' spread only, so that it leaves source_'s draws alone
  std::vector<bool> moved_;       // has driven at >= stopped_speed since the start
  std::vector<int> waited_;       // steps held by the restart wait since it last moved
  std::vector<int> held_;         // steps of release delay still to hold
  std::vector<int> dwelling_;     // steps of protective-stop dwell still to hold at 0
  std::vector<bool> halted_;      // halted, the dwell to start once the law asks to move (DwellFrom::clear)
  // Increases [m/s] commanded over the last actuation_delay_steps_ steps, slot per step in turn.
  std::vector<Eigen::ArrayXd> increases_;
  long long steps_ = 0;
};

}  // namespace jamlab::control
