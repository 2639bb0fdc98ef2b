// Faults during a run: SUMO failing mid-run, max_time, collisions, and SIGINT / SIGTERM.
// A failed run keeps its directory with summary.json saying why and exits 1; an
// interrupted one leaves nothing (an earlier run at the same path survives) and exits
// 128 + the signal's number.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <libsumo/libsumo.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <thread>

#include "app/run_experiment.hpp"
#include "support/jamlab_binary.hpp"
#include "support/summary.hpp"
#include "config/experiment.hpp"

extern char** environ;

namespace jamlab {
namespace {

namespace fs = std::filesystem;
using namespace jamlab::testing;

nlohmann::json summaryResults(const fs::path& run) {
  return readRunSummary(run)["results"];
}

std::string lastLine(const std::string& text) {
  EXPECT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const auto start = text.rfind('\n', text.size() - 2);
  return text.substr(start + 1, text.size() - start - 2);
}

TEST(Faults, MaxTimeFailsTheRunButKeepsItsDirectory) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "max_time = 50.0\n[circuit]\nrobots = 20\nlaps = 3\n");
  const auto out = dir / "run";
  const Outcome o = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + out.string());
  EXPECT_EQ(o.status, 1);
  EXPECT_EQ(o.stderr_text, "jamlab: run failed: max_time = 50 s reached with a robot still short of its 3 laps (see " +
                               (out / "summary.json").string() + ")\n");
  EXPECT_FALSE(fs::exists(dir / "run.partial"));
  const auto results = summaryResults(out);
  EXPECT_EQ(results["status"], "failed");
  EXPECT_EQ(results["error"], "max_time = 50 s reached with a robot still short of its 3 laps");
  EXPECT_EQ(results["steps"], 50);
  // The trajectory ends on the last complete step: robot 19 at t = 50 s.
  EXPECT_EQ(lastLine(readFile(out / "trajectories.csv")).rfind("50.00,19,", 0), 0u);
}

// A plugin that throws a C++ exception out through the C ABI fails the run as any law error
// does: the message names the library and the time, and the run directory replaces an
// earlier completed run at --out with summary.json saying failed.
TEST(Faults, AnExceptionThrownAcrossThePluginAbiIsAFailedRun) {
  ScratchDirectory dir;
  const std::string law = JAMLAB_THROWING_LAW;
  writeFile(dir / "exp.toml", "control = \"plugin:" + law + "\"\n[circuit]\nrobots = 4\nlaps = 1\n");
  const auto out = dir / "run";
  const std::string run = "run " + (dir / "exp.toml").string() + " --out " + out.string();
  ASSERT_EQ(runJamlab(dir, run + " --set law.throw_at=1e9").status, 0);
  ASSERT_EQ(summaryResults(out)["status"], "completed");

  const Outcome o = runJamlab(dir, run);
  EXPECT_EQ(o.status, 1);
  const std::string error = "plugin " + law +
                            ": decide threw a C++ exception at t = 3 s (a law must return JAMLAB_LAW_ERROR with a "
                            "message instead; docs/laws.md): deliberate exception";
  EXPECT_EQ(o.stderr_text, "jamlab: run failed: " + error + " (see " + (out / "summary.json").string() + ")\n");
  const auto results = summaryResults(out);
  EXPECT_EQ(results["status"], "failed");
  EXPECT_EQ(results["error"], error);
}

// At 5 s steps the law's stopping distance is judged too late: robots run into each other.
TEST(Faults, CollisionsFailTheRunUnlessAllowed) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "step_length = 5.0\n[circuit]\nrobots = 20\nlaps = 3\n");
  const std::string run = "run " + (dir / "exp.toml").string() + " --out ";

  const Outcome refused = runJamlab(dir, run + (dir / "refused").string());
  EXPECT_EQ(refused.status, 1);
  const auto failed = summaryResults(dir / "refused");
  EXPECT_EQ(failed["status"], "failed");
  const long long collisions = failed["collisions"];
  EXPECT_GT(collisions, 0);
  EXPECT_EQ(failed["error"], std::to_string(collisions) + " collisions, and allow_collisions is false");
  EXPECT_EQ(refused.stderr_text, "jamlab: run failed: " + failed["error"].get<std::string>() + " (see " +
                                     (dir / "refused" / "summary.json").string() + ")\n");

  const Outcome allowed = runJamlab(dir, run + (dir / "allowed").string() + " --set allow_collisions=true");
  EXPECT_EQ(allowed.status, 0) << allowed.stderr_text;
  const auto completed = summaryResults(dir / "allowed");
  EXPECT_EQ(completed["status"], "completed");
  EXPECT_FALSE(completed.contains("error"));
  EXPECT_EQ(completed["collisions"], collisions);
}

