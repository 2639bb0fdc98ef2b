#include "sim/circuit_scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "circuit/scenario_files.hpp"
#include "common/errors.hpp"
#include "common/format_time.hpp"
#include "config/law_contexts.hpp"
#include "config/placement.hpp"

namespace jamlab::sim {
namespace {

// How far SUMO may put a robot from where the placement asked before we call it a mismatch [m].
constexpr double kPlacementTolerance = 1e-6;

std::vector<std::string> vehicleIds(int robots) {
  std::vector<std::string> ids;
  for (int i = 0; i < robots; ++i) {
    ids.push_back(circuit::vehicleId(static_cast<std::size_t>(i), static_cast<std::size_t>(robots)));
  }
  return ids;
}

// For each robot, the bumper distance along the loop to the back of the first robot ahead
// slower than `stopped` [m/s] (its gap if its leader is one; a lone stopped robot finds
// itself a lap ahead), +inf if none is that slow. Walks the loop backwards once from a
// stopped robot: O(N).
void distanceToStoppedAhead(const circuit::Ring& ring, const std::vector<double>& speeds, double stopped,
                            const Eigen::ArrayXd& lengths, Eigen::ArrayXd& out) {
  const Eigen::Index n = ring.size();
  out.setConstant(n, control::kNoLeader);
  Eigen::Index first_stopped = -1;
  Eigen::Index present = 0;  // robots on the loop (all but with the insert placement)
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!ring.present(i)) continue;
    ++present;
    if (first_stopped < 0 && speeds[static_cast<std::size_t>(i)] < stopped) first_stopped = i;
  }
  if (first_stopped < 0 || present == 1) return;
  std::vector<Eigen::Index> follower(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    if (ring.leader(i) >= 0) follower[static_cast<std::size_t>(ring.leader(i))] = i;
  }
  double distance = control::kNoLeader;
  Eigen::Index front = first_stopped;
  for (Eigen::Index step = 0; step < present; ++step) {
    const Eigen::Index self = follower[static_cast<std::size_t>(front)];
    const double gap = ring.gap()[self];
    distance = speeds[static_cast<std::size_t>(front)] < stopped ? gap : distance + lengths[front] + gap;
    out[self] = distance;
    front = self;
  }
}

}  // namespace

nlohmann::ordered_json CircuitResults::toJson() const {
  nlohmann::ordered_json json = {{"circulating_time", circulating_time ? nlohmann::ordered_json(*circulating_time) : nullptr},
          {"mean_velocity", mean_velocity},
          {"stopped_fraction", stopped_fraction},
          {"stop_events", stop_events},
          {"collisions", collisions},
          {"teleports", teleports},
          {"steps", steps},
          {"laps", {{"min", min_laps}, {"max", max_laps}}},
          {"step_oscillation", {{"robot_steps", oscillating_robot_steps}, {"fraction", oscillating_fraction}}},
          {"units",
           {{"circulating_time", "s"}, {"mean_velocity", "m/s"}, {"stopped_fraction", "1"}, {"wall_time", "s"}}}};
  if (!circulating_time) json["cut_at"] = cut_at;
  if (groups.empty()) return json;
  nlohmann::ordered_json by_group;
  for (const Group& g : groups) {
    by_group[g.name] = {{"vehicles", g.vehicles},         {"mean_velocity", g.mean_velocity},
                        {"stopped_fraction", g.stopped_fraction}, {"stop_events", g.stop_events},
                        {"laps", {{"min", g.min_laps}, {"max", g.max_laps}}}};
  }
  json["groups"] = std::move(by_group);
  return json;
}

std::vector<std::string> CircuitResults::warnings(double step_length) const {
  if (oscillating_fraction <= kOscillationWarning) return {};
  return {fmt::format("speeds oscillate from step to step in {:.0f} % of robot-steps: Δt = {} s is too coarse for "
                      "this law and these parameters (docs/experiments.md, run.step_length)",
                      100.0 * oscillating_fraction, step_length)};
}

