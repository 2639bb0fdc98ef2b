// The cost of one decision per vehicle-step through the law interface, as a run pays it
// (control::decideWith: prepare the decisions, let the law decide, check every command):
// a built-in law beside user laws. Another kind of law is one more BENCHMARK_CAPTURE of
// BM_Law with a function that makes it. docs/performance.md, "Laws".

#include <benchmark/benchmark.h>

#include <functional>
#include <memory>

#include "config/experiment.hpp"
#include "config/law_contexts.hpp"
#include "config/file_digest.hpp"
#include "control/speed_law.hpp"
#include "laws/make_law.hpp"
#include "random_ring.hpp"

namespace {

using namespace jamlab;
using LawMaker = std::function<std::unique_ptr<control::SpeedLaw>(const config::Experiment&)>;

void BM_Law(benchmark::State& state, const LawMaker& make) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  config::Experiment experiment;  // the defaults: Δt = 1 s, the robots' 2.1 m/s
  const auto law = make(experiment);
  control::Observations in = bench::randomRing(n);
  control::Decisions out;
  for (auto _ : state) {
    control::decideWith(*law, in, out);
    benchmark::DoNotOptimize(out.command.data());
    in.time += in.step_length;
  }
  state.SetItemsProcessed(state.iterations() * n);
}

std::unique_ptr<control::SpeedLaw> builtin(const config::Experiment& experiment) {
  return laws::makeLaw(experiment.law, config::lawContext(experiment));  // acc1
}

// A law library as `control = "plugin:<file>"` makes it.
LawMaker plugin(const char* library) {
  return [library](const config::Experiment& experiment) {
    config::ResolvedLaw choice;
    choice.kind = config::LawChoice::Kind::plugin;
    choice.library = library;
    choice.sha256 = config::sha256OfFile(library);
    return laws::makeLaw(choice, config::lawContext(experiment));
  };
}

BENCHMARK_CAPTURE(BM_Law, acc1, builtin)->Arg(20)->Arg(1000);
BENCHMARK_CAPTURE(BM_Law, follower_stopper_plugin, plugin(JAMLAB_FOLLOWER_STOPPER))->Arg(20)->Arg(1000);
BENCHMARK_CAPTURE(BM_Law, pi_saturation_plugin, plugin(JAMLAB_PI_SATURATION))->Arg(20)->Arg(1000);

}  // namespace
