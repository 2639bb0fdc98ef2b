#pragma once
// One robot's decision under a control law, from what it senses: the unit tests of the
// laws and of their readings work their numbers by hand for a single robot.

#include "control/control_law.hpp"

namespace jamlab::testing {

inline constexpr double kTight = 1e-12;  // for values worked by hand exactly
// m, front to back bumper: the paper's robots' (docs/model.md), which the centre reading of the
// inter-robot distance adds to the gap.
inline constexpr double kRobotLength = 0.5;

// The law's outputs for the robot.
struct One {
  double command;
  int mode;
  control::Damper damper;
  double stickiness;
};

// What the robot senses; the defaults are those of Observations::resize (no robot stopped
// ahead, a leader in mode 0 whose speed did not drop) and no destination.
struct Sensed {
  double speed;
  double gap;
  double leader_speed;
  double stopped_ahead = control::kNoLeader;
  int leader_mode = 0;
  double leader_speed_drop = 0.0;
  double destination = control::kNoDestination;
};

inline One decideOne(const control::ControlLaw& law, const Sensed& s) {
  control::Observations in;
  in.resize(1);
  in.speed << s.speed;
  in.gap << s.gap;
  in.leader_speed << s.leader_speed;
  in.destination << s.destination;
  in.stopped_ahead << s.stopped_ahead;
  in.leader_mode << s.leader_mode;
  in.leader_speed_drop << s.leader_speed_drop;
  control::Decisions out;
  law.decide(in, out);
  return {out.command[0], out.mode[0], static_cast<control::Damper>(out.damper[0]), out.stickiness[0]};
}

}  // namespace jamlab::testing
