// The literal reading's outputs never change: every option of the model is off by default,
// and these runs must give exactly the bytes they gave before the options existed; nor do
// the paper preset's since its laws moved behind the law interface. Nor does summary.json
// (less what differs between two builds or two runs of one: the build id, the version, the
// wall time, the checkout's path) or results.csv of small sweeps (less its wall_time
// column): the golden record a restructuring of the code must leave unchanged (issue 21).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "support/csv.hpp"
#include "support/jamlab_binary.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;

std::string sha256(const std::filesystem::path& file) {
  const std::string command = "sha256sum '" + file.string() + "'";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return "";
  char digest[65] = {};
  const std::size_t read = std::fread(digest, 1, 64, pipe);
  pclose(pipe);
  return std::string(digest, read);
}

std::string sha256OfText(const ScratchDirectory& dir, const std::string& text) {
  const auto file = dir / "hashed";
  writeFile(file, text);
  return sha256(file);
}

// Every occurrence of the checkout's path (the experiment file, the default nets) as
// "<source>", so that the hash holds in any checkout.
std::string withoutSourceDirectory(std::string text) {
  const std::string source = JAMLAB_SOURCE_DIR;
  for (auto at = text.find(source); at != std::string::npos; at = text.find(source, at)) {
    text.replace(at, source.size(), "<source>");
  }
  return text;
}

// Keys of the resolved configuration added since the golden record (main e2a7133), each a
// model option off by default whose reading and default unit/config/test_experiment.cpp
// checks: a new option adds its key here rather than changing every summary hash below, so
// the hashes keep saying that nothing else in any summary changed.
constexpr const char* kKeysAddedSinceTheRecord[] = {
    "/configuration/robot/protective_stop_dwell",
    "/configuration/robot/sensing_range",
    "/configuration/robot/protective_stop",
    "/configuration/robot/protective_stop_dwell_spread",
    "/configuration/circuit/insert_interval",
    "/configuration/circuit/insert_gap",
    "/configuration/circuit/insert_position",
    "/configuration/robot/max_deceleration",
    "/configuration/fleet/0/robot/max_deceleration",
    "/configuration/fleet/1/robot/max_deceleration",
    "/configuration/damper/moving_modes",
    "/configuration/fleet/0/damper/moving_modes",
    "/configuration/fleet/1/damper/moving_modes",
    "/configuration/robot/protective_stop_dwell_from",
    "/configuration/circuit/insert_room_behind",
};

// summary.json as two builds and two runs of the same experiment write it alike: without the
// build id, jamlab's version, the wall time, the checkout's path and the keys added since.
std::string comparableSummary(const std::filesystem::path& file) {
  nlohmann::ordered_json summary = nlohmann::ordered_json::parse(readFile(file));
  summary.erase("jamlab_build");
  summary.erase("jamlab_version");
  summary["results"].erase("wall_time");
  for (const char* key : kKeysAddedSinceTheRecord) {
    const nlohmann::ordered_json::json_pointer pointer(key);
    if (summary.contains(pointer)) summary[pointer.parent_pointer()].erase(pointer.back());
  }
  return withoutSourceDirectory(summary.dump(2));
}

struct LiteralRun {
  const char* name;
  const char* arguments;  // experiment file under experiments/ and overrides
  const char* trajectory_sha256;
  const char* tasks_sha256;  // plant only
  const char* summary_sha256;  // of comparableSummary
};

