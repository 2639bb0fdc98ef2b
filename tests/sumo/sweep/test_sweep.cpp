// `jamlab sweep`: the cross product, a failed run beside good ones, and resuming after
// kill -9 with the same results.csv as an uninterrupted sweep.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "support/csv.hpp"
#include "support/files.hpp"
#include "support/summary.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;

// 2 controls × 4 robot counts, a few laps each; the second max_time fails every run it applies to.
std::string sweepFile(const std::string& max_times) {
  return "experiment = \"base.toml\"\n[set]\noutput.trajectory = false\ncircuit.laps = 40\n"
         "[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc2\"]\n"
         "[[vary]]\nkey = \"circuit.robots\"\nfrom = 5\nto = 20\nstep = 5\n"
         "[[vary]]\nkey = \"max_time\"\nvalues = " + max_times + "\n";
}

int runSweep(const ScratchDirectory& dir, const std::string& out) {
  const std::string command = std::string(JAMLAB_BINARY) + " sweep " + (dir / "sweep.toml").string() + " -j 2 --out " +
                              (dir / out).string() + " 2> " + (dir / (out + ".err")).string();
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

void writeInputs(const ScratchDirectory& dir, const std::string& max_times) {
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "sweep.toml", sweepFile(max_times));
}

// A relative path in [set] or [[vary]] is the sweep file's, wherever the sweep is started
// from: here the net sits beside the sweep file, and the sweep runs from the directory above.
TEST(Sweep, RelativePathsInSetResolveAgainstTheSweepFile) {
  ScratchDirectory dir;
  std::filesystem::create_directories(dir / "study");
  std::filesystem::copy_file(std::filesystem::path(JAMLAB_SOURCE_DIR) / "experiments" / "user-ring" / "ring.net.xml",
                             dir / "study" / "ring.net.xml");
  writeFile(dir / "study" / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "study" / "sweep.toml",
            "experiment = \"base.toml\"\n[set]\n\"circuit.net\" = \"ring.net.xml\"\n\"circuit.laps\" = 1\n"
            "\"output.trajectory\" = false\n[[vary]]\nkey = \"circuit.robots\"\nvalues = [2, 3]\n");
  const std::string command = "cd " + dir.path().string() + " && " + JAMLAB_BINARY +
                              " sweep study/sweep.toml --out out 2> sweep.err";
  const int raw = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  ASSERT_EQ(WEXITSTATUS(raw), 0) << readFile(dir / "sweep.err");
  const auto summary = readRunSummary(dir / "out" / "runs" / "robots=3");
  EXPECT_EQ(summary["configuration"]["circuit"]["net"], (dir / "study" / "ring.net.xml").string());
  EXPECT_EQ(summary["results"]["status"], "completed");
}

TEST(Sweep, CrossProductWithAFailedRunBesideGoodOnes) {
  ScratchDirectory dir;
  writeInputs(dir, "[100000.0, 20.0]");
  EXPECT_EQ(runSweep(dir, "out"), 1);  // some runs failed
  const std::string csv = readFile(dir / "out" / "results.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "control,circuit.robots,max_time,status,circulating_time,mean_velocity,stopped_fraction,stop_events,"
            "collisions,teleports,steps,wall_time,error,run");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 4 * 2);
  EXPECT_NE(csv.find("\nprevious,5,100000.0,completed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nacc2,20,100000.0,completed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nacc2,20,20.0,failed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",max_time = 20 s reached with a robot still short of its 40 laps,"
                     "runs/control=acc2_robots=20_max_time=20.0\n"),
            std::string::npos)
      << csv;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "runs" / "control=acc2_robots=20_max_time=20.0" / "summary.json"));
  EXPECT_NE(readFile(dir / "out.err").find("runs done"), std::string::npos);
}

