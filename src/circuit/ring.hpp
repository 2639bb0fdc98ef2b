#pragma once
// Geometry of robots on a closed single-lane loop, free of any simulator: who precedes whom,
// the bumper gap to it, and each robot's odometer and lap count from its loop position.
//
// On a loop a simulator's own leader query can return the robot itself, or nothing beyond
// its look-ahead; here the leader is the next robot ahead in loop order, found once by
// sorting and re-checked each step in O(N) (robots cannot pass on one lane, so the order
// only changes after a collision).

#include <Eigen/Core>

#include <vector>

namespace jamlab::circuit {

class Ring {
 public:
  // perimeter [m]; robot_length [m] (front to back bumper); positions: each robot's front
  // bumper along the loop [m], in [0, perimeter).
  Ring(double perimeter, double robot_length, const Eigen::ArrayXd& initial_positions);
  // Vehicles of different lengths [m] each (mixed traffic): the gap is to the back of the one ahead.
  Ring(double perimeter, const Eigen::ArrayXd& lengths, const Eigen::ArrayXd& initial_positions);
  // Some vehicles not on the loop yet (present[i] false; their positions are ignored): they
  // are nobody's leader and have none, until enter().
  Ring(double perimeter, const Eigen::ArrayXd& lengths, const Eigen::ArrayXd& initial_positions,
       std::vector<bool> present);

  // A vehicle comes onto the loop at `position` [m]; its odometer starts at 0.
  void enter(Eigen::Index robot, double position);
  bool present(Eigen::Index robot) const { return present_[static_cast<std::size_t>(robot)]; }

  // Takes each robot's new loop position (ignored for one not present) and advances
  // odometers, laps, leaders and gaps.
  void update(const Eigen::ArrayXd& positions);

  double perimeter() const { return perimeter_; }
  Eigen::Index size() const { return position_.size(); }
  const Eigen::ArrayXd& position() const { return position_; }  // s [m]
  const Eigen::ArrayXd& distance() const { return distance_; }  // cumulative odometer [m]
  int laps(Eigen::Index robot) const;                            // completed laps
  // Index of the preceding robot, or -1 when the robot is alone on the loop (or not on it).
  int leader(Eigen::Index robot) const { return leader_[robot]; }
  // Bumper-to-bumper gap to the preceding robot [m]; +inf when alone (or not on the loop).
  const Eigen::ArrayXd& gap() const { return gap_; }

  // The room for a vehicle of `length` [m] to come onto the loop with its front at `at` [m]:
  // the bumper gaps it would have to the present vehicle ahead and the present vehicle behind
  // would have to it (negative where they overlap; +inf with none present), and which vehicle
  // that is behind (-1: none).
  struct Room {
    double ahead;
    double behind;
    int follower;
  };
  Room roomAt(double at, double length) const;

  // Forward distance from a to b along the loop, in [0, perimeter).
  double ahead(double from, double to) const;

 private:
  void sortOrder();
  bool orderStillValid() const;
  void computeLeadersAndGaps();

  double perimeter_;
  Eigen::ArrayXd length_;  // m, per robot
  Eigen::ArrayXd position_;
  Eigen::ArrayXd distance_;
  Eigen::ArrayXd gap_;
  std::vector<bool> present_;  // per robot: on the loop
  std::vector<int> order_;   // indices of the robots present, by increasing loop position
  std::vector<int> leader_;  // per robot
};

}  // namespace jamlab::circuit
