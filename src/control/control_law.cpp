#include "control/control_law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jamlab::control {
namespace {

// Speeds reached by adding the profile's accelerations step by step carry round-off
// (14 × 0.05 is not exactly 0.7 in binary); a band starts this much below its bound.
constexpr double kSpeedTolerance = 1e-9;  // m/s

}  // namespace

bool parseLaw(std::string_view name, Law& law) {
  if (name == "previous") {
    law = Law::previous;
  } else if (name == "acc1") {
    law = Law::acc1;
  } else if (name == "acc2") {
    law = Law::acc2;
  } else {
    return false;
  }
  return true;
}

std::string_view lawName(Law law) {
  switch (law) {
    case Law::previous: return "previous";
    case Law::acc1: return "acc1";
    case Law::acc2: return "acc2";
  }
  return "?";
}

bool parseModeTwo(std::string_view name, ModeTwo& mode) {
  if (name == "stop_short") {
    mode = ModeTwo::stop_short;
  } else if (name == "brake") {
    mode = ModeTwo::brake;
  } else {
    return false;
  }
  return true;
}

std::string_view modeTwoName(ModeTwo mode) { return mode == ModeTwo::brake ? "brake" : "stop_short"; }

namespace {

// One table per reading: its names in the order of the enum.
template <class Reading, std::size_t N>
bool parseReading(std::string_view name, const std::string_view (&names)[N], Reading& reading) {
  for (std::size_t k = 0; k < N; ++k) {
    if (name == names[k]) {
      reading = static_cast<Reading>(k);
      return true;
    }
  }
  return false;
}

constexpr std::string_view kDistanceNames[] = {"bumper", "centre"};
constexpr std::string_view kTriggerNames[] = {"stopped_leader", "stopped_ahead", "congested_leader", "braking_leader"};
constexpr std::string_view kReferenceNames[] = {"gap", "room"};
constexpr std::string_view kAreaNames[] = {"kept", "removed"};
constexpr std::string_view kMovingModesNames[] = {"mode_three", "modes_two_and_three"};

}  // namespace

bool parseInterRobotDistance(std::string_view name, InterRobotDistance& reading) {
  return parseReading(name, kDistanceNames, reading);
}
std::string_view interRobotDistanceName(InterRobotDistance reading) {
  return kDistanceNames[static_cast<std::size_t>(reading)];
}
bool parseDamperTrigger(std::string_view name, DamperTrigger& trigger) {
  return parseReading(name, kTriggerNames, trigger);
}
std::string_view damperTriggerName(DamperTrigger trigger) { return kTriggerNames[static_cast<std::size_t>(trigger)]; }
bool parseStoppedReference(std::string_view name, StoppedReference& reference) {
  return parseReading(name, kReferenceNames, reference);
}
std::string_view stoppedReferenceName(StoppedReference reference) {
  return kReferenceNames[static_cast<std::size_t>(reference)];
}
bool parseObjectiveArea(std::string_view name, ObjectiveArea& area) { return parseReading(name, kAreaNames, area); }
std::string_view objectiveAreaName(ObjectiveArea area) { return kAreaNames[static_cast<std::size_t>(area)]; }
bool parseMovingDamperModes(std::string_view name, MovingDamperModes& modes) {
  return parseReading(name, kMovingModesNames, modes);
}
std::string_view movingDamperModesName(MovingDamperModes modes) {
  return kMovingModesNames[static_cast<std::size_t>(modes)];
}

std::string_view damperName(Damper damper) {
  switch (damper) {
    case Damper::none: return "none";
    case Damper::stopped: return "stopped";
    case Damper::moving: return "moving";
  }
  return "?";
}

double AccelerationProfile::at(double speed) const {
  std::size_t band = 0;
  while (band < band_speeds.size() && speed >= band_speeds[band] - kSpeedTolerance) {
    ++band;
  }
  return accelerations[band];
}

