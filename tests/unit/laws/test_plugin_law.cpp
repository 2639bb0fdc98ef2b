// User laws in shared libraries through the C ABI (include/jamlab/law_plugin.h): the two
// example laws' numbers hand-worked at a few states, what the loader refuses and how it says
// so, and what summary.json records of the library so that a sweep redoes a run when it
// changed. The libraries are the examples and tests/laws/test_law.c, built by CMake.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "config/experiment.hpp"
#include "config/law_contexts.hpp"
#include "laws/make_law.hpp"
#include "laws/plugin_law.hpp"
#include "output/summary.hpp"
#include "sweep/run_reuse.hpp"
#include "support/files.hpp"

namespace jamlab::laws {
namespace {

namespace fs = std::filesystem;
using jamlab::testing::ScratchDirectory;
using jamlab::testing::writeFile;

const fs::path kFollowerStopper = JAMLAB_FOLLOWER_STOPPER;
const fs::path kPiSaturation = JAMLAB_PI_SATURATION;
const fs::path kTestLaw = JAMLAB_TEST_LAW;
const fs::path kTestLawOtherAbi = JAMLAB_TEST_LAW_OTHER_ABI;
const fs::path kTestLawWithoutDestroy = JAMLAB_TEST_LAW_WITHOUT_DESTROY;

// An experiment driven by `library` with the extra TOML `rest`, loaded from dir/exp.toml.
config::Experiment pluginExperiment(const ScratchDirectory& dir, const fs::path& library, const std::string& rest = "",
                                    const std::string& robot = "speed_limit = 5.0\n") {
  writeFile(dir / "exp.toml",
            "control = \"plugin:" + library.string() + "\"\nstep_length = 1.0\n[robot]\n" + robot + rest);
  return config::loadExperiment(dir / "exp.toml");
}

std::string inputError(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "no InputError";
}

// Observations of vehicles given as {speed, gap, leader speed}; leader k+1 where there is a gap.
control::Observations observe(double time, const std::vector<std::array<double, 3>>& vehicles) {
  control::Observations o;
  o.resize(static_cast<Eigen::Index>(vehicles.size()));
  o.time = time;
  o.step_length = 1.0;
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    o.speed[i] = vehicles[k][0];
    o.gap[i] = vehicles[k][1];
    o.leader_speed[i] = vehicles[k][2];
    o.leader[i] = std::isinf(vehicles[k][1]) ? -1 : static_cast<int>(k + 1);
    o.destination[i] = control::kNoDestination;
  }
  return o;
}

control::Decisions decide(control::SpeedLaw& law, const control::Observations& o) {
  control::Decisions d;
  control::decideWith(law, o, d);
  return d;
}

constexpr double kInf = control::kNoLeader;

TEST(FollowerStopperPlugin, CommandsTheFourRegionsAsHandWorked) {
  ScratchDirectory dir;
  const auto experiment = pluginExperiment(dir, kFollowerStopper, "[law]\nv_des = 4.0\n");
  const auto law = makeLaw(experiment.law, config::lawContext(experiment));
  // Δv⁻ = 0: Δx_1 = 4.5, Δx_2 = 5.25, Δx_3 = 6 m; U = 4, v = min(v_lead, U) = 3.
  // Vehicle 4: v_own 6, v_lead 4, Δv⁻ = −2: Δx_1 = 4.5 + 4/3, Δx_2 = 5.25 + 2 = 7.25, Δx_3 = 6 + 4 = 10.
  const auto d = decide(*law, observe(0.0, {{3.0, kInf, 0.0},
                                            {3.0, 4.0, 3.0},     // below Δx_1: 0
                                            {3.0, 5.0, 3.0},     // 3 (5 − 4.5)/0.75
                                            {3.0, 5.5, 3.0},     // 3 + (4 − 3)(5.5 − 5.25)/0.75
                                            {6.0, 7.0, 4.0},     // 4 (7 − 35/6)/(7.25 − 35/6) = 56/17
                                            {6.0, 20.0, 4.0}}));  // beyond Δx_3 = 10: U
  EXPECT_DOUBLE_EQ(d.command[0], 4.0);
  EXPECT_DOUBLE_EQ(d.command[1], 0.0);
  EXPECT_DOUBLE_EQ(d.command[2], 2.0);
  EXPECT_DOUBLE_EQ(d.command[3], 10.0 / 3.0);
  EXPECT_DOUBLE_EQ(d.command[4], 56.0 / 17.0);
  EXPECT_DOUBLE_EQ(d.command[5], 4.0);
  EXPECT_EQ(d.mode[0], 0);  // shows nothing it did not set
  EXPECT_EQ(d.damper[0], -1);
}

TEST(FollowerStopperPlugin, NeverCommandsMoreThanTheSpeedLimit) {
  ScratchDirectory dir;
  // v_des at its default, 15 m/s, above the 2.1 m/s robots' limit.
  const auto experiment = pluginExperiment(dir, kFollowerStopper, "", "speed_limit = 2.1\n");
  const auto law = makeLaw(experiment.law, config::lawContext(experiment));
  const auto d = decide(*law, observe(0.0, {{2.1, kInf, 0.0}, {2.0, 5.9, 2.1}}));
  EXPECT_DOUBLE_EQ(d.command[0], 2.1);
  EXPECT_DOUBLE_EQ(d.command[1], 2.1);  // region 3 from v = min(2.1, U) = U holds U
}

TEST(FollowerStopperPlugin, ReachesItsCommandAtMostAtMaxAccel) {
  ScratchDirectory dir;
  const auto experiment = pluginExperiment(dir, kFollowerStopper, "[law]\nv_des = 4.0\nmax_accel = 0.5\n");
  const auto law = makeLaw(experiment.law, config::lawContext(experiment));
  // Free road: U = 4, cut to 1 + 0.5 · 1 s; braking (gap below Δx_1) is not limited.
  const auto d = decide(*law, observe(0.0, {{1.0, kInf, 0.0}, {5.0, 4.0, 5.0}}));
  EXPECT_DOUBLE_EQ(d.command[0], 1.5);
  EXPECT_DOUBLE_EQ(d.command[1], 0.0);
}

TEST(FollowerStopperPlugin, DeclaresThePapersParameters) {
  ScratchDirectory dir;
  const auto experiment = pluginExperiment(dir, kFollowerStopper);
  const PluginLaw law(experiment.law, config::lawContext(experiment));
  std::vector<std::string> names;
  for (const auto& p : law.declaredParameters()) names.emplace_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"v_des", "dx1_0", "dx2_0", "dx3_0", "d1", "d2", "d3", "max_accel"}));
  EXPECT_DOUBLE_EQ(law.declaredParameters()[1].default_value, 4.5);
  EXPECT_DOUBLE_EQ(law.declaredParameters()[6].default_value, 0.5);
}

