#pragma once
// Loop positions from lane positions alone. Asking SUMO for each robot's road id costs a
// string per robot-step; instead each robot's edge is followed here: robots only move
// forward and less than one edge per step (checked when the run starts), so a robot's lane
// position falling means it has taken the next edge of the loop.

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace jamlab::circuit {

class LoopTracker {
 public:
  // edge_offsets: loop position of each edge's start, in driving order [m];
  // start_edges and start_lane_positions [m]: where each robot is at the start.
  LoopTracker(std::vector<double> edge_offsets, double perimeter, std::vector<std::size_t> start_edges,
              std::vector<double> start_lane_positions);

  // Takes each robot's new lane position [m] (negative: off the road, a SimulationError) and
  // writes its loop position [m], in [0, perimeter).
  void update(const std::vector<double>& lane_positions, Eigen::ArrayXd& positions);

  std::size_t edge(std::size_t robot) const { return edges_[robot]; }

 private:
  std::vector<double> edge_offsets_;
  double perimeter_;
  std::vector<std::size_t> edges_;
  std::vector<double> lane_positions_;  // m, at the last update
};

}  // namespace jamlab::circuit
