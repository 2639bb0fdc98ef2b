// Mixed traffic in real SUMO runs: the one-AV ring preset (experiments/stern-ring/),
// shortened, with its human drivers left to SUMO and its AV switched from SUMO's model to
// its law; the group columns and the per-group results; bad fleets refused before any run.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/csv.hpp"
#include "support/jamlab_binary.hpp"
#include "support/summary.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;

const std::string kPreset = std::string(JAMLAB_SOURCE_DIR) + "/experiments/stern-ring/ring.toml";

struct Row {
  double time;
  int robot;
  double speed;
  double gap;
  std::string command;
  std::string mode;
  std::string group;
};

std::vector<Row> readRows(const std::filesystem::path& csv, std::string& header) {
  const CsvTable table(csv);
  header = table.header();
  std::vector<Row> rows;
  for (std::size_t k = 0; k < table.size(); ++k) {
    rows.push_back({table.number(k, "time"), table.integer(k, "robot"), table.number(k, "speed"),
                    table.number(k, "gap", INFINITY), table.text(k, "command"), table.text(k, "mode"),
                    table.text(k, "group")});
  }
  return rows;
}

double speedSpread(const std::vector<Row>& rows, double from, double until) {
  double sum = 0.0, squares = 0.0;
  long long n = 0;
  for (const Row& r : rows) {
    if (r.time < from || r.time >= until) continue;
    sum += r.speed;
    squares += r.speed * r.speed;
    ++n;
  }
  const double mean = sum / static_cast<double>(n);
  return std::sqrt(squares / static_cast<double>(n) - mean * mean);
}

// The preset for 240 s with the switch at 120 s: the humans' waves are there before it, no
// car collides, the AV drives by SUMO's model (no command) before and by its law after.
TEST(FleetSumo, TheOneAvRingWavesBeforeTheSwitchAndTheAvTakesOverAfterIt) {
  ScratchDirectory dir;
  const auto run = dir / "run";
  const auto outcome = runJamlab(dir, "run " + kPreset + " --set duration=240 --set fleet.av.human_until=120 --set fleet.av.control=acc2 --out " +
                                          run.string());
  ASSERT_EQ(outcome.status, 0) << outcome.stderr_text;
  EXPECT_NE(outcome.stdout_text.find("fleets human x21 sumo:EIDM, av x1 sumo:IDM then acc2"), std::string::npos)
      << outcome.stdout_text;
  const auto summary = readRunSummary(run);
  const auto& results = summary["results"];
  EXPECT_EQ(results["status"], "completed");
  EXPECT_EQ(results["collisions"], 0);
  EXPECT_EQ(results["groups"]["human"]["vehicles"], 21);
  EXPECT_EQ(results["groups"]["av"]["vehicles"], 1);
  EXPECT_TRUE(results["jam_metrics"]["groups"].contains("human"));
  EXPECT_TRUE(results["jam_metrics"]["groups"].contains("av"));
  EXPECT_TRUE(results["warnings"].empty()) << results["warnings"].dump();  // no step-to-step oscillation

  std::string header;
  const std::vector<Row> rows = readRows(run / "trajectories.csv", header);
  EXPECT_EQ(header, "time,robot,lap,s,distance,x,y,edge,speed,accel,mode,damper,D,gap,leader,leader_speed,command,group");
  std::set<int> robots;
  bool av_commanded_before = false, av_uncommanded_after = false, human_commanded = false;
  for (const Row& r : rows) {
    robots.insert(r.robot);
    EXPECT_EQ(r.group, r.robot == 21 ? "av" : "human") << "robot " << r.robot;
    EXPECT_GE(r.gap, 0.0) << "robot " << r.robot << " at " << r.time << " s";
    if (r.robot != 21) human_commanded = human_commanded || !r.command.empty();
    if (r.robot == 21 && r.time < 120.0 - 1e-6) av_commanded_before = av_commanded_before || !r.command.empty();
    if (r.robot == 21 && r.time >= 120.0 + 1e-6) av_uncommanded_after = av_uncommanded_after || r.command.empty() || r.mode.empty();
  }
  EXPECT_EQ(robots.size(), 22u);
  EXPECT_FALSE(human_commanded) << "SUMO drives the humans: jamlab sends them no speed";
  EXPECT_FALSE(av_commanded_before) << "the AV drives as a human before human_until";
  EXPECT_FALSE(av_uncommanded_after) << "the AV's law commands it from human_until";

  // The wave: a wide spread of speeds, cars standing or nearly and others well above 5 m/s.
  EXPECT_GT(speedSpread(rows, 60.0, 120.0), 1.5);
  double slowest = INFINITY, fastest = 0.0;
  for (const Row& r : rows) {
    if (r.time < 60.0 || r.time >= 120.0) continue;
    slowest = std::min(slowest, r.speed);
    fastest = std::max(fastest, r.speed);
  }
  EXPECT_LT(slowest, 0.5);
  EXPECT_GT(fastest, 5.0);

  // `jamlab analyze` reads the group column: the metrics per group, as in the summary.
  const auto analyzed = runJamlab(dir, "analyze --json " + (run / "trajectories.csv").string());
  ASSERT_EQ(analyzed.status, 0) << analyzed.stderr_text;
  const auto metrics = nlohmann::json::parse(analyzed.stdout_text);
  EXPECT_EQ(metrics["groups"]["av"]["speed_stddev"], results["jam_metrics"]["groups"]["av"]["speed_stddev"]);
  EXPECT_EQ(metrics["groups"]["human"]["throughput"], results["jam_metrics"]["groups"]["human"]["throughput"]);
}

