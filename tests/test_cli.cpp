// `jamlab run` as a user meets it: bad input gives one line naming the problem, exit
// status 2 and no run directory; a good run writes its files.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cstdlib>

#include "test_support.hpp"

#ifndef JAMLAB_BINARY
#error "JAMLAB_BINARY must name the jamlab executable"
#endif

namespace jamlab {
namespace {

using jamlab::testing::readFile;
using jamlab::testing::ScratchDirectory;
using jamlab::testing::writeFile;

struct Outcome {
  int status;
  std::string stdout_text;
  std::string stderr_text;
};

Outcome runJamlab(const ScratchDirectory& dir, const std::string& arguments) {
  const std::string command = std::string(JAMLAB_BINARY) + " " + arguments + " > " + (dir / "stdout").string() +
                              " 2> " + (dir / "stderr").string();
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, readFile(dir / "stdout"), readFile(dir / "stderr")};
}

struct BadInput {
  const char* name;
  const char* file_text;  // the experiment file
  const char* extra;      // further arguments
  const char* message;    // what stderr must say after "jamlab: error: <file>"
};

void PrintTo(const BadInput& bad, std::ostream* out) { *out << bad.name; }

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, OneLineExitTwoNoRunDirectory) {
  const BadInput& bad = GetParam();
  ScratchDirectory dir;
  const auto file = dir / "exp.toml";
  writeFile(file, bad.file_text);
  const auto out = dir / "run";
  const Outcome o = runJamlab(dir, "run " + file.string() + " --out " + out.string() + " " + bad.extra);
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text, "jamlab: error: " + file.string() + bad.message + "\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::path partial = out;
  partial += ".partial";
  EXPECT_FALSE(std::filesystem::exists(partial));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(
        BadInput{"unknown_key", "[circuit]\nrobot = 3\n", "",
                 ": unknown key 'circuit.robot' (did you mean 'circuit.robots'?)"},
        BadInput{"unknown_control", "control = \"mpc\"\n", "",
                 ": control: unknown control 'mpc' (known: previous, acc1, acc2)"},
        BadInput{"no_robots", "[circuit]\nrobots = 0\n", "", ": circuit.robots: must be at least 1, got 0"},
        BadInput{"too_many_robots", "", "--set circuit.robots=40",
                 ": circuit.robots: 40 robots of 0.5 m do not fit on the 120 m loop at d_min = 3 m (at most 34)"},
        BadInput{"zero_step", "step_length = 0.0\n", "", ": step_length: must be positive, got 0"},
        BadInput{"negative_step", "", "--set step_length=-1", " (--set step_length=-1): step_length: must be positive, got -1"},
        BadInput{"perimeter_differs_from_net", "[circuit]\nperimeter = 100.0\nrobots = 2\n", "",
                 ": circuit.net: edge 'top' of " JAMLAB_SOURCE_DIR
                 "/net/circuit.net.xml is 30 m long, but circuit.perimeter = 100 m over 4 edges needs 25 m each"}),
    [](const ::testing::TestParamInfo<BadInput>& param) { return std::string(param.param.name); });

TEST(Cli, MissingExperimentFile) {
  ScratchDirectory dir;
  const auto missing = dir / "nothing.toml";
  const Outcome o = runJamlab(dir, "run " + missing.string() + " --out " + (dir / "run").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text, "jamlab: error: " + missing.string() + ": no such experiment file\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
}

TEST(Cli, UnknownOptionIsAnInputError) {
  ScratchDirectory dir;
  const Outcome o = runJamlab(dir, "run x.toml --colour");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text.rfind("jamlab: error: ", 0), 0u);
  EXPECT_EQ(std::count(o.stderr_text.begin(), o.stderr_text.end(), '\n'), 1);
}

TEST(Cli, RunWritesTrajectorySummaryAndSumoFiles) {
  ScratchDirectory dir;
  const auto file = dir / "exp.toml";
  writeFile(file, "control = \"acc2\"\n[circuit]\nrobots = 6\nlaps = 2\n");
  const auto out = dir / "run";
  const Outcome o = runJamlab(dir, "run " + file.string() + " --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.stderr_text;
  for (const char* name : {"trajectories.csv", "summary.json", "circuit.sumocfg", "circuit.net.xml", "circuit.rou.xml"}) {
    EXPECT_TRUE(std::filesystem::exists(out / name)) << name;
  }
  const auto summary = nlohmann::json::parse(readFile(out / "summary.json"));
  EXPECT_EQ(summary["configuration"]["control"], "acc2");
  EXPECT_EQ(summary["configuration"]["circuit"]["robots"], 6);
  EXPECT_EQ(summary["results"]["collisions"], 0);
  EXPECT_EQ(summary["results"]["laps"]["min"], 2);
  EXPECT_TRUE(summary["sumo_version"].get<std::string>().find("1.") != std::string::npos);
  EXPECT_GT(summary["results"]["mean_velocity"].get<double>(), 0.5);

  // The scenario files run in plain SUMO too (its own Krauss model then drives).
  const std::string sumo = std::string(SUMO_BINARY) + " -c " + (out / "circuit.sumocfg").string() +
                           " --end 50 --no-step-log > " + (dir / "sumo.out").string() + " 2>&1";
  EXPECT_EQ(std::system(sumo.c_str()), 0) << readFile(dir / "sumo.out");
}

}  // namespace
}  // namespace jamlab

namespace jamlab {
namespace {

TEST(Cli, SameSeedGivesTheSameOutputsBarWallTime) {
  ScratchDirectory dir;
  const auto file = dir / "exp.toml";
  writeFile(file, "seed = 3\ncontrol = \"acc1\"\n[circuit]\nrobots = 10\nlaps = 2\n[noise]\nsigma = 0.05\n");
  auto run = [&](const std::string& name) {
    const Outcome o = runJamlab(dir, "run " + file.string() + " --out " + (dir / name).string());
    EXPECT_EQ(o.status, 0) << o.stderr_text;
    auto summary = nlohmann::json::parse(readFile(dir / name / "summary.json"));
    EXPECT_GT(summary["results"]["wall_time"].get<double>(), 0.0);
    summary["results"].erase("wall_time");
    return std::make_pair(readFile(dir / name / "trajectories.csv"), summary.dump());
  };
  const auto first = run("a");
  const auto second = run("b");
  EXPECT_EQ(first.first, second.first);
  EXPECT_EQ(first.second, second.second);
}

}  // namespace
}  // namespace jamlab