CircuitScenario::CircuitScenario(const config::Experiment& experiment)
    : experiment_(experiment),
      law_context_(config::lawContext(experiment)),
      types_(vehicleTypes(experiment, experiment.robots)) {
  const auto n = static_cast<std::size_t>(experiment.robots);
  stopped_steps_of_.assign(n, 0);
  stop_events_of_.assign(n, 0);
  sensed_speed_.setZero(experiment.robots);
  speed_change_.setZero(experiment.robots);
  if (experiment.circuit.placement == config::Placement::insert) {
    next_route_check_.assign(n, experiment.circuit.laps);
    route_length_.assign(n, (experiment.circuit.laps + 2) * static_cast<int>(experiment.loop.edges.size()));
  }
}

void CircuitScenario::open(const std::filesystem::path& directory, const sumo::LiveView& live_view, bool take_control) {
  const config::Experiment& e = experiment_;
  const auto intended = config::initialPositions(e);
  const auto configuration = circuit::writeScenarioFiles(e, intended, directory);
  try {
    std::vector<std::string> segments;  // edges and internal lanes, so that a place on either resolves
    for (const network::Segment& segment : e.loop.segments) segments.push_back(segment.id);
    session_ = sumo::openSession({configuration, directory / "sumo.log", vehicleIds(e.robots), segments,
                                  take_control, live_view, intended.size()});
  } catch (const sumo::LoadError& error) {
    // jamlab writes the rest of the scenario from checked input; the routes file carries the
    // free vType attributes (checked against SUMO's schema), the net is the user's own.
    if (error.file().filename() == "circuit.rou.xml") {
      throw InputError(fmt::format("{}: sumo.parameters: SUMO refuses the robots' vehicle type: {}", e.source.string(),
                                   error.what()));
    }
    throw InputError(fmt::format("{}: circuit.net: SUMO cannot load {} ({}; SUMO's messages above say why)",
                                 e.source.string(), e.circuit.net.string(), error.what()));
  }
  checkLoopMatchesNet(intended);
}

void CircuitScenario::checkLoopMatchesNet(const std::vector<double>& intended) {
  const auto& c = experiment_.circuit;
  const auto& segments = experiment_.loop.segments;
  std::vector<double> lengths;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    // SUMO takes a lane's length from the file, as the loader did: a difference means a net
    // SUMO reads otherwise than jamlab, and every loop position would be off.
    const double length = session_->edgeLength(static_cast<int>(k));
    if (std::abs(length - segments[k].length) > kPlacementTolerance) {
      throw InputError(fmt::format("{}: circuit.net: SUMO loads '{}' of {} as {} m long, its file says {} m",
                                   experiment_.source.string(), segments[k].id, c.net.string(), length,
                                   segments[k].length));
    }
    lengths.push_back(segments[k].length);
  }
  std::vector<std::size_t> start_segments;
  std::vector<double> start_lane_positions;
  for (std::size_t i = 0; i < intended.size(); ++i) {
    const sumo::RobotPlace r = session_->place(i);
    const double s = r.edge < 0 ? -1.0 : segments[static_cast<std::size_t>(r.edge)].offset + r.lane_position;
    if (std::abs(s - intended[i]) > kPlacementTolerance) {
      throw SimulationError(fmt::format("SUMO placed robot {} at {} m instead of {} m", i, s, intended[i]));
    }
    start_segments.push_back(static_cast<std::size_t>(r.edge));
    start_lane_positions.push_back(r.lane_position);
  }
  // Robots that enter later (the insert placement) are left out until they do.
  const std::size_t entered = intended.size();
  start_segments.resize(static_cast<std::size_t>(experiment_.robots), 0);
  start_lane_positions.resize(static_cast<std::size_t>(experiment_.robots), 0.0);
  loop_.emplace(std::move(lengths), std::move(start_segments), std::move(start_lane_positions));
  for (std::size_t i = entered; i < static_cast<std::size_t>(experiment_.robots); ++i) loop_->leaveOut(i);
}

