// Sensing on a ring of many robots: read every robot's lane position and speed from SUMO,
// turn them into loop positions and update leaders, gaps and odometers; reported per robot.
// SUMO does not step between iterations: this is the cost of reading its state, not of
// moving it. The ring has the circuit's spacing (6 m per robot) on 120 m edges, written by
// scripts/make-ring into a scratch directory.

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "circuit/loop_tracker.hpp"
#include "config/experiment.hpp"
#include "sim/circuit_scenario.hpp"
#include "sim/run.hpp"

#ifndef JAMLAB_SOURCE_DIR
#error "JAMLAB_SOURCE_DIR must name the checkout holding scripts/make-ring"
#endif

namespace {

using namespace jamlab;
namespace fs = std::filesystem;

void BM_Sensing(benchmark::State& state) {
  const auto robots = static_cast<int>(state.range(0));
  const double perimeter = 6.0 * robots;
  const int edges = std::max(4, static_cast<int>(perimeter / 120.0));  // 20 robots: the circuit's 4 × 30 m
  const fs::path dir = fs::temp_directory_path() / fmt::format("jamlab-bench-sensing-{}", robots);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string make_ring = fmt::format("{}/scripts/make-ring --perimeter {} --edges {} --out {} > /dev/null",
                                            JAMLAB_SOURCE_DIR, perimeter, edges, dir.string());
  if (std::system(make_ring.c_str()) != 0) {
    state.SkipWithError("scripts/make-ring failed");
    return;
  }
  const config::Experiment experiment = config::loadExperiment(
      dir / "ring.toml", {fmt::format("circuit.robots={}", robots), "circuit.laps=1", "output.trajectory=false"});
  {
    sim::CircuitScenario circuit(experiment);
    sim::Run run(experiment, circuit, dir);  // SUMO started, the robots inserted at rest
    const sumo::Session& session = circuit.session();
    const std::vector<double> lengths(static_cast<std::size_t>(edges), perimeter / edges);
    std::vector<std::size_t> start_edges;
    std::vector<double> start_lane_positions;
    for (std::size_t i = 0; i < session.robots(); ++i) {
      const sumo::RobotPlace place = session.place(i);
      start_edges.push_back(static_cast<std::size_t>(place.edge));
      start_lane_positions.push_back(place.lane_position);
    }
    circuit::LoopTracker loop(lengths, start_edges, start_lane_positions);
    circuit::Ring ring = circuit.ring();
    std::vector<double> lane_positions;
    std::vector<double> speeds;
    Eigen::ArrayXd positions;
    for (auto _ : state) {
      session.readMotion(lane_positions, speeds);
      loop.update(lane_positions, speeds, experiment.run.step_length, positions);
      ring.update(positions);
      benchmark::DoNotOptimize(ring.gap().data());
    }
    run.finish();
  }
  state.SetItemsProcessed(state.iterations() * robots);
  fs::remove_all(dir);
}
BENCHMARK(BM_Sensing)->Arg(20)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace
