#include <gtest/gtest.h>

#include <cmath>

#include "circuit/ring.hpp"

namespace jamlab::circuit {
namespace {

Eigen::ArrayXd at(std::initializer_list<double> xs) {
  Eigen::ArrayXd a(static_cast<Eigen::Index>(xs.size()));
  Eigen::Index k = 0;
  for (double x : xs) a[k++] = x;
  return a;
}

TEST(Ring, LeaderIsTheNextRobotAheadAndGapsAreBumperToBumper) {
  const Ring ring(120.0, 0.5, at({0.0, 50.0, 100.0}));
  EXPECT_EQ(ring.leader(0), 1);
  EXPECT_EQ(ring.leader(1), 2);
  EXPECT_EQ(ring.leader(2), 0);  // across the 120 → 0 wrap
  EXPECT_DOUBLE_EQ(ring.gap()[0], 49.5);
  EXPECT_DOUBLE_EQ(ring.gap()[1], 49.5);
  EXPECT_DOUBLE_EQ(ring.gap()[2], 19.5);
}

TEST(Ring, AloneThereIsNoLeader) {
  const Ring ring(120.0, 0.5, at({30.0}));
  EXPECT_EQ(ring.leader(0), -1);
  EXPECT_TRUE(std::isinf(ring.gap()[0]));
}

TEST(Ring, OdometerAndLapsAcrossTheWrap) {
  Ring ring(120.0, 0.5, at({100.0, 110.0}));
  ring.update(at({119.0, 1.0}));  // robot 1 crossed the wrap: 11 m
  EXPECT_DOUBLE_EQ(ring.distance()[0], 19.0);
  EXPECT_DOUBLE_EQ(ring.distance()[1], 11.0);
  EXPECT_EQ(ring.leader(0), 1);
  EXPECT_DOUBLE_EQ(ring.gap()[0], 1.5);  // 119 → 121 is 2 m, less 0.5 m of robot 1
  for (int k = 0; k < 6; ++k) {
    ring.update(at({std::fmod(119.0 + 20.0 * (k + 1), 120.0), std::fmod(1.0 + 20.0 * (k + 1), 120.0)}));
  }
  EXPECT_DOUBLE_EQ(ring.distance()[1], 131.0);
  EXPECT_EQ(ring.laps(1), 1);
  EXPECT_EQ(ring.laps(0), 1);  // 19 + 120 = 139 m
}

TEST(Ring, OrderIsRebuiltWhenRobotsPassThroughEachOther) {
  Ring ring(120.0, 0.5, at({0.0, 50.0, 100.0}));
  ring.update(at({60.0, 52.0, 101.0}));  // only a collision lets robot 0 get ahead of robot 1
  EXPECT_EQ(ring.leader(1), 0);
  EXPECT_DOUBLE_EQ(ring.gap()[1], 7.5);
  EXPECT_EQ(ring.leader(0), 2);
  EXPECT_DOUBLE_EQ(ring.gap()[0], 40.5);
  EXPECT_EQ(ring.leader(2), 1);
  EXPECT_DOUBLE_EQ(ring.gap()[2], 70.5);
}

TEST(Ring, AheadWrapsForward) {
  const Ring ring(120.0, 0.5, at({0.0}));
  EXPECT_DOUBLE_EQ(ring.ahead(110.0, 10.0), 20.0);
  EXPECT_DOUBLE_EQ(ring.ahead(10.0, 110.0), 100.0);
  EXPECT_DOUBLE_EQ(ring.ahead(10.0, 10.0), 0.0);
}

// Two of three robots of 0.5 m on a 100 m loop at 20 and 60 m; robot 2 not on it yet.
TEST(Ring, ARobotNotPresentIsNobodysLeaderUntilItEnters) {
  Eigen::ArrayXd s(3);
  s << 20.0, 60.0, 99.0;  // robot 2's position is ignored while it is absent
  Ring ring(100.0, Eigen::ArrayXd::Constant(3, 0.5), s, {true, true, false});
  EXPECT_EQ(ring.leader(0), 1);
  EXPECT_EQ(ring.leader(1), 0);
  EXPECT_EQ(ring.leader(2), -1);
  EXPECT_TRUE(std::isinf(ring.gap()[2]));
  EXPECT_DOUBLE_EQ(ring.gap()[1], 59.5);  // 60 → 20 round the loop, less robot 0's length
  // Room at 0 m for a 0.5 m robot: 19.5 m to robot 0's back, 39.5 m from robot 1's front to its back.
  const auto expectRoom = [&](double at, double ahead, double behind, int follower) {
    const Ring::Room room = ring.roomAt(at, 0.5);
    EXPECT_DOUBLE_EQ(room.ahead, ahead) << "at " << at;
    EXPECT_DOUBLE_EQ(room.behind, behind) << "at " << at;
    EXPECT_EQ(room.follower, follower) << "at " << at;
  };
  expectRoom(0.0, 19.5, 39.5, 1);
  expectRoom(58.0, 1.5, 37.5, 0);   // robot 1's back at 59.5 m; robot 0's front 38 m behind our back at 57.5 m
  expectRoom(21.0, 38.5, 0.5, 0);   // robot 0's front at 20 m, our back at 20.5 m
  expectRoom(20.0, -0.5, -0.5, 0);  // on top of robot 0
  ring.enter(2, 0.0);
  EXPECT_EQ(ring.leader(1), 2);
  EXPECT_EQ(ring.leader(2), 0);
  EXPECT_DOUBLE_EQ(ring.gap()[2], 19.5);
  EXPECT_DOUBLE_EQ(ring.gap()[1], 39.5);
  EXPECT_DOUBLE_EQ(ring.distance()[2], 0.0);
  s << 21.0, 61.0, 1.0;
  ring.update(s);
  EXPECT_DOUBLE_EQ(ring.distance()[2], 1.0);  // its odometer counts from its entry
  EXPECT_EQ(ring.laps(2), 0);
}

}  // namespace
}  // namespace jamlab::circuit
