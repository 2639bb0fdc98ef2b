#include "circuit/loop_tracker.hpp"

#include <fmt/format.h>

#include <utility>

#include "common/errors.hpp"

namespace jamlab::circuit {

LoopTracker::LoopTracker(std::vector<double> edge_offsets, double perimeter, std::vector<std::size_t> start_edges,
                         std::vector<double> start_lane_positions)
    : edge_offsets_(std::move(edge_offsets)),
      perimeter_(perimeter),
      edges_(std::move(start_edges)),
      lane_positions_(std::move(start_lane_positions)) {}

void LoopTracker::update(const std::vector<double>& lane_positions, Eigen::ArrayXd& positions) {
  positions.resize(static_cast<Eigen::Index>(lane_positions.size()));
  for (std::size_t i = 0; i < lane_positions.size(); ++i) {
    const double lane_position = lane_positions[i];
    if (lane_position < 0.0) throw SimulationError(fmt::format("robot {} left the loop's edges", i));
    if (lane_position < lane_positions_[i]) edges_[i] = (edges_[i] + 1) % edge_offsets_.size();
    lane_positions_[i] = lane_position;
    const double s = edge_offsets_[edges_[i]] + lane_position;
    positions[static_cast<Eigen::Index>(i)] = s >= perimeter_ ? s - perimeter_ : s;
  }
}

}  // namespace jamlab::circuit
