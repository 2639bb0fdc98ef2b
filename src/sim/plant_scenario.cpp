#include "sim/plant_scenario.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.hpp"
#include "plant/geometry.hpp"
#include "scenario/sumo_files.hpp"

namespace jamlab::sim {

using plant::EdgeInfo;
using plant::plantEdges;
namespace {

namespace fs = std::filesystem;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The initial station's stop is held until we resume it: its dwell starts only once the
// robot has a task, which it is given on arrival.
constexpr double kHeldUntilResumed = 1e7;  // s
// How far before a merge robots on the other branches are taken into account [m]: more
// than d_min plus the stopping distance from the speed limit plus a step at it.
constexpr double kMergeHorizon = 30.0;
constexpr double kEps = 1e-9;

using plant::kMainLoopEdges;
using plant::kMainLoopLength;
using plant::kSideLength;

std::string placeOfStation(int station) { return fmt::format("station_{}", station); }

int edgeIndex(std::string_view id) {
  const auto& edges = plantEdges();
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (edges[k].id == id) return static_cast<int>(k);
  }
  throw SimulationError(fmt::format("edge '{}' is not part of the plant", id));
}

std::vector<std::string> allEdgeIds() {
  std::vector<std::string> ids;
  for (const auto& e : plantEdges()) ids.emplace_back(e.id);
  return ids;
}

std::vector<std::string> robotIds(int robots) {
  std::vector<std::string> ids;
  for (int i = 0; i < robots; ++i) ids.push_back(fmt::format("r{}", i));
  return ids;
}

// Robots start queued at rest behind the initial station, robot 0 standing on it.
double initialLoopPosition(const config::Experiment& e, std::size_t robot, double initial_target) {
  const double s = initial_target - static_cast<double>(robot) * (e.robot.length + e.control.min_safety_distance);
  return std::fmod(std::fmod(s, kMainLoopLength) + kMainLoopLength, kMainLoopLength);
}

// Main-lane edges from the one holding loop position s round to `top`, where the initial
// station is; a full lap if the robot starts on `top` past the station.
std::vector<std::string> routeToInitial(double s, double initial_target) {
  const auto side = static_cast<std::size_t>(s / kSideLength);
  std::vector<std::string> route;
  if (side == 0 && s <= initial_target + kEps) return {"top"};
  for (std::size_t k = side; k < std::size(kMainLoopEdges); ++k) route.emplace_back(kMainLoopEdges[k]);
  route.emplace_back("top");
  return route;
}

void writeScenarioFiles(const config::Experiment& e, const fs::path& directory, double initial_target) {
  std::error_code ec;
  fs::copy_file(e.plant.net, directory / "plant.net.xml", fs::copy_options::overwrite_existing, ec);
  if (ec) throw InputError(fmt::format("{}: plant.net: cannot copy {}: {}", e.source.string(), e.plant.net.string(), ec.message()));
  fs::copy_file(e.plant.stations, directory / "plant.add.xml", fs::copy_options::overwrite_existing, ec);
  if (ec) {
    throw InputError(fmt::format("{}: plant.stations_file: cannot copy {}: {}", e.source.string(),
                                 e.plant.stations.string(), ec.message()));
  }
  auto out = fmt::output_file((directory / "plant.rou.xml").string());
  out.print("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- Written by jamlab for experiment {}: the robots "
            "queued behind the initial station. Tasks, routes and stops are given at run time. -->\n<routes>\n",
            e.name);
  std::vector<std::string_view> type;
  out.print("{}", scenario::robotVTypes(e, type));
  for (std::size_t i = 0; i < static_cast<std::size_t>(e.robots); ++i) {
    const double s = initialLoopPosition(e, i, initial_target);
    const auto side = static_cast<std::size_t>(s / kSideLength);
    std::string edges;
    for (const auto& edge : routeToInitial(s, initial_target)) edges += (edges.empty() ? "" : " ") + edge;
    out.print("    <vehicle id=\"r{}\" type=\"{}\" depart=\"0\" departLane=\"0\" departPos=\"{:.6f}\" "
              "departSpeed=\"0\">\n        <route edges=\"{}\"/>\n    </vehicle>\n",
              i, type[i], s - kSideLength * static_cast<double>(side), edges);
  }
  out.print("</routes>\n");
}

}  // namespace

