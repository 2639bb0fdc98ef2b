// `jamlab run` as a user meets it: a good run writes its files (SUMO's own outputs too), the
// same seed gives the same bytes, it needs no SUMO_HOME and shows its progress on a terminal.
// The table of bad input is in test_bad_input.cpp, faults in test_faults.cpp.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>

#include "support/jamlab_binary.hpp"
#include "support/summary.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;

TEST(Cli, UnknownOptionIsAnInputError) {
  ScratchDirectory dir;
  const Outcome o = runJamlab(dir, "run x.toml --colour");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text.rfind("jamlab: error: ", 0), 0u);
  EXPECT_EQ(std::count(o.stderr_text.begin(), o.stderr_text.end(), '\n'), 1);
}

// `jamlab --version` needs no subcommand: it prints jamlab's version and build and SUMO's.
TEST(Cli, VersionNeedsNoSubcommand) {
  ScratchDirectory dir;
  const Outcome o = runJamlab(dir, "--version");
  EXPECT_EQ(o.status, 0) << o.stderr_text;
  EXPECT_EQ(o.stdout_text.rfind("jamlab ", 0), 0u) << o.stdout_text;
  EXPECT_NE(o.stdout_text.find(" (build "), std::string::npos) << o.stdout_text;
  EXPECT_NE(o.stdout_text.find(", SUMO 1."), std::string::npos) << o.stdout_text;
  EXPECT_EQ(o.stderr_text, "");
}

// A rerun at the same --out replaces the earlier run whole (swapped in one rename); a file
// at --out is bad input and stays as it was.
TEST(Cli, RerunReplacesTheEarlierRunAndAFileAtOutIsBadInput) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "[circuit]\nrobots = 4\nlaps = 1\n");
  const std::string run = "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string();
  ASSERT_EQ(runJamlab(dir, run).status, 0);
  writeFile(dir / "run" / "left-by-the-first-run", "x");
  ASSERT_EQ(runJamlab(dir, run + " --set circuit.laps=2").status, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "left-by-the-first-run"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run.partial"));
  EXPECT_EQ(readRunSummary(dir / "run")["results"]["laps"]["min"], 2);

  writeFile(dir / "a-file", "keep me\n");
  const Outcome o = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "a-file").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text, "jamlab: error: " + (dir / "a-file").string() +
                               " is a file, not a run directory; choose another --out\n");
  EXPECT_EQ(readFile(dir / "a-file"), "keep me\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "a-file.partial"));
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
  const auto summary = readRunSummary(out);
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

// A run cut by its duration has no circulating time: summary.json says null with the laps
// done, the result line says so, and a sweep's results.csv leaves the cell empty.
TEST(Cli, ARunCutByItsDurationHasNoCirculatingTime) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "duration = 120.0\n[circuit]\nrobots = 5\nlaps = 100\n[output]\ntrajectory = false\n");
  const auto out = dir / "run";
  const Outcome o = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.stderr_text;
  const auto results = readRunSummary(out)["results"];
  EXPECT_TRUE(results["circulating_time"].is_null()) << results.dump();
  EXPECT_EQ(results["cut_at"], 120.0);
  const int min_laps = results["laps"]["min"].get<int>();
  const int max_laps = results["laps"]["max"].get<int>();
  EXPECT_GE(min_laps, 1);  // 120 s at up to 2.1 m/s on the 120 m circuit: at most 2 laps
  EXPECT_LE(max_laps, 2);
  EXPECT_NE(o.stdout_text.find(fmt::format("cut by its duration at 120 s with {} to {} of 100 laps done, mean velocity",
                                           min_laps, max_laps)),
            std::string::npos)
      << o.stdout_text;

  writeFile(dir / "sweep.toml", "experiment = \"exp.toml\"\n[[vary]]\nkey = \"circuit.robots\"\nvalues = [5]\n");
  const Outcome sweep = runJamlab(dir, "sweep " + (dir / "sweep.toml").string() + " --out " + (dir / "sweep").string());
  ASSERT_EQ(sweep.status, 0) << sweep.stderr_text;
  const std::string csv = readFile(dir / "sweep" / "results.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')).rfind("circuit.robots,status,circulating_time,", 0), 0u) << csv;
  EXPECT_EQ(csv.substr(csv.find('\n') + 1).rfind("5,completed,,", 0), 0u) << csv;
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
    auto summary = readRunSummary(dir / name);
    EXPECT_GT(summary["results"]["wall_time"].get<double>(), 0.0);
    summary["results"].erase("wall_time");
    return std::make_pair(readFile(dir / name / "trajectories.csv"), summary.dump());
  };
  const auto first = run("a");
  const auto second = run("b");
  EXPECT_EQ(first.first, second.first);
  EXPECT_EQ(first.second, second.second);
}

// SUMO checks the net against its schema, which it finds through SUMO_HOME; a user's shell
// need not set it.
TEST(RunCli, WorksWithoutSumoHomeInTheEnvironment) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "[circuit]\nrobots = 4\nlaps = 1\n");
  const Outcome with = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(with.status, 0) << with.stderr_text;
  const Outcome without =
      runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "bare").string(), "env -u SUMO_HOME");
  EXPECT_EQ(without.status, 0) << without.stderr_text;
}

// On a terminal (here a pseudo-terminal from script(1)) a run shows its progress; the first
// line comes after the first step.
TEST(Progress, ShownOnATerminal) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "[circuit]\nrobots = 5\nlaps = 2\n");
  const std::string command = "script -qec '" + std::string(JAMLAB_BINARY) + " run " + (dir / "exp.toml").string() +
                              " --out " + (dir / "run").string() + "' /dev/null > " + (dir / "terminal").string();
  ASSERT_EQ(std::system(command.c_str()), 0) << readFile(dir / "terminal");
  const std::string terminal = readFile(dir / "terminal");
  EXPECT_NE(terminal.find("jamlab: t = 1 s simulated, laps 0 of 2 (0.0 %), 0 s wall, ETA"), std::string::npos)
      << terminal;
  EXPECT_NE(terminal.find("\r\033[Kexp: circuit 5 robots"), std::string::npos) << "the result replaces the line";
}

// SUMO's own outputs by name land in the run directory; tripinfo lists every robot, though
// none arrives.
TEST(SumoOutputs, WrittenIntoTheRunDirectory) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "[circuit]\nrobots = 4\nlaps = 1\n[output]\nsumo = [\"summary\", \"tripinfo\", \"emission\"]\n");
  const Outcome o = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string());
  ASSERT_EQ(o.status, 0) << o.stderr_text;
  const std::string summary = readFile(dir / "run" / "summary.xml");
  EXPECT_NE(summary.find("<step time=\"1.00\" loaded=\"4\""), std::string::npos) << summary.substr(0, 2000);
  const std::string tripinfo = readFile(dir / "run" / "tripinfo.xml");
  std::size_t trips = 0;
  for (auto at = tripinfo.find("<tripinfo "); at != std::string::npos; at = tripinfo.find("<tripinfo ", at + 1)) ++trips;
  EXPECT_EQ(trips, 4u);
  EXPECT_NE(readFile(dir / "run" / "emission.xml").find("CO2="), std::string::npos);
}

}  // namespace
}  // namespace jamlab
