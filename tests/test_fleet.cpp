// Mixed traffic ([[fleet]]): the groups as the loader reads them, bad fleets as one-line
// errors naming fleet[k].key, and the jam metrics per group on a trajectory whose numbers
// are known by construction.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analysis/jam_metrics.hpp"
#include "common/errors.hpp"
#include "config/experiment.hpp"
#include "test_support.hpp"

namespace jamlab {
namespace {

using jamlab::testing::ScratchDirectory;
using jamlab::testing::writeFile;

// The one-AV ring's keys, with the fleets given by each test.
std::string ring(const std::string& fleets, const std::string& extra = "") {
  return std::string("scenario = \"circuit\"\nstep_length = 0.1\n") + extra + "[circuit]\nnet = \"" + JAMLAB_SOURCE_DIR +
         "/net/stern.net.xml\"\n[robot]\nlength = 4.5\nmin_safety_distance = 2.0\nspeed_limit = 30.0\n"
         "braking_rate = 4.5\nacceleration_band_speeds = []\naccelerations = [1.0]\nresponse_time = 1.0\n" +
         fleets;
}

const std::string kTwoFleets =
    "[[fleet]]\nname = \"human\"\ncount = 21\ncontrol = \"sumo:EIDM\"\n"
    "[[fleet]]\nname = \"av\"\ncount = 1\ncontrol = \"acc2\"\nhuman_until = 120.0\nhuman_model = \"sumo:IDM\"\n"
    "[fleet.robot]\nlength = 5.0\nspeed_limit = 12.0\n[fleet.damper]\nmoving = 0.5\n";

config::Experiment load(const ScratchDirectory& dir, const std::string& text, const std::vector<std::string>& overrides = {}) {
  writeFile(dir / "x.toml", text);
  return config::loadExperiment(dir / "x.toml", overrides);
}

std::string loadError(const ScratchDirectory& dir, const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load(dir, text, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Fleet, GroupsTakeTheirVehiclesInDeclarationOrderWithTheirOwnSettings) {
  ScratchDirectory dir;
  const config::Experiment e = load(dir, ring(kTwoFleets));
  ASSERT_EQ(e.fleets.size(), 2u);
  EXPECT_EQ(e.circuit.robots, 22);
  const config::FleetSettings& human = e.fleets[0];
  const config::FleetSettings& av = e.fleets[1];
  EXPECT_EQ(human.members.front(), 0);
  EXPECT_EQ(human.members.back(), 20);
  EXPECT_EQ(av.members, std::vector<int>{21});
  EXPECT_TRUE(human.control.drivenBySumo());
  EXPECT_EQ(human.control.sumo_model, "EIDM");
  EXPECT_EQ(av.control.law, control::Law::acc2);
  EXPECT_EQ(av.human_until, 120.0);
  EXPECT_EQ(av.human_model.sumo_model, "IDM");
  // The AV's own vehicle and law settings; the rest is the experiment's.
  EXPECT_EQ(av.robot.length, 5.0);
  EXPECT_EQ(av.parameters.robot_length, 5.0);
  EXPECT_EQ(av.parameters.speed_limit, 12.0);
  EXPECT_EQ(av.parameters.moving_damper, 0.5);
  EXPECT_EQ(av.parameters.braking_rate, 4.5);
  EXPECT_EQ(human.robot.length, 4.5);
  EXPECT_EQ(human.parameters.speed_limit, 30.0);
  EXPECT_EQ(human.sumoModelAtStart()->sumo_model, "EIDM");
  EXPECT_EQ(av.sumoModelAtStart()->sumo_model, "IDM");
  const auto json = config::resolvedConfiguration(e);
  EXPECT_EQ(json["fleet"][1]["control"], "acc2");
  EXPECT_EQ(json["fleet"][1]["robot"]["length"], 5.0);
  EXPECT_EQ(json["fleet"][1]["human_model"], "sumo:IDM");
  EXPECT_EQ(json["fleet"][0]["indices"].size(), 21u);
}

TEST(Fleet, IndicesPlaceAGroupAndTheOthersFillTheRest) {
  ScratchDirectory dir;
  const config::Experiment e = load(dir, ring("[[fleet]]\nname = \"human\"\ncount = 3\ncontrol = \"sumo:IDM\"\n"
                                              "[[fleet]]\nname = \"av\"\ncount = 2\ncontrol = \"acc1\"\nindices = [3, 1]\n"));
  EXPECT_EQ(e.fleets[0].members, (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(e.fleets[1].members, (std::vector<int>{1, 3}));
}

TEST(Fleet, AnOverrideNamesTheFleet) {
  ScratchDirectory dir;
  const config::Experiment e = load(dir, ring(kTwoFleets), {"fleet.av.control=acc1", "fleet.av.robot.length=4"});
  EXPECT_EQ(e.fleets[1].control.law, control::Law::acc1);
  EXPECT_EQ(e.fleets[1].robot.length, 4.0);
  EXPECT_NE(loadError(dir, ring(kTwoFleets), {"fleet.bus.count=2"}).find("fleet.bus.count: there is no fleet named 'bus'"),
            std::string::npos);
}

TEST(Fleet, WithoutFleetsNothingChanges) {
  ScratchDirectory dir;
  const config::Experiment e = load(dir, ring("", "control = \"sumo:IDM\"\n"));
  EXPECT_TRUE(e.fleets.empty());
  EXPECT_EQ(config::resolvedConfiguration(e).count("fleet"), 0u);
}

TEST(Fleet, BadFleetsAreOneLineErrorsNamingTheKey) {
  ScratchDirectory dir;
  const std::string human = "[[fleet]]\nname = \"human\"\ncount = 21\ncontrol = \"sumo:EIDM\"\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\ncontrol = \"acc9\"\n"), "fleet[1].control: unknown control 'acc9'"},
      {ring(human + "[[fleet]]\nname = \"human\"\ncount = 1\n"), "fleet[1].name: 'human' names fleet[0] already"},
      {ring(human + "[[fleet]]\ncount = 1\n"), "fleet[1].name: is missing"},
      {ring(human + "[[fleet]]\nname = \"av\"\n"), "fleet[1].count: is missing"},
      {ring(human + "[[fleet]]\nname = \"a v\"\ncount = 1\n"), "fleet[1].name: 'a v' is not a group name"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 0\n"), "fleet[1].count: must be at least 1"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\n[fleet.robot]\nsensing_delay = 0.1\n"),
       "fleet[1].robot.sensing_delay: is not a fleet setting"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\ncontrol = \"acc1\"\n[fleet.law]\ngain = 2.0\n"),
       "fleet[1].law.gain: the control acc1 takes no [law] parameters"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\ncontrol = \"acc1\"\nhuman_until = 10.0\n"),
       "fleet[1].human_model: human_until and human_model go together"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\ncontrol = \"acc1\"\nhuman_until = 10.0\nhuman_model = \"acc2\"\n"),
       "fleet[1].human_model: must name a SUMO model"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\ncontrol = \"sumo:IDM\"\nhuman_until = 10.0\nhuman_model = \"sumo:IDM\"\n"),
       "fleet[1].human_until: switches to a jamlab law"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\ncontrol = \"acc1\"\nhuman_until = 10.0\nhuman_model = \"sumo:EIDM\"\n"),
       "fleet[1].human_model: SUMO's EIDM cannot hand its vehicles to a law"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 20\n"), "fleet: the fleets' 41 vehicles need 266.5 m at rest"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 2\nindices = [21, 30]\n"),
       "fleet[1].indices: vehicle 30 is not among the fleets' 23 vehicles"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 2\nindices = [5]\n"), "fleet[1].indices: lists 1 vehicles for count = 2"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\n[fleet.robot]\nspeed_limit = 60.0\n"),
       "fleet[1].robot.speed_limit = 60 m/s"},
      {"scenario = \"plant\"\n" + human, "fleet: the plant holds one type of robot"},
      {ring("[fleet]\nname = \"av\"\n"), "fleet: expected [[fleet]] tables"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string error = loadError(dir, text);
    EXPECT_NE(error.find(expected), std::string::npos) << "expected '" << expected << "' in: " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
  EXPECT_NE(loadError(dir, ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\n"), {"circuit.robots=30"})
                .find("circuit.robots: is 30, but the fleets' counts sum to 22"),
            std::string::npos);
}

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
}  // namespace jamlab
