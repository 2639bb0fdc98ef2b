// `jamlab analyze` on a real run's trajectory, and the jam metrics in a circuit summary.

#include <gtest/gtest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>

#include "support/jamlab_binary.hpp"
#include "support/summary.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;

int jamlab(const ScratchDirectory& dir, const std::string& arguments) {
  return jamlab::testing::runJamlab(dir, arguments).status;
}

TEST(AnalyzeCli, AJamSeededByADelayIsFoundMovingUpstream) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml",
            "control = \"previous\"\n[circuit]\nlaps = 20\n[robot]\nsensing_delay = 1.0\n"
            "[perturbation]\nrobot = 0\nstart = 100.0\nduration = 10.0\n[output]\ntrajectory_until = 1000.0\n");
  ASSERT_EQ(jamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string()), 0)
      << readFile(dir / "stderr");
  const auto summary = readRunSummary(dir / "run");
  const auto& jam = summary["results"]["jam_metrics"];
  EXPECT_TRUE(jam["jam_present"].get<bool>());
  EXPECT_LT(jam["jam_front_speed"].get<double>(), -0.1);
  EXPECT_NEAR(jam["jam_front_speed_kmh"].get<double>(), 3.6 * jam["jam_front_speed"].get<double>(), 1e-9);

  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "run" / "trajectories.csv").string() + " --json"), 0);
  auto standalone = nlohmann::json::parse(readFile(dir / "stdout"));
  // --json adds the loop length it used (the 120 m of the summary beside the file); the
  // metrics themselves are the run's own.
  EXPECT_EQ(standalone["perimeter"].get<double>(), 120.0);
  standalone.erase("perimeter");
  EXPECT_EQ(standalone, jam);
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "run" / "trajectories.csv").string()), 0);
  EXPECT_NE(readFile(dir / "stdout").find("front speed -"), std::string::npos) << readFile(dir / "stdout");
}

// A run's [jam] table defines its jams, in its summary and for `jamlab analyze` beside it;
// the command line overrides it.
TEST(AnalyzeCli, TheRunsJamDefinitionHoldsUnlessTheCommandLineSaysOtherwise) {
  ScratchDirectory dir;
  writeFile(dir / "exp.toml",
            "control = \"previous\"\n[circuit]\nlaps = 20\n[robot]\nsensing_delay = 1.0\n"
            "[perturbation]\nrobot = 0\nstart = 100.0\nduration = 10.0\n[output]\ntrajectory_until = 1000.0\n"
            "[jam]\nmin_duration = 5000.0\n");
  ASSERT_EQ(jamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string()), 0)
      << readFile(dir / "stderr");
  const auto summary = readRunSummary(dir / "run");
  EXPECT_EQ(summary["configuration"]["jam"]["min_duration"], 5000.0);
  EXPECT_FALSE(summary["results"]["jam_metrics"]["jam_present"].get<bool>());

  const std::string trajectory = (dir / "run" / "trajectories.csv").string();
  ASSERT_EQ(jamlab(dir, "analyze " + trajectory + " --json"), 0);
  EXPECT_FALSE(nlohmann::json::parse(readFile(dir / "stdout"))["jam_present"].get<bool>());
  ASSERT_EQ(jamlab(dir, "analyze " + trajectory + " --json --min-duration 20"), 0);
  const auto by_default = nlohmann::json::parse(readFile(dir / "stdout"));
  EXPECT_TRUE(by_default["jam_present"].get<bool>());
  // Standing robots keep d_min = 3 m plus a 0.5 m length between fronts: never within 2 m.
  ASSERT_EQ(jamlab(dir, "analyze " + trajectory + " --json --min-duration 20 --cluster-gap 2"), 0);
  EXPECT_FALSE(nlohmann::json::parse(readFile(dir / "stdout"))["jam_present"].get<bool>());
  // Counting robots up to 0.3 m/s as slow puts more robot-steps in the jam than up to 0.1.
  ASSERT_EQ(jamlab(dir, "analyze " + trajectory + " --json --min-duration 20 --slow-speed 0.3"), 0);
  EXPECT_GT(nlohmann::json::parse(readFile(dir / "stdout"))["jammed_fraction"].get<double>(),
            by_default["jammed_fraction"].get<double>());
  // A braking event is a deceleration of at least jam.braking (0.1 m/s² here); --braking sets it.
  EXPECT_GT(by_default["braking_events"].get<long long>(), 0);
  ASSERT_EQ(jamlab(dir, "analyze " + trajectory + " --json --braking 100"), 0);
  EXPECT_EQ(nlohmann::json::parse(readFile(dir / "stdout"))["braking_events"], 0);
}

