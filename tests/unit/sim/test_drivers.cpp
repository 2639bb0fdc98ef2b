// The stepping kernel's drivers (src/sim/drivers.hpp), free of SUMO: the sensing delay, the
// readings of the leader's mode and braking, the speed noise, against values worked out by hand.

#include <gtest/gtest.h>

#include <cmath>

#include "config/experiment.hpp"
#include "sim/drivers.hpp"
#include "sim/law_groups.hpp"

namespace jamlab::sim {
namespace {

control::Observations observationsOf(std::initializer_list<double> gaps) {
  control::Observations o;
  o.resize(static_cast<Eigen::Index>(gaps.size()));
  Eigen::Index k = 0;
  for (double gap : gaps) {
    o.gap[k] = gap;
    o.leader_speed[k] = gap / 10.0;
    ++k;
  }
  return o;
}

// Δt = 1 s and a delay of 2 s: at t = 0 and 1 the start state, from t = 2 the reading of t - 2.
TEST(SensingDelay, ReadsTheStateOfWholeStepsAgo) {
  SensingDelay delay(2.0, 1.0, false);
  const double fresh[] = {1.0, 2.0, 3.0, 4.0, 5.0};
  const double seen[] = {1.0, 1.0, 1.0, 2.0, 3.0};
  for (int t = 0; t < 5; ++t) {
    control::Observations o = observationsOf({fresh[t]});
    delay.apply(o);
    EXPECT_EQ(o.gap[0], seen[t]) << "t = " << t;
    EXPECT_EQ(o.leader_speed[0], seen[t] / 10.0) << "t = " << t;
    EXPECT_TRUE(std::isinf(o.stopped_ahead[0]));  // not sensed: passes as it came
  }
}

TEST(SensingDelay, WithoutDelayPassesTheReadingsThrough) {
  SensingDelay delay(0.0, 0.5, true);
  for (double gap : {3.0, 7.0, 2.5}) {
    control::Observations o = observationsOf({gap, 2.0 * gap});
    o.stopped_ahead << gap + 1.0, 9.0;
    delay.apply(o);
    EXPECT_EQ(o.gap[0], gap);
    EXPECT_EQ(o.gap[1], 2.0 * gap);
    EXPECT_EQ(o.stopped_ahead[0], gap + 1.0);
  }
}

// The leader's speed fell from 0.8 to 0.5 m/s: a drop of 0.3; a new leader or none reads 0.
TEST(LeaderReadings, DropOnlyForTheSameLeader) {
  LeaderReadings readings(control::DamperTrigger::braking_leader);
  control::Observations o;
  o.resize(3);
  control::Decisions none;
  readings.remember(o);  // as the run starts: no leaders seen yet
  o.leader << 1, 2, 0;
  o.leader_speed << 0.8, 0.4, 0.6;
  readings.apply(none, o);
  EXPECT_EQ(o.leader_speed_drop[0], 0.0);  // no last step: unknown
  readings.remember(o);
  o.leader << 1, 0, -1;
  o.leader_speed << 0.5, 0.1, 0.0;
  readings.apply(none, o);
  EXPECT_NEAR(o.leader_speed_drop[0], 0.3, 1e-12);
  EXPECT_EQ(o.leader_speed_drop[1], 0.0);  // a new leader
  EXPECT_EQ(o.leader_speed_drop[2], 0.0);  // none
  EXPECT_EQ(o.leader_mode[0], 0);          // only congested_leader reads modes
}

TEST(LeaderReadings, ModeOfTheLeaderAtItsLastDecision) {
  LeaderReadings readings(control::DamperTrigger::congested_leader);
  control::Observations o;
  o.resize(3);
  o.leader << 1, 2, -1;
  control::Decisions last;
  last.resize(3);
  last.mode << 3, 1, 2;
  readings.remember(o);
  readings.apply(last, o);
  EXPECT_EQ(o.leader_mode[0], 1);
  EXPECT_EQ(o.leader_mode[1], 2);
  EXPECT_EQ(o.leader_mode[2], 0);
}

control::Decisions decisionsOf(std::initializer_list<int> modes) {
  control::Decisions d;
  d.resize(static_cast<Eigen::Index>(modes.size()));
  Eigen::Index k = 0;
  for (int mode : modes) {
    d.mode[k] = mode;
    d.command[k] = 0.5;
    ++k;
  }
  return d;
}

// Noise moves free-driving commands only, within [0, speed limit], the same for the same
// seed, and leaves a vehicle not present alone.
TEST(SpeedNoise, OnlyInModeThreeOfPresentVehicles) {
  config::Experiment e;  // acc1 drives every vehicle
  const LawGroups groups(e, 4);
  const std::vector<bool> present{true, true, true, false};
  SpeedNoise noise(0.05, 7), same(0.05, 7);
  control::Decisions d = decisionsOf({3, 1, 2, 3}), again = decisionsOf({3, 1, 2, 3});
  noise.apply(groups, present, d);
  same.apply(groups, present, again);
  EXPECT_NE(d.command[0], 0.5);
  EXPECT_GE(d.command[0], 0.0);
  EXPECT_LE(d.command[0], e.control.speed_limit);
  EXPECT_EQ(d.command[0], again.command[0]);
  EXPECT_EQ(d.command[1], 0.5);
  EXPECT_EQ(d.command[2], 0.5);
  EXPECT_EQ(d.command[3], 0.5);
}

TEST(SpeedNoise, OffDrawsNothing) {
  config::Experiment e;
  const LawGroups groups(e, 2);
  SpeedNoise noise(0.0, 7);
  control::Decisions d = decisionsOf({3, 3});
  noise.apply(groups, {true, true}, d);
  EXPECT_EQ(d.command[0], 0.5);
  EXPECT_EQ(d.command[1], 0.5);
}

}  // namespace
}  // namespace jamlab::sim
