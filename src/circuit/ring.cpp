#include "circuit/ring.hpp"

#include <algorithm>
#include <cmath>

#include "control/control_law.hpp"

namespace jamlab::circuit {
namespace {

// An odometer that has just reached a whole lap may read a hair below it after summing
// thousands of steps; counts within this much of a lap boundary as on it [m].
constexpr double kLapTolerance = 1e-6;

}  // namespace

Ring::Ring(double perimeter, double robot_length, const Eigen::ArrayXd& initial_positions)
    : Ring(perimeter, Eigen::ArrayXd::Constant(initial_positions.size(), robot_length), initial_positions) {}

Ring::Ring(double perimeter, const Eigen::ArrayXd& lengths, const Eigen::ArrayXd& initial_positions)
    : Ring(perimeter, lengths, initial_positions, std::vector<bool>(static_cast<std::size_t>(initial_positions.size()), true)) {}

Ring::Ring(double perimeter, const Eigen::ArrayXd& lengths, const Eigen::ArrayXd& initial_positions,
           std::vector<bool> present)
    : perimeter_(perimeter),
      length_(lengths),
      position_(initial_positions),
      distance_(Eigen::ArrayXd::Zero(initial_positions.size())),
      gap_(initial_positions.size()),
      present_(std::move(present)),
      leader_(static_cast<std::size_t>(initial_positions.size()), -1) {
  sortOrder();
  computeLeadersAndGaps();
}

void Ring::enter(Eigen::Index robot, double position) {
  present_[static_cast<std::size_t>(robot)] = true;
  position_[robot] = position;
  distance_[robot] = 0.0;
  sortOrder();
  computeLeadersAndGaps();
}

double Ring::ahead(double from, double to) const {
  const double d = std::fmod(to - from, perimeter_);
  return d < 0.0 ? d + perimeter_ : d;
}

Ring::Room Ring::roomAt(double at, double length) const {
  Room room{control::kNoLeader, control::kNoLeader, -1};
  for (int j : order_) {
    room.ahead = std::min(room.ahead, ahead(at, position_[j]) - length_[j]);  // its back ahead of our front
    const double behind_gap = ahead(position_[j], at) - length;               // its front behind our back
    if (behind_gap < room.behind) {
      room.behind = behind_gap;
      room.follower = j;
    }
  }
  return room;
}

int Ring::laps(Eigen::Index robot) const {
  return static_cast<int>(std::floor((distance_[robot] + kLapTolerance) / perimeter_));
}

void Ring::update(const Eigen::ArrayXd& positions) {
  for (Eigen::Index i = 0; i < position_.size(); ++i) {
    if (!present_[static_cast<std::size_t>(i)]) continue;
    distance_[i] += ahead(position_[i], positions[i]);  // robots only move forward
    position_[i] = positions[i];
  }
  if (!orderStillValid()) {
    sortOrder();
  }
  computeLeadersAndGaps();
}

void Ring::sortOrder() {
  order_.clear();
  for (std::size_t i = 0; i < present_.size(); ++i) {
    if (present_[i]) order_.push_back(static_cast<int>(i));
  }
  std::stable_sort(order_.begin(), order_.end(), [this](int a, int b) { return position_[a] < position_[b]; });
}

// The forward distances between consecutive robots of a cyclic sequence add up to a whole
// number of perimeters; exactly one perimeter iff the sequence is in loop order.
bool Ring::orderStillValid() const {
  const std::size_t n = order_.size();
  double around = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    around += ahead(position_[order_[k]], position_[order_[(k + 1) % n]]);
  }
  return around < 1.5 * perimeter_;
}

void Ring::computeLeadersAndGaps() {
  const std::size_t n = order_.size();
  gap_.setConstant(control::kNoLeader);  // for the robots not present
  if (n == 0) return;
  if (n == 1) {
    leader_[static_cast<std::size_t>(order_[0])] = -1;
    gap_[order_[0]] = control::kNoLeader;
    return;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const int self = order_[k];
    const int front = order_[(k + 1) % n];
    leader_[static_cast<std::size_t>(self)] = front;
    gap_[self] = ahead(position_[self], position_[front]) - length_[front];
  }
}

}  // namespace jamlab::circuit
