// What `--collect` says of a run whose Slurm task ended without it: from the files the run
// left (sweep/slurm_tally.cpp), with no cluster needed.

#include <gtest/gtest.h>

#include <filesystem>

#include "support/files.hpp"
#include "sweep/slurm_tally.hpp"

namespace jamlab {
namespace {

namespace fs = std::filesystem;
using namespace jamlab::testing;

// Three runs, one per task, all three tasks cancelled: the first was killed outright after it
// had begun its directory (Slurm's SIGKILL once KillWait ran out), the second said why it
// stopped on its log's last line, the third never started.
TEST(SlurmTally, ARunKilledOutrightIsNotOneThatDidNotStart) {
  ScratchDirectory dir;
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "sweep.toml", "experiment = \"base.toml\"\n[[vary]]\nkey = \"circuit.robots\"\nvalues = [4, 8, 12]\n");
  const sweep::SweepPlan plan = sweep::loadSweep(dir / "sweep.toml", dir / "out", sweep::RunCheck::none);
  fs::create_directories(dir / "out" / "runs" / "robots=4.partial");
  fs::create_directories(dir / "out" / "logs");
  writeFile(dir / "out" / "logs" / "robots=4.log", "");
  writeFile(dir / "out" / "logs" / "robots=8.log", "jamlab: interrupted by SIGTERM; nothing written to x\n");
  sweep::slurm::ArrayState array;
  array.known = true;
  for (long task = 0; task < 3; ++task) array.tasks[task] = {"CANCELLED", "None"};

  const sweep::slurm::Tally t = sweep::slurm::tally(plan, sweep::slurm::JobRecord{"7", 1}, array);
  EXPECT_EQ(t.completed, 0u);
  EXPECT_EQ(t.lost.at(0), "Slurm task 7_0 CANCELLED; the run: started, then killed before it could say why (SIGKILL?)");
  EXPECT_EQ(t.lost.at(1), "Slurm task 7_1 CANCELLED; the run: jamlab: interrupted by SIGTERM; nothing written to x");
  EXPECT_EQ(t.lost.at(2), "Slurm task 7_2 CANCELLED; the run: did not start");
}

}  // namespace
}  // namespace jamlab