// With trajectories, a circuit run's jam metrics (summary.json's jam_metrics) become columns
// of results.csv, beside its wall time; each cell is the summary's value.
TEST(Sweep, ResultsCarryTheJamMetricsAndWallTime) {
  ScratchDirectory dir;
  writeFile(dir / "base.toml", "[circuit]\nlaps = 3\nrobots = 25\n");
  writeFile(dir / "sweep.toml",
            "experiment = \"base.toml\"\n[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc2\"]\n");
  ASSERT_EQ(runSweep(dir, "out"), 0);
  const CsvTable table(dir / "out" / "results.csv");
  EXPECT_EQ(table.header(),
            "control,status,circulating_time,mean_velocity,stopped_fraction,stop_events,collisions,teleports,steps,"
            "jam_metrics.jam_present,jam_metrics.jam_front_speed,jam_metrics.jam_front_speed_kmh,"
            "jam_metrics.jammed_fraction,jam_metrics.speed_stddev,jam_metrics.mean_speed,jam_metrics.stop_events,"
            "jam_metrics.braking_events,jam_metrics.throughput,jam_metrics.density,jam_metrics.flow,wall_time,error,run");
  ASSERT_EQ(table.size(), 2u);
  for (std::size_t k = 0; k < table.size(); ++k) {
    const std::string control = table.text(k, "control");
    EXPECT_EQ(control, k == 0 ? "previous" : "acc2");  // the cross product's order
    EXPECT_EQ(table.text(k, "status"), "completed");
    ASSERT_EQ(table.cells(k).size(), table.columns());
    const auto cell = [&](const std::string& name) { return table.text(k, name); };
    const auto results =
        readRunSummary(dir / "out" / "runs" / ("control=" + control))["results"];
    for (const std::string key : {"jam_present", "jam_front_speed", "jammed_fraction", "speed_stddev", "stop_events"}) {
      const auto& value = results["jam_metrics"][key];
      EXPECT_EQ(cell("jam_metrics." + key), value.is_null() ? "" : value.dump()) << control << " " << key;  // null: empty
    }
    EXPECT_EQ(cell("wall_time"), results["wall_time"].dump());
    EXPECT_GT(std::stod(cell("wall_time")), 0.0);
    EXPECT_DOUBLE_EQ(std::stod(cell("jam_metrics.density")), 25.0 / 0.120);  // robots/km on the 120 m circuit
  }
}