// With the insert placement the robots that entered first drive more laps than `laps` + 2,
// the length of the route they share: every `laps` laps each robot's route is checked, and
// renewed from its current edge for laps + 3 more loops when fewer than laps + 2 are left.
void CircuitScenario::extendRoutes() {
  const auto& c = experiment_.circuit;
  if (c.placement != config::Placement::insert) return;
  const auto loop_edges = static_cast<int>(experiment_.loop.edges.size());
  for (Eigen::Index i = 0; i < ring_->size(); ++i) {
    const auto robot = static_cast<std::size_t>(i);
    if (!ring_->present(i) || ring_->laps(i) < next_route_check_[robot]) continue;
    next_route_check_[robot] = ring_->laps(i) + c.laps;
    const int index = session_->routeIndex(robot);
    if (route_length_[robot] - index >= (c.laps + 2) * loop_edges) continue;
    std::vector<std::string> route;
    for (int k = 0; k < (c.laps + 3) * loop_edges; ++k) {
      route.push_back(experiment_.loop.edges[static_cast<std::size_t>((index + k) % loop_edges)]);
    }
    session_->setRoute(robot, route);
    route_length_[robot] = static_cast<int>(route.size());
  }
}

// The insert placement: the next robot enters at rest at circuit.insert_position once its
// time has come (robot k at k × circuit.insert_interval at the earliest, after robot k − 1)
// and the insert gap is free ahead of that place and the room behind it (the gap, or the gap
// plus the braking distance of the robot behind), measured as the laws measure distance; at
// most one a step.
void CircuitScenario::insertNext(double time) {
  const auto& c = experiment_.circuit;
  if (c.placement != config::Placement::insert) return;
  Eigen::Index next = 0;
  while (next < ring_->size() && ring_->present(next)) ++next;
  if (next == ring_->size() || time < static_cast<double>(next) * c.insert_interval - 1e-9) return;
  const circuit::Ring::Room room = ring_->roomAt(c.insert_position, types_.lengths[next]);
  const control::ControlParameters& control = law_context_.parameters;
  const auto distance = [&](double gap) { return control::interRobotDistance(control, law_context_.robot_length, gap); };
  const double gap = config::insertGap(experiment_);
  double behind = gap;  // m
  if (c.insert_room_behind == config::InsertRoomBehind::braking && room.follower >= 0) {
    behind += control::brakingDistance(control, speeds_[static_cast<std::size_t>(room.follower)]);
  }
  if (distance(room.ahead) < gap - 1e-9 || distance(room.behind) < behind - 1e-9) {
    failIfNeverEntering(next, time);
    return;
  }
  const auto robot = static_cast<std::size_t>(next);
  const network::Where where = experiment_.loop.locate(c.insert_position);
  session_->insert(robot, "loop", "robot", static_cast<int>(where.segment), where.position);
  const sumo::RobotPlace r = session_->place(robot);
  if (r.edge != static_cast<int>(where.segment) || std::abs(r.lane_position - where.position) > kPlacementTolerance) {
    throw SimulationError(fmt::format("SUMO inserted robot {} at {} m of segment {} instead of {} m of segment {}", next,
                                      r.lane_position, r.edge, where.position, where.segment));
  }
  route_length_[robot] = (c.laps + 2) * static_cast<int>(experiment_.loop.edges.size());
  lane_positions_[robot] = where.position;
  speeds_[robot] = 0.0;
  loop_->enter(robot, where.segment, where.position);
  positions_[next] = c.insert_position;
  ring_->enter(next, c.insert_position);
}

