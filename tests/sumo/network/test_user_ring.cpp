// A user's own ring, as plain netconvert builds it: five unequal edges joined by
// junction-internal lanes, no circuit.edges and no circuit.perimeter given. Through the
// binary and the plot scripts, as a user would run them.
//
// Hand-computed from experiments/user-ring/ring.{nod,edg}.xml and netconvert's lengths:
// edges ab 100, bc 60, cd 67.08, de 56.57, ea 50 m; internal lanes :b_0 2.58, :c_0 1.78,
// :d_0 2.01, :e_0 1.26, :a_0 2.58 m; perimeter 333.65 + 10.21 = 343.86 m.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/csv.hpp"
#include "support/jamlab_binary.hpp"
#include "support/summary.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;

constexpr double kPerimeter = 343.86;  // m

// Loop position of each segment's start [m], in driving order from ab.
const std::map<std::string, double> kOffsets = {
    {"ab", 0.0},     {":b_0", 100.0},  {"bc", 102.58}, {":c_0", 162.58}, {"cd", 164.36},
    {":d_0", 231.44}, {"de", 233.45}, {":e_0", 290.02}, {"ea", 291.28}, {":a_0", 341.28}};

// The ring built fresh by plain netconvert (internal links on, its default) into `dir`.
void buildRing(const ScratchDirectory& dir) {
  const std::string source = std::string(JAMLAB_SOURCE_DIR) + "/experiments/user-ring/";
  const std::string command = "netconvert -n " + source + "ring.nod.xml -e " + source + "ring.edg.xml -o " +
                              (dir / "ring.net.xml").string() + " > " + (dir / "netconvert.out").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << readFile(dir / "netconvert.out");
}

class UserRing : public ::testing::TestWithParam<const char*> {};

// Every control drives the ring safely round its laps; the loop position of each trajectory
// row lies on the edge (or junction lane) the row names, at the hand-computed offsets.
TEST_P(UserRing, RunsUnderTheControlWithTheLengthsOfTheNet) {
  ScratchDirectory dir;
  buildRing(dir);
  writeFile(dir / "exp.toml", std::string("control = \"") + GetParam() +
                                  "\"\n[circuit]\nnet = \"ring.net.xml\"\nrobots = 25\nlaps = 2\n");
  const auto out = dir / "run";
  const Outcome o = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.stderr_text;
  EXPECT_EQ(o.stderr_text, "");  // not a terminal: no progress line
  const auto summary = readRunSummary(out);
  EXPECT_EQ(summary["configuration"]["circuit"]["perimeter"].get<double>(), kPerimeter);
  EXPECT_EQ(summary["configuration"]["circuit"]["edges"], nlohmann::json({"ab", "bc", "cd", "de", "ea"}));
  EXPECT_EQ(summary["results"]["collisions"], 0);
  EXPECT_EQ(summary["results"]["laps"]["min"], 2);
  // Robots drive the junction lanes: SUMO runs with internal links.
  EXPECT_EQ(readFile(out / "circuit.sumocfg").find("no-internal-links"), std::string::npos);

  const CsvTable trajectory(out / "trajectories.csv");
  std::map<std::string, int> seen;
  double worst = 0.0;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const double s = trajectory.number(k, "s");
    const std::string& edge = trajectory.text(k, "edge");
    ASSERT_TRUE(kOffsets.count(edge)) << "row " << k << ": " << edge;
    ++seen[edge];
    ASSERT_GE(s, 0.0);
    ASSERT_LT(s, kPerimeter);
    // The row's s lies on its segment (which starts at its offset), up to rounding to 0.1 mm.
    double along = s - kOffsets.at(edge);
    if (along < -1e-3) along += kPerimeter;
    worst = std::min(worst, along);
  }
  EXPECT_GE(worst, -1e-4);
  EXPECT_EQ(seen.size(), kOffsets.size()) << "some edge or junction lane never appears";
}

INSTANTIATE_TEST_SUITE_P(Controls, UserRing,
                         ::testing::Values("previous", "acc1", "acc2", "sumo:Krauss", "sumo:IDM", "sumo:EIDM",
                                           "sumo:ACC", "sumo:CACC"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           std::string name = param.param;
                           return name.rfind("sumo:", 0) == 0 ? "sumo_" + name.substr(5) : name;
                         });