TEST(Sweep, ResumesAfterKillNineWithTheSameResults) {
  ScratchDirectory dir;
  writeInputs(dir, "[100000.0]");
  ASSERT_EQ(runSweep(dir, "whole"), 0);
  const std::string whole = readFile(dir / "whole" / "results.csv");

  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = (dir / "cut").string();
    execl(JAMLAB_BINARY, "jamlab", "sweep", (dir / "sweep.toml").c_str(), "-j", "2", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it outright once some but not all runs are done.
  const auto runs = dir / "cut" / "runs";
  int finished = 0;
  for (int wait = 0; wait < 600 && finished < 2; ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    finished = 0;
    if (std::filesystem::exists(runs)) {
      for (const auto& entry : std::filesystem::directory_iterator(runs)) {
        finished += std::filesystem::exists(entry.path() / "summary.json") ? 1 : 0;
      }
    }
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  ASSERT_GE(finished, 2);
  ASSERT_FALSE(std::filesystem::exists(dir / "cut" / "results.csv")) << "killed too late to test resuming";

  ASSERT_EQ(runSweep(dir, "cut"), 0);
  EXPECT_NE(readFile(dir / "cut.err").find("skipped as finished"), std::string::npos);
  EXPECT_EQ(withoutWallTime(readFile(dir / "cut" / "results.csv")), withoutWallTime(whole));
}

// Workers are forked from the sweep and never exec its binary again, so replacing the binary
// (a rebuild) while a sweep runs does not fail its later runs.
TEST(Sweep, RunsSurviveTheBinaryBeingReplacedMidSweep) {
  ScratchDirectory dir;
  writeInputs(dir, "[100000.0]");
  const auto binary = dir / "jamlab";
  std::filesystem::copy_file(JAMLAB_BINARY, binary);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = (dir / "out").string();
    execl(binary.c_str(), "jamlab", "sweep", (dir / "sweep.toml").c_str(), "-j", "1", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Once the first run is done, the binary goes, as a rebuild would replace it.
  const auto first = dir / "out" / "runs" / "control=previous_robots=5_max_time=100000.0" / "summary.json";
  for (int wait = 0; wait < 600 && !std::filesystem::exists(first); ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(std::filesystem::exists(first));
  std::filesystem::remove(binary);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const std::string csv = readFile(dir / "out" / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 4);
  EXPECT_EQ(csv.find(",failed,"), std::string::npos) << csv;
}

TEST(Sweep, BadRunConfigurationIsCaughtBeforeAnythingRuns) {
  ScratchDirectory dir;
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "sweep.toml",
            "experiment = \"base.toml\"\n[[vary]]\nkey = \"circuit.robots\"\nvalues = [10, 50]\n");
  EXPECT_EQ(runSweep(dir, "out"), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  EXPECT_NE(readFile(dir / "out.err").find("(run robots=50): " + (dir / "base.toml").string() +
                                           " (--set circuit.robots=50): circuit.robots: 50 robots"),
            std::string::npos)
      << readFile(dir / "out.err");
}

// A run is reused only if its summary.json records the configuration, jamlab build and SUMO
// version a run would have now; any change redoes exactly the runs it affects, and the
// result is what a fresh sweep into an empty directory gives.
std::string smallSweep(int laps) {
  return "experiment = \"base.toml\"\n[set]\noutput.trajectory = false\ncircuit.laps = " + std::to_string(laps) +
         "\n[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc2\"]\n"
         "[[vary]]\nkey = \"circuit.robots\"\nvalues = [5, 10]\n";
}

// Replaces `field`'s value in a run's summary.json, as a run made by another build would hold it.
void rewriteSummaryField(const std::filesystem::path& summary, const std::string& field, const std::string& value) {
  std::string text = readFile(summary);
  const auto key = text.find("\"" + field + "\": \"");
  ASSERT_NE(key, std::string::npos) << text;
  const auto start = key + field.size() + 5;
  text.replace(start, text.find('"', start) - start, value);
  writeFile(summary, text);
}

TEST(Sweep, RedoesExactlyTheRunsThatChangedAndMatchesAFreshSweep) {
  ScratchDirectory dir;
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "sweep.toml", smallSweep(20));
  ASSERT_EQ(runSweep(dir, "out"), 0);
  const std::string before = readFile(dir / "out" / "results.csv");

  // A changed [set]: every run redone, as a fresh sweep of the new file gives.
  writeFile(dir / "sweep.toml", smallSweep(30));
  ASSERT_EQ(runSweep(dir, "out"), 0);
  EXPECT_NE(readFile(dir / "out.err").find("redoing 4 finished runs: 4 configuration changed: circuit.laps\n"),
            std::string::npos)
      << readFile(dir / "out.err");
  ASSERT_EQ(runSweep(dir, "fresh"), 0);
  const std::string fresh = readFile(dir / "fresh" / "results.csv");
  EXPECT_NE(fresh, before);
  EXPECT_EQ(withoutWallTime(readFile(dir / "out" / "results.csv")), withoutWallTime(fresh));

  // A base change that every run overrides changes no run.
  writeFile(dir / "base.toml", "scenario = \"circuit\"\ncircuit.robots = 7\n");
  ASSERT_EQ(runSweep(dir, "out"), 0);
  EXPECT_NE(readFile(dir / "out.err").find("4 skipped as finished, 0 redone"), std::string::npos) << readFile(dir / "out.err");

  // A base change that does: all four again.
  writeFile(dir / "base.toml", "scenario = \"circuit\"\nrobot.length = 0.4\n");
  ASSERT_EQ(runSweep(dir, "out"), 0);
  EXPECT_NE(readFile(dir / "out.err").find("redoing 4 finished runs: 4 configuration changed: robot.length\n"),
            std::string::npos)
      << readFile(dir / "out.err");

  // Runs made by another jamlab build or another SUMO: exactly those two are redone.
  const auto runs = dir / "out" / "runs";
  const std::string reference = readFile(dir / "out" / "results.csv");
  rewriteSummaryField(runs / "control=previous_robots=10" / "summary.json", "jamlab_build", "0123abcd");
  rewriteSummaryField(runs / "control=acc2_robots=5" / "summary.json", "sumo_version", "1.0.0");
  ASSERT_EQ(runSweep(dir, "out"), 0);
  EXPECT_NE(readFile(dir / "out.err").find("redoing 2 finished runs: 1 SUMO version changed; 1 jamlab rebuilt\n"),
            std::string::npos)
      << readFile(dir / "out.err");
  EXPECT_NE(readFile(dir / "out.err").find("2 skipped as finished, 2 redone"), std::string::npos);
  EXPECT_EQ(withoutWallTime(readFile(dir / "out" / "results.csv")), withoutWallTime(reference));
  EXPECT_EQ(readFile(runs / "control=previous_robots=10" / "summary.json").find("0123abcd"), std::string::npos);
}

// `--collect` applies the sweep's reuse rule: after circuit.laps changed, the runs made
// under the old value are missing (with the reason), never rows marked completed.
TEST(Sweep, CollectCountsStaleRunsAsMissing) {
  ScratchDirectory dir;
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "sweep.toml", smallSweep(20));
  ASSERT_EQ(runSweep(dir, "out"), 0);
  writeFile(dir / "sweep.toml", smallSweep(10));
  const std::string collect = std::string(JAMLAB_BINARY) + " sweep " + (dir / "sweep.toml").string() + " --out " +
                              (dir / "out").string() + " --collect 2> " + (dir / "collect.err").string();
  const int raw = std::system(collect.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 1);
  const std::string err = readFile(dir / "collect.err");
  EXPECT_NE(err.find("4 runs missing: stale (configuration changed: circuit.laps); running the sweep redoes it\n"), std::string::npos) << err;
  EXPECT_NE(err.find("4 runs, 0 completed, 0 failed, 4 missing"), std::string::npos) << err;
  const CsvTable results(dir / "out" / "results.csv");
  for (std::size_t k = 0; k < results.size(); ++k) EXPECT_EQ(results.text(k, "status"), "missing") << k;
  EXPECT_EQ(results.size(), 4u);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "runs" / "control=acc2_robots=5" / "summary.json"))
      << "collecting removes nothing";
}

// `--slurm --dry-run` names the sweep directory the user gave in its hints to collect it.
TEST(Sweep, SlurmDryRunHintsCollectTheGivenOut) {
  ScratchDirectory dir;
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "sweep.toml", smallSweep(2));
  const auto out = dir / "elsewhere";
  const std::string command = std::string(JAMLAB_BINARY) + " sweep " + (dir / "sweep.toml").string() + " --out " +
                              out.string() + " --slurm --dry-run 2> " + (dir / "dry.err").string();
  ASSERT_EQ(std::system(command.c_str()), 0) << readFile(dir / "dry.err");
  const std::string collect =
      "`jamlab sweep " + (dir / "sweep.toml").string() + " --out " + out.string() + " --collect`";
  EXPECT_NE(readFile(dir / "dry.err").find(collect), std::string::npos) << readFile(dir / "dry.err");
  EXPECT_NE(readFile(out / "slurm" / "sweep.sbatch").find(collect + " then writes results.csv"), std::string::npos)
      << readFile(out / "slurm" / "sweep.sbatch");
}

TEST(Sweep, VaryThatIsNotATableOfAxesIsBadInput) {
  ScratchDirectory dir;
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "sweep.toml", "experiment = \"base.toml\"\nvary = \"control\"\n");
  EXPECT_EQ(runSweep(dir, "out"), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  EXPECT_NE(readFile(dir / "out.err").find("sweep.toml: vary: must be tables [[vary]]"), std::string::npos)
      << readFile(dir / "out.err");
}

// Issue 22, item 15: narrowing an axis leaves the wider sweep's run directories, which the
// sweep names (and `--prune` removes, with their logs); a finished sweep leaves no sweep.lock.
TEST(Sweep, NamesRunDirectoriesOfAWiderSweepAndPrunesThemOnRequest) {
  ScratchDirectory dir;
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n");
  const auto sweep = [](const std::string& robots) {
    return "experiment = \"base.toml\"\n[set]\noutput.trajectory = false\ncircuit.laps = 1\n"
           "[[vary]]\nkey = \"circuit.robots\"\nvalues = " + robots + "\n";
  };
  writeFile(dir / "sweep.toml", sweep("[2, 3, 4]"));
  ASSERT_EQ(runSweep(dir, "out"), 0) << readFile(dir / "out.err");
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "sweep.lock"));

  writeFile(dir / "sweep.toml", sweep("[2]"));
  ASSERT_EQ(runSweep(dir, "out"), 0) << readFile(dir / "out.err");
  EXPECT_NE(readFile(dir / "out.err").find("2 directories under runs/ are no run of this sweep (robots=3, robots=4); "
                                           "not in results.csv, left as they are (--prune removes them)"),
            std::string::npos)
      << readFile(dir / "out.err");
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "runs" / "robots=3" / "summary.json"));
  const std::string results = readFile(dir / "out" / "results.csv");
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 2) << results;

  const std::string prune = std::string(JAMLAB_BINARY) + " sweep " + (dir / "sweep.toml").string() + " --prune --out " +
                            (dir / "out").string() + " 2> " + (dir / "prune.err").string();
  ASSERT_EQ(std::system(prune.c_str()), 0) << readFile(dir / "prune.err");
  EXPECT_NE(readFile(dir / "prune.err").find("removed 2 directories under runs/ are no run of this sweep (robots=3, robots=4)"),
            std::string::npos)
      << readFile(dir / "prune.err");
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "runs" / "robots=3"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "logs" / "robots=4.log"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "runs" / "robots=2" / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "sweep.lock"));
}

