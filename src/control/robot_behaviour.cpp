#include "control/robot_behaviour.hpp"

#include <algorithm>
#include <cmath>

namespace jamlab::control {
namespace {

// Mixed into the seed so that this generator's stream differs from the speed noise's, which
// the runs seed with run.seed alone.
constexpr std::uint32_t kStreamTag = 0x726f626fu;  // "robo"
constexpr std::uint32_t kDwellStreamTag = 0x6477656cu;  // "dwel"

int wholeSteps(double seconds, double step) { return static_cast<int>(std::lround(seconds / step)); }

// A uniform in [0, 1) from 53 random bits of `source`.
double unitUniform(std::mt19937_64& source) { return static_cast<double>(source() >> 11) * 0x1.0p-53; }

}  // namespace

bool parseProtectiveStop(std::string_view name, ProtectiveStop& stop) {
  for (auto candidate : {ProtectiveStop::safety_modes, ProtectiveStop::mode_one}) {
    if (name == protectiveStopName(candidate)) {
      stop = candidate;
      return true;
    }
  }
  return false;
}

std::string_view protectiveStopName(ProtectiveStop stop) {
  return stop == ProtectiveStop::mode_one ? "mode_one" : "safety_modes";
}

bool parseDwellFrom(std::string_view name, DwellFrom& from) {
  for (auto candidate : {DwellFrom::halt, DwellFrom::clear}) {
    if (name == dwellFromName(candidate)) {
      from = candidate;
      return true;
    }
  }
  return false;
}

std::string_view dwellFromName(DwellFrom from) { return from == DwellFrom::clear ? "clear" : "halt"; }

RobotBehaviour::RobotBehaviour(RobotBehaviourParameters parameters, const ControlParameters& control,
                               double robot_length, double step, std::uint64_t seed, Eigen::Index robots)
    : parameters_(parameters),
      control_(control),
      robot_length_(robot_length),
      step_(step),
      restart_wait_steps_(wholeSteps(parameters.restart_wait, step)),
      release_delay_steps_(wholeSteps(parameters.release_delay, step)),
      protective_stop_dwell_steps_(wholeSteps(parameters.protective_stop_dwell, step)),
      actuation_delay_steps_(wholeSteps(parameters.actuation_delay, step)),
      moved_(static_cast<std::size_t>(robots), false),
      waited_(static_cast<std::size_t>(robots), 0),
      held_(static_cast<std::size_t>(robots), 0),
      dwelling_(static_cast<std::size_t>(robots), 0),
      halted_(static_cast<std::size_t>(robots), false),
      increases_(static_cast<std::size_t>(actuation_delay_steps_), Eigen::ArrayXd(robots)) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), kStreamTag};
  source_.seed(sequence);
  std::seed_seq dwell_sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                               kDwellStreamTag};
  dwell_source_.seed(dwell_sequence);
}

int RobotBehaviour::dwellSteps() {
  if (parameters_.protective_stop_dwell_spread == 0.0) return protective_stop_dwell_steps_;
  const double factor = 1.0 + parameters_.protective_stop_dwell_spread * (2.0 * unitUniform(dwell_source_) - 1.0);
  return wholeSteps(parameters_.protective_stop_dwell * factor, step_);
}

double RobotBehaviour::uniform() { return unitUniform(source_); }

void RobotBehaviour::apply(double time, const Observations& observations, Decisions& decisions) {
  const RobotBehaviourParameters& p = parameters_;
  const bool random = p.random();
  if (!random && restart_wait_steps_ == 0 && release_delay_steps_ == 0 && protective_stop_dwell_steps_ == 0 &&
      actuation_delay_steps_ == 0) {
    return;
  }
  const double stopped = control_.stopped_speed;
  const std::size_t slot = actuation_delay_steps_ > 0 ? static_cast<std::size_t>(steps_ % actuation_delay_steps_) : 0;
  const bool lag_known = steps_ >= actuation_delay_steps_;
  for (Eigen::Index i = 0; i < decisions.command.size(); ++i) {
    const auto robot = static_cast<std::size_t>(i);
    const double v = observations.speed[i];
    if (v >= stopped) {
      moved_[robot] = true;
      waited_[robot] = 0;
    }
    double command = decisions.command[i];
    // Drawn for every robot whenever any behaviour is random, so the stream never depends
    // on the state: every control sees the same draws.
    const double braking_draw = random ? uniform() : 1.0;
    const double restart_draw = random ? uniform() : 1.0;

    const double distance = interRobotDistance(control_, robot_length_, observations.gap[i]);  // m, +inf without a leader
    const bool in_range =
        (std::isinf(p.braking_range) || distance < p.braking_range) &&
        (std::isinf(p.braking_area_factor) || distance < p.braking_area_factor * objectiveAreaEnd(control_, v));
    if (braking_draw < p.braking_probability && time >= p.braking_from && v >= p.braking_min_speed && in_range) {
      command = std::max(0.0, command - p.braking_step);
    }
    if (v < stopped && command > v && (moved_[robot] || p.restart_at_start)) {
      if (waited_[robot] < restart_wait_steps_) {
        ++waited_[robot];
        command = v;
      } else if (restart_draw < p.restart_probability) {
        command = v;
      }
    }
    if (release_delay_steps_ > 0) {
      if (held_[robot] > 0) {
        --held_[robot];
        command = std::min(command, v);
      }
      if (decisions.mode[i] == 1 || decisions.mode[i] == 2) held_[robot] = release_delay_steps_;
    }
    if (protective_stop_dwell_steps_ > 0) {
      // The halt step itself drives its command. Counted from the halt, the next dwell steps
      // command 0; counted from the field clearing, the dwell steps from the first one whose
      // command (the law's, at rest) reaches stopped_speed.
      // A robot sensed at >= stopped has moved (moved_), so "has moved" needs no test of its own.
      // A halt with no robot sensed ahead is mode 2 stopping at the robot's destination (a
      // station, a planned stop), not a safety field tripping: it costs nothing.
      const int mode = decisions.mode[i];
      const bool protective = mode == 1 || (mode == 2 && p.protective_stop == ProtectiveStop::safety_modes);
      const bool for_a_robot = observations.gap[i] < kNoLeader;
      const bool safety_halt = v >= stopped && command < stopped && protective && for_a_robot;
      if (halted_[robot] && command >= stopped) {
        halted_[robot] = false;
        dwelling_[robot] = dwellSteps();
      }
      if (dwelling_[robot] > 0) {
        --dwelling_[robot];
        command = 0.0;
      } else if (safety_halt) {
        if (p.protective_stop_dwell_from == DwellFrom::halt) {
          dwelling_[robot] = dwellSteps();
        } else {
          halted_[robot] = true;
        }
      }
    }
    if (actuation_delay_steps_ > 0) {
      const double increase = command - v;  // m/s asked for now
      const double earlier = lag_known ? increases_[slot][i] : increase;
      increases_[slot][i] = increase;
      if (increase > 0.0) command = v + std::min(increase, std::max(0.0, earlier));
    }
    decisions.command[i] = std::clamp(command, 0.0, control_.speed_limit);
  }
  ++steps_;
}

}  // namespace jamlab::control
