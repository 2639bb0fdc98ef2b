// A Python law's cost per vehicle-step beside the built-in acc1, both through
// control::decideWith as a run calls them: the example laws of examples/laws/ (numpy,
// vectorised over vehicles) and a law that returns its speeds unchanged, the embedding's own
// overhead (five array views made, one call, the result copied back).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "control/speed_law.hpp"
#include "laws/python_law.hpp"
#include "random_ring.hpp"

namespace {

using namespace jamlab;

void runLaw(benchmark::State& state, control::SpeedLaw& law) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  control::Observations in = bench::randomRing(n);
  in.step_length = 0.5;
  control::Decisions out;
  for (auto _ : state) {
    control::decideWith(law, in, out);
    in.time += in.step_length;
    benchmark::DoNotOptimize(out.command.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}

void BM_BuiltinAcc1(benchmark::State& state) {
  control::BuiltinLaw law(control::ControlLaw(control::Law::acc1, {}, 0.5, 0.5));  // 0.5 m robots, Δt = 0.5 s
  runLaw(state, law);
}
BENCHMARK(BM_BuiltinAcc1)->Arg(20)->Arg(1000);

void BM_Python(benchmark::State& state, const std::filesystem::path& script, const char* class_name) {
  config::LawChoice choice;
  choice.kind = config::LawChoice::Kind::python;
  choice.python_script = script;
  choice.python_class = class_name;
  laws::PythonLaw law(choice, {2.1, 0.5, 1, "bench"});
  runLaw(state, law);
}

const std::filesystem::path kExamples = std::filesystem::path(JAMLAB_SOURCE_DIR) / "examples" / "laws";

// The embedding alone: a law that commands the speeds it is given.
std::filesystem::path identityLaw() {
  const auto path = std::filesystem::temp_directory_path() / "jamlab_bench_identity_law.py";
  std::ofstream(path) << "class Identity:\n"
                         "    def __init__(self, parameters, run):\n"
                         "        pass\n"
                         "    def decide(self, time, step_length, speed, gap, leader_speed, leader, destination):\n"
                         "        return speed\n";
  return path;
}

BENCHMARK_CAPTURE(BM_Python, identity, identityLaw(), "Identity")->Arg(20)->Arg(1000);
BENCHMARK_CAPTURE(BM_Python, follower_stopper, kExamples / "follower_stopper.py", "FollowerStopper")->Arg(20)->Arg(1000);
BENCHMARK_CAPTURE(BM_Python, pi_saturation, kExamples / "pi_saturation.py", "PISaturation")->Arg(20)->Arg(1000);

}  // namespace
