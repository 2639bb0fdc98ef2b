// Stopping `jamlab sweep`: SIGTERM to the sweep and its workers at once (as Ctrl-C in a
// terminal or a Slurm cancel deliver it, the sweep passing it on as well) stops every worker
// after its step, each saying so in its log and leaving no partial directory; a second
// signal to the sweep ends a worker stuck in a step.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "support/files.hpp"

namespace jamlab {
namespace {

namespace fs = std::filesystem;
using namespace jamlab::testing;

// Two runs, one per worker, long enough to be under way when the signal comes.
void writeInputs(const ScratchDirectory& dir, const std::string& set) {
  writeFile(dir / "base.toml", "scenario = \"circuit\"\n");
  writeFile(dir / "sweep.toml", "experiment = \"base.toml\"\n[set]\noutput.trajectory = false\ncircuit.laps = 3000\n" +
                                    set + "[[vary]]\nkey = \"circuit.robots\"\nvalues = [4, 8]\n");
}

const std::vector<std::string> kRuns{"robots=4", "robots=8"};

// `jamlab sweep` in a process group of its own, so that a signal may reach it and its workers together.
pid_t startSweep(const ScratchDirectory& dir) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const std::string out = (dir / "out").string();
    const std::string err = (dir / "sweep.err").string();
    if (!freopen(err.c_str(), "w", stderr)) _exit(127);
    execl(JAMLAB_BINARY, "jamlab", "sweep", (dir / "sweep.toml").c_str(), "-j", "2", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);  // whichever of the two runs first
  return pid;
}

// Until both runs have begun writing their directories (or a minute has passed).
bool bothRunsStarted(const ScratchDirectory& dir) {
  for (int wait = 0; wait < 3000; ++wait) {
    bool all = true;
    for (const std::string& run : kRuns) all = all && fs::exists(dir / "out" / "runs" / (run + ".partial"));
    if (all) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

int exitStatus(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string lastLineOf(const fs::path& file) {
  std::string text = readFile(file);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text.substr(text.rfind('\n') + 1);
}

// A worker got the signal twice (from the group and from its sweep): before, the second
// killed it by SIGTERM's default action, without a word and with its partial directory
// left, in about half of the tries. Three tries of two workers each.
TEST(SweepInterrupt, ASignalToTheSweepAndItsWorkersStopsEachRunSayingSo) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    ScratchDirectory dir;
    writeInputs(dir, "");
    const pid_t pid = startSweep(dir);
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(bothRunsStarted(dir)) << readFile(dir / "sweep.err");
    ASSERT_EQ(kill(-pid, SIGTERM), 0);
    EXPECT_EQ(exitStatus(pid), 130) << readFile(dir / "sweep.err");
    for (const std::string& run : kRuns) {
      EXPECT_EQ(lastLineOf(dir / "out" / "logs" / (run + ".log")),
                "jamlab: interrupted by SIGTERM; nothing written to " + (dir / "out" / "runs" / run).string())
          << "attempt " << attempt;
      EXPECT_FALSE(fs::exists(dir / "out" / "runs" / (run + ".partial"))) << run << ", attempt " << attempt;
      EXPECT_FALSE(fs::exists(dir / "out" / "runs" / run)) << run;
    }
    EXPECT_FALSE(fs::exists(dir / "out" / "results.csv"));
  }
}

// A law that never returns from decide (tests/laws/faulty_law.c): its worker never gets to
// its next step, so the first signal cannot stop it; the second, to the sweep, kills it.
TEST(SweepInterrupt, ASecondSignalEndsAWorkerStuckInAStep) {
  ScratchDirectory dir;
  writeInputs(dir, std::string("control = \"plugin:") + JAMLAB_FAULTY_LAW + "\"\nlaw.hang_at = 1.0\n");
  const pid_t pid = startSweep(dir);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(bothRunsStarted(dir)) << readFile(dir / "sweep.err");
  for (const std::string& run : kRuns) {
    const fs::path log = dir / "out" / "logs" / (run + ".log");
    for (int wait = 0; wait < 3000 && readFile(log).find("hanging") == std::string::npos; ++wait) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_NE(readFile(log).find("faulty_law: hanging at t = 1 s"), std::string::npos) << readFile(log);
  }
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, WNOHANG), 0) << "the sweep ended though its workers are stuck";
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  EXPECT_EQ(exitStatus(pid), 130) << readFile(dir / "sweep.err");
  for (const std::string& run : kRuns) {
    EXPECT_FALSE(fs::exists(dir / "out" / "runs" / (run + ".partial"))) << run;
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "results.csv"));
}

}  // namespace
}  // namespace jamlab
