// `jamlab run --gui`: the same run in sumo-gui through libtraci. Without a display it is a
// one-line error; on a virtual display (Xvfb, installed by scripts/setup) it must give the
// very bytes the in-process libsumo run gives, for the circuit and for the plant.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "support/jamlab_binary.hpp"
#include "support/summary.hpp"

extern char** environ;

namespace jamlab {
namespace {

namespace fs = std::filesystem;
using namespace jamlab::testing;

std::string experiment(const char* name) { return std::string(JAMLAB_SOURCE_DIR) + "/experiments/" + name; }

// An X server of its own for each test, on a display number Xvfb picks itself and reports
// (-displayfd), so tests running at once never race for one.
class LiveViewOnXvfb : public ::testing::Test {
 protected:
  void SetUp() override {
    int report[2];
    ASSERT_EQ(pipe(report), 0);
    const std::string fd = std::to_string(report[1]);
    const char* argv[] = {"Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1024x768x24", "-nolisten", "tcp", nullptr};
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addclose(&files, report[0]);
    posix_spawn_file_actions_addopen(&files, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    const int spawned = posix_spawnp(&server_, "Xvfb", &files, nullptr, const_cast<char**>(argv), environ);
    posix_spawn_file_actions_destroy(&files);
    close(report[1]);
    ASSERT_EQ(spawned, 0) << "cannot start Xvfb (scripts/setup installs the package xvfb)";
    std::string number;
    char c = 0;
    while (read(report[0], &c, 1) == 1 && c != '\n') number += c;
    close(report[0]);
    ASSERT_FALSE(number.empty()) << "Xvfb reported no display";
    launcher_ = "env DISPLAY=:" + number;
  }

  void TearDown() override {
    if (server_ <= 0) return;
    kill(server_, SIGTERM);
    waitpid(server_, nullptr, 0);
  }

  const std::string& launcher() const { return launcher_; }

 private:
  pid_t server_ = -1;
  std::string launcher_;
};

TEST(LiveView, WithoutADisplayIsAOneLineInputError) {
  ScratchDirectory dir;
  const fs::path out = dir / "run";
  const Outcome o = runJamlab(dir, "run " + experiment("circuit-acc1-20.toml") + " --gui --out " + out.string(),
                              "env -u DISPLAY");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text,
            "jamlab: error: --gui needs a display and DISPLAY is not set (run without --gui, or under xvfb-run)\n");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "run.partial"));
}

TEST(LiveView, GuiOptionsAreCheckedBeforeAnything) {
  ScratchDirectory dir;
  const std::string run = "run " + experiment("circuit-acc1-20.toml") + " --out " + (dir / "run").string();
  Outcome o = runJamlab(dir, run + " --gui-delay 5");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text, "jamlab: error: --gui-delay requires --gui\n");
  o = runJamlab(dir, run + " --gui --gui-delay -5");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text, "jamlab: error: --gui-delay: Value -5 not in range 0 to 60000\n");
  EXPECT_FALSE(fs::exists(dir / "run"));
}

TEST(LiveView, ADisplayNobodyServesFailsTheRunWithSumoGuisReason) {
  ScratchDirectory dir;
  const fs::path out = dir / "run";
  const Outcome o = runJamlab(
      dir, "run " + experiment("circuit-acc1-20.toml") + " --set circuit.laps=1 --gui --out " + out.string(),
      "env DISPLAY=:97531");
  EXPECT_EQ(o.status, 1) << o.stderr_text;
  EXPECT_EQ(std::count(o.stderr_text.begin(), o.stderr_text.end(), '\n'), 1) << o.stderr_text;
  // sumo-gui's own last words say why it stopped; they are kept in sumo-gui.out too.
  EXPECT_NE(o.stderr_text.find("sumo-gui stopped (exit status 1) before jamlab could connect: "
                               "FXApp::openDisplay: unable to open display :97531"),
            std::string::npos)
      << o.stderr_text;
  // A run that fails before its first step still leaves its summary: the error, no results.
  const auto results = readRunSummary(out)["results"];
  EXPECT_EQ(results["status"], "failed");
  EXPECT_EQ("jamlab: run failed: " + results["error"].get<std::string>() + " (see " + (out / "summary.json").string() +
                ")\n",
            o.stderr_text);
  EXPECT_FALSE(results.contains("circulating_time"));
  EXPECT_NE(readFile(out / "sumo-gui.out").find("unable to open display"), std::string::npos);
}