nlohmann::ordered_json PlantResults::toJson() const {
  nlohmann::ordered_json per_station = nlohmann::ordered_json::object();
  for (const auto& [name, st] : stations) {
    per_station[name] = {{"visits", st.visits},
                         {"utilisation", operation_time > 0.0 ? st.busy_time / operation_time : 0.0},
                         {"busy_time", st.busy_time},
                         {"queueing_time", st.queueing_time}};
  }
  nlohmann::ordered_json json = {{"status", "completed"},
          {"operation_time", operation_time},
          {"mean_velocity", mean_velocity},
          {"products", products},
          {"products_per_hour", products_per_hour},
          {"stop_events", stop_events},
          {"congestion_stop_events", congestion_stop_events},
          {"collisions", collisions},
          {"teleports", teleports},
          {"steps", steps},
          {"stations", per_station},
          {"units",
           {{"operation_time", "s"}, {"mean_velocity", "m/s"}, {"busy_time", "s"}, {"queueing_time", "s"},
            {"wall_time", "s"}}}};
  if (groups.empty()) return json;
  nlohmann::ordered_json by_group;
  for (const Group& g : groups) {
    by_group[g.name] = {{"vehicles", g.vehicles},       {"mean_velocity", g.mean_velocity},
                        {"products", g.products},       {"stop_events", g.stop_events},
                        {"congestion_stop_events", g.congestion_stop_events}};
  }
  json["groups"] = std::move(by_group);
  return json;
}

PlantScenario::PlantScenario(const config::Experiment& experiment)
    : experiment_(experiment),
      pool_(plant::generateTasks(experiment.plant.tasks, experiment.run.seed), experiment.plant.assignment) {}

void PlantScenario::open(const fs::path& directory, const sumo::LiveView& live_view, bool take_control) {
  const config::Experiment& experiment = experiment_;
  directory_ = directory;
  // The initial station's target is needed to place the robots before SUMO runs; the
  // stations file is read back through SUMO below and checked against it.
  const double initial_target_guess = 22.5 + experiment.robot.length / 2.0;
  writeScenarioFiles(experiment, directory, initial_target_guess);
  // The plant's net has no internal lanes either (net/plant.netccfg): SUMO skips its
  // junction-blocking check, which only runs with internal links; merges are jamlab's own.
  scenario::writeSumoConfiguration(directory / "plant.sumocfg", experiment,
                                   {"plant.net.xml", "plant.rou.xml", "plant.add.xml", "stops.xml", false});
  session_ = sumo::openSession({directory / "plant.sumocfg", directory / "sumo.log", robotIds(experiment.robots),
                                allEdgeIds(), take_control, live_view});

  for (const auto& e : plantEdges()) edge_length_.push_back(session_->laneLength(std::string(e.id)));
  std::vector<std::string> names{"initial", "discharge"};
  for (int k = 1; k <= plant::kStations; ++k) names.push_back(placeOfStation(k));
  for (const auto& name : names) {
    const sumo::StoppingPlace place = session_->stoppingPlace(name);
    places_[name] = {edgeIndex(place.edge), (place.start + place.end) / 2.0 + experiment.robot.length / 2.0};
  }
  if (std::abs(places_["initial"].target - initial_target_guess) > kEps || plantEdges()[places_["initial"].edge].id != "top") {
    throw InputError(fmt::format("{}: plant.stations_file: the initial station must sit at 22.5 m on edge top",
                                 experiment.source.string()));
  }
  for (const auto& [name, st] : places_) totals_.stations[name];

  robots_.resize(static_cast<std::size_t>(experiment.robots));
  task_records_.resize(static_cast<std::size_t>(experiment.plant.tasks.products));
  readState();
  startRobots();
}

// Each robot's first route, from the route file, ends at the initial station.
void PlantScenario::startRobots() {
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    adoptRoute(i);
    robots_[i].plan.push_back({"initial", kHeldUntilResumed});
    setNextStop(i);
  }
}

void PlantScenario::setRoute(std::size_t robot, const std::vector<std::string>& edges) {
  session_->setRoute(robot, edges);
  adoptRoute(robot);
}