// A robot that has not entered when every robot on the loop has driven all its laps cannot
// take part in the experiment asked for (the flow left the insert gap free nowhere in that time:
// a moving flow spaced closer than the gap, say); said then, rather than at max_time.
void CircuitScenario::failIfNeverEntering(Eigen::Index waiting, double time) const {
  const auto& c = experiment_.circuit;
  for (Eigen::Index i = 0; i < ring_->size(); ++i) {
    if (ring_->present(i) && ring_->laps(i) < c.laps) return;
  }
  throw SimulationError(fmt::format(
      "robot {} of {} had not entered when every robot on the loop had driven its {} laps (t = {} s): "
      "circuit.insert_gap = {} m was not free ahead of and behind circuit.insert_position = {} m{} in all that time "
      "(a smaller insert_gap, or fewer robots)",
      waiting, ring_->size(), c.laps, formatNumber(time), formatNumber(config::insertGap(experiment_)),
      formatNumber(c.insert_position),
      c.insert_room_behind == config::InsertRoomBehind::braking ? " (behind, with the braking distance of the robot there)"
                                                               : ""));
}

void CircuitScenario::sense(const StepContext& step) {
  session_->readMotion(lane_positions_, speeds_);
  loop_->update(lane_positions_, speeds_, step.step_length, positions_);
  if (ring_) {
    ring_->update(positions_);
  } else {
    std::vector<bool> present(static_cast<std::size_t>(experiment_.robots));
    for (std::size_t i = 0; i < present.size(); ++i) present[i] = session_->active(i);
    ring_.emplace(experiment_.loop.perimeter, types_.lengths, positions_, std::move(present));
  }
  insertNext(step.time());
  extendRoutes();
  // Stop events and step-to-step oscillations, from the speeds of this sense and the last.
  const double stopped = experiment_.control.stopped_speed;
  for (Eigen::Index i = 0; i < ring_->size(); ++i) {
    if (!ring_->present(i)) continue;  // not on the loop yet: at rest, no leader (the ring's gap is +inf)
    const auto robot = static_cast<std::size_t>(i);
    const double previous_speed = sensed_speed_[i];
    const double speed = speeds_[robot];
    const double change = step.steps > 0 ? speed - previous_speed : 0.0;
    const double oscillation_step = kOscillationStep * types_.speed_limits[i];
    if (std::abs(speed_change_[i]) >= oscillation_step && std::abs(change + speed_change_[i]) <= 0.1 * std::abs(speed_change_[i])) {
      ++oscillating_robot_steps_;
    }
    speed_change_[i] = change;
    sensed_speed_[i] = speed;
    if (step.steps > 0 && speed < stopped) {
      ++stopped_robot_steps_;
      ++stopped_steps_of_[robot];
      if (previous_speed >= stopped) {
        ++stop_events_;
        ++stop_events_of_[robot];
      }
    }
  }
}

void CircuitScenario::observe(StepContext& step) {
  control::Observations& o = step.observations;
  for (Eigen::Index i = 0; i < ring_->size(); ++i) {
    if (!ring_->present(i)) continue;  // the kernel's neutral entries
    const int leader = ring_->leader(i);
    o.speed[i] = speeds_[static_cast<std::size_t>(i)];
    o.leader[i] = leader;
    o.leader_speed[i] = leader >= 0 ? speeds_[static_cast<std::size_t>(leader)] : 0.0;
  }
  o.gap = ring_->gap();
  o.destination.setConstant(control::kNoDestination);  // robots never stop on the circuit
  if (experiment_.control.trigger == control::DamperTrigger::stopped_ahead) {
    distanceToStoppedAhead(*ring_, speeds_, experiment_.control.stopped_speed, types_.lengths, o.stopped_ahead);
  }
}

Whereabouts CircuitScenario::whereabouts(std::size_t vehicle) const {
  const auto i = static_cast<Eigen::Index>(vehicle);
  // SUMO's edge: the tracker follows every change it makes.
  return {ring_->laps(i), ring_->position()[i], ring_->distance()[i],
          experiment_.loop.segments[loop_->segment(vehicle)].id};
}

