#include "circuit/circuit_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "circuit/scenario_files.hpp"
#include "common/errors.hpp"
#include "laws/make_law.hpp"

namespace jamlab::circuit {
namespace {

// How far SUMO may put a robot from where the placement asked before we call it a mismatch [m].
constexpr double kPlacementTolerance = 1e-6;

std::vector<std::string> vehicleIds(int robots) {
  std::vector<std::string> ids;
  for (int i = 0; i < robots; ++i) ids.push_back(vehicleId(static_cast<std::size_t>(i), static_cast<std::size_t>(robots)));
  return ids;
}

// For each robot, the bumper distance along the loop to the back of the first robot ahead
// slower than `stopped` [m/s] (its gap if its leader is one; a lone stopped robot finds
// itself a lap ahead), +inf if none is that slow. Walks the loop backwards once from a
// stopped robot: O(N).
void distanceToStoppedAhead(const Ring& ring, const std::vector<double>& speeds, double stopped,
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

// A group's part of the run's observations: its vehicles' rows, in its order.
void gather(const control::Observations& all, const std::vector<Eigen::Index>& members, control::Observations& part) {
  const auto m = static_cast<Eigen::Index>(members.size());
  if (part.speed.size() != m) part.resize(m);
  part.time = all.time;
  part.step_length = all.step_length;
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::Index i = members[static_cast<std::size_t>(k)];
    part.speed[k] = all.speed[i];
    part.gap[k] = all.gap[i];
    part.leader_speed[k] = all.leader_speed[i];
    part.leader[k] = all.leader[i];  // an index among all the run's vehicles, as the law is told
    part.destination[k] = all.destination[i];
    part.stopped_ahead[k] = all.stopped_ahead[i];
    part.leader_mode[k] = all.leader_mode[i];
    part.leader_speed_drop[k] = all.leader_speed_drop[i];
  }
}

void scatter(const control::Decisions& part, const std::vector<Eigen::Index>& members, control::Decisions& all) {
  for (std::size_t k = 0; k < members.size(); ++k) {
    const Eigen::Index i = members[k];
    const auto from = static_cast<Eigen::Index>(k);
    all.command[i] = part.command[from];
    all.mode[i] = part.mode[from];
    all.damper[i] = part.damper[from];
    all.stickiness[i] = part.stickiness[from];
  }
}

}  // namespace

nlohmann::ordered_json CircuitResults::toJson() const {
  nlohmann::ordered_json json = {{"circulating_time", circulating_time},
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

CircuitRun::CircuitRun(const config::Experiment& experiment, const std::filesystem::path& directory,
                       const sumo::LiveView& live_view)
    : experiment_(experiment),
      noise_source_(experiment.run.seed),
      noise_(0.0, experiment.noise.sigma > 0.0 ? experiment.noise.sigma : 1.0),
      behaviour_(experiment.behaviour, experiment.control, experiment.run.step_length, experiment.run.seed,
                 experiment.circuit.robots) {
  const Eigen::Index n = experiment.circuit.robots;
  group_of_.assign(static_cast<std::size_t>(n), 0);
  lengths_.setConstant(n, experiment.robot.length);
  speed_limits_.setConstant(n, experiment.control.speed_limit);
  braking_rates_.setConstant(n, experiment.control.braking_rate);
  law_driven_.assign(static_cast<std::size_t>(n), false);
  stopped_steps_of_.assign(static_cast<std::size_t>(n), 0);
  stop_events_of_.assign(static_cast<std::size_t>(n), 0);
  // In place: a law may keep a reference to the settings it was made from.
  groups_.reserve(std::max<std::size_t>(1, experiment.fleets.size()));
  if (experiment.fleets.empty()) {
    Group& all = groups_.emplace_back();
    for (Eigen::Index i = 0; i < n; ++i) all.members.push_back(i);
    all.settings = experiment;
    all.law = laws::makeLaw(experiment.run.control, all.settings);
    all.driving = all.law != nullptr;  // SUMO hands every robot over when it opens (take_control)
  }
  for (const config::FleetSettings& fleet : experiment.fleets) {
    Group& group = groups_.emplace_back();
    group.name = fleet.name;
    group.settings = config::fleetExperiment(experiment, fleet);
    try {
      group.law = laws::makeLaw(group.settings.run.control, group.settings);
    } catch (const InputError& error) {
      throw InputError(fmt::format("fleet {}: {}", fleet.name, error.what()));  // a user law refusing the fleet's [law]
    }
    group.human_until = fleet.human_until;
    for (int i : fleet.members) {
      group.members.push_back(i);
      group_of_[static_cast<std::size_t>(i)] = groups_.size() - 1;
      lengths_[i] = fleet.robot.length;
      speed_limits_[i] = fleet.parameters.speed_limit;
      braking_rates_[i] = fleet.parameters.braking_rate;
    }
  }
  const auto intended = initialPositions(experiment);
  const auto configuration = writeScenarioFiles(experiment, intended, directory);
  try {
    std::vector<std::string> segments;  // edges and internal lanes, so that a place on either resolves
    for (const network::Segment& segment : experiment.circuit.loop.segments) segments.push_back(segment.id);
    // With fleets each group's speed is taken when its law starts to drive it (decideGroups).
    const bool take_all = experiment.fleets.empty() && !experiment.run.control.drivenBySumo();
    sumo::SessionOptions options{configuration, directory / "sumo.log", vehicleIds(experiment.circuit.robots), segments,
                                 take_all, live_view, intended.size()};
    session_ = sumo::openSession(options);
  } catch (const sumo::LoadError& error) {
    // jamlab writes the rest of the scenario from checked input; the routes file carries the
    // free vType attributes (checked against SUMO's schema), the net is the user's own.
    if (error.file().filename() == "circuit.rou.xml") {
      throw InputError(fmt::format("{}: sumo.parameters: SUMO refuses the robots' vehicle type: {}",
                                   experiment.source.string(), error.what()));
    }
    throw InputError(fmt::format("{}: circuit.net: SUMO cannot load {} ({}; SUMO's messages above say why)",
                                 experiment.source.string(), experiment.circuit.net.string(), error.what()));
  }
  checkLoopMatchesNet(intended);
  if (experiment.output.trajectory) trajectory_.emplace(directory / "trajectories.csv", !experiment.fleets.empty());
  observations_.resize(experiment.circuit.robots);
  observations_.destination.setConstant(control::kNoDestination);  // robots never stop on the circuit
  if (experiment.circuit.placement == config::Placement::insert) {
    next_route_check_.assign(static_cast<std::size_t>(n), experiment.circuit.laps);
    route_length_.assign(static_cast<std::size_t>(n), (experiment.circuit.laps + 2) * static_cast<int>(experiment.circuit.edges.size()));
  }
  sense();
}

void CircuitRun::checkLoopMatchesNet(const std::vector<double>& intended) {
  const auto& c = experiment_.circuit;
  const auto& segments = c.loop.segments;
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
  start_segments.resize(static_cast<std::size_t>(c.robots), 0);
  start_lane_positions.resize(static_cast<std::size_t>(c.robots), 0.0);
  loop_.emplace(std::move(lengths), std::move(start_segments), std::move(start_lane_positions));
  for (std::size_t i = entered; i < static_cast<std::size_t>(c.robots); ++i) loop_->leaveOut(i);
}

// With the insert placement the robots that entered first drive more laps than `laps` + 2,
// the length of the route they share: every `laps` laps each robot's route is checked, and
// renewed from its current edge for laps + 3 more loops when fewer than laps + 2 are left.
void CircuitRun::extendRoutes() {
  const auto& c = experiment_.circuit;
  if (c.placement != config::Placement::insert) return;
  const auto loop_edges = static_cast<int>(c.edges.size());
  for (Eigen::Index i = 0; i < ring_->size(); ++i) {
    const auto robot = static_cast<std::size_t>(i);
    if (!ring_->present(i) || ring_->laps(i) < next_route_check_[robot]) continue;
    next_route_check_[robot] = ring_->laps(i) + c.laps;
    const int index = session_->routeIndex(robot);
    if (route_length_[robot] - index >= (c.laps + 2) * loop_edges) continue;
    std::vector<std::string> route;
    for (int k = 0; k < (c.laps + 3) * loop_edges; ++k) route.push_back(c.edges[static_cast<std::size_t>((index + k) % loop_edges)]);
    session_->setRoute(robot, route);
    route_length_[robot] = static_cast<int>(route.size());
  }
}

// The insert placement: the next robot enters at rest at circuit.insert_position once its
// time has come (robot k at k × circuit.insert_interval at the earliest, after robot k − 1)
// and the insert gap is free ahead of and behind that place, measured as the laws measure
// distance; at most one a step.
void CircuitRun::insertNext() {
  const auto& c = experiment_.circuit;
  if (c.placement != config::Placement::insert) return;
  Eigen::Index next = 0;
  while (next < ring_->size() && ring_->present(next)) ++next;
  if (next == ring_->size() || time() < static_cast<double>(next) * c.insert_interval - 1e-9) return;
  const double room = control::interRobotDistance(experiment_.control, ring_->roomAt(c.insert_position, lengths_[next]));
  if (room < config::insertGap(experiment_) - 1e-9) return;
  const auto robot = static_cast<std::size_t>(next);
  const network::Where where = c.loop.locate(c.insert_position);
  session_->insert(robot, "loop", "robot", static_cast<int>(where.segment), where.position);
  const sumo::RobotPlace r = session_->place(robot);
  if (r.edge != static_cast<int>(where.segment) || std::abs(r.lane_position - where.position) > kPlacementTolerance) {
    throw SimulationError(fmt::format("SUMO inserted robot {} at {} m of segment {} instead of {} m of segment {}", next,
                                      r.lane_position, r.edge, where.position, where.segment));
  }
  route_length_[robot] = (c.laps + 2) * static_cast<int>(c.edges.size());
  lane_positions_[robot] = where.position;
  speeds_[robot] = 0.0;
  loop_->enter(robot, where.segment, where.position);
  positions_[next] = c.insert_position;
  ring_->enter(next, c.insert_position);
}

double CircuitRun::time() const { return static_cast<double>(steps_) * experiment_.run.step_length; }

bool CircuitRun::advance() {
  decide();
  record();
  if (finished() || time() >= experiment_.run.duration) return false;
  if (time() >= experiment_.run.max_time) {
    throw SimulationError(fmt::format("max_time = {} s reached with a robot still short of its {} laps",
                                      experiment_.run.max_time, experiment_.circuit.laps));
  }
  if (static_cast<double>(standstill_steps_) * experiment_.run.step_length >= experiment_.run.stall_time) {
    throw SimulationError(fmt::format("every robot has stood still for stall_time = {} s (a deadlock) at t = {} s",
                                      experiment_.run.stall_time, time()));
  }
  actuate();
  sense();
  return true;
}

void CircuitRun::run() {
  while (advance()) {
  }
}

void CircuitRun::finish() {
  if (trajectory_) trajectory_->close();
  session_->close();
}

void CircuitRun::sense() {
  session_->readMotion(lane_positions_, speeds_);
  loop_->update(lane_positions_, speeds_, experiment_.run.step_length, positions_);
  const double perimeter = experiment_.circuit.perimeter;
  if (ring_) {
    ring_->update(positions_);
  } else {
    std::vector<bool> present(static_cast<std::size_t>(experiment_.circuit.robots));
    for (std::size_t i = 0; i < present.size(); ++i) present[i] = session_->active(i);
    ring_.emplace(perimeter, lengths_, positions_, std::move(present));
  }
  insertNext();
  extendRoutes();

  // What the law sees of the robot ahead is robot.sensing_delay old (the start state until
  // then): the last delay + 1 steps sit in a ring of preallocated slots, oldest read.
  if (sensed_gap_.empty()) {
    const auto slots = 1 + static_cast<std::size_t>(std::lround(experiment_.robot.sensing_delay / experiment_.run.step_length));
    sensed_gap_.assign(slots, Eigen::ArrayXd(ring_->size()));
    sensed_leader_speed_.assign(slots, Eigen::ArrayXd(ring_->size()));
    if (sensesStoppedAhead()) sensed_stopped_ahead_.assign(slots, Eigen::ArrayXd(ring_->size()));
  }
  const std::size_t slot = sensed_steps_ % sensed_gap_.size();
  sensed_gap_[slot] = ring_->gap();
  if (sensesStoppedAhead()) {
    distanceToStoppedAhead(*ring_, speeds_, experiment_.control.stopped_speed, lengths_, sensed_stopped_ahead_[slot]);
  }
  Eigen::ArrayXd& leader_speed = sensed_leader_speed_[slot];

  const double stopped = experiment_.control.stopped_speed;
  if (speed_change_.size() != ring_->size()) speed_change_.setZero(ring_->size());
  bool all_stopped = true;
  for (Eigen::Index i = 0; i < ring_->size(); ++i) {
    if (!ring_->present(i)) {  // not on the loop yet: at rest, no leader (the ring's gap is +inf)
      observations_.speed[i] = 0.0;
      leader_speed[i] = 0.0;
      observations_.leader[i] = -1;
      continue;
    }
    const double previous_speed = observations_.speed[i];
    const double speed = speeds_[static_cast<std::size_t>(i)];
    const double change = steps_ > 0 ? speed - previous_speed : 0.0;
    const double oscillation_step = kOscillationStep * speed_limits_[i];
    if (std::abs(speed_change_[i]) >= oscillation_step && std::abs(change + speed_change_[i]) <= 0.1 * std::abs(speed_change_[i])) {
      ++oscillating_robot_steps_;
    }
    speed_change_[i] = change;
    observations_.speed[i] = speed;
    const int leader = ring_->leader(i);
    leader_speed[i] = leader >= 0 ? speeds_[static_cast<std::size_t>(leader)] : 0.0;
    observations_.leader[i] = leader;
    if (steps_ > 0 && speed < stopped) {
      ++stopped_robot_steps_;
      ++stopped_steps_of_[static_cast<std::size_t>(i)];
      if (previous_speed >= stopped) {
        ++stop_events_;
        ++stop_events_of_[static_cast<std::size_t>(i)];
      }
    }
    all_stopped = all_stopped && speed < stopped;
  }
  standstill_steps_ = steps_ > 0 && all_stopped ? standstill_steps_ + 1 : 0;
  ++sensed_steps_;
  const std::size_t oldest = sensed_steps_ < sensed_gap_.size() ? 0 : sensed_steps_ % sensed_gap_.size();
  observations_.gap = sensed_gap_[oldest];
  if (experiment_.control.trigger == control::DamperTrigger::braking_leader) {
    // What the robot sees its leader's speed do between two senses (0 at the first).
    if (sensed_steps_ > 1) {
      observations_.leader_speed_drop = observations_.leader_speed - sensed_leader_speed_[oldest];
    } else {
      observations_.leader_speed_drop.setZero(ring_->size());
    }
  }
  observations_.leader_speed = sensed_leader_speed_[oldest];
  if (sensesStoppedAhead()) observations_.stopped_ahead = sensed_stopped_ahead_[oldest];
}

bool CircuitRun::sensesStoppedAhead() const {
  if (experiment_.control.trigger != control::DamperTrigger::stopped_ahead) return false;
  return std::any_of(groups_.begin(), groups_.end(), [](const Group& g) {
    const config::LawChoice& control = g.settings.run.control;
    return control.kind == config::LawChoice::Kind::builtin && control.law == control::Law::acc1;
  });
}

void CircuitRun::decide() {
  const bool any_law = std::any_of(groups_.begin(), groups_.end(), [](const Group& g) { return g.law != nullptr; });
  observations_.time = time();
  observations_.step_length = experiment_.run.step_length;
  if (any_law && experiment_.control.trigger == control::DamperTrigger::congested_leader && decisions_.mode.size() > 0) {
    // The modes still held are those of the last step's decisions.
    for (Eigen::Index i = 0; i < ring_->size(); ++i) {
      const int leader = ring_->leader(i);
      observations_.leader_mode[i] = leader >= 0 ? decisions_.mode[leader] : 0;
    }
  }
  decideGroups();

  const auto& p = experiment_.perturbation;
  const double t = time();
  const double dt = experiment_.run.step_length;
  if (any_law && experiment_.noise.sigma > 0.0) {
    for (Eigen::Index i = 0; i < decisions_.command.size(); ++i) {
      const double noise = noise_(noise_source_);  // drawn for every robot, so the stream never depends on modes
      if (decisions_.mode[i] == 3) {  // a law's free driving: never a vehicle SUMO drives (mode 0)
        decisions_.command[i] = std::clamp(decisions_.command[i] + noise, 0.0, speed_limits_[i]);
      }
    }
  }
  if (p.duration > 0.0 && t >= p.start && t < p.start + p.duration) {
    const Eigen::Index i = p.robot;
    decisions_.command[i] = std::max(0.0, observations_.speed[i] - braking_rates_[i] * dt);
    decisions_.mode[i] = 1;
    decisions_.damper[i] = law_driven_[static_cast<std::size_t>(i)] ? static_cast<int>(control::Damper::none) : -1;
    decisions_.stickiness[i] = 0.0;
  }
  applyBehaviour(t);
}

void CircuitRun::decideGroups() {
  const Eigen::Index n = ring_->size();
  if (decisions_.command.size() != n) decisions_.resize(n);
  for (Group& g : groups_) {
    const bool drives = g.law != nullptr && time() >= g.human_until;
    if (drives && !g.driving) {
      for (Eigen::Index i : g.members) session_->takeControl(static_cast<std::size_t>(i));
      g.driving = true;
    }
    for (Eigen::Index i : g.members) law_driven_[static_cast<std::size_t>(i)] = drives;
    if (!drives) {
      // SUMO's model decides inside SUMO's step: nothing to command (NaN leaves the vehicle to
      // it), no mode or damper; only the perturbation takes a vehicle over for a while.
      for (Eigen::Index i : g.members) {
        decisions_.command[i] = std::numeric_limits<double>::quiet_NaN();
        decisions_.mode[i] = 0;
        decisions_.damper[i] = -1;
        decisions_.stickiness[i] = 0.0;
      }
    } else if (static_cast<Eigen::Index>(g.members.size()) == n) {
      control::decideWith(*g.law, observations_, decisions_);
    } else {
      gather(observations_, g.members, g.observations);
      control::decideWith(*g.law, g.observations, g.decisions);
      scatter(g.decisions, g.members, decisions_);
    }
  }
}

// The robot behaviours are jamlab's laws' only: a vehicle SUMO drives keeps its command.
void CircuitRun::applyBehaviour(double t) {
  const bool any = std::find(law_driven_.begin(), law_driven_.end(), true) != law_driven_.end();
  if (!any) return;
  held_commands_.clear();
  for (std::size_t i = 0; i < law_driven_.size(); ++i) {
    if (law_driven_[i]) continue;
    const auto k = static_cast<Eigen::Index>(i);
    held_commands_.emplace_back(k, decisions_.command[k]);
    decisions_.command[k] = observations_.speed[k];  // a finite stand-in, restored below
  }
  behaviour_.apply(t, observations_, decisions_);
  for (const auto& [k, command] : held_commands_) decisions_.command[k] = command;
}

void CircuitRun::record() {
  if (!trajectory_) return;
  const double t = time();
  const auto& window = experiment_.output;
  if (t < window.trajectory_from - 1e-9 || t > window.trajectory_until + 1e-9) return;
  const auto& segments = experiment_.circuit.loop.segments;
  for (Eigen::Index i = 0; i < ring_->size(); ++i) {
    if (!ring_->present(i)) continue;
    const auto robot = static_cast<std::size_t>(i);
    const sumo::RobotDetail r = session_->detail(robot);
    output::TrajectoryRow row;
    row.time = t;
    row.robot = static_cast<int>(i);
    row.lap = ring_->laps(i);
    row.s = ring_->position()[i];
    row.distance = ring_->distance()[i];
    row.x = r.x;
    row.y = r.y;
    row.edge = segments[loop_->segment(robot)].id;  // SUMO's edge: the tracker follows every change it makes
    row.speed = speeds_[robot];
    row.accel = r.acceleration;
    row.mode = decisions_.mode[i];
    row.damper = decisions_.damper[i] < 0 ? std::string_view{}
                                          : control::damperName(static_cast<control::Damper>(decisions_.damper[i]));
    row.stickiness = decisions_.stickiness[i];
    row.gap = observations_.gap[i];
    row.leader = ring_->leader(i);
    row.leader_speed = observations_.leader_speed[i];
    row.command = decisions_.command[i];
    row.group = groups_[group_of_[robot]].name;
    trajectory_->write(row);
  }
}

void CircuitRun::actuate() {
  session_->command(decisions_.command.data());  // under SUMO's models, only a perturbation sends anything
  session_->step();
  ++steps_;
  collisions_ += session_->collisions();
  teleports_ += session_->teleports();
}

bool CircuitRun::finished() const {
  for (Eigen::Index i = 0; i < ring_->size(); ++i) {
    if (ring_->laps(i) < experiment_.circuit.laps) return false;
  }
  return true;
}

CircuitResults CircuitRun::results() const {
  CircuitResults r;
  const auto robots = static_cast<double>(ring_->size());
  r.steps = steps_;
  r.circulating_time = time();
  r.mean_velocity = r.circulating_time > 0.0 ? ring_->distance().sum() / (robots * r.circulating_time) : 0.0;
  r.stopped_fraction = steps_ > 0 ? static_cast<double>(stopped_robot_steps_) / (robots * static_cast<double>(steps_)) : 0.0;
  r.stop_events = stop_events_;
  r.collisions = collisions_;
  r.teleports = teleports_;
  r.oscillating_robot_steps = oscillating_robot_steps_;
  r.oscillating_fraction =
      steps_ > 0 ? static_cast<double>(oscillating_robot_steps_) / (robots * static_cast<double>(steps_)) : 0.0;
  for (const config::FleetSettings& fleet : experiment_.fleets) {
    CircuitResults::Group g;
    g.name = fleet.name;
    g.vehicles = fleet.count;
    double distance = 0.0;
    long long stopped = 0;
    g.min_laps = ring_->laps(fleet.members.front());
    g.max_laps = g.min_laps;
    for (int i : fleet.members) {
      distance += ring_->distance()[i];
      stopped += stopped_steps_of_[static_cast<std::size_t>(i)];
      g.stop_events += stop_events_of_[static_cast<std::size_t>(i)];
      g.min_laps = std::min(g.min_laps, ring_->laps(i));
      g.max_laps = std::max(g.max_laps, ring_->laps(i));
    }
    const double vehicles = static_cast<double>(fleet.count);
    g.mean_velocity = r.circulating_time > 0.0 ? distance / (vehicles * r.circulating_time) : 0.0;
    g.stopped_fraction = steps_ > 0 ? static_cast<double>(stopped) / (vehicles * static_cast<double>(steps_)) : 0.0;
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

}  // namespace jamlab::circuit
