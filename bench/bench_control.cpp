// Kernel benchmarks: the control law and the ring geometry for many robots at once,
// reported per robot (items).

#include <benchmark/benchmark.h>


#include "circuit/ring.hpp"
#include "control/control_law.hpp"
#include "random_ring.hpp"

namespace {

using namespace jamlab;

void BM_ControlLaw(benchmark::State& state, control::Law law) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const control::ControlLaw control_law(law, {}, 0.5, 1.0);  // the paper's 0.5 m robots
  const control::Observations in = bench::randomRing(n);
  control::Decisions out;
  out.resize(n);
  for (auto _ : state) {
    control_law.decide(in, out);
    benchmark::DoNotOptimize(out.command.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK_CAPTURE(BM_ControlLaw, previous, control::Law::previous)->RangeMultiplier(10)->Range(20, 100000);
BENCHMARK_CAPTURE(BM_ControlLaw, acc1, control::Law::acc1)->RangeMultiplier(10)->Range(20, 100000);
BENCHMARK_CAPTURE(BM_ControlLaw, acc2, control::Law::acc2)->RangeMultiplier(10)->Range(20, 100000);

void BM_RingUpdate(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const double perimeter = 6.0 * static_cast<double>(n);
  Eigen::ArrayXd positions = Eigen::ArrayXd::LinSpaced(n, 0.0, perimeter - 6.0);
  circuit::Ring ring(perimeter, 0.5, positions);
  for (auto _ : state) {
    positions += 1.0;
    positions = (positions >= perimeter).select(positions - perimeter, positions);
    ring.update(positions);
    benchmark::DoNotOptimize(ring.gap().data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_RingUpdate)->RangeMultiplier(10)->Range(20, 100000);

}  // namespace