// SUMO inserts vehicles on edges only: the even placement counts along the edges alone, so
// 90 robots (3.5 m each at rest, 3.71 m of edge each) start clear of the junction lanes; a
// listed position on a junction lane is bad input naming it.
TEST(UserRingPlacement, RobotsStartOnEdgesOnly) {
  ScratchDirectory dir;
  buildRing(dir);
  writeFile(dir / "dense.toml", "[circuit]\nnet = \"ring.net.xml\"\nrobots = 90\nlaps = 1\n[output]\ntrajectory_until = 0\n");
  const Outcome dense = runJamlab(dir, "run " + (dir / "dense.toml").string() + " --out " + (dir / "dense").string());
  ASSERT_EQ(dense.status, 0) << dense.stderr_text;
  const CsvTable trajectory(dir / "dense" / "trajectories.csv");
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    EXPECT_NE(trajectory.text(k, "edge")[0], ':') << "robot " << trajectory.text(k, "robot");
    EXPECT_GE(trajectory.number(k, "gap"), 3.0 - 1e-9) << "robot " << trajectory.text(k, "robot");  // gap at least d_min
  }
  EXPECT_EQ(trajectory.size(), 90u);

  writeFile(dir / "list.toml",
            "[circuit]\nnet = \"ring.net.xml\"\nrobots = 2\nplacement = \"list\"\npositions = [0.0, 101.0]\n");
  const Outcome listed = runJamlab(dir, "run " + (dir / "list.toml").string() + " --out " + (dir / "list").string());
  EXPECT_EQ(listed.status, 2);
  EXPECT_EQ(listed.stderr_text, "jamlab: error: " + (dir / "list.toml").string() +
                                    ": circuit.positions: robot 1 at 101 m lies on the junction lane ':b_0' [100, "
                                    "102.58) m; SUMO inserts vehicles on edges only\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "list"));
}