// The field experiment's controller, shortened: humans only until 200 s, FollowerStopper after.
// The wave is there before the switch and the AV dissipates it: at the end the whole flow's
// speed spread is a fraction of what it was (the full preset: 2.87 -> 0.36 m/s).
TEST(FleetSumo, FollowerStopperDissipatesTheWave) {
  ScratchDirectory dir;
  const auto run = dir / "run";
  const std::string preset = std::string(JAMLAB_SOURCE_DIR) + "/experiments/stern-ring/follower-stopper.toml";
  const auto outcome = runJamlab(dir, "run " + preset + " --set duration=600 --set fleet.av.human_until=200 " +
                                          "--set fleet.av.control=plugin:" + JAMLAB_FOLLOWER_STOPPER + " --out " +
                                          run.string());
  ASSERT_EQ(outcome.status, 0) << outcome.stderr_text;
  const auto summary = readRunSummary(run);
  EXPECT_EQ(summary["results"]["collisions"], 0);
  std::string header;
  const std::vector<Row> rows = readRows(run / "trajectories.csv", header);
  const double before = speedSpread(rows, 60.0, 200.0);
  const double after = speedSpread(rows, 460.0, 600.0);
  EXPECT_GT(before, 1.5);
  EXPECT_LT(after, 0.3 * before) << "before " << before << " m/s, after " << after << " m/s";
}

// Issue 22, item 11: FollowerStopper switched in at speed commands the target speed at
// once, braking harder than the car's 4.5 m/s²; SUMO drives it as given and the run says so
// (stderr, summary). robot.max_deceleration = 4.5 for the AV's fleet bounds it: its speed
// never falls by more than 4.5 · 0.1 m/s a step, and there is no warning.
double largestDrop(const std::vector<Row>& rows, const std::string& group) {
  std::map<int, double> last;
  double largest = 0.0;
  for (const Row& r : rows) {
    if (r.group != group) continue;
    if (last.count(r.robot) > 0) largest = std::max(largest, last[r.robot] - r.speed);
    last[r.robot] = r.speed;
  }
  return largest;
}