// Issue 22, item 15: a value that is a path names its run by the file's stem, never with
// ".." or '/' in the name; two values of one axis the short form cannot tell apart are
// named in full, and two values that would share a name are bad input.
TEST(Sweep, RunNamesOfPathValuesAreSafeAndReadable) {
  ScratchDirectory dir;
  std::filesystem::create_directories(dir / "study");
  std::filesystem::create_directories(dir / "lib");
  std::filesystem::copy_file(JAMLAB_FOLLOWER_STOPPER, dir / "lib" / "follower_stopper.so");
  writeFile(dir / "study" / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "sweep.toml",
            "experiment = \"study/base.toml\"\n[set]\noutput.trajectory = false\ncircuit.laps = 1\ncircuit.robots = 2\n"
            "[[vary]]\nkey = \"control\"\nvalues = [\"acc1\", \"plugin:study/../lib/follower_stopper.so\"]\n");
  ASSERT_EQ(runSweep(dir, "out"), 0) << readFile(dir / "out.err");
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "runs" / "control=acc1" / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "runs" / "control=plugin-follower-stopper" / "summary.json"))
      << readFile(dir / "out" / "results.csv");
  EXPECT_NE(readFile(dir / "out" / "results.csv").find("\nplugin:study/../lib/follower_stopper.so,completed,"), std::string::npos)
      << readFile(dir / "out" / "results.csv");

  std::filesystem::create_directories(dir / "other");
  std::filesystem::copy_file(JAMLAB_FOLLOWER_STOPPER, dir / "other" / "follower_stopper.so");
  writeFile(dir / "sweep.toml",
            "experiment = \"study/base.toml\"\n[set]\noutput.trajectory = false\ncircuit.laps = 1\ncircuit.robots = 2\n"
            "[[vary]]\nkey = \"control\"\nvalues = [\"plugin:lib/follower_stopper.so\", \"plugin:other/follower_stopper.so\"]\n");
  ASSERT_EQ(runSweep(dir, "full"), 0) << readFile(dir / "full.err");
  EXPECT_TRUE(std::filesystem::exists(dir / "full" / "runs" / "control=plugin-lib-follower-stopper.so" / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "full" / "runs" / "control=plugin-other-follower-stopper.so" / "summary.json"));

  writeFile(dir / "sweep.toml",
            "experiment = \"study/base.toml\"\n[[vary]]\nkey = \"control\"\nvalues = [\"plugin:lib/follower_stopper.so\", "
            "\"plugin:lib/follower-stopper.so\"]\n");
  EXPECT_EQ(runSweep(dir, "clash"), 2);
  EXPECT_NE(readFile(dir / "clash.err").find("sweep.toml: control: the values 'plugin:lib/follower_stopper.so' and "
                                             "'plugin:lib/follower-stopper.so' would share the run directory "
                                             "control=plugin-lib-follower-stopper.so"),
            std::string::npos)
      << readFile(dir / "clash.err");
  EXPECT_FALSE(std::filesystem::exists(dir / "clash"));
}

