#include <gtest/gtest.h>

#include "circuit/loop_tracker.hpp"
#include "common/errors.hpp"

namespace jamlab::circuit {
namespace {

// The default circuit: four 30 m edges.
LoopTracker fourEdges(std::vector<std::size_t> edges, std::vector<double> lane_positions) {
  return LoopTracker({30.0, 30.0, 30.0, 30.0}, std::move(edges), std::move(lane_positions));
}

TEST(LoopTracker, AddsTheEdgeOffsetToTheLanePosition) {
  LoopTracker loop = fourEdges({0, 2}, {5.0, 10.0});
  Eigen::ArrayXd s;
  loop.update({6.5, 12.0}, {1.5, 2.0}, 1.0, s);
  EXPECT_DOUBLE_EQ(s[0], 6.5);
  EXPECT_DOUBLE_EQ(s[1], 72.0);
  EXPECT_DOUBLE_EQ(loop.perimeter(), 120.0);
}

TEST(LoopTracker, ARobotDrivingOverAnEdgeEndIsOnTheNextAndTheLastEdgeWrapsToTheFirst) {
  LoopTracker loop = fourEdges({1, 3}, {29.0, 29.5});
  Eigen::ArrayXd s;
  loop.update({0.8, 1.5}, {1.8, 2.0}, 1.0, s);
  EXPECT_EQ(loop.segment(0), 2u);
  EXPECT_DOUBLE_EQ(s[0], 60.8);
  EXPECT_EQ(loop.segment(1), 0u);
  EXPECT_DOUBLE_EQ(s[1], 1.5);
}

TEST(LoopTracker, AStandingRobotKeepsItsEdgeAndTheEdgeEndIsTheNextEdgeStart) {
  LoopTracker loop = fourEdges({3}, {30.0});
  Eigen::ArrayXd s;
  loop.update({30.0}, {0.0}, 1.0, s);
  EXPECT_EQ(loop.segment(0), 3u);
  EXPECT_DOUBLE_EQ(s[0], 0.0);  // 90 + 30 is the loop's start
}

// A plain netconvert ring: edges of 100 and 60 m joined by junction lanes of 1.26 and
// 2.58 m, shorter than a step's drive. A robot can cross a whole junction lane in one
// step, and its lane position then rises (0.2 -> 1.0), which only the speed explains.
TEST(LoopTracker, ARobotCrossingAJunctionLaneShorterThanAStepLandsOnTheEdgeBeyond) {
  LoopTracker loop({100.0, 1.26, 60.0, 2.58}, {0, 1}, {99.0, 0.2});
  Eigen::ArrayXd s;
  // Robot 0: 99 + 2.1 = 101.1, past the 100 m edge onto the junction lane at 1.1 m.
  // Robot 1: 0.2 + 2.06 = 2.26, past the 1.26 m junction lane onto the 60 m edge at 1.0 m.
  loop.update({1.1, 1.0}, {2.1, 2.06}, 1.0, s);
  EXPECT_EQ(loop.segment(0), 1u);
  EXPECT_NEAR(s[0], 101.1, 1e-12);
  EXPECT_EQ(loop.segment(1), 2u);
  EXPECT_NEAR(s[1], 102.26, 1e-12);
  // Robot 0 on at 0.5 m/s over half a second: 1.1 + 0.25 = 1.35 > 1.26, on the 60 m edge at 0.09 m.
  loop.update({0.09, 3.0}, {0.5, 4.0}, 0.5, s);
  EXPECT_EQ(loop.segment(0), 2u);
  EXPECT_NEAR(s[0], 101.35, 1e-12);
  EXPECT_NEAR(s[1], 104.26, 1e-12);
  // Round the last junction lane back to the start of the loop.
  LoopTracker wrap({100.0, 1.26, 60.0, 2.58}, {2}, {59.5});
  wrap.update({0.3}, {3.38}, 1.0, s);  // 59.5 + 3.38 = 62.88: past 60 and 2.58, 0.3 m into the first edge
  EXPECT_EQ(wrap.segment(0), 0u);
  EXPECT_NEAR(s[0], 0.3, 1e-12);
}

TEST(LoopTracker, ALanePositionTheSpeedDoesNotExplainIsASimulationError) {
  LoopTracker loop = fourEdges({0}, {10.0});
  Eigen::ArrayXd s;
  EXPECT_THROW(loop.update({15.0}, {1.0}, 1.0, s), SimulationError);  // 5 m in a step at 1 m/s
}

TEST(LoopTracker, ARobotOffTheRoadIsASimulationError) {
  LoopTracker loop = fourEdges({0}, {1.0});
  Eigen::ArrayXd s;
  EXPECT_THROW(loop.update({-1073741824.0}, {0.0}, 1.0, s), SimulationError);
}

}  // namespace
}  // namespace jamlab::circuit