// A summary.json beside the trajectory that is not a run's (here a JSON array) is no
// reason to fail: the defaults apply.
TEST(AnalyzeCli, AForeignSummaryBesideTheTrajectoryFallsBackToTheDefaults) {
  ScratchDirectory dir;
  writeFile(dir / "trajectories.csv", "time,robot,s,speed,distance\n0,0,0,0,0\n0,1,60,0,0\n1,0,0,0,0\n1,1,60,0,0\n");
  writeFile(dir / "summary.json", "[1, 2]\n");
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "trajectories.csv").string() + " --json --perimeter 120"), 0)
      << readFile(dir / "stderr");
  EXPECT_NEAR(nlohmann::json::parse(readFile(dir / "stdout"))["density"].get<double>(), 2.0 / 0.120, 1e-9);
}

// Another tool's trajectory of 5 vehicles 49 m apart at 1 m/s on a 245 m ring for 300 s,
// rows by time (or by vehicle), ids as `id(i)`, with or without the odometer column.
std::string foreignTrajectory(bool by_vehicle, const std::function<std::string(int)>& id, bool odometer = true) {
  std::string csv = odometer ? "time,robot,s,speed,distance\n" : "time,robot,s,speed\n";
  const auto row = [&](int t, int i) {
    csv += fmt::format("{},{},{:.4f},1.0", t, id(i), std::fmod(49.0 * i + t, 245.0));
    csv += odometer ? fmt::format(",{}\n", t) : "\n";
  };
  for (int outer = 0; outer < (by_vehicle ? 5 : 301); ++outer) {
    for (int inner = 0; inner < (by_vehicle ? 301 : 5); ++inner) by_vehicle ? row(inner, outer) : row(outer, inner);
  }
  return csv;
}

std::string numbered(int i) { return std::to_string(i); }

TEST(AnalyzeCli, TheLoopLengthIsInferredFromTheDataOrCheckedAgainstIt) {
  ScratchDirectory dir;
  writeFile(dir / "t.csv", foreignTrajectory(false, numbered));
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string() + " --json"), 0) << readFile(dir / "stderr");
  EXPECT_NEAR(nlohmann::json::parse(readFile(dir / "stdout"))["density"].get<double>(), 5.0 / 0.245, 1e-6);
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string()), 0);
  EXPECT_NE(readFile(dir / "stdout").find("loop 245 m (inferred from the robots passing s = 0)"), std::string::npos)
      << readFile(dir / "stdout");
  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string() + " --perimeter 245 --json"), 0);

  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string() + " --perimeter 120"), 2);
  EXPECT_EQ(readFile(dir / "stderr"), "jamlab: error: " + (dir / "t.csv").string() +
                                          ": --perimeter = 120 m is shorter than the positions in the trajectory (s up "
                                          "to 244 m)\n");
  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string() + " --perimeter 300"), 2);
  EXPECT_EQ(readFile(dir / "stderr"), "jamlab: error: " + (dir / "t.csv").string() +
                                          ": --perimeter = 300 m does not match the trajectory: its robots pass s = 0 "
                                          "every 245.00 m\n");
  // Without an odometer, from the speeds.
  writeFile(dir / "bare.csv", foreignTrajectory(false, numbered, false));
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "bare.csv").string() + " --json"), 0) << readFile(dir / "stderr");
  EXPECT_NEAR(nlohmann::json::parse(readFile(dir / "stdout"))["density"].get<double>(), 5.0 / 0.245, 1e-6);
  // Nothing to infer it from.
  writeFile(dir / "short.csv", "time,robot,s,speed\n0,a,0,0\n0,b,60,0\n1,a,0,0\n1,b,60,0\n");
  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "short.csv").string()), 2);
  EXPECT_EQ(readFile(dir / "stderr"), "jamlab: error: " + (dir / "short.csv").string() +
                                          ": no robot passes s = 0 in the trajectory, so its loop length cannot be "
                                          "inferred; give --perimeter\n");
}