TEST(PiSaturationPlugin, BlendsAsHandWorkedOverTwoSteps) {
  ScratchDirectory dir;
  const auto experiment = pluginExperiment(dir, kPiSaturation);
  const auto law = makeLaw(experiment.law, config::lawContext(experiment));
  // Step 1, v_cmd,0 = 0. Vehicle 0, no leader: U = 2, v_target = 3, α = 1, β = 1/2: 1.5.
  // Vehicle 1: Δx = 10, U = 2, v_target = 2 + 3/23; Δv = 1, Δx_s = 4, α = 1: v_target / 2.
  // Vehicle 2: Δx = 5, U = 2 = v_target; Δv = −1, Δx_s = 4, α = 1/2, β = 3/4: 3/4 (1 + 1/2).
  auto d = decide(*law, observe(0.0, {{2.0, kInf, 0.0}, {2.0, 10.0, 3.0}, {2.0, 5.0, 1.0}}));
  EXPECT_DOUBLE_EQ(d.command[0], 1.5);
  EXPECT_DOUBLE_EQ(d.command[1], (2.0 + 3.0 / 23.0) / 2.0);
  EXPECT_DOUBLE_EQ(d.command[2], 1.125);
  // Step 2. Vehicle 0: U = (2 + 4)/2 = 3, v_target = 4: 4/2 + 1.5/2 = 2.75.
  // Vehicle 2: U = (2 + 1)/2 = 1.5 = v_target, Δv = 0, α = 1/2, β = 3/4: 3/4 (0.75 + 0.5) + 1.125/4.
  d = decide(*law, observe(1.0, {{4.0, kInf, 0.0}, {2.0, 10.0, 3.0}, {1.0, 5.0, 1.0}}));
  EXPECT_DOUBLE_EQ(d.command[0], 2.75);
  EXPECT_DOUBLE_EQ(d.command[2], 1.21875);
}