// SUMO keeps the edges already driven in front of a replaced route, so the route and the
// index into it are read back rather than assumed.
void PlantScenario::adoptRoute(std::size_t robot) {
  Robot& r = robots_[robot];
  r.route.clear();
  r.route_offset.clear();
  double offset = 0.0;
  for (const auto& edge : session_->route(robot)) {
    r.route.push_back(edgeIndex(edge));
    r.route_offset.push_back(offset);
    offset += edge_length_[static_cast<std::size_t>(r.route.back())];
  }
  route_states_[robot].route_index = session_->routeIndex(robot);
}

// Hands SUMO the robot's next planned stop, on the first occurrence of its edge ahead.
void PlantScenario::setNextStop(std::size_t robot) {
  Robot& r = robots_[robot];
  r.next_place.clear();
  r.next_route_index = -1;
  if (r.plan.empty()) return;
  const PlannedStop stop = r.plan.front();
  r.plan.pop_front();
  const Place& place = places_.at(stop.place);
  const int current = route_states_[robot].route_index;
  const double here = lane_positions_[robot];
  for (int k = current; k < static_cast<int>(r.route.size()); ++k) {
    if (r.route[static_cast<std::size_t>(k)] == place.edge && (k > current || place.target >= here - kEps)) {
      r.next_route_index = k;
      break;
    }
  }
  if (r.next_route_index < 0) {
    throw SimulationError(fmt::format("robot {}: stop '{}' is not on its route ahead", robot, stop.place));
  }
  r.next_place = stop.place;
  session_->addStop(robot, stop.place, stop.duration);
}

void PlantScenario::readState() {
  session_->readMotion(lane_positions_, speeds_);
  session_->readRouteStates(route_states_);
}

void PlantScenario::sense(const StepContext&) { readState(); }

// The edge a robot is on, from its place in the route: no road-id look-up needed.
int PlantScenario::currentEdge(std::size_t robot) const {
  return robots_[robot].route.at(static_cast<std::size_t>(route_states_[robot].route_index));
}

void PlantScenario::afterStep(const StepContext& step) {
  const double time = step.time();
  const double stopped_speed = experiment_.control.stopped_speed;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    if (!session_->active(i)) continue;
    Robot& r = robots_[i];
    const bool standing_at_stop = route_states_[i].stopped;
    if (standing_at_stop && r.standing_at.empty()) {
      arrive(i, time);
    } else if (!standing_at_stop && !r.standing_at.empty()) {
      depart(i, time);
    }
    if (!session_->active(i)) continue;
    if (r.standing_at == "initial" && r.task >= 0 && r.next_place.empty() && time >= r.resume_at - kEps) {
      session_->resume(i);
      setNextStop(i);
    }
    // Stop events and queueing: standing still anywhere, or away from its stops.
    const bool standing = speeds_[i] < stopped_speed;
    if (standing && !r.was_standing) {
      ++totals_.stop_events;
      ++r.stop_events;
      if (r.standing_at.empty()) {
        ++totals_.congestion_stop_events;
        ++r.congestion_stop_events;
      }
    }
    if (standing && r.standing_at.empty() && !r.next_place.empty()) {
      totals_.stations[r.next_place].queueing_time += experiment_.run.step_length;
    }
    r.was_standing = standing;
    robot_time_ += experiment_.run.step_length;
    ++r.steps_present;
  }
}

void PlantScenario::arrive(std::size_t robot, double time) {
  Robot& r = robots_[robot];
  r.standing_at = r.next_place;
  r.arrived_at = time;
  ++totals_.stations[r.standing_at].visits;
  r.next_place.clear();
  if (r.standing_at != "initial") {
    setNextStop(robot);  // SUMO holds the current stop for its dwell, then drives on to this one
    return;
  }
  std::optional<plant::Task> task = pool_.take();
  if (!task) {
    session_->remove(robot);  // nothing left to carry: the robot leaves the plant
    return;
  }
  r.task = task->id;
  r.resume_at = time + task->initial_dwell;
  task_records_[static_cast<std::size_t>(task->id)] = {*task, robot, time, -1.0};
  setRoute(robot, plant::taskRoute(task->stations, experiment_.plant.passing_lanes));
  for (std::size_t k = 0; k < task->stations.size(); ++k) {
    r.plan.push_back({placeOfStation(task->stations[k]), task->station_dwell[k]});
  }
  r.plan.push_back({"discharge", task->discharge_dwell});
  r.plan.push_back({"initial", kHeldUntilResumed});
}

