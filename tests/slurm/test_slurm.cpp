// `jamlab sweep --slurm` on a real single-node Slurm cluster (tests/slurm/cluster, started by
// the CTest fixture slurm_cluster): results.csv byte-identical to a local sweep, a cancelled
// array task and the resubmission after it, the dry run's batch script, one submission at a
// time, an array beyond MaxArraySize refused, and the one-line errors when Slurm is missing or
// its controller does not answer.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "support/csv.hpp"
#include "support/jamlab_binary.hpp"
#include "support/files.hpp"

namespace jamlab {
namespace {

namespace fs = std::filesystem;
using namespace jamlab::testing;

// The cluster the fixture started; every sbatch, squeue and scancel here and in jamlab finds it so.
class SlurmCluster : public ::testing::Environment {
 public:
  void SetUp() override { setenv("SLURM_CONF", JAMLAB_SLURM_CONF, 1); }
};
const auto* const cluster = ::testing::AddGlobalTestEnvironment(new SlurmCluster);

// 2 controls x 3 robot counts on the circuit; `laps` sets how long a run takes.
void writeSweep(const ScratchDirectory& dir, int laps) {
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "sweep.toml", "experiment = \"base.toml\"\n[set]\noutput.trajectory = false\ncircuit.laps = " +
                                    std::to_string(laps) +
                                    "\n[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc2\"]\n"
                                    "[[vary]]\nkey = \"circuit.robots\"\nvalues = [4, 12, 20]\n");
}

std::string sweepArguments(const ScratchDirectory& dir, const std::string& out) {
  return (dir / "sweep.toml").string() + " --out " + (dir / out).string();
}

// The reference: the same sweep run locally.
// The local sweep's results.csv without its wall times, which no two sweeps share.
std::string localResults(const ScratchDirectory& dir) {
  const Outcome local = runJamlab(dir, "sweep " + sweepArguments(dir, "local") + " -j 2");
  EXPECT_EQ(local.status, 0) << local.stderr_text;
  return withoutWallTime(readFile(dir / "local" / "results.csv"));
}

std::string jobId(const fs::path& sweep_directory) {
  const std::string record = readFile(sweep_directory / "slurm" / "job.json");
  std::smatch match;
  EXPECT_TRUE(std::regex_search(record, match, std::regex("\"job_id\": \"([0-9]+)\""))) << record;
  return match.size() > 1 ? match[1].str() : "";
}

int shell(const std::string& command) {
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// The line of results.csv that starts with these axis values ("previous,4,").
std::string rowOf(const std::string& csv, const std::string& values) {
  const auto at = csv.find("\n" + values);
  return at == std::string::npos ? "" : csv.substr(at + 1, csv.find('\n', at + 1) - at - 1);
}

// A failed or missing row: its status after the axis values, its error and run at its end.
void expectRow(const std::string& csv, const std::string& values, const std::string& status, const std::string& error,
               const std::string& run) {
  const std::string row = rowOf(csv, values);
  EXPECT_EQ(row.rfind(values + status + ",", 0), 0u) << row << "\n" << csv;
  const std::string tail = "," + error + "," + run;
  EXPECT_TRUE(row.size() >= tail.size() && row.compare(row.size() - tail.size(), tail.size(), tail) == 0)
      << row << "\nshould end with\n" << tail;
}

// A run directory appears only complete: whatever is in runs/ has its summary.json.
void expectNoPartialRunDirectories(const fs::path& sweep_directory) {
  for (const auto& entry : fs::directory_iterator(sweep_directory / "runs")) {
    EXPECT_TRUE(fs::exists(entry.path() / "summary.json")) << entry.path();
  }
}

TEST(SlurmSweep, ResultsAreByteIdenticalToALocalSweep) {
  ScratchDirectory dir;
  writeSweep(dir, 40);
  const std::string local = localResults(dir);
  const Outcome slurm =
      runJamlab(dir, "sweep " + sweepArguments(dir, "slurm") + " --slurm --wait --poll 1 --runs-per-task 2");
  ASSERT_EQ(slurm.status, 0) << slurm.stderr_text;
  EXPECT_EQ(withoutWallTime(readFile(dir / "slurm" / "results.csv")), local);
  // The local sweep's progress line, with what Slurm says is pending and running.
  EXPECT_NE(slurm.stderr_text.find("6 runs submitted as Slurm job"), std::string::npos) << slurm.stderr_text;
  EXPECT_TRUE(std::regex_search(slurm.stderr_text,
                                std::regex("sweep sweep: 6/6 runs done, 0 running, 0 pending, 0 failed, 0 skipped")))
      << slurm.stderr_text;
  // Three array tasks of two runs each, each with its output beside the batch script.
  const std::string job = jobId(dir / "slurm");
  for (int task = 0; task < 3; ++task) {
    const fs::path output = dir / "slurm" / "slurm" / (job + "_" + std::to_string(task) + ".out");
    EXPECT_NE(readFile(output).find(fmt::format("task {}: runs {} to {}, 2 run here, 0 failed", task, 2 * task,
                                                2 * task + 1)),
              std::string::npos)
        << readFile(output);
  }
  // Submitting again finds nothing to do and keeps the results.
  const Outcome again = runJamlab(dir, "sweep " + sweepArguments(dir, "slurm") + " --slurm --wait --poll 1");
  EXPECT_EQ(again.status, 0) << again.stderr_text;
  EXPECT_NE(again.stderr_text.find("all 6 runs finished; nothing to submit"), std::string::npos) << again.stderr_text;
  EXPECT_EQ(withoutWallTime(readFile(dir / "slurm" / "results.csv")), local);
}

// A worker that segfaults inside an array task (tests/laws/faulty_law.c): the task records
// its death as a local sweep does, `--wait` and `--collect` give the task's state with that
// record (how, when, in which law, the log's last line), and the other run completes.
TEST(SlurmSweep, AWorkerThatSegfaultsIsRecordedWithHowWhenAndInWhichLaw) {
  ScratchDirectory dir;
  const std::string law = std::string("plugin:") + JAMLAB_FAULTY_LAW;
  writeFile(dir / "base.toml", "[circuit]\nrobots = 4\nlaps = 1\n[output]\ntrajectory = false\n");
  writeFile(dir / "sweep.toml", "experiment = \"base.toml\"\n[set]\ncontrol = \"" + law +
                                    "\"\n[[vary]]\nkey = \"law.segfault_at\"\nvalues = [1000.0, 3.0]\n");
  const Outcome slurm = runJamlab(dir, "sweep " + sweepArguments(dir, "out") + " --slurm --wait --poll 1");
  EXPECT_EQ(slurm.status, 1) << slurm.stderr_text;
  const std::string job = jobId(dir / "out");
  const std::string record = "killed by signal 11 (SIGSEGV) at t = 3 s simulated, law " + law +
                             "; its log's last line: faulty_law: dereferencing a null pointer at t = 3 s";
  const std::string csv = readFile(dir / "out" / "results.csv");
  EXPECT_EQ(rowOf(csv, "1000.0,").rfind("1000.0,completed,", 0), 0u) << csv;
  const std::string row = rowOf(csv, "3.0,");
  EXPECT_EQ(row.rfind("3.0,failed,", 0), 0u) << csv;
  EXPECT_NE(row.find(",\"Slurm task " + job + "_1 FAILED"), std::string::npos) << row;
  EXPECT_NE(row.find("; the run: " + record + "\",runs/segfault_at=3.0"), std::string::npos) << row;
  EXPECT_NE(slurm.stderr_text.find("; the run: " + record + "\n"), std::string::npos) << slurm.stderr_text;
  EXPECT_NE(readFile(dir / "out" / "slurm" / (job + "_1.out"))
                .find("task 1: runs 1 to 1, 1 run here, 1 failed (segfault_at=3.0: killed by signal 11 (SIGSEGV))"),
            std::string::npos)
      << readFile(dir / "out" / "slurm" / (job + "_1.out"));
  // Collected later, the same record.
  const Outcome collected = runJamlab(dir, "sweep " + sweepArguments(dir, "out") + " --collect");
  EXPECT_EQ(collected.status, 1) << collected.stderr_text;
  EXPECT_EQ(readFile(dir / "out" / "results.csv"), csv);
}

TEST(SlurmSweep, CancelledTasksAreReportedAndResubmissionRunsOnlyWhatIsMissing) {
  ScratchDirectory dir;
  // Runs of some 10 s unloaded: a cancel lands mid-run, and task 1 still runs through the two
  // refused submissions below, which check every run's configuration first (600 laps were
  // too short on a loaded machine: task 1 had ended, and the local sweep rightly ran).
  writeSweep(dir, 3000);
  const std::string local = localResults(dir);
  const fs::path out = dir / "cut";

  // One task at a time: task 0 runs, tasks 1 and 2 wait.
  const Outcome submitted =
      runJamlab(dir, "sweep " + sweepArguments(dir, "cut") + " --slurm --runs-per-task 2 --max-running 1");
  ASSERT_EQ(submitted.status, 0) << submitted.stderr_text;
  const std::string job = jobId(out);
  const fs::path first_log = out / "logs" / "control=previous_robots=4.log";
  for (int wait = 0; wait < 1200 && !fs::exists(first_log); ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(fs::exists(first_log));
  // Task 0 mid-run, task 2 before it ever started.
  ASSERT_EQ(shell("scancel " + job + "_0 " + job + "_2"), 0);

  // A second submission, or a local sweep, while task 1 still runs: refused, nothing touched.
  const Outcome second = runJamlab(dir, "sweep " + sweepArguments(dir, "cut") + " --slurm");
  EXPECT_EQ(second.status, 2);
  EXPECT_NE(second.stderr_text.find("Slurm job " + job + " of this sweep still has"), std::string::npos)
      << second.stderr_text;
  EXPECT_EQ(std::count(second.stderr_text.begin(), second.stderr_text.end(), '\n'), 1) << second.stderr_text;
  ASSERT_EQ(shell("squeue -h -j " + job + "_1 | grep -q ."), 0) << "task 1 ended before the checks could run";
  const Outcome local_too = runJamlab(dir, "sweep " + sweepArguments(dir, "cut") + " -j 1");
  EXPECT_EQ(local_too.status, 2) << local_too.stderr_text;

  const Outcome collected = runJamlab(dir, "sweep " + sweepArguments(dir, "cut") + " --collect --wait --poll 1");
  EXPECT_EQ(collected.status, 1) << collected.stderr_text;
  const std::string cut = readFile(out / "results.csv");
  // Task 0: its first run stopped by the cancel (jamlab's SIGTERM line), its second never started.
  expectRow(cut, "previous,4,", "failed",
            "Slurm task " + job + "_0 CANCELLED; the run: jamlab: interrupted by SIGTERM; nothing written to " +
                (out / "runs" / "control=previous_robots=4").string(),
            "runs/control=previous_robots=4");
  expectRow(cut, "previous,12,", "failed", "Slurm task " + job + "_0 CANCELLED; the run: did not start",
            "runs/control=previous_robots=12");
  // Task 1 completed both its runs; task 2 was cancelled before it ran, which leaves no record in
  // Slurm without accounting (sacct would say CANCELLED).
  EXPECT_EQ(rowOf(cut, "previous,20,").rfind("previous,20,completed,", 0), 0u) << cut;
  EXPECT_EQ(rowOf(cut, "acc2,4,").rfind("acc2,4,completed,", 0), 0u) << cut;
  expectRow(cut, "acc2,12,", "failed",
            "Slurm task " + job + "_2 has no record in Slurm (cancelled before it started or ended longer ago than "
            "Slurm keeps jobs); the run: did not start",
            "runs/control=acc2_robots=12");
  EXPECT_NE(collected.stderr_text.find("run control=acc2_robots=20 failed: Slurm task " + job + "_2 has no record"),
            std::string::npos)
      << collected.stderr_text;
  expectNoPartialRunDirectories(out);
  EXPECT_FALSE(fs::exists(out / "runs" / "control=previous_robots=4.partial"));

  // The same command again: only the four missing runs, in tasks 0 and 2, and the local results.
  const Outcome resubmitted =
      runJamlab(dir, "sweep " + sweepArguments(dir, "cut") + " --slurm --runs-per-task 2 --wait --poll 1");
  ASSERT_EQ(resubmitted.status, 0) << resubmitted.stderr_text;
  EXPECT_NE(resubmitted.stderr_text.find("4 runs submitted as Slurm job"), std::string::npos) << resubmitted.stderr_text;
  EXPECT_NE(readFile(out / "slurm" / "sweep.sbatch").find("\n#SBATCH --array=0,2\n"), std::string::npos);
  EXPECT_EQ(withoutWallTime(readFile(out / "results.csv")), local);
  expectNoPartialRunDirectories(out);
}

TEST(SlurmSweep, DryRunWritesTheBatchScriptAndSubmitsNothing) {
  ScratchDirectory dir;
  writeSweep(dir, 40);
  const Outcome dry = runJamlab(dir, "sweep " + sweepArguments(dir, "dry") +
                                         " --slurm --dry-run --partition debug --time 10 --cpus-per-task 2 --mem 200M "
                                         "--runs-per-task 4 --max-running 3 --sbatch-arg=--qos=short");
  ASSERT_EQ(dry.status, 0) << dry.stderr_text;
  const fs::path script = dir / "dry" / "slurm" / "sweep.sbatch";
  EXPECT_NE(dry.stderr_text.find("batch script for 2 array tasks written to " + script.string()), std::string::npos)
      << dry.stderr_text;
  const std::string text = readFile(script);
  const std::string out = (dir / "dry").string();
  EXPECT_EQ(text.substr(0, text.find('\n')), "#!/bin/bash");
  for (const std::string& line :
       {std::string("#SBATCH --job-name=jamlab-sweep"), std::string("#SBATCH --array=0-1%3"),
        "#SBATCH --output=" + out + "/slurm/%A_%a.out", std::string("#SBATCH --cpus-per-task=2"),
        std::string("#SBATCH --partition=debug"), std::string("#SBATCH --time=10"), std::string("#SBATCH --mem=200M"),
        std::string("#SBATCH --qos=short"),
        "exec '" + std::string(JAMLAB_BINARY) + "' sweep '" + (dir / "sweep.toml").string() + "' --out '" + out +
            "' --slurm-task \"$SLURM_ARRAY_TASK_ID\" --runs-per-task 4 -j \"${SLURM_CPUS_PER_TASK:-1}\""}) {
    EXPECT_NE(text.find("\n" + line + "\n"), std::string::npos) << line << "\n" << text;
  }
  // Every #SBATCH line before the first command, as sbatch requires.
  EXPECT_LT(text.rfind("#SBATCH"), text.find("\nexport")) << text;
  EXPECT_FALSE(fs::exists(dir / "dry" / "slurm" / "job.json"));
  EXPECT_FALSE(fs::exists(dir / "dry" / "runs"));
}

TEST(SlurmSweep, AScriptSubmittedByHandIsCollected) {
  ScratchDirectory dir;
  writeSweep(dir, 40);
  const std::string local = localResults(dir);
  ASSERT_EQ(runJamlab(dir, "sweep " + sweepArguments(dir, "hand") + " --slurm --dry-run --runs-per-task 3").status, 0);
  ASSERT_EQ(shell("sbatch --quiet " + (dir / "hand" / "slurm" / "sweep.sbatch").string()), 0);
  // The tasks record their job, so --collect --wait follows it.
  for (int wait = 0; wait < 1200 && !fs::exists(dir / "hand" / "slurm" / "job.json"); ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const Outcome collected = runJamlab(dir, "sweep " + sweepArguments(dir, "hand") + " --collect --wait --poll 1");
  EXPECT_EQ(collected.status, 0) << collected.stderr_text;
  EXPECT_EQ(withoutWallTime(readFile(dir / "hand" / "results.csv")), local);
}

TEST(SlurmSweep, CollectBeforeSubmittingSaysWhatIsMissing) {
  ScratchDirectory dir;
  writeSweep(dir, 40);
  const Outcome collected = runJamlab(dir, "sweep " + sweepArguments(dir, "none") + " --collect");
  EXPECT_EQ(collected.status, 1);
  EXPECT_NE(collected.stderr_text.find("6 runs missing: not submitted to Slurm"), std::string::npos)
      << collected.stderr_text;
  expectRow(readFile(dir / "none" / "results.csv"), "acc2,20,", "missing", "not submitted to Slurm",
            "runs/control=acc2_robots=20");
}

// Without Slurm on PATH, or with no controller answering: one line, exit 2, nothing written.
TEST(SlurmSweep, NoSlurmInstalledIsOneLineAndExitTwo) {
  ScratchDirectory dir;
  writeSweep(dir, 40);
  const Outcome outcome = runJamlab(dir, "sweep " + sweepArguments(dir, "out") + " --slurm", "env PATH=/nonexistent");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_EQ(outcome.stderr_text, "jamlab: error: --slurm: sbatch is not on PATH (is Slurm installed?)\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(SlurmSweep, NoControllerReachableIsOneLineAndExitTwo) {
  ScratchDirectory dir;
  writeSweep(dir, 40);
  // The test cluster's configuration with a controller port nothing listens on.
  std::string conf = readFile(JAMLAB_SLURM_CONF);
  conf = std::regex_replace(conf, std::regex("SlurmctldPort=[0-9]+"), "SlurmctldPort=1");
  writeFile(dir / "slurm.conf", conf);
  const Outcome outcome =
      runJamlab(dir, "sweep " + sweepArguments(dir, "out") + " --slurm", "env SLURM_CONF=" + (dir / "slurm.conf").string());
  EXPECT_EQ(outcome.status, 2);
  EXPECT_EQ(outcome.stderr_text,
            "jamlab: error: --slurm: cannot read the cluster's MaxArraySize (scontrol show config): slurm_load_ctl_conf "
            "error: Unable to contact slurm controller (connect failure)\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// An array sbatch would refuse (an index at or above the cluster's MaxArraySize, Slurm's default
// 1001 on the test cluster) is refused before anything is submitted or written, naming the
// --runs-per-task that fits; with that, sbatch takes it.
TEST(SlurmSweep, AnArrayBeyondMaxArraySizeIsRefusedNamingTheRunsPerTaskThatFits) {
  ScratchDirectory dir;
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "sweep.toml", "experiment = \"base.toml\"\n[set]\noutput.trajectory = false\ncircuit.laps = 1\n"
                                "[[vary]]\nkey = \"seed\"\nfrom = 1\nto = 1002\n");
  const Outcome refused = runJamlab(dir, "sweep " + sweepArguments(dir, "out") + " --slurm");
  EXPECT_EQ(refused.status, 2);
  EXPECT_EQ(refused.stderr_text,
            "jamlab: error: --slurm: with --runs-per-task 1 the array's task indices go up to 1001, but the cluster's "
            "MaxArraySize is 1001 (indices 0 to 1000); use --runs-per-task 2 or more\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
  // Held, so that none of its tasks runs before it is cancelled.
  const Outcome taken =
      runJamlab(dir, "sweep " + sweepArguments(dir, "out") + " --slurm --runs-per-task 2 --sbatch-arg=--hold");
  ASSERT_EQ(taken.status, 0) << taken.stderr_text;
  EXPECT_NE(taken.stderr_text.find("1002 runs submitted as Slurm job"), std::string::npos) << taken.stderr_text;
  EXPECT_NE(taken.stderr_text.find("(501 array tasks"), std::string::npos) << taken.stderr_text;
  EXPECT_EQ(shell("scancel " + jobId(dir / "out")), 0);
}

// Two local sweeps into one directory: the second is refused while the first runs.
TEST(SweepLock, ASecondSweepInTheSameDirectoryIsRefused) {
  ScratchDirectory dir;
  writeSweep(dir, 600);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = (dir / "out").string();
    execl(JAMLAB_BINARY, "jamlab", "sweep", (dir / "sweep.toml").c_str(), "-j", "1", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int wait = 0; wait < 1200 && !fs::exists(dir / "out" / "logs"); ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const Outcome second = runJamlab(dir, "sweep " + sweepArguments(dir, "out") + " -j 1");
  const Outcome on_slurm = runJamlab(dir, "sweep " + sweepArguments(dir, "out") + " --slurm");
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  EXPECT_EQ(second.status, 2);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  EXPECT_EQ(second.stderr_text, fmt::format("jamlab: error: {}: another sweep is running in this directory (pid {} on "
                                            "{}); wait for it to end\n",
                                            (dir / "out").string(), pid, host));
  EXPECT_EQ(on_slurm.status, 2);
  EXPECT_NE(on_slurm.stderr_text.find("another sweep is running in this directory"), std::string::npos)
      << on_slurm.stderr_text;
}

}  // namespace
}  // namespace jamlab
