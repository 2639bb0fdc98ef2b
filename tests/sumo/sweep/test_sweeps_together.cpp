// `jamlab sweep A.toml B.toml`: several sweeps sharing one pool of workers. Each writes into
// its own directory exactly what it writes alone (results.csv, run directories), reuses its
// own finished runs, fails only its own failed runs; bad input in one stops all before anything.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <string>

#include "support/csv.hpp"
#include "support/files.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;
namespace fs = std::filesystem;

struct Outcome {
  int status;
  std::string err;
};

Outcome sweepCommand(const ScratchDirectory& dir, const std::string& arguments) {
  const std::string command =
      "cd " + dir.path().string() + " && " + JAMLAB_BINARY + " sweep " + arguments + " 2> sweep.err";
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, readFile(dir / "sweep.err")};
}

// Two sweeps of a few laps: the controls at 5 robots, and 3 and 6 robots under acc1 (the
// second `max_time` of b fails its runs).
void writeSweeps(const ScratchDirectory& dir, const std::string& b_max_time = "50000.0") {
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n[circuit]\nlaps = 5\n");
  writeFile(dir / "a.toml", "experiment = \"base.toml\"\nout = \"a\"\n[set]\ncircuit.robots = 5\n"
                            "[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc2\"]\n");
  writeFile(dir / "b.toml", "experiment = \"base.toml\"\nout = \"b\"\n[set]\ncontrol = \"acc1\"\n"
                            "[[vary]]\nkey = \"circuit.robots\"\nvalues = [3, 6]\n"
                            "[[vary]]\nkey = \"max_time\"\nvalues = [100000.0, " + b_max_time + "]\n");
}

TEST(SweepsTogether, EachWritesWhatItWritesAloneAndReusesItsOwnRuns) {
  ScratchDirectory dir;
  writeSweeps(dir);
  ASSERT_EQ(sweepCommand(dir, "a.toml -j 2 --out alone-a").status, 0);
  ASSERT_EQ(sweepCommand(dir, "b.toml -j 2 --out alone-b").status, 0);
  const Outcome together = sweepCommand(dir, "a.toml b.toml -j 2");
  ASSERT_EQ(together.status, 0) << together.err;
  EXPECT_NE(together.err.find("sweep a and 1 more: 6/6 runs done"), std::string::npos) << together.err;
  for (const std::string sweep : {"a", "b"}) {
    EXPECT_EQ(withoutWallTime(readFile(dir / sweep / "results.csv")),
              withoutWallTime(readFile(dir / ("alone-" + sweep) / "results.csv")));
    EXPECT_NE(together.err.find("sweep " + sweep + ": "), std::string::npos) << together.err;
  }
  EXPECT_EQ(readFile(dir / "a" / "runs" / "control=acc2" / "trajectories.csv"),
            readFile(dir / "alone-a" / "runs" / "control=acc2" / "trajectories.csv"));
  EXPECT_EQ(readFile(dir / "b" / "runs" / "robots=6_max_time=100000.0" / "trajectories.csv"),
            readFile(dir / "alone-b" / "runs" / "robots=6_max_time=100000.0" / "trajectories.csv"));

  // Again, with a's laps changed: a's runs are redone (its configuration changed), b's reused.
  writeFile(dir / "a.toml", "experiment = \"base.toml\"\nout = \"a\"\n[set]\ncircuit.robots = 5\ncircuit.laps = 6\n"
                            "[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc2\"]\n");
  const Outcome again = sweepCommand(dir, "a.toml b.toml -j 2");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("sweep a: redoing 2 finished runs: 2 configuration changed: circuit.laps"), std::string::npos)
      << again.err;
  EXPECT_NE(again.err.find("6/6 runs done, 0 running, 0 pending, 0 failed, 4 skipped as finished, 2 redone"),
            std::string::npos)
      << again.err;
  EXPECT_EQ(withoutWallTime(readFile(dir / "b" / "results.csv")), withoutWallTime(readFile(dir / "alone-b" / "results.csv")));
  EXPECT_NE(readFile(dir / "a" / "results.csv").find("\nacc2,completed,"), std::string::npos);
}

TEST(SweepsTogether, AFailedRunFailsOnlyItsOwnSweep) {
  ScratchDirectory dir;
  writeSweeps(dir, "20.0");
  const Outcome outcome = sweepCommand(dir, "a.toml b.toml -j 2");
  EXPECT_EQ(outcome.status, 1) << outcome.err;  // some runs failed
  EXPECT_NE(outcome.err.find("run b.toml robots=6_max_time=20.0 failed: jamlab: run failed: max_time = 20 s reached"), std::string::npos)
      << outcome.err;
  EXPECT_NE(outcome.err.find("sweep a: 2 runs, 0 failed"), std::string::npos) << outcome.err;
  const std::string b = readFile(dir / "b" / "results.csv");
  EXPECT_NE(b.find("\n6,20.0,failed,"), std::string::npos) << b;
  EXPECT_NE(b.find("\n6,100000.0,completed,"), std::string::npos) << b;
  EXPECT_EQ(readFile(dir / "a" / "results.csv").find("failed"), std::string::npos);
}

TEST(SweepsTogether, BadInputInOneStopsAllBeforeAnythingIsWritten) {
  ScratchDirectory dir;
  writeSweeps(dir, "-1.0");
  const Outcome outcome = sweepCommand(dir, "a.toml b.toml -j 2");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_NE(outcome.err.find("b.toml (run robots=3_max_time=-1.0)"), std::string::npos) << outcome.err;
  EXPECT_FALSE(fs::exists(dir / "a"));
  EXPECT_FALSE(fs::exists(dir / "b"));
}

// --out names one sweep's directory; several sweeps (also as one Slurm array) each sweep into their own.
TEST(SweepsTogether, OutAndASharedDirectoryAreRefused) {
  ScratchDirectory dir;
  writeSweeps(dir);
  const Outcome outcome = sweepCommand(dir, "a.toml b.toml --out elsewhere");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_EQ(outcome.err, "jamlab: error: --out: takes one sweep file, got 2\n");
  const Outcome shared_on_slurm = sweepCommand(dir, "a.toml a.toml --slurm --dry-run");
  EXPECT_EQ(shared_on_slurm.status, 2);
  EXPECT_NE(shared_on_slurm.err.find("both sweep into"), std::string::npos) << shared_on_slurm.err;
  writeFile(dir / "c.toml", readFile(dir / "a.toml"));  // also into a/
  const Outcome shared = sweepCommand(dir, "a.toml c.toml --check");
  EXPECT_EQ(shared.status, 2);
  EXPECT_NE(shared.err.find("a.toml and c.toml: both sweep into"), std::string::npos) << shared.err;
  const Outcome checked = sweepCommand(dir, "a.toml b.toml --check");
  EXPECT_EQ(checked.status, 0) << checked.err;
  EXPECT_FALSE(fs::exists(dir / "a"));
  EXPECT_FALSE(fs::exists(dir / "b"));
}

}  // namespace
}  // namespace jamlab
