// `jamlab analyze` on a real run's trajectory, and the jam metrics in a circuit summary.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace jamlab {
namespace {

using jamlab::testing::readFile;
using jamlab::testing::ScratchDirectory;
using jamlab::testing::writeFile;

int jamlab(const ScratchDirectory& dir, const std::string& arguments) {
  return jamlab::testing::runJamlab(dir, arguments).status;
}

TEST(AnalyzeCli, AJamSeededByADelayIsFoundMovingUpstream) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml",
            "control = \"previous\"\n[circuit]\nlaps = 20\n[robot]\nsensing_delay = 1.0\n"
            "[perturbation]\nrobot = 0\nstart = 100.0\nduration = 10.0\n[output]\ntrajectory_until = 1000.0\n");
  ASSERT_EQ(jamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string()), 0)
      << readFile(dir / "stderr");
  const auto summary = nlohmann::json::parse(readFile(dir / "run" / "summary.json"));
  const auto& jam = summary["results"]["jam_metrics"];
  EXPECT_TRUE(jam["jam_present"].get<bool>());
  EXPECT_LT(jam["jam_front_speed"].get<double>(), -0.1);
  EXPECT_NEAR(jam["jam_front_speed_kmh"].get<double>(), 3.6 * jam["jam_front_speed"].get<double>(), 1e-9);

  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "run" / "trajectories.csv").string() + " --json"), 0);
  const auto standalone = nlohmann::json::parse(readFile(dir / "stdout"));
  EXPECT_EQ(standalone, jam);
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "run" / "trajectories.csv").string()), 0);
  EXPECT_NE(readFile(dir / "stdout").find("front speed -"), std::string::npos) << readFile(dir / "stdout");
}

// A run's [jam] table defines its jams, in its summary and for `jamlab analyze` beside it;
// the command line overrides it.
TEST(AnalyzeCli, TheRunsJamDefinitionHoldsUnlessTheCommandLineSaysOtherwise) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml",
            "control = \"previous\"\n[circuit]\nlaps = 20\n[robot]\nsensing_delay = 1.0\n"
            "[perturbation]\nrobot = 0\nstart = 100.0\nduration = 10.0\n[output]\ntrajectory_until = 1000.0\n"
            "[jam]\nmin_duration = 5000.0\n");
  ASSERT_EQ(jamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string()), 0)
      << readFile(dir / "stderr");
  const auto summary = nlohmann::json::parse(readFile(dir / "run" / "summary.json"));
  EXPECT_EQ(summary["configuration"]["jam"]["min_duration"], 5000.0);
  EXPECT_FALSE(summary["results"]["jam_metrics"]["jam_present"].get<bool>());

  const std::string trajectory = (dir / "run" / "trajectories.csv").string();
  ASSERT_EQ(jamlab(dir, "analyze " + trajectory + " --json"), 0);
  EXPECT_FALSE(nlohmann::json::parse(readFile(dir / "stdout"))["jam_present"].get<bool>());
  ASSERT_EQ(jamlab(dir, "analyze " + trajectory + " --json --min-duration 20"), 0);
  const auto by_default = nlohmann::json::parse(readFile(dir / "stdout"));
  EXPECT_TRUE(by_default["jam_present"].get<bool>());
  // Standing robots keep d_min = 3 m plus a 0.5 m length between fronts: never within 2 m.
  ASSERT_EQ(jamlab(dir, "analyze " + trajectory + " --json --min-duration 20 --cluster-gap 2"), 0);
  EXPECT_FALSE(nlohmann::json::parse(readFile(dir / "stdout"))["jam_present"].get<bool>());
  // Counting robots up to 0.3 m/s as slow puts more robot-steps in the jam than up to 0.1.
  ASSERT_EQ(jamlab(dir, "analyze " + trajectory + " --json --min-duration 20 --slow-speed 0.3"), 0);
  EXPECT_GT(nlohmann::json::parse(readFile(dir / "stdout"))["jammed_fraction"].get<double>(),
            by_default["jammed_fraction"].get<double>());
}

// SUMO checks the net against its schema, which it finds through SUMO_HOME; a user's shell
// need not set it.
TEST(RunCli, WorksWithoutSumoHomeInTheEnvironment) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "[circuit]\nrobots = 4\nlaps = 1\n");
  EXPECT_EQ(jamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string()), 0);
  const std::string command = "env -u SUMO_HOME " + std::string(JAMLAB_BINARY) + " run " + (dir / "exp.toml").string() +
                              " --out " + (dir / "bare").string() + " > /dev/null 2> " + (dir / "err").string();
  const int raw = std::system(command.c_str());
  EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 0) << readFile(dir / "err");
}

// A summary.json beside the trajectory that is not a run's (here a JSON array) is no
// reason to fail: the defaults apply.
TEST(AnalyzeCli, AForeignSummaryBesideTheTrajectoryFallsBackToTheDefaults) {
  ScratchDirectory dir;
  writeFile(dir / "trajectories.csv", "time,robot,s,speed,distance\n0,0,0,0,0\n0,1,60,0,0\n1,0,0,0,0\n1,1,60,0,0\n");
  writeFile(dir / "summary.json", "[1, 2]\n");
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "trajectories.csv").string() + " --json"), 0) << readFile(dir / "stderr");
  EXPECT_NEAR(nlohmann::json::parse(readFile(dir / "stdout"))["density"].get<double>(), 2.0 / 0.120, 1e-9);
}

TEST(AnalyzeCli, MissingOrMalformedTrajectoryIsAnInputError) {
  ScratchDirectory dir;
  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "none.csv").string()), 2);
  writeFile(dir / "bad.csv", "time,robot,s,speed,distance\n0,0,zero,1,0\n");
  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "bad.csv").string()), 2);
  EXPECT_EQ(readFile(dir / "stderr"), "jamlab: error: " + (dir / "bad.csv").string() + ":2: not a trajectory row\n");
}

}  // namespace
}  // namespace jamlab