// Today's literal outputs (SUMO 1.15, commit f5e14fd of main, before the options of issue 11):
// they must never change. The 3- and 6-robot runs brake one robot to a stop so that ACC (I)'s
// and ACC (II)'s dampers act; the 20-robot ones are the paper's circuit, jam-free.
constexpr LiteralRun kLiteralRuns[] = {
    {"previous-20", "circuit-previous-20.toml --set circuit.laps=20",
     "a4896c292f2ac08b90d6b3d0b30981337c322390265a9352f32c7489ce8a1a2a", nullptr, "cf47028e2b06c2f5b5d50b4cd6c5c81890bcfd79df1dba629bc5084cbd466166"},
    {"acc1-20", "circuit-acc1-20.toml --set circuit.laps=20",
     "a4896c292f2ac08b90d6b3d0b30981337c322390265a9352f32c7489ce8a1a2a", nullptr, "6548281c5b96a6178a147e1d248818d5cc855ed45a3cfaa01573ca0c080c2c05"},
    {"acc2-20", "circuit-acc2-20.toml --set circuit.laps=20",
     "8c253388d7e3d586d172920a09a11c0a84afc306f7c01b3e98ebfbccb1c8f0ad", nullptr, "815405d74629aecc9cacb9f31eebaa4a3ed5bf9ab79acef42eb10a7b47de5122"},
    {"acc1-3-braked",
     "circuit-acc1-20.toml --set circuit.robots=3 --set circuit.laps=5 --set perturbation.robot=1 "
     "--set perturbation.start=60 --set perturbation.duration=60",
     "f736334e24cffdf070e284f2f67937d450fa94d58e1da3825d48af1b3e94432f", nullptr, "ff5af6ce7ea4bed86fe1f48aee593c6ef38975efecbc998a621d5f4eef62921a"},
    {"acc2-6-braked",
     "circuit-acc2-20.toml --set circuit.robots=6 --set circuit.laps=5 --set perturbation.robot=2 "
     "--set perturbation.start=60 --set perturbation.duration=30",
     "20c07f4666cc38d4e56e82cb7fb1413099498cd1daf38c0f5b30164268eae13d", nullptr, "e40a2ff19f490ca63621a82abd731b07a9e9cd41103c0cd7301b64cd36914e71"},
    {"plant-acc1-10", "plant-acc1-10.toml --set plant.products=20",
     "0b1d6a35601d730b9a5b9b7c74c8cf969973298b992221d85dfa3a0718630abc",
     "dfe16d22e4ecebe1a766fb71b51757acb8439117d1897ed5029b89e8154abc4c", "5ee60cb4601606b7ecdd8d236464164410c1551d7ed0d0a5b9667b8d58a6ef8a"},
    // The paper preset (experiments/paper/, every option on) as jamlab gave it before its laws
    // moved behind the law interface (commit a8bb9ed): the interface, user laws and fleets
    // change nothing a built-in law does.
    {"paper-previous-20", "paper/circuit-previous-20.toml --set circuit.laps=20",
     "29d8bcaa10816b0874c96a40b9c605514f8c542d49dfcc18aba817a7a8c27d7f", nullptr, "5411dbf860ddfc5bf2fdd892fc19829f6bb4c2456ca8f120d3040960898e771d"},
    {"paper-acc1-20", "paper/circuit-acc1-20.toml --set circuit.laps=20",
     "6392b45afa6ee43d5f3d7c5cd8fc041660362b9547d9e0e4d60846c7c207cfe1", nullptr, "e4bdb7394e1e22e38f082e35c4400346621a25e6bc0f04c8781241d5c4029ffd"},
    {"paper-acc2-20", "paper/circuit-acc2-20.toml --set circuit.laps=20",
     "7b5f3589d7f0741f4774d01f23235053d2cae9e6df8c701c2c39d72c050a3774", nullptr, "82b2da4b4b6c714ff8d1152aa09ba392d19629cd73870556b5dc0fa93cffc96c"},
    {"paper-plant-acc1-10", "paper/plant-acc1-10.toml --set plant.products=20",
     "be8a704c0a99c065cc36c949d2d5ebae034eaddbf6eed378f8355ebfc283d4ec",
     "466f6515a3c89d101f2b9e838e2d4ae9b416a7559def461e8efbde5f8913fbc5",
     // Its summary also since the preset's plant file dropped noise.sigma, which the plant
     // ignored until the kernel (that key alone differs; checked against e2a7133 on that file).
     "8ce9432570f4e29d05d51854b19bf6504a9c1bbc20fc820523f4081b60c79c6a"},
    // Mixed traffic (two fleets, one switching from SUMO's model to a law) and SUMO's own
    // model driving every robot, as jamlab gave them before the redesign of issue 21 (commit
    // e2a7133 of main, which also gave every summary hash here). Issue 22 changed the fleet
    // run's summary on purpose: its configuration has no top-level control (the fleets' own
    // say what drove them), and, cut at 60 s by its duration short of its laps,
    // circulating_time is null with cut_at = 60.
    {"fleet-stern-ring", "stern-ring/ring.toml --set duration=60 --set fleet.av.human_until=30",
     "f7e7fb2ad9bc88566ede6bec1281ea56fe94dbffbc5365d0423bda1d65ef151d", nullptr, "85401fd9544f62042381e7da43341b3ecdd09a06ee5280756d2fa0a973ef1947"},
    {"sumo-idm-20", "circuit-acc1-20.toml --set circuit.laps=5 --set control=sumo:IDM", "fc1bec3f66c3646287d173016da005f6bc17eeed86ee12aed4f622a8254fba77", nullptr,
     "ac941a559912d81335c75125faa9769017ca698c11ac1e063cfc5d50cf957308"},
};