// Runs `experiment_file` in-process and in sumo-gui on `launcher`'s display; every named
// output must be equal.
void expectSameRunInSumoGui(const std::string& launcher, const std::string& experiment_file,
                            const std::string& overrides, const std::vector<std::string>& outputs) {
  ScratchDirectory dir;
  const std::string run = "run " + experiment_file + " " + overrides + " --out ";
  const Outcome in_process = runJamlab(dir, run + (dir / "in-process").string());
  ASSERT_EQ(in_process.status, 0) << in_process.stderr_text;
  const Outcome live = runJamlab(dir, run + (dir / "live").string() + " --gui --gui-delay 0", launcher);
  ASSERT_EQ(live.status, 0) << live.stderr_text;

  for (const std::string& name : outputs) {
    EXPECT_EQ(readFile(dir / "in-process" / name), readFile(dir / "live" / name)) << name;
  }
  // The view settings (robots coloured by speed) are written, and sumo-gui reported no error.
  EXPECT_NE(readFile(dir / "live" / "sumo-gui.view.xml").find("<colorScheme name=\"by speed\""), std::string::npos);
  EXPECT_EQ(readFile(dir / "live" / "sumo-gui.out").find("Error"), std::string::npos)
      << readFile(dir / "live" / "sumo-gui.out");
  const auto summary = readRunSummary(dir / "live");
  EXPECT_EQ(summary["sumo_library"], "libtraci/sumo-gui");
  EXPECT_EQ(summary["results"]["status"], "completed");
  EXPECT_EQ(summary["results"]["collisions"], 0);
  EXPECT_EQ(readRunSummary(dir / "in-process")["sumo_library"], "libsumo");
}

TEST_F(LiveViewOnXvfb, CircuitInSumoGuiGivesTheInProcessTrajectory) {
  expectSameRunInSumoGui(launcher(), experiment("circuit-acc1-20.toml"), "--set circuit.laps=2", {"trajectories.csv"});
}

TEST_F(LiveViewOnXvfb, PlantInSumoGuiGivesTheInProcessTrajectoryAndTasks) {
  expectSameRunInSumoGui(launcher(), experiment("plant-acc1-10.toml"), "--set plant.products=10",
                         {"trajectories.csv", "tasks.csv"});
}

// SUMO's own model with driver imperfection: the same seed draws the same randomness in
// sumo-gui as in-process.
TEST_F(LiveViewOnXvfb, SugiyamaKraussInSumoGuiGivesTheInProcessTrajectory) {
  expectSameRunInSumoGui(launcher(), experiment("sugiyama-ring.toml"), "--set circuit.laps=3", {"trajectories.csv"});
}

// A collision is still seen through libtraci (counted as robots involved, not collisions).
TEST_F(LiveViewOnXvfb, CollisionsAreCountedInSumoGuiToo) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "step_length = 5.0\n[circuit]\nrobots = 20\nlaps = 3\n");
  const Outcome o = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --gui --gui-delay 0 --out " +
                                       (dir / "run").string(), launcher());
  EXPECT_EQ(o.status, 1) << o.stderr_text;
  const auto results = readRunSummary(dir / "run")["results"];
  EXPECT_GT(results["collisions"].get<long long>(), 0);
}

// Ctrl-C while jamlab waits on sumo-gui's socket: the step finishes, and the run ends as
// interrupted (SUMO closed, nothing written), not as a failed read.
TEST_F(LiveViewOnXvfb, InterruptClosesSumoGuiAndLeavesNothing) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", "[circuit]\nrobots = 20\nlaps = 5000\n[output]\ntrajectory_until = 1000.0\n");
  const fs::path out = dir / "run";
  // The inner shell writes its pid and becomes jamlab, so the signal reaches jamlab alone.
  const std::string jamlab = "sh -c 'echo $$ > " + (dir / "pid").string() + "; exec " + JAMLAB_BINARY + " run " +
                             (dir / "exp.toml").string() + " --gui --gui-delay 50 --out " + out.string() + "'";
  const std::string command = launcher() + " " + jamlab + " > " + (dir / "stdout").string() + " 2> " +
                              (dir / "stderr").string();
  const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
  pid_t launcher = 0;
  ASSERT_EQ(posix_spawn(&launcher, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  int raw = 0;
  while (!fs::exists(dir / "run.partial" / "trajectories.csv")) {
    ASSERT_EQ(waitpid(launcher, &raw, WNOHANG), 0) << "jamlab ended before its run got under way: "
                                                   << readFile(dir / "stderr");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(std::stoi(readFile(dir / "pid")), SIGINT), 0);
  ASSERT_EQ(waitpid(launcher, &raw, 0), launcher);

  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 128 + SIGINT) << readFile(dir / "stderr");
  EXPECT_EQ(readFile(dir / "stderr"), "jamlab: interrupted by SIGINT; nothing written to " + out.string() + "\n");
  EXPECT_FALSE(fs::exists(dir / "run.partial"));
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace jamlab