TEST(PiSaturationPlugin, AveragesOverItsWindowOnly) {
  ScratchDirectory dir;
  const auto speeds = {2.0, 4.0, 6.0};
  // window = 2 s at Δt = 1 s: step 3's U = (4 + 6)/2 = 5, v_target = 6: 6/2 + 2.75/2 = 4.375.
  // The default 38 s window: U = 4, v_target = 5: 5/2 + 2.75/2 = 3.875.
  for (const auto& [window, expected] : {std::pair{"[law]\nwindow = 2.0\n", 4.375}, std::pair{"", 3.875}}) {
    const auto experiment = pluginExperiment(dir, kPiSaturation, window);
    const auto law = makeLaw(experiment.law, config::lawContext(experiment));
    double command = 0.0;
    double time = 0.0;
    for (double speed : speeds) command = decide(*law, observe(time++, {{speed, kInf, 0.0}})).command[0];
    EXPECT_DOUBLE_EQ(command, expected) << window;
  }
}

TEST(PiSaturationPlugin, CapsItsCommandAtTheSpeedLimit) {
  ScratchDirectory dir;
  const auto experiment = pluginExperiment(dir, kPiSaturation, "", "speed_limit = 2.1\n");
  const auto law = makeLaw(experiment.law, config::lawContext(experiment));
  double command = 0.0;
  for (int step = 0; step < 50; ++step) {
    command = decide(*law, observe(step, {{2.1, kInf, 0.0}})).command[0];
    ASSERT_LE(command, 2.1);
  }
  EXPECT_DOUBLE_EQ(command, 2.1);  // U + v_catch = 3.1 is cut to the limit
}

TEST(PiSaturationPlugin, SendsItsCommandAtMostAtMaxAccelButKeepsItsOwnState) {
  ScratchDirectory dir;
  const auto experiment = pluginExperiment(dir, kPiSaturation, "[law]\nmax_accel = 0.2\n");
  const auto law = makeLaw(experiment.law, config::lawContext(experiment));
  // No leader (α = 1, β = 1/2). Step 1, own 0: v_cmd = 1/2, sent min(1/2, 0 + 0.2).
  // Step 2, own 0.2: U = 0.1, v_cmd = 1.1/2 + 1/4 = 0.8, sent 0.2 + 0.2.
  // Step 3, own 5: U = 5.2/3, v_cmd = (5.2/3 + 1)/2 + 0.8/2 = 5.3/3, from the uncut 0.8.
  const double own[] = {0.0, 0.2, 5.0};
  const double sent[] = {0.2, 0.4, 5.3 / 3.0};
  for (int step = 0; step < 3; ++step) {
    EXPECT_DOUBLE_EQ(decide(*law, observe(step, {{own[step], kInf, 0.0}})).command[0], sent[step]) << step;
  }
}

TEST(PiSaturationPlugin, AChangedNumberOfVehiclesFailsTheRunNamingTheLibrary) {
  ScratchDirectory dir;
  const auto experiment = pluginExperiment(dir, kPiSaturation);
  const auto law = makeLaw(experiment.law, config::lawContext(experiment));
  decide(*law, observe(0.0, {{1.0, kInf, 0.0}, {1.0, kInf, 0.0}}));
  try {
    decide(*law, observe(1.0, {{1.0, kInf, 0.0}}));
    FAIL() << "no SimulationError";
  } catch (const SimulationError& error) {
    EXPECT_EQ(std::string(error.what()), "plugin " + kPiSaturation.string() +
                                             ": decide failed at t = 1 s: drives 1 vehicles, 2 before: its state is "
                                             "per vehicle");
  }
}

TEST(PluginLaw, HandsTheLawItsParametersAndObservationsAndTakesBackAllFourOutputs) {
  ScratchDirectory dir;
  const auto experiment = pluginExperiment(dir, kTestLaw, "[law]\nspeed = 1.25\n");
  const auto law = makeLaw(experiment.law, config::lawContext(experiment));
  EXPECT_EQ(law->name(), "plugin:" + kTestLaw.string());
  const auto d = decide(*law, observe(7.0, {{1.0, 3.0, 1.0}, {1.0, kInf, 0.0}}));
  EXPECT_DOUBLE_EQ(d.command[0], 1.25);
  EXPECT_DOUBLE_EQ(d.command[1], 1.25);
  EXPECT_EQ(d.mode[0], 1);  // the leader's index
  EXPECT_EQ(d.mode[1], -1);
  EXPECT_EQ(d.damper[1], 1);
  EXPECT_DOUBLE_EQ(d.stickiness[0], 7.0);  // the step's time
}

