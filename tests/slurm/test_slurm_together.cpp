// `jamlab sweep A.toml B.toml --slurm`: several sweeps as one job array on the test cluster
// (tests/slurm/cluster, CTest fixture slurm_cluster; test_slurm.cpp points SLURM_CONF at it).
// Each sweep keeps its own directory, job record and results.csv, equal to a local sweep's of
// the same files; a task's slice may span two sweeps; a resubmission runs only what is missing.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "support/csv.hpp"
#include "support/files.hpp"
#include "support/jamlab_binary.hpp"

namespace jamlab {
namespace {

namespace fs = std::filesystem;
using namespace jamlab::testing;

// Sweeps a (3 runs) and b (2 runs) in `where`, each into where/<name>.
void writeSweeps(const ScratchDirectory& dir, const std::string& where) {
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n[circuit]\nlaps = 20\n[output]\ntrajectory = false\n");
  fs::create_directories(dir / where);
  writeFile(dir / where / "a.toml", "experiment = \"../base.toml\"\nout = \"a\"\n[set]\ncontrol = \"acc2\"\n"
                                    "[[vary]]\nkey = \"circuit.robots\"\nvalues = [4, 8, 12]\n");
  writeFile(dir / where / "b.toml", "experiment = \"../base.toml\"\nout = \"b\"\n[set]\ncircuit.robots = 6\n"
                                    "[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc1\"]\n");
}

std::string files(const ScratchDirectory& dir, const std::string& where) {
  return (dir / where / "a.toml").string() + " " + (dir / where / "b.toml").string();
}

// "job_id" and "first_run" of a job record.
std::pair<std::string, std::string> jobRecord(const fs::path& sweep_directory) {
  const std::string record = readFile(sweep_directory / "slurm" / "job.json");
  std::smatch id, first;
  EXPECT_TRUE(std::regex_search(record, id, std::regex("\"job_id\": \"([0-9]+)\""))) << record;
  EXPECT_TRUE(std::regex_search(record, first, std::regex("\"first_run\": ([0-9]+)"))) << record;
  return {id.size() > 1 ? id[1].str() : "", first.size() > 1 ? first[1].str() : ""};
}

TEST(SlurmSweepsTogether, OneArrayOverTwoSweepsEqualsTheirLocalSweepAndResubmitsOnlyWhatIsMissing) {
  ScratchDirectory dir;
  writeSweeps(dir, "local");
  const Outcome local = runJamlab(dir, "sweep " + files(dir, "local") + " -j 2");
  ASSERT_EQ(local.status, 0) << local.stderr_text;
  writeSweeps(dir, "slurm");
  const fs::path a = dir / "slurm" / "a", b = dir / "slurm" / "b";

  // Five runs, two a task: task 1 runs a's last run and b's first.
  const Outcome slurm = runJamlab(dir, "sweep " + files(dir, "slurm") + " --slurm --wait --poll 1 --runs-per-task 2");
  ASSERT_EQ(slurm.status, 0) << slurm.stderr_text;
  EXPECT_NE(slurm.stderr_text.find("sweep a and 1 more: 5 runs submitted as Slurm job"), std::string::npos)
      << slurm.stderr_text;
  for (const std::string sweep : {"a", "b"}) {
    EXPECT_EQ(withoutWallTime(readFile(dir / "slurm" / sweep / "results.csv")),
              withoutWallTime(readFile(dir / "local" / sweep / "results.csv")))
        << sweep;
    EXPECT_NE(readFile(dir / "slurm" / sweep / "slurm" / "sweep.sbatch").find("\n#SBATCH --array=0-2\n"),
              std::string::npos);
  }
  const auto [job, a_first] = jobRecord(a);
  EXPECT_EQ(a_first, "0");
  EXPECT_EQ(jobRecord(b), std::make_pair(job, std::string("3")));
  // The tasks' output is in the first sweep's directory.
  const std::string task1 = readFile(a / "slurm" / (job + "_1.out"));
  EXPECT_NE(task1.find("task 1: runs 2 to 3, 2 run here, a: 0 failed; b: 0 failed"), std::string::npos) << task1;
  EXPECT_FALSE(fs::exists(b / "slurm" / (job + "_1.out")));

  // Runs lost from each sweep (tasks 0 and 2): only those are submitted again.
  fs::remove_all(a / "runs" / "robots=4");
  fs::remove_all(b / "runs" / "control=acc1");
  const Outcome collected = runJamlab(dir, "sweep " + files(dir, "slurm") + " --collect");
  EXPECT_EQ(collected.status, 1) << collected.stderr_text;
  // Its task ended without it: failed, with the task's state (or that Slurm forgot it).
  EXPECT_NE(collected.stderr_text.find("sweep b: run control=acc1 failed: Slurm task " + job + "_2 "), std::string::npos)
      << collected.stderr_text;
  EXPECT_NE(collected.stderr_text.find("sweep a: run robots=4 failed: Slurm task " + job + "_0 "), std::string::npos)
      << collected.stderr_text;
  const Outcome again = runJamlab(dir, "sweep " + files(dir, "slurm") + " --slurm --wait --poll 1 --runs-per-task 2");
  ASSERT_EQ(again.status, 0) << again.stderr_text;
  EXPECT_NE(again.stderr_text.find("2 runs submitted as Slurm job"), std::string::npos) << again.stderr_text;
  EXPECT_NE(readFile(b / "slurm" / "sweep.sbatch").find("\n#SBATCH --array=0,2\n"), std::string::npos);
  for (const std::string sweep : {"a", "b"}) {
    EXPECT_EQ(withoutWallTime(readFile(dir / "slurm" / sweep / "results.csv")),
              withoutWallTime(readFile(dir / "local" / sweep / "results.csv")))
        << sweep;
  }
  EXPECT_NE(jobRecord(b).first, job);
}

}  // namespace
}  // namespace jamlab
