// Jam metrics on synthetic trajectories whose jam, wave speed and flow are known by
// construction, for all robots and per group of a mixed fleet.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/jam_metrics.hpp"
#include "common/errors.hpp"
#include "support/files.hpp"

namespace jamlab::analysis {
namespace {

using jamlab::testing::ScratchDirectory;
using jamlab::testing::writeFile;

constexpr double kLoop = 120.0;

double wrapped(double x) {
  const double r = std::fmod(x, kLoop);
  return r < 0.0 ? r + kLoop : r;
}

// A stationary stop-and-go wave: robots stand in a jam 3.5 m apart and leave its front one
// every `headway` s, so the front moves upstream at −3.5 / headway m/s; between jams they
// drive at the speed that closes the loop (design: 20 robots, 12 of them in the jam).
Trajectory movingJam(double headway, double seconds) {
  const int robots = 20;
  const int in_jam = 12;
  const double spacing = 3.5;                                                         // m in the jam
  const double speed = (kLoop - robots * spacing) / ((robots - in_jam) * headway);   // m/s between jams
  const double wait = in_jam * headway;                                               // s in the jam
  Trajectory t;
  for (double time = 0.0; time <= seconds; time += 1.0) {
    t.times.push_back(time);
    t.steps.emplace_back();
    for (int j = 0; j < robots; ++j) {
      // The pass i = j + n·robots whose exit, at i·headway, comes next.
      const double n = std::max(0.0, std::ceil((time - j * headway) / (robots * headway)));
      const double i = j + n * robots;
      const double exit = i * headway;
      const double stand = 60.0 - i * spacing + n * kLoop;  // unwrapped position in the jam
      const bool standing = time >= exit - wait;
      const double s = standing ? stand : stand - speed * (exit - wait - time);
      t.steps.back().push_back({time, j, wrapped(s), standing ? 0.0 : speed, s});
    }
  }
  return t;
}

TEST(JamMetrics, FindsAJamMovingUpstreamAndItsSpeed) {
  const JamMetrics m = analyze(movingJam(7.0, 2000.0), {});
  ASSERT_TRUE(m.jam_present);
  ASSERT_EQ(m.jams.size(), 1u);
  EXPECT_NEAR(m.jam_front_speed, -0.5, 0.02);
  EXPECT_GE(m.jams.front().max_size, 11);
  EXPECT_NEAR(m.jammed_fraction, 12.0 / 20.0, 0.05);
  EXPECT_GT(m.stop_events, 100);
}

TEST(JamMetrics, AShorterHeadwayMakesAFasterWave) {
  const JamMetrics m = analyze(movingJam(3.5, 2000.0), {});
  ASSERT_TRUE(m.jam_present);
  EXPECT_NEAR(m.jam_front_speed, -1.0, 0.04);
}

// The same jam, but for 30 s a robot in its middle creeps at 0.5 m/s (above slow_speed), so
// that the cluster of slow robots falls apart into two and joins again: still one jam, from
// start to end, at the front speed of the whole wave.
TEST(JamMetrics, AJamThatSplitsAndJoinsAgainIsOneJamAtItsOwnSpeed) {
  Trajectory t = movingJam(7.0, 2000.0);
  for (std::size_t k = 0; k < t.times.size(); ++k) {
    if (t.times[k] < 500.0 || t.times[k] >= 530.0) continue;
    std::vector<Sample*> standing;
    for (Sample& x : t.steps[k]) {
      if (x.speed == 0.0) standing.push_back(&x);
    }
    std::sort(standing.begin(), standing.end(), [](const Sample* a, const Sample* b) { return a->distance < b->distance; });
    ASSERT_GE(standing.size(), 10u);
    standing[standing.size() / 2]->speed = 0.5;
  }
  const JamMetrics m = analyze(t, {});
  ASSERT_EQ(m.jams.size(), 1u);
  EXPECT_EQ(m.jams.front().start, 0.0);
  EXPECT_EQ(m.jams.front().end, 2000.0);
  EXPECT_NEAR(m.jam_front_speed, -0.5, 0.5 * 0.03);
}

TEST(JamMetrics, FreeFlowHasNoJamAndTheFlowOfItsDensity) {
  Trajectory t;
  for (double time = 0.0; time <= 1200.0; time += 1.0) {
    t.times.push_back(time);
    t.steps.emplace_back();
    for (int i = 0; i < 10; ++i) {
      t.steps.back().push_back({time, i, wrapped(12.0 * i + 1.0 * time), 1.0, time});
    }
  }
  const JamMetrics m = analyze(t, {});
  EXPECT_FALSE(m.jam_present);
  EXPECT_EQ(m.speed_stddev, 0.0);
  EXPECT_EQ(m.stop_events, 0);
  EXPECT_NEAR(m.density, 10 / 0.12, 1e-9);            // robots per km
  EXPECT_NEAR(m.flow, 300.0, 1e-9);                   // 83.3 /km × 3.6 km/h
  EXPECT_NEAR(m.throughput, 300.0, 300.0 * 0.02);     // 10 robots, one pass each per 120 s
}

TEST(JamMetrics, CountsStopAndBrakingEventsOnce) {
  Trajectory t;
  const std::vector<double> speeds{1.0, 1.0, 0.8, 0.6, 0.4, 0.2, 0.0, 0.0, 0.5, 1.0, 0.7, 0.7};
  double s = 0.0;
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    s += speeds[k];
    t.times.push_back(static_cast<double>(k));
    t.steps.push_back({{static_cast<double>(k), 0, s, speeds[k], s}});
  }
  const JamMetrics m = analyze(t, {});
  EXPECT_EQ(m.stop_events, 1);
  EXPECT_EQ(m.braking_events, 2);  // 1.0 → 0 as one event, 1.0 → 0.7 another
  EXPECT_FALSE(m.jam_present);     // one robot is no jam
}

TEST(JamMetrics, ReadsATrajectoryFileAndRejectsAMalformedOne) {
  ScratchDirectory dir;
  writeFile(dir / "t.csv", "time,robot,lap,s,distance,speed\n0,0,0,1.0,0,0.5\n0,1,0,50,0,0.5\n1,0,0,1.5,0.5,0.5\n1,1,0,50.5,0.5,0.5\n");
  const Trajectory t = readTrajectory(dir / "t.csv");
  ASSERT_EQ(t.times.size(), 2u);
  EXPECT_EQ(t.steps[1][1].s, 50.5);
  writeFile(dir / "bad.csv", "time,robot,lap,s,distance,speed\n0,0,0,x,0,0.5\n");
  EXPECT_THROW(readTrajectory(dir / "bad.csv"), std::exception);
}

// Mixed traffic ([[fleet]]): the metrics per group.
// Three robots on a 120 m loop, sampled each second for 120 s: robots 0 and 1 ("a") drive at
// 12 m/s from s = 0 and 60 m (a lap in 10 s, 12 passes of s = 0 each), robot 2 ("b") at
// 6 m/s from s = 30 m (passes at 15, 35, ..., 115 s: 6).
analysis::Trajectory twoGroups() {
  analysis::Trajectory t;
  t.robot_ids = {"0", "1", "2"};
  t.robot_groups = {"a", "a", "b"};
  const double start[] = {0.0, 60.0, 30.0};
  const double speed[] = {12.0, 12.0, 6.0};
  for (int k = 0; k <= 120; ++k) {
    const double time = k;
    t.times.push_back(time);
    t.steps.emplace_back();
    for (int r = 0; r < 3; ++r) {
      const double distance = speed[r] * time;
      t.steps.back().push_back({time, r, std::fmod(start[r] + distance, 120.0), speed[r], distance});
    }
  }
  return t;
}

TEST(FleetMetrics, EachGroupCountsItsOwnRobotsAndTheyAddUpToTheWhole) {
  analysis::JamParameters p;
  p.perimeter = 120.0;
  const analysis::Trajectory t = twoGroups();
  const analysis::JamMetrics all = analysis::analyze(t, p);
  const auto groups = analysis::analyzeGroups(t, p);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].first, "a");
  EXPECT_EQ(groups[1].first, "b");
  const analysis::JamMetrics& a = groups[0].second;
  const analysis::JamMetrics& b = groups[1].second;
  EXPECT_NEAR(a.mean_speed, 12.0, 1e-9);
  EXPECT_NEAR(a.speed_stddev, 0.0, 1e-6);
  EXPECT_NEAR(b.mean_speed, 6.0, 1e-9);
  EXPECT_NEAR(all.mean_speed, 10.0, 1e-9);
  EXPECT_NEAR(all.speed_stddev, std::sqrt(8.0), 1e-9);  // (2·144 + 36)/3 − 10²
  EXPECT_NEAR(a.throughput, 24.0 / (120.0 / 3600.0), 1e-9);  // 720 robots/h
  EXPECT_NEAR(b.throughput, 6.0 / (120.0 / 3600.0), 1e-9);   // 180 robots/h
  EXPECT_NEAR(all.throughput, a.throughput + b.throughput, 1e-9);
  EXPECT_NEAR(a.density, 2.0 / 0.12, 1e-9);
  EXPECT_NEAR(b.density, 1.0 / 0.12, 1e-9);
  EXPECT_TRUE(analysis::analyzeGroups(analysis::Trajectory{}, p).empty());
}

TEST(FleetMetrics, TheGroupColumnIsReadAndMustStayTheSameForARobot) {
  ScratchDirectory dir;
  writeFile(dir / "t.csv", "time,robot,s,speed,group\n0,0,0,1,a\n0,1,5,1,b\n1,0,1,1,a\n1,1,6,1,b\n");
  const analysis::Trajectory t = analysis::readTrajectory(dir / "t.csv");
  EXPECT_EQ(t.robot_groups, (std::vector<std::string>{"a", "b"}));
  writeFile(dir / "u.csv", "time,robot,s,speed,group\n0,0,0,1,a\n1,0,1,1,b\n");
  try {
    analysis::readTrajectory(dir / "u.csv");
    ADD_FAILURE() << "a robot in two groups was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot '0' is in group 'b' here and in 'a' before"), std::string::npos) << e.what();
  }
  writeFile(dir / "v.csv", "time,robot,s,speed\n0,0,0,1\n1,0,1,1\n");
  EXPECT_TRUE(analysis::readTrajectory(dir / "v.csv").robot_groups.empty());
}

}  // namespace
}  // namespace jamlab::analysis