// Issue 22, item 12: a fleet's control swept between a user law with a [law] table and
// acc1, over one experiment file: the acc1 run leaves the table out, with a warning, and
// records none; the user law's run has it. A top-level control axis beside the fleet's
// gives run names apart (`control=...` and `av.control=...`).
TEST(Sweep, AFleetsControlIsSweptBetweenAUserLawWithParametersAndAcc1) {
  ScratchDirectory dir;
  const std::string law = std::string("plugin:") + JAMLAB_FOLLOWER_STOPPER;
  writeFile(dir / "base.toml", "include = \"" + std::string(JAMLAB_SOURCE_DIR) + "/experiments/stern-ring/ring.toml\"\n"
            "duration = 4.0\noutput.trajectory = false\n"
            "[[fleet]]\nname = \"human\"\ncount = 21\ncontrol = \"sumo:IDM\"\n"
            "[[fleet]]\nname = \"av\"\ncount = 1\ncontrol = \"" + law + "\"\n[fleet.law]\nv_des = 3.0\n");
  writeFile(dir / "sweep.toml", "experiment = \"base.toml\"\n"
            "[[vary]]\nkey = \"control\"\nvalues = [\"acc1\"]\n"
            "[[vary]]\nkey = \"fleet.av.control\"\nvalues = [\"acc1\", \"" + law + "\"]\n");
  ASSERT_EQ(runSweep(dir, "out"), 0) << readFile(dir / "out.err");
  const auto acc1 = readRunSummary(dir / "out" / "runs" / "control=acc1_av.control=acc1");
  EXPECT_EQ(acc1["configuration"]["fleet"][1]["control"], "acc1");
  EXPECT_FALSE(acc1["configuration"]["fleet"][1].contains("law")) << acc1["configuration"]["fleet"][1].dump();
  ASSERT_EQ(acc1["results"]["warnings"].size(), 1u) << acc1["results"]["warnings"].dump();
  EXPECT_EQ(acc1["results"]["warnings"][0], "fleet av: law.v_des left out: control acc1, named by an override, takes no "
                                            "[law] parameters (the file's are for its own control)");
  const auto user = nlohmann::json::parse(
      readFile(dir / "out" / "runs" / "control=acc1_av.control=plugin-follower-stopper" / "summary.json"));
  EXPECT_EQ(user["configuration"]["fleet"][1]["law"]["v_des"], 3.0);
  EXPECT_EQ(user["results"]["warnings"].dump().find("left out"), std::string::npos) << user["results"]["warnings"].dump();

  // Given by an override itself, a [law] parameter for a control that takes none is still refused.
  writeFile(dir / "sweep.toml", "experiment = \"base.toml\"\n[set]\n\"fleet.av.law.v_des\" = 4.0\n"
            "[[vary]]\nkey = \"fleet.av.control\"\nvalues = [\"acc1\", \"" + law + "\"]\n");
  EXPECT_EQ(runSweep(dir, "refused"), 2);
  EXPECT_NE(readFile(dir / "refused.err").find("law.v_des: the control acc1 takes no [law] parameters"), std::string::npos)
      << readFile(dir / "refused.err");
}

// Item 12 without fleets: the run's own control swept between a user law with a [law]
// table and acc1; the acc1 run leaves the table out with a warning and records no law.
TEST(Sweep, TheRunsControlIsSweptBetweenAUserLawWithParametersAndAcc1) {
  ScratchDirectory dir;
  const std::string law = std::string("plugin:") + JAMLAB_FOLLOWER_STOPPER;
  writeFile(dir / "base.toml", "scenario = \"circuit\"\nduration = 5.0\noutput.trajectory = false\ncontrol = \"" + law +
            "\"\n[law]\nv_des = 1.5\n[circuit]\nnet = \"" + std::string(JAMLAB_SOURCE_DIR) +
            "/net/circuit.net.xml\"\nrobots = 4\n");
  writeFile(dir / "sweep.toml", "experiment = \"base.toml\"\n[[vary]]\nkey = \"control\"\nvalues = [\"acc1\", \"" + law + "\"]\n");
  ASSERT_EQ(runSweep(dir, "out"), 0) << readFile(dir / "out.err");
  const auto acc1 = readRunSummary(dir / "out" / "runs" / "control=acc1");
  EXPECT_EQ(acc1["configuration"]["control"], "acc1");
  EXPECT_FALSE(acc1["configuration"].contains("law")) << acc1["configuration"].dump();
  ASSERT_EQ(acc1["results"]["warnings"].size(), 1u) << acc1["results"]["warnings"].dump();
  EXPECT_EQ(acc1["results"]["warnings"][0], "law.v_des left out: control acc1, named by an override, takes no [law] "
                                            "parameters (the file's are for its own control)");
  const auto user = readRunSummary(dir / "out" / "runs" / "control=plugin-follower-stopper");
  EXPECT_EQ(user["configuration"]["law"]["v_des"], 1.5);
  EXPECT_EQ(user["results"]["warnings"].dump().find("left out"), std::string::npos) << user["results"]["warnings"].dump();
}

}  // namespace
}  // namespace jamlab