void Observations::resize(Eigen::Index robots) {
  speed.resize(robots);
  gap.resize(robots);
  leader_speed.resize(robots);
  destination.resize(robots);
  leader.setConstant(robots, -1);
  stopped_ahead.setConstant(robots, std::numeric_limits<double>::infinity());
  leader_mode.setZero(robots);
  leader_speed_drop.setZero(robots);
}

void Decisions::resize(Eigen::Index robots) {
  command.resize(robots);
  mode.resize(robots);
  damper.resize(robots);
  stickiness.resize(robots);
}

ControlLaw::ControlLaw(Law law, ControlParameters parameters, double robot_length, double step)
    : law_(law), parameters_(std::move(parameters)), robot_length_(robot_length), step_(step) {
  if (!(step_ > 0.0)) {
    throw std::invalid_argument("control step must be positive");
  }
  if (parameters_.acceleration.accelerations.size() != parameters_.acceleration.band_speeds.size() + 1) {
    throw std::invalid_argument("acceleration profile needs one more acceleration than band speeds");
  }
}

double ControlLaw::stoppingDistance(double speed) const { return control::stoppingDistance(parameters_, speed); }

double ControlLaw::objectiveAreaEnd(double speed) const { return control::objectiveAreaEnd(parameters_, speed); }

double ControlLaw::freeAcceleration(double speed) const {
  const double to_limit = (parameters_.speed_limit - speed) / step_;
  return std::clamp(parameters_.acceleration.at(speed), 0.0, std::max(0.0, to_limit));
}

double ControlLaw::speedToStopWithin(double distance) const {
  if (!std::isfinite(distance)) return std::numeric_limits<double>::infinity();
  if (distance <= 0.0) return 0.0;
  // With n full braking steps after the next one (v in [n·bΔt, (n+1)·bΔt)), the distance
  // is Δt·((n+1)·v − bΔt·n(n+1)/2); the n that fits is the largest with bΔt²·n(n+1)/2 ≤ distance.
  const double dt = step_;
  const double per_step = parameters_.braking_rate * dt;  // m/s shed per braking step
  const double n = std::floor((-1.0 + std::sqrt(1.0 + 8.0 * distance / (per_step * dt))) / 2.0);
  return (distance / dt + per_step * n * (n + 1.0) / 2.0) / (n + 1.0);
}

