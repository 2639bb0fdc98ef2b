// Mixed traffic ([[fleet]]): the groups as the loader reads them, and bad fleets as one-line
// errors naming fleet[k].key (the jam metrics per group: unit/analysis/test_jam_metrics.cpp).

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "config/experiment.hpp"
#include "config/law_contexts.hpp"
#include "support/experiment_text.hpp"
#include "support/files.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;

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

TEST(Fleet, GroupsTakeTheirVehiclesInDeclarationOrderWithTheirOwnSettings) {
  ScratchDirectory dir;
  const config::Experiment e = loadText(dir, ring(kTwoFleets));
  ASSERT_EQ(e.fleets.size(), 2u);
  EXPECT_EQ(e.robots, 22);
  EXPECT_EQ(e.circuit.robots, 20);  // as written: not given, so the default, which the fleets' counts replace
  const config::FleetSettings& human = e.fleets[0];
  const config::FleetSettings& av = e.fleets[1];
  ASSERT_EQ(e.fleet_members.size(), 2u);
  EXPECT_EQ(e.fleet_members[0].front(), 0);
  EXPECT_EQ(e.fleet_members[0].back(), 20);
  EXPECT_EQ(e.fleet_members[1], std::vector<int>{21});
  EXPECT_TRUE(human.control.drivenBySumo());
  EXPECT_EQ(human.control.sumo_model, "EIDM");
  EXPECT_EQ(av.control.law, control::Law::acc2);
  EXPECT_EQ(av.human_until, 120.0);
  EXPECT_EQ(av.human_model.sumo_model, "IDM");
  // The AV's own vehicle and law settings; the rest is the experiment's.
  EXPECT_EQ(av.robot.length, 5.0);
  EXPECT_EQ(config::lawContext(e, av).robot_length, 5.0);
  EXPECT_EQ(config::lawContext(e, human).robot_length, 4.5);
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
  const config::Experiment e = loadText(dir, ring("[[fleet]]\nname = \"human\"\ncount = 3\ncontrol = \"sumo:IDM\"\n"
                                              "[[fleet]]\nname = \"av\"\ncount = 2\ncontrol = \"acc1\"\nindices = [3, 1]\n"));
  EXPECT_EQ(e.fleet_members[0], (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(e.fleet_members[1], (std::vector<int>{1, 3}));
  EXPECT_EQ(config::resolvedConfiguration(e)["circuit"]["robots"], 5);
}

TEST(Fleet, AnOverrideNamesTheFleet) {
  ScratchDirectory dir;
  const config::Experiment e = loadText(dir, ring(kTwoFleets), {"fleet.av.control=acc1", "fleet.av.robot.length=4"});
  EXPECT_EQ(e.fleets[1].control.law, control::Law::acc1);
  EXPECT_EQ(e.fleets[1].robot.length, 4.0);
  EXPECT_NE(loadError(dir, ring(kTwoFleets), {"fleet.bus.count=2"}).find("fleet.bus.count: there is no fleet named 'bus'"),
            std::string::npos);
}

TEST(Fleet, WithoutFleetsNothingChanges) {
  ScratchDirectory dir;
  const config::Experiment e = loadText(dir, ring("", "control = \"sumo:IDM\"\n"));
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
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\ncontrol = \"sumo:IDM\"\n[fleet.robot]\nmax_deceleration = 4.5\n"),
       "fleet[1].robot.max_deceleration: bounds a jamlab law's command, but control = \"sumo:IDM\" is SUMO's"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\n[fleet.robot]\nmax_deceleration = 0.0\n"),
       "fleet[1].robot.max_deceleration: must be positive (inf: as the law commands), got 0"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\ncontrol = \"acc1\"\nhuman_until = 10.0\nhuman_model = \"sumo:EIDM\"\n"),
       "fleet[1].human_model: SUMO's EIDM cannot hand its vehicles to a law"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 20\n"), "fleet: the fleets' 41 vehicles need 266.5 m at rest"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 2\nindices = [21, 30]\n"),
       "fleet[1].indices: vehicle 30 is not among the fleets' 23 vehicles"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 2\nindices = [5]\n"), "fleet[1].indices: lists 1 vehicles for count = 2"},
      {ring(human + "[[fleet]]\nname = \"av\"\ncount = 1\n[fleet.robot]\nspeed_limit = 60.0\n"),
       "fleet[1].robot.speed_limit = 60 m/s"},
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

// The plant takes fleets driven by jamlab's laws, its robots of one size: the fleets' counts
// are the robots, written as plant.robots in the resolved configuration.
TEST(Fleet, ThePlantTakesFleetsOfJamlabLawsWithTheExperimentsSize) {
  ScratchDirectory dir;
  const std::string plant = "scenario = \"plant\"\n";
  const std::string acc1 = "[[fleet]]\nname = \"a\"\ncount = 3\ncontrol = \"acc1\"\n";
  const config::Experiment e = loadText(dir, plant + acc1 + "[[fleet]]\nname = \"b\"\ncount = 2\ncontrol = \"acc2\"\n"
                                                            "[fleet.robot]\nspeed_limit = 1.5\n");
  EXPECT_EQ(e.robots, 5);
  EXPECT_EQ(e.plant.robots, 10);  // as written: the default, which the fleets' counts replace
  EXPECT_EQ(e.fleet_members[1], (std::vector<int>{3, 4}));
  EXPECT_EQ(config::resolvedConfiguration(e)["plant"]["robots"], 5);
  EXPECT_EQ(config::resolvedConfiguration(e)["circuit"]["robots"], 20);
  const std::string one_size = "the plant's robots are of one size: its stations stop a robot of robot.length = 0.5 m";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {plant + acc1 + "[[fleet]]\nname = \"b\"\ncount = 2\ncontrol = \"sumo:IDM\"\n",
       "fleet[1].control: the plant's merges are jamlab's own (its net has no junction logic)"},
      {plant + acc1 + "[[fleet]]\nname = \"b\"\ncount = 2\nhuman_until = 10.0\nhuman_model = \"sumo:IDM\"\n",
       "fleet[1].human_model: the plant's merges are jamlab's own"},
      {plant + "[[fleet]]\nname = \"b\"\ncount = 2\ncontrol = \"sumo:IDM\"\n", "control: the plant's merges are jamlab's own"},
      {plant + acc1 + "[fleet.robot]\nlength = 0.6\n", "fleet[0].robot.length: " + one_size},
      {plant + acc1 + "[fleet.robot]\nmin_safety_distance = 2.0\n", "fleet[0].robot.min_safety_distance: " + one_size},
      {plant + "[plant]\nrobots = 4\n" + acc1, "plant.robots: is 4, but the fleets' counts sum to 3"},
      {plant + "[[fleet]]\nname = \"a\"\ncount = 40\n", "plant.robots: 40 robots of 0.5 m do not fit"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string error = loadError(dir, text);
    EXPECT_NE(error.find(expected), std::string::npos) << "expected '" << expected << "' in: " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace jamlab