// A robot vanishing from SUMO mid-run (here removed through libsumo between two steps):
// SUMO's error becomes a failed run with its message, not a crash.
TEST(Faults, SumoErrorMidRunBecomesAFailedRun) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "[circuit]\nrobots = 6\nlaps = 3\n");
  const config::Experiment experiment = config::loadExperiment(dir / "exp.toml");
  int steps = 0;
  const app::RunOutcome outcome = app::runExperiment(experiment, dir / "run", [&] {
    if (++steps == 10) libsumo::Vehicle::remove("r3");
    return false;
  });
  ASSERT_EQ(outcome.status, app::RunStatus::failed);
  EXPECT_EQ(outcome.error.rfind("SUMO failed to ", 0), 0u) << outcome.error;
  EXPECT_NE(outcome.error.find("'r3'"), std::string::npos) << outcome.error;
  EXPECT_EQ(outcome.directory, dir / "run");
  EXPECT_FALSE(fs::exists(dir / "run.partial"));
  const auto results = summaryResults(dir / "run");
  EXPECT_EQ(results["status"], "failed");
  EXPECT_EQ(results["error"], outcome.error);
  EXPECT_EQ(results["steps"].get<long long>(), outcome.results["steps"].get<long long>());
  EXPECT_GE(outcome.results["steps"].get<long long>(), 10);
  EXPECT_LT(outcome.results["steps"].get<long long>(), 20);
}

// Starts `jamlab run` as a child process whose output goes to files in `dir`.
pid_t spawnJamlab(const ScratchDirectory& dir, const std::vector<std::string>& arguments) {
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, (dir / "stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, (dir / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> words{JAMLAB_BINARY};
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, JAMLAB_BINARY, &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  EXPECT_EQ(error, 0);
  return pid;
}

struct Interruption {
  int signal;
  const char* name;
  bool earlier_run;  // a completed run already sits at --out
};

void PrintTo(const Interruption& i, std::ostream* out) { *out << i.name; }

class Interrupted : public ::testing::TestWithParam<Interruption> {};

// 5000 laps take far longer than the test waits; the trajectory (first 1000 s only)
// appearing in the partial directory shows the run is under way.
TEST_P(Interrupted, ClosesSumoAndLeavesNoPartialFiles) {
  const Interruption& interruption = GetParam();
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "[circuit]\nrobots = 20\nlaps = 5000\n[output]\ntrajectory_until = 1000.0\n");
  const auto out = dir / "run";
  if (interruption.earlier_run) {
    fs::create_directory(out);
    writeFile(out / "summary.json", "{\"earlier\": true}\n");
  }
  const pid_t pid = spawnJamlab(dir, {"run", (dir / "exp.toml").string(), "--out", out.string()});
  ASSERT_GT(pid, 0);
  int raw = 0;
  while (!fs::exists(dir / "run.partial" / "trajectories.csv")) {
    ASSERT_EQ(waitpid(pid, &raw, WNOHANG), 0) << "jamlab ended before its run got under way: " << readFile(dir / "stderr");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(pid, interruption.signal), 0);
  ASSERT_EQ(waitpid(pid, &raw, 0), pid);

  ASSERT_TRUE(WIFEXITED(raw)) << "ended by signal " << WTERMSIG(raw);
  EXPECT_EQ(WEXITSTATUS(raw), 128 + interruption.signal);
  EXPECT_EQ(readFile(dir / "stderr"),
            std::string("jamlab: interrupted by ") + interruption.name + "; nothing written to " + out.string() + "\n");
  EXPECT_EQ(readFile(dir / "stdout"), "");
  EXPECT_FALSE(fs::exists(dir / "run.partial"));
  if (interruption.earlier_run) {
    EXPECT_EQ(readFile(out / "summary.json"), "{\"earlier\": true}\n");
  } else {
    EXPECT_FALSE(fs::exists(out));
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupted,
                         ::testing::Values(Interruption{SIGTERM, "SIGTERM", false}, Interruption{SIGINT, "SIGINT", true}),
                         [](const ::testing::TestParamInfo<Interruption>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace jamlab