class LiteralOutputs : public ::testing::TestWithParam<LiteralRun> {};

TEST_P(LiteralOutputs, AreByteIdenticalToTodays) {
  const LiteralRun& run = GetParam();
  ScratchDirectory dir;
  const auto out = dir / "run";
  const auto outcome = runJamlab(dir, std::string("run ") + JAMLAB_SOURCE_DIR + "/experiments/" + run.arguments +
                                          " --out " + out.string());
  ASSERT_EQ(outcome.status, 0) << outcome.stderr_text;
  EXPECT_EQ(sha256(out / "trajectories.csv"), run.trajectory_sha256);
  if (run.tasks_sha256) {
    EXPECT_EQ(sha256(out / "tasks.csv"), run.tasks_sha256);
  }
  EXPECT_EQ(sha256OfText(dir, comparableSummary(out / "summary.json")), run.summary_sha256);
}

struct GoldenSweep {
  const char* name;
  const char* experiment;  // under experiments/
  const char* sweep;       // the sweep file's [set] and [[vary]] tables
  const char* results_sha256;  // of results.csv less its wall_time column
};

// Small sweeps of the literal reading and the paper preset, the circuit and the plant, a few
// laps or products each, as jamlab gave them before the redesign of issue 21 (commit e2a7133).
// Issue 22 changed the two circuit hashes on purpose: a null result (jam_front_speed where no
// jam has a front) is an empty cell in results.csv, no longer the text "null".
constexpr GoldenSweep kGoldenSweeps[] = {
    {"literal-circuit", "circuit-acc1-20.toml",
     "[set]\ncircuit.laps = 3\n[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc1\", \"acc2\"]\n"
     "[[vary]]\nkey = \"circuit.robots\"\nvalues = [3, 12]\n",
     "31b2e5fced93f61bf49c1fc4b43a3b6c8eab5b5ab17a0266610d566d7375807d"},
    {"paper-circuit", "paper/circuit-acc1-20.toml",
     "[set]\ncircuit.laps = 3\n[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc1\", \"acc2\"]\n"
     "[[vary]]\nkey = \"circuit.robots\"\nvalues = [12, 20]\n",
     "042d7d6aea5893e7e1f11fd6a94a29f543d2ff775932364dacad22c4dd027644"},
    {"literal-plant", "plant-acc1-10.toml",
     "[set]\nplant.products = 6\noutput.trajectory = false\n"
     "[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc1\", \"acc2\"]\n",
     "f7f63925baf9a5b677b5e729db0a8d69e9e5c2deda371fc64aa5decad421a9ae"},
    {"paper-plant", "paper/plant-acc1-10.toml",
     "[set]\nplant.products = 6\noutput.trajectory = false\n"
     "[[vary]]\nkey = \"control\"\nvalues = [\"previous\", \"acc1\", \"acc2\"]\n",
     "8fb256d29662eb5daa9650f5c891c1996d1a7d07b88ebcb1b6bd7ccaea2e9c8d"},
};

class GoldenSweeps : public ::testing::TestWithParam<GoldenSweep> {};

TEST_P(GoldenSweeps, ResultsAreByteIdenticalToTodays) {
  const GoldenSweep& sweep = GetParam();
  ScratchDirectory dir;
  writeFile(dir / "sweep.toml", std::string("experiment = \"") + JAMLAB_SOURCE_DIR + "/experiments/" + sweep.experiment +
                                    "\"\n" + sweep.sweep);
  const auto outcome = runJamlab(dir, "sweep " + (dir / "sweep.toml").string() + " -j 2 --out " + (dir / "out").string());
  ASSERT_EQ(outcome.status, 0) << outcome.stderr_text;
  EXPECT_EQ(sha256OfText(dir, withoutWallTime(readFile(dir / "out" / "results.csv"))), sweep.results_sha256);
}

std::string testName(std::string name) {
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Runs, LiteralOutputs, ::testing::ValuesIn(kLiteralRuns),
                         [](const ::testing::TestParamInfo<LiteralRun>& param) { return testName(param.param.name); });
INSTANTIATE_TEST_SUITE_P(Sweeps, GoldenSweeps, ::testing::ValuesIn(kGoldenSweeps),
                         [](const ::testing::TestParamInfo<GoldenSweep>& param) { return testName(param.param.name); });

}  // namespace
}  // namespace jamlab
