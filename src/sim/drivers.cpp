#include "sim/drivers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/format_time.hpp"
#include "config/law_contexts.hpp"

namespace jamlab::sim {

SensingDelay::SensingDelay(double delay, double step_length, bool stopped_ahead)
    : slots_(1 + static_cast<std::size_t>(std::lround(delay / step_length))), stopped_ahead_(stopped_ahead) {}

void SensingDelay::apply(control::Observations& observations) {
  const Eigen::Index n = observations.gap.size();
  if (gap_.empty()) {
    gap_.assign(slots_, Eigen::ArrayXd(n));
    leader_speed_.assign(slots_, Eigen::ArrayXd(n));
    if (stopped_ahead_) stopped_ahead_readings_.assign(slots_, Eigen::ArrayXd(n));
  }
  const std::size_t slot = readings_ % slots_;
  gap_[slot] = observations.gap;
  leader_speed_[slot] = observations.leader_speed;
  if (stopped_ahead_) stopped_ahead_readings_[slot] = observations.stopped_ahead;
  ++readings_;
  const std::size_t oldest = readings_ < slots_ ? 0 : readings_ % slots_;
  observations.gap = gap_[oldest];
  observations.leader_speed = leader_speed_[oldest];
  if (stopped_ahead_) observations.stopped_ahead = stopped_ahead_readings_[oldest];
}

void LeaderReadings::remember(const control::Observations& observations) {
  leader_ = observations.leader;
  leader_speed_ = observations.leader_speed;
}

void LeaderReadings::apply(const control::Decisions& last_decisions, control::Observations& o) {
  const bool first = leader_.size() != o.leader.size();
  // The modes still held are those of the last step's decisions.
  const bool modes = trigger_ == control::DamperTrigger::congested_leader && last_decisions.mode.size() == o.leader.size();
  for (Eigen::Index i = 0; i < o.leader.size(); ++i) {
    const int leader = o.leader[i];
    o.leader_speed_drop[i] = !first && leader >= 0 && leader == leader_[i] ? leader_speed_[i] - o.leader_speed[i] : 0.0;
    o.leader_mode[i] = modes && leader >= 0 ? last_decisions.mode[leader] : 0;
  }
}

void DecelerationBound::apply(const LawGroups& groups, const std::vector<bool>& present, const std::vector<bool>& commanded,
                              StepContext& step) {
  const double dt = step.step_length;
  Eigen::ArrayXd& command = step.decisions.command;
  const Eigen::ArrayXd& speed = step.observations.speed;
  for (std::size_t vehicle = 0; vehicle < present.size(); ++vehicle) {
    if (!groups.lawDriven(vehicle) || !present[vehicle]) continue;
    const auto i = static_cast<Eigen::Index>(vehicle);
    command[i] = std::max(command[i], speed[i] - types_.max_decelerations[i] * dt);
    if (!groups.userLaw(vehicle) && !commanded[vehicle]) continue;
    const double deceleration = (speed[i] - command[i]) / dt;
    if (deceleration > types_.braking_rates[i] * (1.0 + 1e-9)) {  // a rounding error is not braking harder
      ++over_steps_;
      if (deceleration > strongest_) {
        strongest_ = deceleration;
        strongest_vehicle_ = i;
        strongest_time_ = step.time();
      }
    }
  }
}

std::vector<std::string> DecelerationBound::warnings() const {
  if (over_steps_ == 0) return {};
  const auto i = strongest_vehicle_;
  return {fmt::format("a law braked harder than robot.braking_rate in {} vehicle-step{}, the strongest {:.1f} m/s² "
                      "(robot {}, braking rate {} m/s²) at t = {} s; SUMO drives a law's command as given, and "
                      "robot.max_deceleration bounds it (docs/experiments.md)",
                      over_steps_, over_steps_ == 1 ? "" : "s", strongest_, i, types_.braking_rates[i],
                      formatNumber(strongest_time_))};
}

SpeedNoise::SpeedNoise(double sigma, std::uint64_t seed) : sigma_(sigma), source_(seed), noise_(0.0, sigma > 0.0 ? sigma : 1.0) {}

void SpeedNoise::apply(const LawGroups& groups, const std::vector<bool>& present, control::Decisions& decisions) {
  if (!(sigma_ > 0.0) || !groups.anyLaw()) return;
  for (Eigen::Index i = 0; i < decisions.command.size(); ++i) {
    const double noise = noise_(source_);  // drawn for every vehicle, so the stream never depends on modes
    // A law's free driving: never a vehicle SUMO drives (mode 0).
    if (decisions.mode[i] == 3 && present[static_cast<std::size_t>(i)]) {
      decisions.command[i] = std::clamp(decisions.command[i] + noise, 0.0, groups.types().speed_limits[i]);
    }
  }
}

void Perturbation::apply(const LawGroups& groups, const std::vector<bool>& present, StepContext& step) const {
  const double t = step.time();
  if (!(settings_.duration > 0.0) || t < settings_.start || t >= settings_.start + settings_.duration) return;
  const Eigen::Index i = settings_.robot;
  const auto vehicle = static_cast<std::size_t>(i);
  if (!present[vehicle]) return;
  control::Decisions& d = step.decisions;
  d.command[i] = std::max(0.0, step.observations.speed[i] - groups.types().braking_rates[i] * step.step_length);
  d.mode[i] = 1;
  d.damper[i] = groups.lawDriven(vehicle) ? static_cast<int>(control::Damper::none) : -1;
  d.stickiness[i] = 0.0;
}

Behaviour::Behaviour(const config::Experiment& e, Eigen::Index vehicles)
    : behaviour_(e.behaviour, config::lawContext(e).parameters, config::lawContext(e).robot_length, e.run.step_length,
                 e.run.seed, vehicles) {}

void Behaviour::apply(const LawGroups& groups, const std::vector<bool>& present, StepContext& step) {
  control::Decisions& d = step.decisions;
  held_.clear();
  bool any = false;
  for (std::size_t i = 0; i < present.size(); ++i) {
    if (groups.lawDriven(i) && present[i]) {
      any = true;
      continue;
    }
    const auto k = static_cast<Eigen::Index>(i);
    held_.emplace_back(k, d.command[k]);
    d.command[k] = step.observations.speed[k];  // a finite stand-in, restored below
  }
  if (any) behaviour_.apply(step.time(), step.observations, d);
  for (const auto& [k, command] : held_) d.command[k] = command;
}

}  // namespace jamlab::sim
