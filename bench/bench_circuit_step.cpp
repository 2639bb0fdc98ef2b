// One step of the stepping kernel on the real circuit in SUMO (observe, decide, actuate, SUMO's step, sense),
// reported per robot. Trajectory output is off: this is the cost of the coupling itself.

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "config/experiment.hpp"
#include "sim/circuit_scenario.hpp"
#include "sim/run.hpp"

namespace {

using namespace jamlab;
namespace fs = std::filesystem;

void BM_CircuitStep(benchmark::State& state, control::Law law) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("jamlab-bench-{}", state.range(0));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "bench.toml") << fmt::format(
      "control = \"{}\"\n[circuit]\nrobots = {}\nlaps = 1000\n[output]\ntrajectory = false\n", control::lawName(law),
      state.range(0));
  const config::Experiment experiment = config::loadExperiment(dir / "bench.toml");
  {
    sim::CircuitScenario circuit(experiment);
    sim::Run run(experiment, circuit, dir);
    for (auto _ : state) {
      if (!run.advance()) state.SkipWithError("run finished early");
    }
    run.finish();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  fs::remove_all(dir);
}
// A fixed step count (1000 laps cover it at 2.1 m/s) keeps each SUMO start to one per case;
// 1 robot costs the per-step overhead, 34 is as many as fit on the 120 m loop.
constexpr int kSteps = 20000;
BENCHMARK_CAPTURE(BM_CircuitStep, previous, control::Law::previous)->Arg(1)->Arg(20)->Arg(34)->Iterations(kSteps);
BENCHMARK_CAPTURE(BM_CircuitStep, acc1, control::Law::acc1)->Arg(1)->Arg(20)->Arg(34)->Iterations(kSteps);
BENCHMARK_CAPTURE(BM_CircuitStep, acc2, control::Law::acc2)->Arg(1)->Arg(20)->Arg(34)->Iterations(kSteps);

}  // namespace
