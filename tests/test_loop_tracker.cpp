#include <gtest/gtest.h>

#include "circuit/loop_tracker.hpp"
#include "common/errors.hpp"

namespace jamlab::circuit {
namespace {

// The default circuit: four 30 m edges.
LoopTracker fourEdges(std::vector<std::size_t> edges, std::vector<double> lane_positions) {
  return LoopTracker({0.0, 30.0, 60.0, 90.0}, 120.0, std::move(edges), std::move(lane_positions));
}

TEST(LoopTracker, AddsTheEdgeOffsetToTheLanePosition) {
  LoopTracker loop = fourEdges({0, 2}, {5.0, 10.0});
  Eigen::ArrayXd s;
  loop.update({6.5, 12.0}, s);
  EXPECT_DOUBLE_EQ(s[0], 6.5);
  EXPECT_DOUBLE_EQ(s[1], 72.0);
}

TEST(LoopTracker, AFallingLanePositionIsTheNextEdgeAndTheLastEdgeWrapsToTheFirst) {
  LoopTracker loop = fourEdges({1, 3}, {29.0, 29.5});
  Eigen::ArrayXd s;
  loop.update({0.8, 1.5}, s);
  EXPECT_EQ(loop.edge(0), 2u);
  EXPECT_DOUBLE_EQ(s[0], 60.8);
  EXPECT_EQ(loop.edge(1), 0u);
  EXPECT_DOUBLE_EQ(s[1], 1.5);
}

TEST(LoopTracker, AStandingRobotKeepsItsEdgeAndTheEdgeEndIsTheNextEdgeStart) {
  LoopTracker loop = fourEdges({3}, {30.0});
  Eigen::ArrayXd s;
  loop.update({30.0}, s);
  EXPECT_EQ(loop.edge(0), 3u);
  EXPECT_DOUBLE_EQ(s[0], 0.0);  // 90 + 30 is the loop's start
}

TEST(LoopTracker, ARobotOffTheRoadIsASimulationError) {
  LoopTracker loop = fourEdges({0}, {1.0});
  Eigen::ArrayXd s;
  EXPECT_THROW(loop.update({-1073741824.0}, s), SimulationError);
}

}  // namespace
}  // namespace jamlab::circuit
