#pragma once
// Loop positions from lane positions alone. Asking SUMO for each robot's road id costs a
// string per robot-step; instead each robot's segment (an edge, or a junction-internal lane)
// is followed here from how far its speed took it: SUMO's Euler update moves a robot by
// exactly speed × Δt, so the segment is the one where the new lane position lies that far
// along the loop. Segments may be shorter than a step's drive (a junction's internal lane).

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace jamlab::circuit {

class LoopTracker {
 public:
  // segment_lengths: each segment of the loop in driving order [m]; start_segments and
  // start_lane_positions [m]: where each robot is at the start.
  LoopTracker(std::vector<double> segment_lengths, std::vector<std::size_t> start_segments,
              std::vector<double> start_lane_positions);

  // Takes each present robot's new lane position [m] (negative: off the road, a
  // SimulationError) and its speed over the last step [m/s], step_length Δt [s], and writes
  // its loop position [m], in [0, perimeter). A lane position that no segment explains within 1 mm is a
  // SimulationError (the robot did not drive along the loop).
  void update(const std::vector<double>& lane_positions, const std::vector<double>& speeds, double step_length,
              Eigen::ArrayXd& positions);

  // A robot not on the loop yet: update() skips it (its lane position and speed are not
  // read) until enter() says where it came onto the loop.
  void leaveOut(std::size_t robot) { present_[robot] = false; }
  void enter(std::size_t robot, std::size_t segment, double lane_position);

  std::size_t segment(std::size_t robot) const { return segments_[robot]; }
  double perimeter() const { return perimeter_; }

 private:
  std::vector<double> lengths_;  // m, per segment
  std::vector<double> offsets_;  // m, loop position of each segment's start
  double perimeter_ = 0.0;
  std::vector<std::size_t> segments_;
  std::vector<double> lane_positions_;  // m, at the last update
  std::vector<bool> present_;
};

}  // namespace jamlab::circuit