TEST(FleetSumo, ALawBrakingHarderThanItsCarWarnsAndMaxDecelerationBoundsIt) {
  ScratchDirectory dir;
  const std::string preset = std::string(JAMLAB_SOURCE_DIR) + "/experiments/stern-ring/follower-stopper.toml";
  const std::string run = "run " + preset + " --set duration=60 --set fleet.av.human_until=40 " +
                          "--set fleet.av.control=plugin:" + JAMLAB_FOLLOWER_STOPPER + " --out ";
  const auto free = runJamlab(dir, run + (dir / "free").string());
  ASSERT_EQ(free.status, 0) << free.stderr_text;
  const std::string warning = "a law braked harder than robot.braking_rate in ";
  EXPECT_NE(free.stderr_text.find("jamlab: warning: " + warning), std::string::npos) << free.stderr_text;
  const auto free_summary = readRunSummary(dir / "free");
  ASSERT_EQ(free_summary["results"]["warnings"].size(), 1u) << free_summary["results"]["warnings"].dump();
  EXPECT_EQ(free_summary["results"]["warnings"][0].get<std::string>().rfind(warning, 0), 0u);
  std::string header;
  EXPECT_GT(largestDrop(readRows(dir / "free" / "trajectories.csv", header), "av"), 4.5 * 0.1 + 0.1);

  const auto bounded = runJamlab(dir, run + (dir / "bounded").string() + " --set fleet.av.robot.max_deceleration=4.5");
  ASSERT_EQ(bounded.status, 0) << bounded.stderr_text;
  EXPECT_EQ(bounded.stderr_text.find(warning), std::string::npos) << bounded.stderr_text;
  const auto summary = readRunSummary(dir / "bounded");
  EXPECT_TRUE(summary["results"]["warnings"].empty()) << summary["results"]["warnings"].dump();
  EXPECT_EQ(summary["configuration"]["fleet"][1]["robot"]["max_deceleration"], 4.5);
  EXPECT_EQ(summary["results"]["collisions"], 0);
  EXPECT_LE(largestDrop(readRows(dir / "bounded" / "trajectories.csv", header), "av"), 4.5 * 0.1 + 1e-9);
}

// Two law-driven vehicles apart on the ring: each gets its own observations; the run's
// summary and the trajectory name both groups, and the humans stay SUMO's, speed noise and
// sporadic braking notwithstanding.
TEST(FleetSumo, ALawGroupApartOnTheRingDrivesOnlyItsVehicles) {
  ScratchDirectory dir;
  const std::string text = "include = \"" + kPreset + "\"\n"
                           "duration = 60.0\n"
                           // noise and sporadic braking: jamlab's laws only, never the humans SUMO drives
                           "noise.sigma = 0.05\nnoise.braking_probability = 0.05\n"
                           "[[fleet]]\nname = \"human\"\ncount = 20\ncontrol = \"sumo:IDM\"\n"
                           "[[fleet]]\nname = \"robots\"\ncount = 2\ncontrol = \"acc1\"\nindices = [0, 11]\n";
  writeFile(dir / "mixed.toml", text);
  const auto run = dir / "run";
  const auto outcome = runJamlab(dir, "run " + (dir / "mixed.toml").string() + " --out " + run.string());
  ASSERT_EQ(outcome.status, 0) << outcome.stderr_text;
  std::string header;
  for (const Row& r : readRows(run / "trajectories.csv", header)) {
    const bool robot = r.robot == 0 || r.robot == 11;
    EXPECT_EQ(r.group, robot ? "robots" : "human");
    if (r.time > 0.0) {
      EXPECT_EQ(r.command.empty(), !robot) << "robot " << r.robot << " at " << r.time;
    }
  }
  const auto summary = readRunSummary(run);
  EXPECT_EQ(summary["results"]["collisions"], 0);
  EXPECT_EQ(summary["configuration"]["fleet"][1]["indices"], nlohmann::json::array({0, 11}));
}