TEST(AnalyzeCli, RowsInAnyOrderAndAnyVehicleIdGiveTheSameMetrics) {
  ScratchDirectory dir;
  writeFile(dir / "by_time.csv", foreignTrajectory(false, numbered));
  writeFile(dir / "by_vehicle.csv", foreignTrajectory(true, numbered));
  writeFile(dir / "named.csv", foreignTrajectory(true, [](int i) { return "veh." + std::to_string(i); }));
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "by_time.csv").string() + " --json"), 0) << readFile(dir / "stderr");
  const auto by_time = nlohmann::json::parse(readFile(dir / "stdout"));
  // Vehicles 0-3 pass s = 0 once in 300 s, vehicle 4 (from 196 m) at 49 s and 294 s: 6 passes.
  EXPECT_NEAR(by_time["throughput"].get<double>(), 6.0 / (300.0 / 3600.0), 1e-9);
  EXPECT_EQ(by_time["mean_speed"], 1.0);
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "by_vehicle.csv").string() + " --json"), 0) << readFile(dir / "stderr");
  EXPECT_EQ(nlohmann::json::parse(readFile(dir / "stdout")), by_time);
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "named.csv").string() + " --json"), 0) << readFile(dir / "stderr");
  EXPECT_EQ(nlohmann::json::parse(readFile(dir / "stdout")), by_time);
}

// Vehicles may come and go (a plant's robots are discharged, SUMO's fcd lists only the
// vehicles on the net): the loop and the density still come out right.
TEST(AnalyzeCli, AVehicleMissingAtSomeTimesIsNoError) {
  ScratchDirectory dir;
  std::string csv = foreignTrajectory(false, numbered);
  for (auto at = csv.find("\n100,4,"); at != std::string::npos; at = csv.find("\n100,4,")) {
    csv.erase(at + 1, csv.find('\n', at + 1) - at);
  }
  writeFile(dir / "gappy.csv", csv);
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "gappy.csv").string() + " --json"), 0) << readFile(dir / "stderr");
  EXPECT_NEAR(nlohmann::json::parse(readFile(dir / "stdout"))["density"].get<double>(), 5.0 / 0.245, 1e-6);
}

TEST(AnalyzeCli, EmptyOrNonFiniteInputIsAnInputError) {
  ScratchDirectory dir;
  const auto expectError = [&](const std::string& name, const std::string& text, const std::string& problem) {
    writeFile(dir / name, text);
    EXPECT_EQ(jamlab(dir, "analyze " + (dir / name).string() + " --perimeter 120"), 2) << name;
    EXPECT_EQ(readFile(dir / "stderr"), "jamlab: error: " + (dir / name).string() + problem + "\n");
  };
  expectError("header.csv", "time,robot,s,speed,distance\n", ": no rows after the header");
  expectError("nan.csv", "time,robot,s,speed\n0,0,1,0\n1,0,2,nan\n", ":3: speed is nan, not a finite number");
  expectError("inf.csv", "time,robot,s,speed\n0,0,inf,0\n", ":2: s is inf, not a finite number");
  expectError("twice.csv", "time,robot,s,speed\n0,a,1,0\n0,a,2,0\n", ": robot 'a' appears twice at time 0 s");
  expectError("columns.csv", "time,vehicle,s,speed\n0,a,1,0\n",
              ": no 'robot' column in the header (analyze needs time, robot, s and speed)");
}

// A bad option value is one short line, not CLI11's range up to DBL_MAX in full.
TEST(AnalyzeCli, ANegativePerimeterIsOneShortLine) {
  ScratchDirectory dir;
  writeFile(dir / "t.csv", foreignTrajectory(false, numbered));
  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string() + " --perimeter -5"), 2);
  EXPECT_EQ(readFile(dir / "stderr"), "jamlab: error: --perimeter: must be a positive number of m, got '-5'\n");
  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string() + " --min-duration -1"), 2);
  EXPECT_EQ(readFile(dir / "stderr"), "jamlab: error: --min-duration: must be a non-negative number of s, got '-1'\n");
}

