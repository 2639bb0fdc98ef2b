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

#include "cli_support.hpp"

#ifndef JAMLAB_SOURCE_DIR
#error "JAMLAB_SOURCE_DIR must name the source tree"
#endif

namespace jamlab {
namespace {

using jamlab::testing::readFile;
using jamlab::testing::runJamlab;
using jamlab::testing::ScratchDirectory;
using jamlab::testing::withoutWallTime;
using jamlab::testing::writeFile;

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

// summary.json as two builds and two runs of the same experiment write it alike: without the
// build id, jamlab's version, the wall time and the checkout's path.
std::string comparableSummary(const std::filesystem::path& file) {
  nlohmann::ordered_json summary = nlohmann::ordered_json::parse(readFile(file));
  summary.erase("jamlab_build");
  summary.erase("jamlab_version");
  summary["results"].erase("wall_time");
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
     "a4896c292f2ac08b90d6b3d0b30981337c322390265a9352f32c7489ce8a1a2a", nullptr, "2563d4b8eb7b5d3b8bd7ced724bd0241fe0bd37f1cf6206c845ff4365e103f89"},
    {"acc1-20", "circuit-acc1-20.toml --set circuit.laps=20",
     "a4896c292f2ac08b90d6b3d0b30981337c322390265a9352f32c7489ce8a1a2a", nullptr, "70ef13f475cff1f23156ae1a829fb78d79e723b0f08ec09fc49a5cea1497e278"},
    {"acc2-20", "circuit-acc2-20.toml --set circuit.laps=20",
     "8c253388d7e3d586d172920a09a11c0a84afc306f7c01b3e98ebfbccb1c8f0ad", nullptr, "feff2fb786d22f45c2895bcb5e0579b839a6b91247fc1e19545b0a2c7f47f726"},
    {"acc1-3-braked",
     "circuit-acc1-20.toml --set circuit.robots=3 --set circuit.laps=5 --set perturbation.robot=1 "
     "--set perturbation.start=60 --set perturbation.duration=60",
     "f736334e24cffdf070e284f2f67937d450fa94d58e1da3825d48af1b3e94432f", nullptr, "4fcea203b3db3d5d625c2e095f2155b70e5a54822086f4ff75443de2616ec5de"},
    {"acc2-6-braked",
     "circuit-acc2-20.toml --set circuit.robots=6 --set circuit.laps=5 --set perturbation.robot=2 "
     "--set perturbation.start=60 --set perturbation.duration=30",
     "20c07f4666cc38d4e56e82cb7fb1413099498cd1daf38c0f5b30164268eae13d", nullptr, "fa921c426789338d62df10b33730658969bbb233cd35504aeb1aca3815aef358"},
    {"plant-acc1-10", "plant-acc1-10.toml --set plant.products=20",
     "0b1d6a35601d730b9a5b9b7c74c8cf969973298b992221d85dfa3a0718630abc",
     "dfe16d22e4ecebe1a766fb71b51757acb8439117d1897ed5029b89e8154abc4c", "00bd6c0e4b1ce62ccd8d3a880c58d83a9dd5d2170877a99f694720a50d3e13e4"},
    // The paper preset (experiments/paper/, every option on) as jamlab gave it before its laws
    // moved behind the law interface (commit a8bb9ed): the interface, user laws and fleets
    // change nothing a built-in law does.
    {"paper-previous-20", "paper/circuit-previous-20.toml --set circuit.laps=20",
     "29d8bcaa10816b0874c96a40b9c605514f8c542d49dfcc18aba817a7a8c27d7f", nullptr, "5a24d7c805b00697c99d78df6f15d9407512b5e0777aa3e4ede5c01fa4857154"},
    {"paper-acc1-20", "paper/circuit-acc1-20.toml --set circuit.laps=20",
     "6392b45afa6ee43d5f3d7c5cd8fc041660362b9547d9e0e4d60846c7c207cfe1", nullptr, "94c82b5468439c6d1d316b808200c58f55b6aef1ce8e753ebf1033be1d615749"},
    {"paper-acc2-20", "paper/circuit-acc2-20.toml --set circuit.laps=20",
     "7b5f3589d7f0741f4774d01f23235053d2cae9e6df8c701c2c39d72c050a3774", nullptr, "c8211d90242da607af271a748d6b904e45da0abcdf24fcf906c1c0e266d7c70d"},
    {"paper-plant-acc1-10", "paper/plant-acc1-10.toml --set plant.products=20",
     "be8a704c0a99c065cc36c949d2d5ebae034eaddbf6eed378f8355ebfc283d4ec",
     "466f6515a3c89d101f2b9e838e2d4ae9b416a7559def461e8efbde5f8913fbc5",
     // Its summary also since the preset's plant file dropped noise.sigma, which the plant
     // ignored until the kernel (that key alone differs; checked against e2a7133 on that file).
     "8484e5a32f131e3b3eb334e567312105729f433341496b96fd5c9981ee0354a0"},
    // Mixed traffic (two fleets, one switching from SUMO's model to a law) and SUMO's own
    // model driving every robot, as jamlab gave them before the redesign of issue 21 (commit
    // e2a7133 of main, which also gave every summary hash here; since then the summaries'
// configuration records five more keys, robot.protective_stop_dwell, robot.sensing_range and
// circuit.insert_interval, insert_gap and insert_position, and nothing else in them changed).
// Issue 22 changed the fleet run's summary on purpose: its configuration has no top-level
// control (the fleets' own say what drove them), and, cut at 60 s by its duration short of its
// laps, circulating_time is null with cut_at = 60.
    {"fleet-stern-ring", "stern-ring/ring.toml --set duration=60 --set fleet.av.human_until=30",
     "f7e7fb2ad9bc88566ede6bec1281ea56fe94dbffbc5365d0423bda1d65ef151d", nullptr, "33467e8dce415d1bf260c98c465316cbf78faff1ecc02415ceee81e0e642c455"},
    {"sumo-idm-20", "circuit-acc1-20.toml --set circuit.laps=5 --set control=sumo:IDM", "fc1bec3f66c3646287d173016da005f6bc17eeed86ee12aed4f622a8254fba77", nullptr,
     "b0d9fd6e787e93ffec27cf04f4e089657d07bec81589da54c9e2047629b3fefc"},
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
