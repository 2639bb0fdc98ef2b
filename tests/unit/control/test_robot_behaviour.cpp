// The robot's own behaviour on the law's commands (issue 11): restart penalty, sporadic
// braking, release delay, protective-stop dwell, actuation lag, and the draws of its random
// numbers. Steps of 1 s; "stopped" is below damper.stopped_speed = 1e-3 m/s.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "control/robot_behaviour.hpp"
#include "support/one_robot.hpp"

namespace jamlab::control {
namespace {

constexpr double kTight = 1e-12;

// One robot (or a few) fed step by step: the speed it senses, the gap, the law's command and mode.
class Robots {
 public:
  explicit Robots(RobotBehaviourParameters p, ControlParameters control = {}, std::uint64_t seed = 1,
                  Eigen::Index robots = 1)
      : behaviour_(p, control, jamlab::testing::kRobotLength, 1.0, seed, robots) {
    in_.resize(robots);
    in_.gap.setConstant(kNoLeader);
    in_.destination.setConstant(kNoDestination);
    in_.leader_speed.setZero();
    out_.resize(robots);
    out_.damper.setZero();
    out_.stickiness.setZero();
  }

  // The command the behaviour lets robot 0 drive, all robots sensing and commanded alike.
  double step(double speed, double command, int mode = 3, double gap = kNoLeader, double time = 0.0) {
    in_.speed.setConstant(speed);
    in_.gap.setConstant(gap);
    out_.command.setConstant(command);
    out_.mode.setConstant(mode);
    behaviour_.apply(time, in_, out_);
    return out_.command[0];
  }
  const Decisions& decisions() const { return out_; }
  RobotBehaviour& behaviour() { return behaviour_; }