void PlantScenario::depart(std::size_t robot, double time) {
  Robot& r = robots_[robot];
  totals_.stations[r.standing_at].busy_time += time - r.arrived_at;
  if (r.standing_at == "discharge") {
    task_records_[static_cast<std::size_t>(r.task)].discharged_at = time;
    r.task = -1;
    ++r.products;
    ++products_done_;
    operation_time_ = time;
  }
  r.standing_at.clear();
}

double PlantScenario::positionOnRoute(std::size_t robot) const {
  const Robot& r = robots_[robot];
  const auto k = static_cast<std::size_t>(route_states_[robot].route_index);
  return r.route_offset.at(k) + lane_positions_[robot];
}

double PlantScenario::distanceToNextStop(std::size_t robot) const {
  const Robot& r = robots_[robot];
  if (!r.standing_at.empty()) return 0.0;
  if (r.next_place.empty()) return kInfinity;
  const Place& place = places_.at(r.next_place);
  return r.route_offset[static_cast<std::size_t>(r.next_route_index)] + place.target - positionOnRoute(robot);
}

void PlantScenario::senseLeader(std::size_t robot, double range, int& leader, double& gap) const {
  const Robot& me = robots_[robot];
  const int my_index = route_states_[robot].route_index;
  const double me_at = positionOnRoute(robot);
  const double length = experiment_.robot.length;
  leader = -1;
  gap = control::kNoLeader;
  auto consider = [&](std::size_t other, double candidate_gap) {
    if (candidate_gap > range + kEps) return;  // its back lies beyond my destination: I stop before it anyway
    if (candidate_gap < gap) {
      gap = candidate_gap;
      leader = static_cast<int>(other);
    }
  };
  for (std::size_t j = 0; j < robots_.size(); ++j) {
    if (j == robot || !session_->active(j)) continue;
    const Robot& other = robots_[j];
    const int other_edge = currentEdge(j);
    // On my route ahead: the first occurrence of its edge in front of me.
    for (int k = my_index; k < static_cast<int>(me.route.size()); ++k) {
      if (me.route[static_cast<std::size_t>(k)] != other_edge) continue;
      if (k == my_index && lane_positions_[j] <= lane_positions_[robot]) continue;
      consider(j, me.route_offset[static_cast<std::size_t>(k)] + lane_positions_[j] - length - me_at);
      break;
    }
    const int other_index = route_states_[j].route_index;
    // Just past a diverge onto another branch, its back still over the end of an edge of my
    // route: SUMO keeps it on that lane's end until the back clears the junction.
    const double overhang = length - lane_positions_[j];  // m of it still behind its edge's start
    if (overhang > 0.0 && other_index > 0) {
      const int behind = other.route[static_cast<std::size_t>(other_index - 1)];
      for (int k = my_index; k < static_cast<int>(me.route.size()); ++k) {
        if (me.route[static_cast<std::size_t>(k)] != behind) continue;
        const bool my_next_is_its_edge =
            k + 1 < static_cast<int>(me.route.size()) && me.route[static_cast<std::size_t>(k + 1)] == other_edge;
        const double back_at = me.route_offset[static_cast<std::size_t>(k)] +
                               edge_length_[static_cast<std::size_t>(behind)] - overhang;  // on my route [m]
        if (!my_next_is_its_edge && back_at > me_at) consider(j, back_at - me_at);
        break;
      }
    }
    // Coming from another branch into an edge of my route: projected by distance to the merge.
    for (int k = my_index + 1; k < static_cast<int>(me.route.size()); ++k) {
      const double my_distance = me.route_offset[static_cast<std::size_t>(k)] - me_at;
      if (my_distance > kMergeHorizon) break;
      for (int m = other_index + 1; m < static_cast<int>(other.route.size()); ++m) {
        if (other.route[static_cast<std::size_t>(m)] != me.route[static_cast<std::size_t>(k)]) continue;
        const bool same_branch = other.route[static_cast<std::size_t>(m - 1)] == me.route[static_cast<std::size_t>(k - 1)];
        const double other_distance =
            other.route_offset[static_cast<std::size_t>(m)] - (other.route_offset[static_cast<std::size_t>(other_index)] +
                                                              lane_positions_[j]);
        // Ties go to the robot on the main or passing lane; intermediate lanes yield.
        const bool i_yield = plantEdges()[static_cast<std::size_t>(me.route[static_cast<std::size_t>(k - 1)])].kind ==
                             plant::LaneKind::intermediate;
        if (!same_branch && other_distance <= kMergeHorizon &&
            (other_distance < my_distance || (other_distance == my_distance && i_yield))) {
          consider(j, my_distance - other_distance - length);
        }
        break;
      }
    }
  }
}