// summary.json's configuration says what drove each group, and no top-level control (which
// drives nothing in a fleet run); the time-space plot's title names the groups from it.
TEST(FleetSumo, TheConfigurationAndThePlotSayWhatDroveEachGroup) {
  ScratchDirectory dir;
  const auto run = dir / "run";
  const auto outcome = runJamlab(dir, "run " + kPreset + " --set duration=20 --out " + run.string());
  ASSERT_EQ(outcome.status, 0) << outcome.stderr_text;
  const auto configuration = readRunSummary(run)["configuration"];
  EXPECT_FALSE(configuration.contains("control")) << configuration.dump();
  EXPECT_FALSE(configuration.contains("law"));
  EXPECT_EQ(configuration["fleet"][0]["control"], "sumo:EIDM");
  EXPECT_EQ(configuration["fleet"][1]["control"], "acc1");
  EXPECT_EQ(configuration["fleet"][1]["human_model"], "sumo:IDM");

  const std::string plot = std::string(JAMLAB_SOURCE_DIR) + "/scripts/plot_tracks.py " + run.string() + " -o " +
                           (dir / "tracks").string() + " > " + (dir / "plot.out").string() + " 2>&1";
  ASSERT_EQ(std::system(plot.c_str()), 0) << readFile(dir / "plot.out");
  const std::string svg = readFile(dir / "tracks.svg");
  EXPECT_NE(svg.find("human 21 × SUMO's EIDM; av 1 × SUMO's IDM, Proposed ACC (I) from 300 s: 22 vehicles"),
            std::string::npos)
      << svg.substr(0, 3000);
  EXPECT_EQ(svg.find("Proposed ACC (I): 22 robots"), std::string::npos);
}

// A top-level sumo.sigma is every fleet's default: no warning while a fleet taking it is
// Krauss-driven (the law-driven AV ignores it), one when none is.
TEST(FleetSumo, ATopLevelSumoSigmaWarnsOnlyWhenNoFleetUsesIt) {
  ScratchDirectory dir;
  const std::string run = "run " + kPreset + " --set duration=2 --set sumo.sigma=0.5 --out " + (dir / "run").string();
  const auto krauss = runJamlab(dir, run + " --set fleet.human.control=sumo:Krauss");
  ASSERT_EQ(krauss.status, 0) << krauss.stderr_text;
  EXPECT_EQ(krauss.stderr_text, "");
  const auto eidm = runJamlab(dir, run);
  ASSERT_EQ(eidm.status, 0) << eidm.stderr_text;
  EXPECT_EQ(eidm.stderr_text, "jamlab: warning: sumo.sigma = 0.5 does nothing: no fleet that takes it is driven by "
                              "SUMO's Krauss (only Krauss uses sigma)\n");
}

// With fleets a [law] table is each fleet's own: a top-level one reaches no fleet, not even
// one that takes the top-level user law, and the run says so.
TEST(FleetSumo, ATopLevelLawTableWarnsThatItDoesNothingWithFleets) {
  ScratchDirectory dir;
  const std::string run = "run " + kPreset + " --set duration=2 --set control=plugin:" + JAMLAB_FOLLOWER_STOPPER +
                          " --set law.v_des=3 --set fleet.av.control=plugin:" + JAMLAB_FOLLOWER_STOPPER + " --out " +
                          (dir / "run").string();
  const auto outcome = runJamlab(dir, run);
  ASSERT_EQ(outcome.status, 0) << outcome.stderr_text;
  EXPECT_EQ(outcome.stderr_text, "jamlab: warning: law.v_des does nothing: with [[fleet]] groups a [law] table is each "
                                 "fleet's own (fleet.<name>.law.*)\n");
  const auto summary = readRunSummary(dir / "run");
  EXPECT_FALSE(summary["configuration"]["fleet"][1].contains("law")) << summary["configuration"]["fleet"][1].dump();
}

TEST(FleetSumo, ABadFleetIsAnInputErrorAndNothingIsWritten) {
  ScratchDirectory dir;
  const auto run = dir / "run";
  const auto outcome = runJamlab(dir, "run " + kPreset + " --set fleet.av.control=sumo:Wiedemann --out " + run.string());
  EXPECT_EQ(outcome.status, 2);
  EXPECT_NE(outcome.stderr_text.find("fleet.av.control: unknown SUMO model 'Wiedemann'"), std::string::npos)
      << outcome.stderr_text;
  EXPECT_EQ(std::count(outcome.stderr_text.begin(), outcome.stderr_text.end(), '\n'), 1);
  EXPECT_FALSE(std::filesystem::exists(run));
  EXPECT_FALSE(std::filesystem::exists(run.string() + ".partial"));
}

}  // namespace
}  // namespace jamlab