 private:
  RobotBehaviour behaviour_;
  Observations in_;
  Decisions out_;
};

TEST(RobotBehaviour, AllOffPassesCommandsThrough) {
  Robots robots({});
  EXPECT_EQ(robots.step(0.0, 0.05), 0.05);
  EXPECT_EQ(robots.step(1.0, 0.8, 2, 4.0), 0.8);
  EXPECT_EQ(robots.step(0.8, 0.88), 0.88);
}

// Driving the robot as SUMO would (next speed = command): having moved and stopped, it is
// held for exactly restart_wait = 3 steps when first commanded to move, then released.
TEST(RestartPenalty, WaitHoldsExactlyKStepsThenReleases) {
  RobotBehaviourParameters p;
  p.restart_wait = 3.0;
  Robots robots(p);
  EXPECT_NEAR(robots.step(0.0, 0.05), 0.05, kTight);  // never moved: not penalised
  EXPECT_NEAR(robots.step(0.05, 0.0), 0.0, kTight);    // moved, commanded to stop
  EXPECT_EQ(robots.step(0.0, 0.0), 0.0);               // standing, not asked to move: no wait counted
  for (int k = 0; k < 3; ++k) EXPECT_EQ(robots.step(0.0, 0.05), 0.0) << "held step " << k;
  EXPECT_NEAR(robots.step(0.0, 0.05), 0.05, kTight);  // released on the fourth request
  // Moving resets the counter: the next stop holds it three steps again.
  EXPECT_NEAR(robots.step(0.05, 0.0), 0.0, kTight);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(robots.step(0.0, 0.05), 0.0) << "held again " << k;
  EXPECT_NEAR(robots.step(0.0, 0.05), 0.05, kTight);
}

TEST(RestartPenalty, AtStartAlsoPenalisesRobotsThatHaveNotMoved) {
  RobotBehaviourParameters p;
  p.restart_wait = 2.0;
  p.restart_at_start = true;
  Robots robots(p);
  EXPECT_EQ(robots.step(0.0, 0.05), 0.0);
  EXPECT_EQ(robots.step(0.0, 0.05), 0.0);
  EXPECT_NEAR(robots.step(0.0, 0.05), 0.05, kTight);
}

// Each step a standing robot commanded to move stays with restart_probability, judged by the
// second of its two draws; the first is braking's, drawn even when braking is off.
TEST(RestartPenalty, ProbabilityUsesTheSecondDrawOfEachRobot) {
  RobotBehaviourParameters p;
  p.restart_probability = 0.5;
  p.restart_at_start = true;
  Robots robots(p, {}, 7);
  RobotBehaviour replica(p, {}, jamlab::testing::kRobotLength, 1.0, 7, 1);
  int held = 0;
  for (int k = 0; k < 200; ++k) {
    replica.uniform();
    const bool stays = replica.uniform() < 0.5;
    const double command = robots.step(0.0, 0.05);
    EXPECT_EQ(command, stays ? 0.0 : 0.05) << "step " << k;
    held += stays ? 1 : 0;
  }
  EXPECT_GT(held, 0);
  EXPECT_LT(held, 200);
}

TEST(RestartPenalty, ProbabilityZeroNeverHolds) {
  RobotBehaviourParameters p;
  p.restart_probability = 0.0;
  p.braking_probability = 1.0;  // draws happen, braking cannot act on a robot at rest asked for 0.25
  p.braking_step = 0.2;
  p.braking_min_speed = 0.1;
  p.restart_at_start = true;
  Robots robots(p);
  for (int k = 0; k < 50; ++k) EXPECT_NEAR(robots.step(0.0, 0.25), 0.25, kTight);
}

// Probability 1: every robot that passes the gates brakes by the step, never below 0.
TEST(SporadicBraking, ProbabilityOneAlwaysBrakesByTheStep) {
  RobotBehaviourParameters p;
  p.braking_probability = 1.0;
  p.braking_step = 0.2;
  Robots robots(p);
  EXPECT_NEAR(robots.step(1.0, 1.08), 0.88, kTight);
  EXPECT_NEAR(robots.step(0.1, 0.15), 0.0, kTight);
  p.braking_probability = 0.0;
  Robots never(p);
  EXPECT_NEAR(never.step(1.0, 1.08), 1.08, kTight);
}

TEST(SporadicBraking, GatesOnSpeedRangeAndTime) {
  RobotBehaviourParameters p;
  p.braking_probability = 1.0;
  p.braking_step = 0.2;
  p.braking_min_speed = 0.5;
  p.braking_range = 10.0;
  p.braking_from = 5.0;
  Robots robots(p);
  EXPECT_NEAR(robots.step(1.0, 1.08, 3, 8.0, 5.0), 0.88, kTight);   // all gates open
  EXPECT_NEAR(robots.step(0.4, 0.45, 3, 8.0, 5.0), 0.45, kTight);   // below braking_min_speed
  EXPECT_NEAR(robots.step(0.5, 0.55, 3, 8.0, 5.0), 0.35, kTight);   // at it
  EXPECT_NEAR(robots.step(1.0, 1.08, 3, 10.0, 5.0), 1.08, kTight);  // leader not closer than the range
  EXPECT_NEAR(robots.step(1.0, 1.08, 3, 8.0, 4.0), 1.08, kTight);   // before braking_from
  // The range is measured as the law measures distance: 9.6 m bumper is 10.1 m centre to centre.
  ControlParameters centre;
  centre.inter_robot_distance = InterRobotDistance::centre;
  Robots centred(p, centre);
  EXPECT_NEAR(centred.step(1.0, 1.08, 3, 9.6, 5.0), 1.08, kTight);
  EXPECT_NEAR(robots.step(1.0, 1.08, 3, 9.6, 5.0), 0.88, kTight);
}

// braking_area_factor = 0.8 with d_min 3 m, t_r 1 s, b 0.2 m/s²: the objective control area
// ends at 3 + 1 + 1/0.4 = 6.5 m at 1 m/s (so the field is 5.2 m) and at 3 + 2 + 4/0.4 = 15 m
// at 2 m/s (12 m): the field grows with the robot's own speed, measured as the law measures.
TEST(SporadicBraking, AreaFactorScalesTheFieldWithTheRobotsSpeed) {
  RobotBehaviourParameters p;
  p.braking_probability = 1.0;
  p.braking_step = 0.2;
  p.braking_area_factor = 0.8;
  Robots robots(p);
  EXPECT_NEAR(robots.step(1.0, 1.08, 3, 5.1), 0.88, kTight);
  EXPECT_NEAR(robots.step(1.0, 1.08, 3, 5.2), 1.08, kTight);  // not closer than 5.2 m
  EXPECT_NEAR(robots.step(2.0, 2.1, 3, 11.9), 1.9, kTight);
  EXPECT_NEAR(robots.step(2.0, 2.1, 3, 12.0), 2.1, kTight);
  EXPECT_NEAR(robots.step(1.0, 1.08), 1.08, kTight);  // no leader
  // Centre to centre, a 4.8 m gap is 5.3 m: outside the 5.2 m field.
  ControlParameters centre;
  centre.inter_robot_distance = InterRobotDistance::centre;
  Robots centred(p, centre);
  EXPECT_NEAR(centred.step(1.0, 1.08, 3, 4.8), 1.08, kTight);
  EXPECT_NEAR(centred.step(1.0, 1.08, 3, 4.6), 0.88, kTight);
  // Both limits apply: with braking_range = 5 m the 5.1 m gap no longer brakes.
  p.braking_range = 5.0;
  Robots both(p);
  EXPECT_NEAR(both.step(1.0, 1.08, 3, 5.1), 1.08, kTight);
  EXPECT_NEAR(both.step(1.0, 1.08, 3, 4.9), 0.88, kTight);
}

// release_delay = 2: after a mode-2 decision the next two steps may not exceed the current
// speed; braking passes at once; the third step accelerates again.
TEST(ReleaseDelay, HoldsExactlyKStepsAndNeverHoldsBraking) {
  RobotBehaviourParameters p;
  p.release_delay = 2.0;
  Robots robots(p);
  EXPECT_NEAR(robots.step(1.0, 0.8, 2, 5.0), 0.8, kTight);
  EXPECT_NEAR(robots.step(0.8, 0.88), 0.8, kTight);
  EXPECT_NEAR(robots.step(0.8, 0.7), 0.7, kTight);  // braking during the hold
  EXPECT_NEAR(robots.step(0.7, 0.78), 0.78, kTight);
  // Mode 1 starts the hold as well; a new mode-1/2 decision restarts it.
  EXPECT_NEAR(robots.step(0.78, 0.58, 1, 2.5), 0.58, kTight);
  EXPECT_NEAR(robots.step(0.58, 0.38, 2, 3.5), 0.38, kTight);
  EXPECT_NEAR(robots.step(0.38, 0.43), 0.38, kTight);
  EXPECT_NEAR(robots.step(0.38, 0.43), 0.38, kTight);
  EXPECT_NEAR(robots.step(0.38, 0.43), 0.43, kTight);
}

// protective_stop_dwell = 3: a moving robot that mode 2 brings to rest (its command falls
// below 1e-3 m/s from a speed at or above it) drives that command, then is held at 0 for the
// next three steps whatever the law asks, and released on the fourth.
TEST(ProtectiveStopDwell, HaltInModeTwoHeldExactlyKSteps) {
  RobotBehaviourParameters p;
  p.protective_stop_dwell = 3.0;
  Robots robots(p);
  EXPECT_NEAR(robots.step(0.15, 0.0, 2, 3.1), 0.0, kTight);  // the safety halt
  for (int k = 0; k < 3; ++k) EXPECT_EQ(robots.step(0.0, 0.05, 3, 5.0), 0.0) << "held step " << k;
  EXPECT_NEAR(robots.step(0.0, 0.05, 3, 5.0), 0.05, kTight);  // released
  // Moving again, a halt to a command just below stopped_speed (not exactly 0) counts too,
  // and the halt step drives that command.
  EXPECT_NEAR(robots.step(0.01, 0.0005, 2, 3.01), 0.0005, kTight);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(robots.step(0.0005, 0.0505, 3, 5.0), 0.0) << "held again " << k;
  EXPECT_NEAR(robots.step(0.0, 0.05, 3, 5.0), 0.05, kTight);
}

TEST(ProtectiveStopDwell, HaltInModeOneIsHeldToo) {
  RobotBehaviourParameters p;
  p.protective_stop_dwell = 2.0;
  Robots robots(p);
  EXPECT_NEAR(robots.step(0.1, 0.0, 1, 2.9), 0.0, kTight);  // max(0, 0.1 - 0.2·1)
  EXPECT_EQ(robots.step(0.0, 0.05, 3, 5.0), 0.0);
  EXPECT_EQ(robots.step(0.0, 0.05, 3, 5.0), 0.0);
  EXPECT_NEAR(robots.step(0.0, 0.05, 3, 5.0), 0.05, kTight);
}

// The robot's own damper (mode 3) creeping it down to rest is no safety halt: nothing is held.
TEST(ProtectiveStopDwell, DamperCreepDownToRestIsNotHeld) {
  RobotBehaviourParameters p;
  p.protective_stop_dwell = 3.0;
  Robots robots(p);
  EXPECT_NEAR(robots.step(0.02, 0.004, 3, 3.2), 0.004, kTight);
  EXPECT_NEAR(robots.step(0.004, 0.0002, 3, 3.2), 0.0002, kTight);  // below 1e-3 in mode 3
  EXPECT_NEAR(robots.step(0.0002, 0.0502, 3, 5.0), 0.0502, kTight);
}

// Mode 2 bringing a robot to rest with no robot sensed ahead stops it at its destination (a
// plant station): a planned stop, released at once; the same halt behind a robot is held.
TEST(ProtectiveStopDwell, AStopAtTheDestinationIsNotHeld) {
  RobotBehaviourParameters p;
  p.protective_stop_dwell = 2.0;
  Robots robots(p);
  EXPECT_NEAR(robots.step(0.15, 0.0, 2, kNoLeader), 0.0, kTight);  // at its station
  EXPECT_NEAR(robots.step(0.0, 0.05, 3, kNoLeader), 0.05, kTight);  // released at once
  EXPECT_NEAR(robots.step(0.05, 0.0, 2, 3.05), 0.0, kTight);        // behind a robot
  EXPECT_EQ(robots.step(0.0, 0.05, 3, 5.0), 0.0);
  EXPECT_EQ(robots.step(0.0, 0.05, 3, 5.0), 0.0);
  EXPECT_NEAR(robots.step(0.0, 0.05, 3, 5.0), 0.05, kTight);
}

// Never at the start: a robot at rest that mode 2 keeps at rest was not moving, so it is no
// halt; nor is a command that stays at stopped_speed, or a mode-2 step from below it.
TEST(ProtectiveStopDwell, NoHaltWithoutMovingFirst) {
  RobotBehaviourParameters p;
  p.protective_stop_dwell = 3.0;
  Robots robots(p);
  EXPECT_EQ(robots.step(0.0, 0.0, 2, 3.0), 0.0);             // at the start, held by mode 2 at rest
  EXPECT_NEAR(robots.step(0.0, 0.05, 3, 3.1), 0.05, kTight);  // starts at once
  EXPECT_NEAR(robots.step(0.05, 1e-3, 2, 3.05), 1e-3, kTight);  // at stopped_speed: not at rest
  EXPECT_NEAR(robots.step(1e-3, 0.0005, 2, 3.05), 0.0005, kTight);  // from stopped_speed: a halt
  EXPECT_EQ(robots.step(0.0005, 0.05, 3, 5.0), 0.0);
  Robots fresh(p);
  EXPECT_EQ(fresh.step(0.0005, 0.0, 2, 3.0), 0.0);  // from below stopped_speed: no halt
  EXPECT_NEAR(fresh.step(0.0, 0.05, 3, 3.1), 0.05, kTight);
}

// protective_stop = mode_one: only a halt in mode 1 (d_min breached) is protective; mode 2's
// planned stop d_min short is released at once.
TEST(ProtectiveStopDwell, ModeOneReadingHoldsOnlyModeOneHalts) {
  RobotBehaviourParameters p;
  p.protective_stop_dwell = 2.0;
  p.protective_stop = ProtectiveStop::mode_one;
  Robots robots(p);
  EXPECT_NEAR(robots.step(0.15, 0.0, 2, 3.1), 0.0, kTight);   // mode 2 halt: not protective
  EXPECT_NEAR(robots.step(0.0, 0.05, 3, 5.0), 0.05, kTight);  // released at once
  EXPECT_NEAR(robots.step(0.05, 0.0, 1, 2.9), 0.0, kTight);   // mode 1 halt
  EXPECT_EQ(robots.step(0.0, 0.05, 3, 5.0), 0.0);
  EXPECT_EQ(robots.step(0.0, 0.05, 3, 5.0), 0.0);
  EXPECT_NEAR(robots.step(0.0, 0.05, 3, 5.0), 0.05, kTight);
}

// protective_stop_dwell_from = clear, dwell 3: a robot halted in mode 2 behind a stopped one
// queues (the law keeps it at rest, 5 steps: nothing held, and a creep below stopped_speed
// starts nothing); the first step the law asks it to move (0.05 m/s) starts the dwell, so it is
// held for that step and the next two, and released on the fourth. Counted from the halt, the
// same dwell ran out while it queued and the robot moves at once.
TEST(ProtectiveStopDwell, CountedFromTheFieldClearingStartsWhenTheLawAsksToMove) {
  RobotBehaviourParameters p;
  p.protective_stop_dwell = 3.0;
  p.protective_stop_dwell_from = DwellFrom::clear;
  Robots robots(p);
  EXPECT_NEAR(robots.step(0.15, 0.0, 2, 3.1), 0.0, kTight);  // the safety halt
  for (int k = 0; k < 4; ++k) EXPECT_EQ(robots.step(0.0, 0.0, 2, 3.0), 0.0) << "queued " << k;
  EXPECT_NEAR(robots.step(0.0, 0.0005, 3, 3.0), 0.0005, kTight);  // below stopped_speed: still at rest
  for (int k = 0; k < 3; ++k) EXPECT_EQ(robots.step(0.0005, 0.05, 3, 5.0), 0.0) << "held step " << k;
  EXPECT_NEAR(robots.step(0.0, 0.05, 3, 5.0), 0.05, kTight);  // released

  RobotBehaviourParameters from_halt = p;
  from_halt.protective_stop_dwell_from = DwellFrom::halt;
  Robots queued(from_halt);
  EXPECT_NEAR(queued.step(0.15, 0.0, 2, 3.1), 0.0, kTight);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(queued.step(0.0, 0.0, 2, 3.0), 0.0) << "queued " << k;
  EXPECT_NEAR(queued.step(0.0, 0.05, 3, 5.0), 0.05, kTight);
}

// Counted from the field clearing, a robot whose field is clear at once (the law asks it to
// move on the step after the halt) is held exactly as counted from the halt: 2 steps.
TEST(ProtectiveStopDwell, CountedFromTheFieldClearingAtOnceEqualsFromTheHalt) {
  RobotBehaviourParameters p;
  p.protective_stop_dwell = 2.0;
  p.protective_stop_dwell_from = DwellFrom::clear;
  Robots robots(p);
  EXPECT_NEAR(robots.step(0.1, 0.0, 1, 2.9), 0.0, kTight);
  EXPECT_EQ(robots.step(0.0, 0.05, 3, 5.0), 0.0);
  EXPECT_EQ(robots.step(0.0, 0.05, 3, 5.0), 0.0);
  EXPECT_NEAR(robots.step(0.0, 0.05, 3, 5.0), 0.05, kTight);
}

// Steps robot 0 through a mode-1 halt and counts the steps it is then held at 0.
int heldAfterHalt(Robots& robots) {
  robots.step(0.1, 0.0, 1, 2.9);
  int held = 0;
  while (robots.step(0.0, 0.05, 3, 5.0) == 0.0) ++held;
  robots.step(0.05, 0.1, 3, 5.0);  // moving again
  return held;
}

// protective_stop_dwell_spread = 0.5 of 10 s: every dwell lies in [5, 15] whole steps, they
// differ, the same seed gives the same dwells, and the draws leave the braking/restart stream
// (uniform()) untouched.
TEST(ProtectiveStopDwell, SpreadDrawsEachDwellWithinItsRange) {
  RobotBehaviourParameters p;
  p.protective_stop_dwell = 10.0;
  p.protective_stop_dwell_spread = 0.5;
  Robots robots(p, {}, 7);
  Robots again(p, {}, 7);
  std::vector<int> dwells;
  for (int k = 0; k < 40; ++k) {
    dwells.push_back(heldAfterHalt(robots));
    EXPECT_EQ(heldAfterHalt(again), dwells.back()) << "halt " << k;
  }
  EXPECT_GE(*std::min_element(dwells.begin(), dwells.end()), 5);
  EXPECT_LE(*std::max_element(dwells.begin(), dwells.end()), 15);
  EXPECT_GT(std::set<int>(dwells.begin(), dwells.end()).size(), 5u);
  RobotBehaviourParameters plain;
  Robots untouched(plain, {}, 7);
  EXPECT_EQ(robots.behaviour().uniform(), untouched.behaviour().uniform());
}

// actuation_delay = 2 at a steady 1 m/s: an increase commanded at step 2 takes effect at
// step 4, the increases asked in between limited to the one asked two steps before; a
// decrease acts at once.
TEST(ActuationLag, DelaysIncreasesNotDecreases) {
  RobotBehaviourParameters p;
  p.actuation_delay = 2.0;
  Robots robots(p);
  EXPECT_NEAR(robots.step(1.0, 1.0), 1.0, kTight);
  EXPECT_NEAR(robots.step(1.0, 1.0), 1.0, kTight);
  EXPECT_NEAR(robots.step(1.0, 1.08), 1.0, kTight);  // asked two steps ago: 0
  EXPECT_NEAR(robots.step(1.0, 1.08), 1.0, kTight);
  EXPECT_NEAR(robots.step(1.0, 1.08), 1.08, kTight);  // asked two steps ago: +0.08
  EXPECT_NEAR(robots.step(1.0, 1.12), 1.08, kTight);  // at most the earlier +0.08
  EXPECT_NEAR(robots.step(1.0, 0.8), 0.8, kTight);    // braking at once
  EXPECT_NEAR(robots.step(1.0, 1.08), 1.08, kTight);  // +0.12 asked two steps ago allows +0.08
  EXPECT_NEAR(robots.step(1.0, 1.08), 1.0, kTight);   // the braking asked two steps ago allows none
}

TEST(RandomDraws, SameSeedSameSequenceTwoUniformsPerRobotPerStep) {
  RobotBehaviourParameters p;
  p.braking_probability = 0.3;
  p.braking_step = 0.2;
  std::vector<double> first;
  std::vector<double> second;
  for (std::vector<double>* out : {&first, &second}) {
    Robots robots(p, {}, 42, 3);
    for (int k = 0; k < 20; ++k) {
      robots.step(1.0, 1.08);
      for (Eigen::Index i = 0; i < 3; ++i) out->push_back(robots.decisions().command[i]);
    }
    // 20 steps × 3 robots × 2 draws consumed: the next draw is the 121st of the seed.
    RobotBehaviour fresh(p, {}, jamlab::testing::kRobotLength, 1.0, 42, 3);
    for (int k = 0; k < 120; ++k) fresh.uniform();
    EXPECT_EQ(robots.behaviour().uniform(), fresh.uniform());
  }
  EXPECT_EQ(first, second);
  EXPECT_NE(std::count(first.begin(), first.end(), 1.08), 0);
  EXPECT_NE(std::count(first.begin(), first.end(), 1.08), 60);
  // Another seed, another sequence; nothing random on: no draws at all.
  RobotBehaviour a(p, {}, jamlab::testing::kRobotLength, 1.0, 42, 1);
  RobotBehaviour b(p, {}, jamlab::testing::kRobotLength, 1.0, 43, 1);
  EXPECT_NE(a.uniform(), b.uniform());
  RobotBehaviourParameters quiet;
  quiet.restart_wait = 2.0;
  Robots deterministic(quiet, {}, 42);
  deterministic.step(0.0, 0.05);
  RobotBehaviour untouched(quiet, {}, jamlab::testing::kRobotLength, 1.0, 42, 1);
  EXPECT_EQ(deterministic.behaviour().uniform(), untouched.uniform());
}

}  // namespace
}  // namespace jamlab::control
