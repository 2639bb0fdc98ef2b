// The plant without SUMO: the route rule on the passing lanes, task generation, assignment.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>

#include "support/files.hpp"

#include "plant/layout.hpp"
#include "plant/tasks.hpp"

namespace jamlab::plant {
namespace {

using Route = std::vector<std::string>;

TEST(TaskRoute, AllSidesOnTheMainLane) {
  EXPECT_EQ(taskRoute({1, 5, 9}, true), (Route{"top", "right", "bottom", "left", "top"}));
}

TEST(TaskRoute, NoStationsBypassesEverySide) {
  EXPECT_EQ(taskRoute({}, true), (Route{"top", "link_ne_out", "pass_right", "pass_right_corner", "pass_bottom_corner",
                                        "pass_bottom", "pass_left_corner_a", "pass_left_corner_b", "pass_left",
                                        "link_nw_in", "top"}));
}

TEST(TaskRoute, BypassesTheRightSideAndComesBackBeforeTheBottom) {
  EXPECT_EQ(taskRoute({6, 12}, true), (Route{"top", "link_ne_out", "pass_right", "link_e_in", "bottom", "left", "top"}));
}

TEST(TaskRoute, BypassesTheBottomSideOnly) {
  EXPECT_EQ(taskRoute({3, 9}, true), (Route{"top", "right", "link_s1_out", "pass_bottom", "link_s2_in", "left", "top"}));
}

TEST(TaskRoute, BypassesBottomAndLeft) {
  EXPECT_EQ(taskRoute({4}, true), (Route{"top", "right", "link_s1_out", "pass_bottom", "pass_left_corner_a",
                                         "pass_left_corner_b", "pass_left", "link_nw_in", "top"}));
}

TEST(TaskRoute, BypassesTheLeftSideOnly) {
  EXPECT_EQ(taskRoute({1, 8}, true), (Route{"top", "right", "bottom", "link_w_out", "pass_left", "link_nw_in", "top"}));
}

TEST(TaskRoute, WithoutPassingLanesAlwaysTheMainLoop) {
  EXPECT_EQ(taskRoute({}, false), (Route{"top", "right", "bottom", "left", "top"}));
}

TEST(TaskRoute, EveryRouteEdgeExists) {
  for (int mask = 0; mask < 8; ++mask) {
    std::vector<int> stations;
    for (int side = 0; side < 3; ++side) {
      if (mask & (1 << side)) stations.push_back(1 + 4 * side);
    }
    for (const auto& edge : taskRoute(stations, true)) EXPECT_NE(findEdge(edge), nullptr) << edge;
  }
}

TEST(Layout, StationsBelongToTheirSides) {
  EXPECT_EQ(sideOfStation(1), 0);
  EXPECT_EQ(sideOfStation(4), 0);
  EXPECT_EQ(sideOfStation(5), 1);
  EXPECT_EQ(sideOfStation(12), 2);
  EXPECT_THROW(sideOfStation(13), std::out_of_range);
}

TEST(Layout, PassingLaneLengthsFollowTheMainLoop) {
  // The passing stretches beside the sides are as long as the sides (30 m each); with the
  // 5 m corners they make the paper's 35, 40 and 35 m (net/plant.edg.xml).
  EXPECT_EQ(findEdge("pass_right")->loop_end - findEdge("pass_right")->loop_start, 30.0);
  EXPECT_EQ(findEdge("link_ne_out")->kind, LaneKind::intermediate);
  EXPECT_EQ(findEdge("pass_left")->kind, LaneKind::passing);
  EXPECT_EQ(findEdge("top")->kind, LaneKind::main);
}

TEST(Layout, CommittedNetHasThePapersLengths) {
  // net/plant.net.xml as netconvert made it: lane lengths, and every edge of the layout.
  const std::string net = jamlab::testing::readFile(std::string(JAMLAB_SOURCE_DIR) + "/net/plant.net.xml");
  const std::regex lane(R"re(<lane id="([a-z0-9_]+)_0" index="0" speed="[0-9.]+" length="([0-9.]+)")re");
  std::map<std::string, double> length;
  for (auto it = std::sregex_iterator(net.begin(), net.end(), lane); it != std::sregex_iterator(); ++it) {
    length[(*it)[1]] = std::stod((*it)[2]);
  }
  ASSERT_EQ(length.size(), plantEdges().size());
  for (const EdgeInfo& e : plantEdges()) ASSERT_TRUE(length.count(std::string(e.id))) << e.id;
  for (const char* side : {"top", "right", "bottom", "left"}) EXPECT_EQ(length[side], 30.0) << side;
  EXPECT_EQ(length["top"] + length["right"] + length["bottom"] + length["left"], 120.0);
  EXPECT_EQ(length["pass_right"] + length["pass_right_corner"], 35.0);
  EXPECT_EQ(length["pass_bottom_corner"] + length["pass_bottom"] + length["pass_left_corner_a"], 40.0);
  EXPECT_EQ(length["pass_left_corner_b"] + length["pass_left"], 35.0);
  for (const EdgeInfo& e : plantEdges()) {
    if (e.kind == LaneKind::intermediate) {
      EXPECT_EQ(length[std::string(e.id)], 5.0) << e.id;
    }
  }
}

TEST(Layout, StationsAreSevenAndAHalfMetresApart) {
  const std::string stops = jamlab::testing::readFile(std::string(JAMLAB_SOURCE_DIR) + "/additional/plant.add.xml");
  const std::regex bus_stop(R"re(<busStop id="([a-z_0-9]+)" lane="([a-z]+)_0" startPos="([0-9.]+)" endPos="([0-9.]+)")re");
  const std::map<std::string, double> side_start{{"top", 0.0}, {"right", 30.0}, {"bottom", 60.0}, {"left", 90.0}};
  std::map<std::string, double> s;
  for (auto it = std::sregex_iterator(stops.begin(), stops.end(), bus_stop); it != std::sregex_iterator(); ++it) {
    s[(*it)[1]] = side_start.at((*it)[2]) + (std::stod((*it)[3]) + std::stod((*it)[4])) / 2.0;
  }
  ASSERT_EQ(s.size(), 14u);
  EXPECT_DOUBLE_EQ(s["discharge"], 7.5);
  EXPECT_DOUBLE_EQ(s["initial"], 22.5);
  for (int k = 1; k <= 12; ++k) {
    EXPECT_DOUBLE_EQ(s["station_" + std::to_string(k)], 33.75 + 7.5 * (k - 1)) << k;
  }
}

TEST(Tasks, ProbabilitiesAndDwellRangesOverManyDraws) {
  TaskParameters p;
  p.products = 4000;
  p.probability = 0.3;
  const auto tasks = generateTasks(p, 11);
  ASSERT_EQ(tasks.size(), 4000u);
  std::map<int, int> listed;
  for (const Task& t : tasks) {
    EXPECT_TRUE(std::is_sorted(t.stations.begin(), t.stations.end()));
    ASSERT_EQ(t.stations.size(), t.station_dwell.size());
    for (std::size_t k = 0; k < t.stations.size(); ++k) {
      ++listed[t.stations[k]];
      EXPECT_GE(t.station_dwell[k], 30.0);
      EXPECT_LT(t.station_dwell[k], 80.0);
    }
    EXPECT_GE(t.discharge_dwell, 10.0);
    EXPECT_LT(t.discharge_dwell, 40.0);
    EXPECT_GE(t.initial_dwell, 20.0);
    EXPECT_LT(t.initial_dwell, 80.0);
  }
  // Each station listed with p = 0.3: 1200 of 4000, binomial sd ≈ 29; allow 5 sd.
  for (int station = 1; station <= 12; ++station) EXPECT_NEAR(listed[station], 1200, 145) << station;
}

TEST(Tasks, SeededAndRestrictedToTheGivenStations) {
  TaskParameters p;
  p.products = 50;
  p.probability = 1.0;
  p.stations = {2, 7};
  const auto a = generateTasks(p, 5);
  for (const Task& t : a) EXPECT_EQ(t.stations, (std::vector<int>{2, 7}));
  p.stations = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  p.probability = 0.5;
  const auto b = generateTasks(p, 5);
  const auto c = generateTasks(p, 5);
  const auto d = generateTasks(p, 6);
  EXPECT_EQ(b[10].stations, c[10].stations);
  EXPECT_EQ(b[10].station_dwell, c[10].station_dwell);
  bool differs = false;
  for (std::size_t k = 0; k < b.size(); ++k) differs |= b[k].station_dwell != d[k].station_dwell;
  EXPECT_TRUE(differs);
}

Task task(int id, std::vector<int> stations, std::vector<double> dwell) {
  Task t;
  t.id = id;
  t.stations = std::move(stations);
  t.station_dwell = std::move(dwell);
  return t;
}

TEST(Assignment, FifoTakesTasksInOrder) {
  TaskPool pool({task(0, {1}, {50}), task(1, {2}, {30}), task(2, {1}, {40})}, AssignmentRule::fifo);
  EXPECT_EQ(pool.take()->id, 0);
  EXPECT_EQ(pool.take()->id, 1);
  EXPECT_EQ(pool.take()->id, 2);
  EXPECT_FALSE(pool.take().has_value());
}

TEST(Assignment, EvenKeepsTheBusiestStationAsLightAsPossible) {
  // Work after each pick (station 1, station 2):
  //   first:  task 0 → max 50, task 1 → max 30, task 2 → max 40: take task 1 (s2 = 30)
  //   second: task 0 → max(50, 30) = 50, task 2 → max(40, 30) = 40: take task 2 (s1 = 40)
  //   third:  task 0 → 90
  TaskPool pool({task(0, {1}, {50}), task(1, {2}, {30}), task(2, {1}, {40})}, AssignmentRule::even);
  EXPECT_EQ(pool.take()->id, 1);
  EXPECT_EQ(pool.take()->id, 2);
  EXPECT_EQ(pool.accumulatedWork()[0], 40.0);
  EXPECT_EQ(pool.accumulatedWork()[1], 30.0);
  EXPECT_EQ(pool.take()->id, 0);
  EXPECT_EQ(pool.accumulatedWork()[0], 90.0);
  EXPECT_EQ(pool.remaining(), 0u);
}

TEST(Assignment, EvenBreaksTiesByAge) {
  TaskPool pool({task(0, {3}, {40}), task(1, {4}, {40})}, AssignmentRule::even);
  EXPECT_EQ(pool.take()->id, 0);
}

}  // namespace
}  // namespace jamlab::plant