// One speed rule covers every lane of the loop, junction-internal ones included: netconvert's
// default turning speed gives this ring's junction lanes 3.90-4.20 m/s, which SUMO's models
// keep to and jamlab's laws would not. A faster robot.speed_limit is refused naming the lane
// and how to build the net; built with --junctions.limit-turn-speed -1, the same run goes.
TEST(UserRingSpeedRule, JunctionLanesSlowerThanTheSpeedLimitAreRefused) {
  ScratchDirectory dir;
  buildRing(dir);
  writeFile(dir / "fast.toml",
            "control = \"sumo:Krauss\"\n[robot]\nspeed_limit = 5\n[circuit]\nnet = \"ring.net.xml\"\nrobots = 10\n"
            "laps = 1\n");
  const Outcome refused = runJamlab(dir, "run " + (dir / "fast.toml").string() + " --out " + (dir / "fast").string());
  EXPECT_EQ(refused.status, 2);
  EXPECT_EQ(refused.stderr_text,
            "jamlab: error: " + (dir / "fast.toml").string() + ": circuit.net: junction lane ':b_0_0' of " +
                (dir / "ring.net.xml").string() +
                " allows 3.9 m/s, less than robot.speed_limit = 5 m/s: SUMO's models would keep to the lane and "
                "jamlab's laws would not; build the net with netconvert --junctions.limit-turn-speed -1 (or give its "
                "lanes at least robot.speed_limit)\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "fast"));

  const std::string source = std::string(JAMLAB_SOURCE_DIR) + "/experiments/user-ring/";
  const std::string unlimited = "netconvert -n " + source + "ring.nod.xml -e " + source +
                                "ring.edg.xml --junctions.limit-turn-speed -1 -o " + (dir / "ring.net.xml").string() +
                                " > " + (dir / "netconvert.out").string() + " 2>&1";
  ASSERT_EQ(std::system(unlimited.c_str()), 0) << readFile(dir / "netconvert.out");
  const Outcome runs = runJamlab(dir, "run " + (dir / "fast.toml").string() + " --out " + (dir / "fast").string());
  ASSERT_EQ(runs.status, 0) << runs.stderr_text;
  EXPECT_EQ(readRunSummary(dir / "fast")["results"]["laps"]["min"], 1);
}

// SUMO's own fcd output places every robot on the lane and position that jamlab's loop
// position says, internal lanes included.
TEST(UserRingAgainstSumo, LoopPositionsMatchSumosFcdOutput) {
  ScratchDirectory dir;
  buildRing(dir);
  writeFile(dir / "exp.toml",
            "control = \"acc1\"\n[circuit]\nnet = \"ring.net.xml\"\nrobots = 10\nlaps = 1\n[output]\nfcd = true\n");
  const auto out = dir / "run";
  const Outcome o = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.stderr_text;

  // trajectory: (time, robot) -> s
  std::map<std::pair<std::string, int>, double> s_of;
  const CsvTable trajectory(out / "trajectories.csv");
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    s_of[{trajectory.text(k, "time"), trajectory.integer(k, "robot")}] = trajectory.number(k, "s");
  }
  // fcd: <timestep time="T"> then <vehicle id="rK" ... pos="P" lane="L" .../>, T our time.
  const std::regex timestep(R"re(<timestep time="([0-9.]+)")re");
  const std::regex vehicle(R"re(<vehicle id="r(\d+)".*? pos="([0-9.]+)" lane="([^"]+)")re");
  std::istringstream fcd(readFile(out / "fcd.xml"));
  std::string time;
  std::size_t compared = 0;
  double worst = 0.0;
  for (std::string fcd_line; std::getline(fcd, fcd_line);) {
    std::smatch m;
    if (std::regex_search(fcd_line, m, timestep)) {
      time = fmt::format("{:.2f}", std::stod(m[1]));
    } else if (std::regex_search(fcd_line, m, vehicle)) {
      const std::string lane = m[3];
      const auto ours = s_of.find({time, std::stoi(m[1])});
      ASSERT_NE(ours, s_of.end()) << fcd_line;
      double s = kOffsets.at(lane.substr(0, lane.rfind('_'))) + std::stod(m[2]);
      if (s >= kPerimeter) s -= kPerimeter;
      double difference = std::abs(s - ours->second);
      difference = std::min(difference, kPerimeter - difference);
      worst = std::max(worst, difference);
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000u);
  EXPECT_LT(worst, 0.01);  // fcd writes positions to 0.01 m
}

// The plots of the ring say its length: the time-space diagram's axis runs to 343.86 m, the
// fundamental diagram's title names it, and density is robots per km of that loop.
TEST(UserRingPlots, TimeSpaceAndFundamentalDiagramUseTheRingsLength) {
  ScratchDirectory dir;
  buildRing(dir);
  writeFile(dir / "base.toml", "[circuit]\nnet = \"ring.net.xml\"\nlaps = 2\n");
  writeFile(dir / "sweep.toml",
            "experiment = \"base.toml\"\n[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc1\", \"sumo:Krauss\"]\n"
            "[[vary]]\nkey = \"circuit.robots\"\nvalues = [10, 40]\n");
  const Outcome sweep = runJamlab(dir, "sweep " + (dir / "sweep.toml").string() + " -j 2 --out " + (dir / "out").string());
  ASSERT_EQ(sweep.status, 0) << sweep.stderr_text;

  const std::string scripts = std::string(JAMLAB_SOURCE_DIR) + "/scripts/";
  const std::string figures = (dir / "figures").string();
  const std::string fd = scripts + "plot_figures.py fd " + (dir / "out" / "results.csv").string() + " -o " + figures +
                         " > " + (dir / "fd.out").string() + " 2>&1";
  ASSERT_EQ(std::system(fd.c_str()), 0) << readFile(dir / "fd.out");
  const std::string fd_svg = readFile(dir / "figures" / "fundamental-diagram.svg");
  EXPECT_NE(fd_svg.find("Fundamental diagram, 343.86 m loop"), std::string::npos);
  EXPECT_NE(fd_svg.find("SUMO's Krauss"), std::string::npos) << "every control in the data, SUMO's too";
  EXPECT_EQ(fd_svg.find("120 m"), std::string::npos);

  const std::string tracks = scripts + "plot_tracks.py " + (dir / "out" / "runs" / "control=previous_robots=40").string() +
                             " -o " + figures + "/tracks --from 100 --until 400 --speed-unit kmh > " +
                             (dir / "tracks.out").string() + " 2>&1";
  ASSERT_EQ(std::system(tracks.c_str()), 0) << readFile(dir / "tracks.out");
  const std::string tracks_svg = readFile(dir / "figures" / "tracks.svg");
  EXPECT_NE(tracks_svg.find("Position on the 343.86 m loop [m]"), std::string::npos);
  EXPECT_NE(tracks_svg.find("Speed [km/h]"), std::string::npos);
  EXPECT_TRUE(std::filesystem::file_size(dir / "figures" / "tracks.png") > 1000);

  // What a script cannot draw, it refuses in one line, exit status 2 (bad input), with no traceback.
  const std::string plant = scripts + "plot_figures.py plant " + (dir / "out" / "results.csv").string() + " -o " +
                            figures + " > " + (dir / "plant.out").string() + " 2>&1";
  const int raw = std::system(plant.c_str());
  EXPECT_EQ(WEXITSTATUS(raw), 2);
  EXPECT_EQ(readFile(dir / "plant.out"),
            "plot_figures: error: " + (dir / "out" / "results.csv").string() +
                ": no column plant.robots, plant.probability, operation_time; the plant figures need a sweep over "
                "control, plant.robots and plant.probability\n");
}

}  // namespace
}  // namespace jamlab
