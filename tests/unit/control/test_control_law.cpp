// The control laws against numbers worked out by hand from the paper's equations, with the
// defaults of docs/model.md: d_min = 3 m, t_r = 1 s, b = 0.2 m/s², limit 2.1 m/s, Δt = 1 s,
// a(v) = 0.05 / 0.08 / 0.12 m/s² below 0.7 / below 1.4 / up to 2.1 m/s.

#include <gtest/gtest.h>

#include <cmath>

#include "control/control_law.hpp"
#include "support/one_robot.hpp"

namespace jamlab::control {
namespace {

using jamlab::testing::kRobotLength;
using jamlab::testing::kTight;
using jamlab::testing::One;

One decideOne(const ControlLaw& law, double speed, double gap, double leader_speed,
              double destination = kNoDestination) {
  return jamlab::testing::decideOne(law, {speed, gap, leader_speed, kNoLeader, 0, 0.0, destination});
}

ControlLaw makeLaw(Law law, double step = 1.0, ControlParameters p = {}) { return ControlLaw(law, p, kRobotLength, step); }

TEST(ForwardControlArea, StoppingDistanceIsResponsePlusBraking) {
  const ControlLaw law = makeLaw(Law::previous);
  EXPECT_NEAR(law.stoppingDistance(0.0), 0.0, kTight);
  EXPECT_NEAR(law.stoppingDistance(1.0), 1.0 + 1.0 / 0.4, kTight);    // 3.5 m
  EXPECT_NEAR(law.stoppingDistance(2.1), 2.1 + 4.41 / 0.4, kTight);   // 13.125 m
  EXPECT_NEAR(law.objectiveAreaEnd(2.1), 16.125, kTight);
}

TEST(AccelerationProfile, BandsOfSectionIVA) {
  const AccelerationProfile profile;
  EXPECT_EQ(profile.at(0.0), 0.05);
  EXPECT_EQ(profile.at(0.69), 0.05);
  EXPECT_EQ(profile.at(0.7), 0.08);
  EXPECT_EQ(profile.at(0.05 * 14), 0.08);  // round-off of 14 steps of 0.05 still starts the band
  EXPECT_EQ(profile.at(1.39), 0.08);
  EXPECT_EQ(profile.at(1.4), 0.12);
  EXPECT_EQ(profile.at(2.1), 0.12);
}

TEST(AccelerationProfile, FreeAccelerationStopsAtTheLimit) {
  const ControlLaw law = makeLaw(Law::previous);
  EXPECT_NEAR(law.freeAcceleration(2.05), 0.05, kTight);
  EXPECT_EQ(law.freeAcceleration(2.1), 0.0);
  EXPECT_EQ(law.freeAcceleration(1.0), 0.08);
}

TEST(PreviousControl, ModeOneInsideMinimumSafetyDistance) {
  const One d = decideOne(makeLaw(Law::previous), 1.0, 2.99, 0.0);
  EXPECT_EQ(d.mode, 1);
  EXPECT_NEAR(d.command, 0.8, kTight);  // 1.0 − 0.2·1
  const One stopped = decideOne(makeLaw(Law::previous), 0.1, 1.0, 0.0);
  EXPECT_EQ(stopped.command, 0.0);  // never negative
}

TEST(PreviousControl, ModeTwoStopsMinimumSafetyDistanceShort) {
  const ControlLaw law = makeLaw(Law::previous);
  // gap 6.0: room 3.0 m, deceleration v²/(2·room) = 1/6 m/s² < b.
  One d = decideOne(law, 1.0, 6.0, 1.0);
  EXPECT_EQ(d.mode, 2);
  EXPECT_NEAR(d.command, 1.0 - 1.0 / 6.0, kTight);
  // gap 5.0: room 2.0 m would need 0.25 m/s², capped at b.
  d = decideOne(law, 1.0, 5.0, 1.0);
  EXPECT_EQ(d.mode, 2);
  EXPECT_NEAR(d.command, 0.8, kTight);
  // gap exactly d_min is already mode 2 (d_min is the inner edge) and brakes at b.
  d = decideOne(law, 1.0, 3.0, 1.0);
  EXPECT_EQ(d.mode, 2);
  EXPECT_NEAR(d.command, 0.8, kTight);
}

TEST(PreviousControl, ModeTwoReadAsBrakingAtTheFullRate) {
  ControlParameters p;
  p.mode_two = ModeTwo::brake;
  const One d = decideOne(makeLaw(Law::previous, 1.0, p), 1.0, 6.0, 1.0);
  EXPECT_EQ(d.mode, 2);
  EXPECT_NEAR(d.command, 0.8, kTight);  // b·Δt off, not 1/6
}

TEST(PreviousControl, ModeBoundaryAtObjectiveAreaEnd) {
  const ControlLaw law = makeLaw(Law::previous);
  // At v = 1 the objective area ends at a gap of 6.5 m.
  const One inside = decideOne(law, 1.0, 6.4999, 0.0);
  EXPECT_EQ(inside.mode, 2);
  EXPECT_NEAR(inside.command, 1.0 - 1.0 / (2.0 * 3.4999), kTight);
  const One outside = decideOne(law, 1.0, 6.5, 0.0);
  EXPECT_EQ(outside.mode, 3);
  EXPECT_NEAR(outside.command, 1.08, kTight);
}

TEST(PreviousControl, AtRestAMinimumSafetyDistanceAwayItStarts) {
  const One d = decideOne(makeLaw(Law::previous), 0.0, 3.0, 0.0);
  EXPECT_EQ(d.mode, 3);
  EXPECT_NEAR(d.command, 0.05, kTight);
}

TEST(PreviousControl, IgnoresAStoppedLeaderOutsideTheObjectiveArea) {
  const One d = decideOne(makeLaw(Law::previous), 1.0, 10.0, 0.0);
  EXPECT_EQ(d.mode, 3);
  EXPECT_EQ(d.damper, Damper::none);
  EXPECT_NEAR(d.command, 1.08, kTight);
}

TEST(AccOne, EquationOneBehindAStoppedRobot) {
  // D = 1.0/10 = 0.1; v(t+Δt) = 1 + 0.08·1 − 0.1·1·1 = 0.98.
  const One d = decideOne(makeLaw(Law::acc1), 1.0, 10.0, 0.0);
  EXPECT_EQ(d.mode, 3);
  EXPECT_EQ(d.damper, Damper::stopped);
  EXPECT_NEAR(d.stickiness, 0.1, kTight);
  EXPECT_NEAR(d.command, 0.98, kTight);
}

TEST(AccOne, NoDamperBehindAMovingRobot) {
  const One d = decideOne(makeLaw(Law::acc1), 1.0, 10.0, 0.5);
  EXPECT_EQ(d.damper, Damper::none);
  EXPECT_NEAR(d.command, 1.08, kTight);
}

TEST(AccOne, StoppedMeansBelowTheStoppedSpeed) {
  const ControlLaw law = makeLaw(Law::acc1);
  EXPECT_EQ(decideOne(law, 1.0, 10.0, 0.0009).damper, Damper::stopped);
  EXPECT_NEAR(decideOne(law, 1.0, 10.0, 0.0009).command, 0.98, kTight);  // eq. (1) uses v, not v − v′
  EXPECT_EQ(decideOne(law, 1.0, 10.0, 0.002).damper, Damper::none);
}

TEST(AccOne, DamperAtTheSpeedLimit) {
  // At 2.1 m/s mode 3 holds (a = 0); gap 20 m: D = 0.05, v = 2.1 − 0.05·2.1 = 1.995.
  const One d = decideOne(makeLaw(Law::acc1), 2.1, 20.0, 0.0);
  EXPECT_NEAR(d.command, 1.995, kTight);
}

TEST(AccOne, ModesOneAndTwoKeepPrecedence) {
  const ControlLaw law = makeLaw(Law::acc1);
  EXPECT_EQ(decideOne(law, 1.0, 6.0, 0.0).mode, 2);
  EXPECT_EQ(decideOne(law, 1.0, 6.0, 0.0).damper, Damper::none);
  EXPECT_EQ(decideOne(law, 1.0, 2.0, 0.0).mode, 1);
}

TEST(AccOne, BoundThreeKeepsTheSpeedNonNegative) {
  // gain 100 → D = 10 exceeds (3): 1/Δt + a/v = 1 + 0.08 = 1.08, which lands exactly on 0.
  ControlParameters p;
  p.stopped_damper_gain = 100.0;
  const One d = decideOne(makeLaw(Law::acc1, 1.0, p), 1.0, 10.0, 0.0);
  EXPECT_NEAR(d.stickiness, 1.08, kTight);
  EXPECT_NEAR(d.command, 0.0, kTight);
}

TEST(AccOne, LongerStepScalesEquationOne) {
  // Δt = 2: v = 1 + 0.08·2 − 0.1·1·2 = 0.96; the objective area is unchanged (6.5 m).
  const One d = decideOne(makeLaw(Law::acc1, 2.0), 1.0, 10.0, 0.0);
  EXPECT_NEAR(d.command, 0.96, kTight);
}

TEST(AccTwo, EquationTwoBehindASlowerMovingRobot) {
  // D = 1.0; v = 1 + 0.08 − 1.0·(1 − 0.5)·1 = 0.58.
  const One d = decideOne(makeLaw(Law::acc2), 1.0, 10.0, 0.5);
  EXPECT_EQ(d.damper, Damper::moving);
  EXPECT_NEAR(d.stickiness, 1.0, kTight);
  EXPECT_NEAR(d.command, 0.58, kTight);
}

TEST(AccTwo, NoDamperBehindAFasterRobot) {
  const One d = decideOne(makeLaw(Law::acc2), 1.0, 10.0, 1.2);
  EXPECT_EQ(d.damper, Damper::none);
  EXPECT_NEAR(d.command, 1.08, kTight);
  EXPECT_EQ(decideOne(makeLaw(Law::acc2), 1.0, 10.0, 1.0).damper, Damper::none);  // equal speeds: v ≤ v′
}

TEST(AccTwo, EquationOneBehindAStoppedRobot) {
  const One d = decideOne(makeLaw(Law::acc2), 1.0, 10.0, 0.0);
  EXPECT_EQ(d.damper, Damper::stopped);
  EXPECT_NEAR(d.command, 0.98, kTight);
}

TEST(AccTwo, BoundFourKeepsTheSpeedNonNegative) {
  // D = 10 exceeds (4): v/((v − v′)Δt) + a/(v − v′) = 1/0.5 + 0.08/0.5 = 2.16, landing on 0.
  ControlParameters p;
  p.moving_damper = 10.0;
  const One d = decideOne(makeLaw(Law::acc2, 1.0, p), 1.0, 10.0, 0.5);
  EXPECT_NEAR(d.stickiness, 2.16, kTight);
  EXPECT_NEAR(d.command, 0.0, kTight);
}

TEST(AloneOnTheLoop, ReachesTheLimitWithThePapersAccelerations) {
  // 14 steps of 0.05 to 0.70, 9 of 0.08 to 1.42, 5 of 0.12 to 2.02, then capped at 2.1.
  const ControlLaw law = makeLaw(Law::acc1);
  double v = 0.0;
  std::vector<double> speeds;
  for (int k = 1; k <= 31; ++k) {
    v = decideOne(law, v, kNoLeader, 0.0).command;
    speeds.push_back(v);
  }
  EXPECT_NEAR(speeds[13], 0.70, 1e-9);
  EXPECT_NEAR(speeds[14], 0.78, 1e-9);
  EXPECT_NEAR(speeds[22], 1.42, 1e-9);
  EXPECT_NEAR(speeds[27], 2.02, 1e-9);
  EXPECT_LT(speeds[27], 2.1);
  EXPECT_EQ(speeds[28], 2.1);
  EXPECT_EQ(speeds[30], 2.1);
}

TEST(Arrays, DecidesEveryRobotAtOnce) {
  const ControlLaw law = makeLaw(Law::acc2);
  Observations in;
  in.resize(4);
  in.speed << 1.0, 1.0, 1.0, 0.0;
  in.gap << 2.0, 6.0, 10.0, kNoLeader;
  in.leader_speed << 0.0, 1.0, 0.5, 0.0;
  in.destination.setConstant(kNoDestination);
  Decisions out;
  law.decide(in, out);
  EXPECT_EQ(out.mode[0], 1);
  EXPECT_EQ(out.mode[1], 2);
  EXPECT_EQ(out.mode[2], 3);
  EXPECT_EQ(out.mode[3], 3);
  EXPECT_NEAR(out.command[0], 0.8, kTight);
  EXPECT_NEAR(out.command[1], 1.0 - 1.0 / 6.0, kTight);
  EXPECT_NEAR(out.command[2], 0.58, kTight);
  EXPECT_NEAR(out.command[3], 0.05, kTight);
  EXPECT_EQ(out.damper[2], static_cast<int>(Damper::moving));
  EXPECT_EQ(out.damper[3], static_cast<int>(Damper::none));
}

TEST(Destination, SpeedToStopWithinLandsExactly) {
  const ControlLaw law = makeLaw(Law::previous);
  EXPECT_EQ(law.speedToStopWithin(0.0), 0.0);
  EXPECT_NEAR(law.speedToStopWithin(0.1), 0.1, kTight);  // one step of 0.1 m, then 0
  // 1.0 m: 0.5333 + 0.3333 + 0.1333 = 1.0 m, each step b·Δt = 0.2 m/s slower.
  EXPECT_NEAR(law.speedToStopWithin(1.0), 1.6 / 3.0, kTight);
  EXPECT_NEAR(law.speedToStopWithin(1.0 - 1.6 / 3.0), 1.6 / 3.0 - 0.2, 1e-12);
  EXPECT_TRUE(std::isinf(law.speedToStopWithin(kNoDestination)));
}

TEST(Destination, CapsTheCommandAsModeTwo) {
  const ControlLaw law = makeLaw(Law::acc2);
  const One d = decideOne(law, 0.6, kNoLeader, 0.0, 1.0);
  EXPECT_EQ(d.mode, 2);
  EXPECT_EQ(d.damper, Damper::none);
  EXPECT_NEAR(d.command, 1.6 / 3.0, kTight);
  // Far from it the destination changes nothing.
  EXPECT_NEAR(decideOne(law, 0.6, kNoLeader, 0.0, 50.0).command, 0.65, kTight);
  // Mode 1 stays mode 1 when it is the stricter.
  EXPECT_EQ(decideOne(law, 0.6, 2.0, 0.0, 1.0).mode, 1);
}

TEST(Destination, ARobotDrivenByTheRuleStopsOnThePoint) {
  const ControlLaw law = makeLaw(Law::acc1);
  double v = 0.0;
  double left = 20.0;  // m to the station
  for (int k = 0; k < 200; ++k) {
    v = decideOne(law, v, kNoLeader, 0.0, left).command;
    left -= v * 1.0;  // Euler, as SUMO: the new speed is driven for the whole step
    ASSERT_GE(left, -1e-9);
  }
  EXPECT_NEAR(left, 0.0, 1e-9);
  EXPECT_EQ(v, 0.0);
}

TEST(Laws, NamesRoundTrip) {
  for (Law law : {Law::previous, Law::acc1, Law::acc2}) {
    Law parsed{};
    ASSERT_TRUE(parseLaw(lawName(law), parsed));
    EXPECT_EQ(parsed, law);
  }
  Law unused{};
  EXPECT_FALSE(parseLaw("acc3", unused));
}

}  // namespace
}  // namespace jamlab::control