bool CircuitScenario::finished(const StepContext&) const {
  for (Eigen::Index i = 0; i < ring_->size(); ++i) {
    if (ring_->laps(i) < experiment_.circuit.laps) return false;
  }
  return true;
}

std::string CircuitScenario::shortOfGoal() const {
  return fmt::format("a robot still short of its {} laps", experiment_.circuit.laps);
}

// Done when its slowest robot has driven every lap (or the duration is up).
Progress CircuitScenario::progress(const StepContext& step) const {
  const auto& c = experiment_.circuit;
  const double lap_fraction = ring_->distance().minCoeff() / (experiment_.loop.perimeter * c.laps);
  const double time_fraction = std::isfinite(experiment_.run.duration) ? step.time() / experiment_.run.duration : 0.0;
  int laps = c.laps;
  for (Eigen::Index i = 0; i < ring_->size(); ++i) laps = std::min(laps, ring_->laps(i));
  return {step.time(), std::clamp(std::max(lap_fraction, time_fraction), 0.0, 1.0),
          fmt::format("laps {} of {}", laps, c.laps), 0.0};
}

void CircuitScenario::finish(const StepContext&) { session_->close(); }

std::vector<std::string> CircuitScenario::warnings(const StepContext& step) const {
  return circuitResults(step).warnings(step.step_length);
}

CircuitResults CircuitScenario::circuitResults(const StepContext& step) const {
  CircuitResults r;
  const auto robots = static_cast<double>(ring_->size());
  const auto steps = static_cast<double>(step.steps);
  r.steps = step.steps;
  const double elapsed = step.time();  // s
  if (!finished(step) && elapsed >= experiment_.run.duration) {
    r.cut_at = elapsed;  // short of its laps: no circulating time
  } else {
    r.circulating_time = elapsed;  // a failed run's: when it failed
  }
  r.mean_velocity = elapsed > 0.0 ? ring_->distance().sum() / (robots * elapsed) : 0.0;
  r.stopped_fraction = step.steps > 0 ? static_cast<double>(stopped_robot_steps_) / (robots * steps) : 0.0;
  r.stop_events = stop_events_;
  r.collisions = step.collisions;
  r.teleports = step.teleports;
  r.oscillating_robot_steps = oscillating_robot_steps_;
  r.oscillating_fraction = step.steps > 0 ? static_cast<double>(oscillating_robot_steps_) / (robots * steps) : 0.0;
  for (std::size_t k = 0; k < experiment_.fleets.size(); ++k) {
    const config::FleetSettings& fleet = experiment_.fleets[k];
    const std::vector<int>& members = experiment_.fleet_members[k];
    CircuitResults::Group g;
    g.name = fleet.name;
    g.vehicles = fleet.count;
    double distance = 0.0;
    long long stopped = 0;
    g.min_laps = ring_->laps(members.front());
    g.max_laps = g.min_laps;
    for (int i : members) {
      distance += ring_->distance()[i];
      stopped += stopped_steps_of_[static_cast<std::size_t>(i)];
      g.stop_events += stop_events_of_[static_cast<std::size_t>(i)];
      g.min_laps = std::min(g.min_laps, ring_->laps(i));
      g.max_laps = std::max(g.max_laps, ring_->laps(i));
    }
    const double vehicles = static_cast<double>(fleet.count);
    g.mean_velocity = elapsed > 0.0 ? distance / (vehicles * elapsed) : 0.0;
    g.stopped_fraction = step.steps > 0 ? static_cast<double>(stopped) / (vehicles * steps) : 0.0;
    r.groups.push_back(std::move(g));
  }
  r.min_laps = ring_->laps(0);
  r.max_laps = r.min_laps;
  for (Eigen::Index i = 1; i < ring_->size(); ++i) {
    r.min_laps = std::min(r.min_laps, ring_->laps(i));
    r.max_laps = std::max(r.max_laps, ring_->laps(i));
  }
  return r;
}

}  // namespace jamlab::sim