TEST(PluginLaw, EachRunGetsItsOwnInstance) {
  ScratchDirectory dir;
  const auto slow = pluginExperiment(dir, kTestLaw, "[law]\nspeed = 0.5\n");
  const auto slow_law = makeLaw(slow.law, config::lawContext(slow));
  const auto fast = pluginExperiment(dir, kTestLaw, "[law]\nspeed = 2.0\n");
  const auto fast_law = makeLaw(fast.law, config::lawContext(fast));
  EXPECT_DOUBLE_EQ(decide(*slow_law, observe(0.0, {{0.0, kInf, 0.0}})).command[0], 0.5);
  EXPECT_DOUBLE_EQ(decide(*fast_law, observe(0.0, {{0.0, kInf, 0.0}})).command[0], 2.0);
}

TEST(PluginLaw, ADecideErrorFailsTheRunWithTheLawsMessage) {
  ScratchDirectory dir;
  const auto experiment = pluginExperiment(dir, kTestLaw, "[law]\nfail_at = 3.0\n");
  const auto law = makeLaw(experiment.law, config::lawContext(experiment));
  decide(*law, observe(2.0, {{1.0, kInf, 0.0}}));
  try {
    decide(*law, observe(3.0, {{1.0, kInf, 0.0}}));
    FAIL() << "no SimulationError";
  } catch (const SimulationError& error) {
    EXPECT_EQ(std::string(error.what()),
              "plugin " + kTestLaw.string() + ": decide failed at t = 3 s: asked to fail from t = 3 s");
  }
}

TEST(PluginLaw, ANegativeCommandIsCaughtLikeAnyLaws) {
  ScratchDirectory dir;
  const auto experiment = pluginExperiment(dir, kTestLaw, "[law]\nspeed = -1.0\n");
  const auto law = makeLaw(experiment.law, config::lawContext(experiment));
  EXPECT_THROW(decide(*law, observe(0.0, {{1.0, kInf, 0.0}})), SimulationError);
}

TEST(PluginLaw, ResolvesTheLibraryAgainstTheExperimentsDirectory) {
  ScratchDirectory dir;
  fs::create_directories(dir / "laws");
  fs::copy_file(kTestLaw, dir / "laws" / "mine.so");
  writeFile(dir / "exp.toml", "control = \"plugin:laws/mine.so\"\n");
  const auto experiment = config::loadExperiment(dir / "exp.toml");
  EXPECT_EQ(experiment.run.control.library, fs::absolute(dir / "laws" / "mine.so").lexically_normal());
  EXPECT_NO_THROW(makeLaw(experiment.law, config::lawContext(experiment)));
}