// Six robots at 1 m/s on a 120 m loop for 300 s; robots 0-2 stand at 10, 13 and 16 m from
// 100 to 200 s: a jam of 3 robots from 100 to 200 s with a standing front.
std::string threeStanding() {
  std::string csv = "time,robot,s,speed\n";
  for (int t = 0; t <= 300; ++t) {
    for (int i = 0; i < 6; ++i) {
      const bool standing = i < 3 && t >= 100 && t <= 200;
      const int driven = i >= 3 ? 40 + 20 * i + t : 10 + 3 * i + (t < 100 ? t - 100 : t > 200 ? t - 200 : 0);
      csv += fmt::format("{},{},{},{}\n", t, i, ((driven % 120) + 120) % 120, standing ? 0 : 1);
    }
  }
  return csv;
}

TEST(AnalyzeCli, ATimeWindowAndAMinimumSizeSelectTheJams) {
  ScratchDirectory dir;
  writeFile(dir / "t.csv", threeStanding());
  const auto jams = [&](const std::string& options) {
    EXPECT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string() + " --perimeter 120 --json --min-duration 0 " +
                              options),
              0)
        << readFile(dir / "stderr");
    return nlohmann::json::parse(readFile(dir / "stdout"));
  };
  const auto whole = jams("--min-size 3");
  ASSERT_EQ(whole["jams"].size(), 1u);
  EXPECT_EQ(whole["jams"][0]["start"], 100.0);
  EXPECT_EQ(whole["jams"][0]["end"], 200.0);
  EXPECT_EQ(whole["jams"][0]["max_size"], 3);
  EXPECT_EQ(whole["jams"][0]["front_speed"], 0.0);
  EXPECT_TRUE(jams("--min-size 4")["jams"].empty());
  const auto late = jams("--min-size 3 --from 150");
  ASSERT_EQ(late["jams"].size(), 1u);
  EXPECT_EQ(late["jams"][0]["start"], 150.0);
  const auto early = jams("--min-size 3 --until 120.5");
  ASSERT_EQ(early["jams"].size(), 1u);
  EXPECT_EQ(early["jams"][0]["end"], 120.0);
  const auto before = jams("--until 99");
  EXPECT_TRUE(before["jams"].empty());
  EXPECT_EQ(before["mean_speed"], 1.0);
  EXPECT_NEAR(before["density"].get<double>(), 6.0 / 0.120, 1e-9);

  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string() + " --perimeter 120 --from 400"), 2);
  EXPECT_EQ(readFile(dir / "stderr"),
            "jamlab: error: " + (dir / "t.csv").string() + ": no rows between 400 s and the end (the trajectory covers 0 to 300 s)\n");
  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string() + " --from 200 --until 100"), 2);
  EXPECT_EQ(readFile(dir / "stderr"), "jamlab: error: --from 200 s is after --until 100 s\n");
  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string() + " --min-size 0"), 2);
}

// No jam, no front speed: null, not a 0.0 that reads as a standing jam.
TEST(AnalyzeCli, NoJamHasANullFrontSpeed) {
  ScratchDirectory dir;
  writeFile(dir / "t.csv", foreignTrajectory(false, numbered));
  ASSERT_EQ(jamlab(dir, "analyze " + (dir / "t.csv").string() + " --json"), 0);
  const auto metrics = nlohmann::json::parse(readFile(dir / "stdout"));
  EXPECT_FALSE(metrics["jam_present"].get<bool>());
  EXPECT_TRUE(metrics["jam_front_speed"].is_null());
  EXPECT_TRUE(metrics["jam_front_speed_kmh"].is_null());
}

TEST(AnalyzeCli, MissingOrMalformedTrajectoryIsAnInputError) {
  ScratchDirectory dir;
  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "none.csv").string()), 2);
  writeFile(dir / "bad.csv", "time,robot,s,speed,distance\n0,0,zero,1,0\n");
  EXPECT_EQ(jamlab(dir, "analyze " + (dir / "bad.csv").string()), 2);
  EXPECT_EQ(readFile(dir / "stderr"),
            "jamlab: error: " + (dir / "bad.csv").string() + ":2: not a trajectory row: s 'zero' is not a number\n");
}

}  // namespace
}  // namespace jamlab