void PlantScenario::observe(StepContext& step) {
  control::Observations& o = step.observations;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    if (!session_->active(i)) continue;
    const auto k = static_cast<Eigen::Index>(i);
    const double destination = distanceToNextStop(i);
    int leader = -1;
    double gap = control::kNoLeader;
    senseLeader(i, destination, leader, gap);
    o.speed[k] = speeds_[i];
    o.gap[k] = gap;
    o.leader_speed[k] = leader >= 0 ? speeds_[static_cast<std::size_t>(leader)] : 0.0;
    o.destination[k] = destination;
    o.leader[k] = leader;
  }
}

Whereabouts PlantScenario::whereabouts(std::size_t i) const {
  const int edge_index = currentEdge(i);
  const EdgeInfo& edge = plantEdges()[static_cast<std::size_t>(edge_index)];
  const double length = edge_length_[static_cast<std::size_t>(edge_index)];
  return {robots_[i].products,
          std::fmod(edge.loop_start + (edge.loop_end - edge.loop_start) * lane_positions_[i] / length, kMainLoopLength),
          route_states_[i].odometer, edge.id};
}

bool PlantScenario::finished(const StepContext&) const { return products_done_ == experiment_.plant.tasks.products; }

std::string PlantScenario::shortOfGoal() const {
  return fmt::format("{} of {} products discharged", products_done_, experiment_.plant.tasks.products);
}

Progress PlantScenario::progress(const StepContext& step) const {
  const int products = experiment_.plant.tasks.products;
  return {step.time(), static_cast<double>(products_done_) / products,
          fmt::format("products {} of {}", products_done_, products), 0.0};
}

void PlantScenario::finish(const StepContext&) {
  auto out = fmt::output_file((directory_ / "tasks.csv").string());
  out.print("task,robot,stations,station_dwells,discharge_dwell,initial_dwell,assigned_at,discharged_at\n");
  for (const TaskRecord& record : task_records_) {
    std::string stations, dwells;
    for (std::size_t k = 0; k < record.task.stations.size(); ++k) {
      stations += fmt::format("{}{}", k ? " " : "", record.task.stations[k]);
      dwells += fmt::format("{}{:.3f}", k ? " " : "", record.task.station_dwell[k]);
    }
    out.print("{},{},{},{},{:.3f},{:.3f},{:.2f},{:.2f}\n", record.task.id, record.robot, stations, dwells,
              record.task.discharge_dwell, record.task.initial_dwell, record.assigned_at, record.discharged_at);
  }
  out.close();
  session_->close();
}

PlantResults PlantScenario::plantResults(const StepContext& step) const {
  PlantResults r = totals_;
  r.steps = step.steps;
  r.collisions = step.collisions;
  r.teleports = step.teleports;
  r.products = products_done_;
  r.operation_time = operation_time_;
  r.products_per_hour = operation_time_ > 0.0 ? products_done_ / (operation_time_ / 3600.0) : 0.0;
  double distance = 0.0;
  for (std::size_t i = 0; i < robots_.size(); ++i) distance += route_states_[i].odometer;
  r.mean_velocity = robot_time_ > 0.0 ? distance / robot_time_ : 0.0;
  for (std::size_t k = 0; k < experiment_.fleets.size(); ++k) {
    PlantResults::Group g;
    g.name = experiment_.fleets[k].name;
    g.vehicles = experiment_.fleets[k].count;
    double group_distance = 0.0;
    long long steps_present = 0;
    for (int member : experiment_.fleet_members[k]) {
      const auto i = static_cast<std::size_t>(member);
      group_distance += route_states_[i].odometer;
      steps_present += robots_[i].steps_present;
      g.products += robots_[i].products;
      g.stop_events += robots_[i].stop_events;
      g.congestion_stop_events += robots_[i].congestion_stop_events;
    }
    const double time_present = static_cast<double>(steps_present) * experiment_.run.step_length;  // s
    g.mean_velocity = time_present > 0.0 ? group_distance / time_present : 0.0;
    r.groups.push_back(std::move(g));
  }
  return r;
}

}  // namespace jamlab::sim