TEST(PluginLaw, EveryRefusalIsOneLineNamingTheLibrary) {
  ScratchDirectory dir;
  const std::string file = (dir / "exp.toml").string();
  const std::string missing = fs::absolute(dir / "missing.so").lexically_normal().string();
  EXPECT_EQ(inputError([&] { pluginExperiment(dir, dir / "missing.so"); }),
            file + ": control: plugin " + missing + ": no such law library (build it first: docs/laws.md)");

  writeFile(dir / "not_a_library.so", "hello\n");
  const std::string text_file = (dir / "not_a_library.so").string();
  const auto not_loadable = pluginExperiment(dir, dir / "not_a_library.so");
  const std::string refused = inputError([&] { makeLaw(not_loadable.law, config::lawContext(not_loadable)); });
  EXPECT_EQ(refused.rfind("plugin " + text_file + ": cannot load the library: " + text_file, 0), 0u) << refused;

  const auto without_destroy = pluginExperiment(dir, kTestLawWithoutDestroy);
  EXPECT_EQ(inputError([&] { makeLaw(without_destroy.law, config::lawContext(without_destroy)); }),
            "plugin " + kTestLawWithoutDestroy.string() +
                ": the library exports no jamlab_law_destroy() (include/jamlab/law_plugin.h)");

  const auto other_abi = pluginExperiment(dir, kTestLawOtherAbi);
  EXPECT_EQ(inputError([&] { makeLaw(other_abi.law, config::lawContext(other_abi)); }),
            "plugin " + kTestLawOtherAbi.string() +
                ": the library was built for law ABI version 99, this jamlab speaks version 1 (rebuild it against "
                "this jamlab's include/jamlab/law_plugin.h)");

  const auto create_fails = pluginExperiment(dir, kTestLaw, "[law]\nfail_create = 2\n");
  EXPECT_EQ(inputError([&] { makeLaw(create_fails.law, config::lawContext(create_fails)); }),
            "plugin " + kTestLaw.string() + ": create failed: asked to fail (fail_create = 2)");

  const auto unknown = pluginExperiment(dir, kTestLaw, "[law]\nspeeed = 2\n");
  EXPECT_EQ(inputError([&] { makeLaw(unknown.law, config::lawContext(unknown)); }),
            file + ": law.speeed: plugin " + kTestLaw.string() +
                " declares no parameter 'speeed' (it declares: speed, fail_create, fail_at)");

  EXPECT_EQ(inputError([&] { pluginExperiment(dir, kTestLaw, "[law]\nspeed = \"fast\"\n"); }),
            file + ": law.speed: expected a number, got a string (a parameter of plugin:" + kTestLaw.string() + ")");

  EXPECT_EQ(inputError([&] { pluginExperiment(dir, ""); }),
            file + ": control: plugin: names no library (plugin:<file>, e.g. plugin:laws/follower_stopper.so)");
}

TEST(PluginLaw, ALibraryChangedAfterTheExperimentWasLoadedIsRefused) {
  ScratchDirectory dir;
  fs::copy_file(kTestLaw, dir / "law.so");
  const auto experiment = pluginExperiment(dir, dir / "law.so");
  std::ofstream(dir / "law.so", std::ios::app) << "appended";
  EXPECT_EQ(inputError([&] { makeLaw(experiment.law, config::lawContext(experiment)); }),
            "plugin " + (dir / "law.so").string() +
                ": the library changed since the experiment was loaded (rebuilt during the run?); run again");
}

TEST(PluginLaw, TheSummaryRecordsTheLibrarySoAChangedOneIsRedone) {
  ScratchDirectory dir;
  fs::copy_file(kTestLaw, dir / "law.so");
  const auto before = pluginExperiment(dir, dir / "law.so", "[law]\nspeed = 1.5\nfail_at = inf\n");
  const auto configuration = config::resolvedConfiguration(before);
  EXPECT_EQ(configuration["control"], "plugin:" + (dir / "law.so").string());
  EXPECT_EQ(configuration["law"]["speed"], 1.5);
  EXPECT_EQ(configuration["law"]["fail_at"], "inf");  // as every infinite value, not JSON's null
  EXPECT_EQ(configuration["law_library"]["path"], (dir / "law.so").string());
  const std::string sha256 = configuration["law_library"]["sha256"];
  EXPECT_EQ(sha256.size(), 64u);
  EXPECT_EQ(sha256, config::resolvedConfiguration(before)["law_library"]["sha256"]);

  // A finished run of `before`, as summary.json holds it.
  const sweep::RunIdentity identity{nlohmann::json::parse(configuration.dump()), "0.1.0", "build", "sumo"};
  fs::create_directories(dir / "run");
  output::writeSummary(dir / "run", {identity.jamlab_version, identity.jamlab_build, identity.sumo_version, "libsumo",
                                     "", 1, nlohmann::ordered_json(identity.configuration), {{"status", "completed"}}});
  EXPECT_TRUE(sweep::mayReuse(dir / "run", identity).reuse);

  fs::copy_file(kFollowerStopper, dir / "law.so", fs::copy_options::overwrite_existing);  // rebuilt
  const auto after = pluginExperiment(dir, dir / "law.so", "[law]\nspeed = 1.5\nfail_at = inf\n");
  sweep::RunIdentity now = identity;
  now.configuration = nlohmann::json::parse(config::resolvedConfiguration(after).dump());
  const auto verdict = sweep::mayReuse(dir / "run", now);
  EXPECT_FALSE(verdict.reuse);
  EXPECT_EQ(verdict.reason, "configuration changed: law_library.sha256");
}

}  // namespace
}  // namespace jamlab::laws