ControlLaw::Decision ControlLaw::decideOne(const Observations& o, Eigen::Index i) const {
  const ControlParameters& p = parameters_;
  const double v = o.speed[i];
  const double gap = seenGap(p, robot_length_, o.gap[i]);  // a leader beyond the sensing range is no leader
  const double leader_speed = o.leader_speed[i];
  const double dt = step_;
  const double distance = interRobotDistance(p, robot_length_, gap);  // m, as every mode and damper measures it
  const bool has_leader = std::isfinite(gap);
  const bool leader_stopped = has_leader && leader_speed < p.stopped_speed;

  // Which damper would act in mode 3, and the distance its eq. (1) reads.
  Damper damper = Damper::none;
  double damper_distance = distance;  // m
  if (law_ == Law::acc1 && p.trigger == DamperTrigger::stopped_ahead) {
    const double stopped_ahead = seenGap(p, robot_length_, o.stopped_ahead[i]);
    if (std::isfinite(stopped_ahead)) {
      damper = Damper::stopped;
      damper_distance = interRobotDistance(p, robot_length_, stopped_ahead);
    }
  } else if (law_ != Law::previous && leader_stopped) {
    damper = Damper::stopped;
  }
  if (damper == Damper::none && has_leader && v > leader_speed) {
    // ACC (I)'s reading of a leader "being congested" (III-B).
    const bool congested =
        (p.trigger == DamperTrigger::congested_leader && (o.leader_mode[i] == 1 || o.leader_mode[i] == 2)) ||
        (p.trigger == DamperTrigger::braking_leader && o.leader_speed_drop[i] >= p.braking_deceleration * dt);
    if (law_ == Law::acc2 || (law_ == Law::acc1 && congested)) {
      damper = Damper::moving;
    }
  }

  // Mode 1: the leader is inside the minimum safety distance; brake at b.
  if (distance < p.min_safety_distance) {
    return {std::max(0.0, v - p.braking_rate * dt), 1, Damper::none, 0.0};
  }
  // Mode 2: the leader is inside the objective control area; brake so as to stop d_min
  // short of it, judged from its position alone (the previous control knows no leader speed).
  // With the area removed, the damper behind a stopped leader (or ACC (I)'s behind a
  // congested one) takes over instead.
  const bool area_removed = p.objective_area == ObjectiveArea::removed && v > 0.0 &&
                            ((damper == Damper::stopped && leader_stopped) ||
                             (damper == Damper::moving && law_ == Law::acc1));
  if (distance < objectiveAreaEnd(v) && !area_removed) {
    const double room = distance - p.min_safety_distance;  // m, > 0 here unless v = 0
    const double deceleration = room > 0.0 && p.mode_two == ModeTwo::stop_short
                                    ? std::min(p.braking_rate, v * v / (2.0 * room))
                                    : p.braking_rate;
    const double braked = std::max(0.0, v - deceleration * dt);
    if (damper != Damper::moving || p.moving_damper_modes != MovingDamperModes::modes_two_and_three) {
      return {braked, 2, Damper::none, 0.0};
    }
    // Eq. (2) with a = −deceleration, D fixed, bounded by (4) so the speed stays >= 0.
    const double relative = v - leader_speed;
    const double d = std::min(p.moving_damper, std::max(0.0, braked / (relative * dt)));
    return {std::max(0.0, braked - d * relative * dt), 2, Damper::moving, d};
  }

  // Mode 3: accelerate at a(v) up to the limit, or hold it; ACC adds its damper here (and,
  // with damper.moving_modes = modes_two_and_three, eq. (2) to mode 2's braking above).
  const double a = freeAcceleration(v);
  const double free_speed = v + a * dt;
  if (damper == Damper::none || v <= 0.0) {
    return {free_speed, 3, Damper::none, 0.0};
  }
  if (damper == Damper::stopped) {
    // Eq. (1), D = gain / reference, bounded by (3) so the speed stays >= 0.
    const double bound = 1.0 / dt + a / v;
    const double reference = p.stopped_reference == StoppedReference::room
                                 ? damper_distance - p.min_safety_distance
                                 : damper_distance;  // m
    const double d = reference > 0.0 ? std::min(p.stopped_damper_gain / reference, bound) : bound;
    return {std::max(0.0, free_speed - d * v * dt), 3, Damper::stopped, d};
  }
  // Eq. (2), D fixed, bounded by (4); only when the robot is faster than its leader.
  const double relative = v - leader_speed;
  const double bound = v / (relative * dt) + a / relative;
  const double d = std::min(p.moving_damper, bound);
  return {std::max(0.0, free_speed - d * relative * dt), 3, Damper::moving, d};
}

void ControlLaw::decide(const Observations& observations, Decisions& decisions) const {
  const Eigen::Index robots = observations.speed.size();
  decisions.resize(robots);
  for (Eigen::Index i = 0; i < robots; ++i) {
    Decision d = decideOne(observations, i);
    // Braking to stand still at the destination is mode 2's job there: stop short of a point.
    const double at_most = speedToStopWithin(observations.destination[i]);
    if (at_most < d.command) d = {at_most, std::min(d.mode, 2), Damper::none, 0.0};
    decisions.command[i] = d.command;
    decisions.mode[i] = d.mode;
    decisions.damper[i] = static_cast<int>(d.damper);
    decisions.stickiness[i] = d.stickiness;
  }
}

}  // namespace jamlab::control
