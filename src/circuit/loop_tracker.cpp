#include "circuit/loop_tracker.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "common/errors.hpp"

namespace jamlab::circuit {
namespace {

// How far a lane position may lie from where the speed took the robot [m]: rounding only.
constexpr double kMatchTolerance = 1e-3;
// A robot this close to a segment's end may already count as on the next one [m].
constexpr double kBoundary = 1e-9;

}  // namespace

LoopTracker::LoopTracker(std::vector<double> segment_lengths, std::vector<std::size_t> start_segments,
                         std::vector<double> start_lane_positions)
    : lengths_(std::move(segment_lengths)),
      segments_(std::move(start_segments)),
      lane_positions_(std::move(start_lane_positions)),
      present_(segments_.size(), true) {
  for (double length : lengths_) {
    offsets_.push_back(perimeter_);
    perimeter_ += length;
  }
}

void LoopTracker::update(const std::vector<double>& lane_positions, const std::vector<double>& speeds,
                         double step_length, Eigen::ArrayXd& positions) {
  positions.resize(static_cast<Eigen::Index>(lane_positions.size()));
  for (std::size_t i = 0; i < lane_positions.size(); ++i) {
    if (!present_[i]) continue;
    const double lane_position = lane_positions[i];
    if (lane_position < 0.0) throw SimulationError(fmt::format("robot {} left the loop's edges", i));
    // Where the robot's speed took it, measured from the start of its last segment; each
    // segment it may have reached is a candidate, the closest match wins.
    const double reached = lane_positions_[i] + speeds[i] * step_length;
    std::size_t segment = segments_[i];
    std::size_t best = segment;
    double best_miss = std::abs(lane_position - reached);
    double start = 0.0;
    while (start + lengths_[segment] < reached + kBoundary) {
      start += lengths_[segment];
      segment = (segment + 1) % lengths_.size();
      const double miss = std::abs(start + lane_position - reached);
      if (miss < best_miss) {
        best = segment;
        best_miss = miss;
      }
    }
    if (best_miss > kMatchTolerance) {
      throw SimulationError(fmt::format("robot {} is {} m from where its speed of {} m/s took it along the loop", i,
                                        best_miss, speeds[i]));
    }
    segments_[i] = best;
    lane_positions_[i] = lane_position;
    const double s = offsets_[best] + lane_position;
    positions[static_cast<Eigen::Index>(i)] = s >= perimeter_ ? s - perimeter_ : s;
  }
}

void LoopTracker::enter(std::size_t robot, std::size_t segment, double lane_position) {
  present_[robot] = true;
  segments_[robot] = segment;
  lane_positions_[robot] = lane_position;
}

}  // namespace jamlab::circuit
