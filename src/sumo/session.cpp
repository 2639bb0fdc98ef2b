#include "sumo/session.hpp"

#include <fmt/format.h>

#include <libsumo/libsumo.h>

#include <cstdlib>
#include <exception>
#include <limits>
#include <utility>

#include "common/errors.hpp"

#ifndef JAMLAB_SUMO_HOME
#error "JAMLAB_SUMO_HOME must name SUMO's data directory"
#endif

namespace jamlab::sumo {
namespace {

// Runs a call into SUMO and turns whatever it throws into a SimulationError.
template <class Call>
auto guarded(std::string_view what, Call&& call) {
  try {
    return std::forward<Call>(call)();
  } catch (const std::exception& error) {
    throw SimulationError(fmt::format("SUMO failed to {}: {}", what, error.what()));
  }
}

}  // namespace

Session::Session(const SessionOptions& options)
    : vehicles_(options.vehicles),
      active_(options.vehicles.size(), true),
      edges_(options.edges),
      commanded_(options.vehicles.size(), std::numeric_limits<double>::quiet_NaN()) {
  for (std::size_t k = 0; k < edges_.size(); ++k) edge_index_.emplace(edges_[k], static_cast<int>(k));
  // SUMO finds its XML schemas (for the network check below) under SUMO_HOME; without it
  // it would try to fetch them from the web. Default to the installation CMake found.
  setenv("SUMO_HOME", JAMLAB_SUMO_HOME, 0);
  try {
    // SUMO's warnings would go to the terminal whatever --log says; what they report that
    // matters (collisions, teleports) is counted through the API instead. The network is
    // checked against its schema (netconvert declares it; SUMO has it locally) because
    // SUMO 1.15 crashes on some malformed networks it would otherwise half-load.
    libsumo::Simulation::load({"-c", options.configuration.string(), "--log", options.log.string(), "--no-step-log",
                               "true", "--duration-log.disable", "true", "--no-warnings", "true",
                               "--xml-validation.net", "auto"});
  } catch (const std::exception& error) {
    throw LoadError(error.what());
  }
  open_ = true;
  // No destructor runs for a constructor that throws, so SUMO is closed here on the way out.
  try {
    step();
    const int present = guarded("count robots", [] { return libsumo::Vehicle::getIDCount(); });
    if (present != static_cast<int>(vehicles_.size())) {
      throw SimulationError(fmt::format("SUMO inserted {} of {} robots at the start (see {})", present,
                                        vehicles_.size(), options.log.string()));
    }
    if (options.take_control) {
      guarded("take over the robots' speed", [this] {
        for (const std::string& id : vehicles_) libsumo::Vehicle::setSpeedMode(id, 0);
      });
    }
  } catch (const SimulationError&) {
    closeQuietly();
    throw;
  }
}

Session::~Session() { closeQuietly(); }

void Session::closeQuietly() noexcept {
  try {
    close();
  } catch (const std::exception&) {
    // Closing while unwinding from an error: that error is the one to report.
  }
}

std::string Session::version() {
  return guarded("report its version", [] { return libsumo::Simulation::getVersion().second; });
}

double Session::time() const {
  return guarded("report the time", [] { return libsumo::Simulation::getTime(); });
}

double Session::edgeLength(int edge) const {
  return guarded("report an edge length",
                 [&] { return libsumo::Lane::getLength(edges_.at(static_cast<std::size_t>(edge)) + "_0"); });
}

void Session::readMotion(std::vector<double>& lane_positions, std::vector<double>& speeds) const {
  lane_positions.resize(vehicles_.size());
  speeds.resize(vehicles_.size());
  guarded("read the robots", [&] {
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
      if (!active_[i]) continue;
      lane_positions[i] = libsumo::Vehicle::getLanePosition(vehicles_[i]);
      speeds[i] = libsumo::Vehicle::getSpeed(vehicles_[i]);
    }
  });
}

RobotPlace Session::place(std::size_t robot) const {
  return guarded("locate a robot", [&] {
    const std::string& id = vehicles_.at(robot);
    RobotPlace r;
    const auto edge = edge_index_.find(libsumo::Vehicle::getRoadID(id));
    r.edge = edge == edge_index_.end() ? -1 : edge->second;
    r.lane_position = libsumo::Vehicle::getLanePosition(id);
    return r;
  });
}

RobotDetail Session::detail(std::size_t robot) const {
  return guarded("read a robot's details", [&] {
    const std::string& id = vehicles_.at(robot);
    const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition(id);
    return RobotDetail{libsumo::Vehicle::getAcceleration(id), p.x, p.y};
  });
}

void Session::command(const double* speeds) {
  guarded("set the robots' speeds", [&] {
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
      if (!active_[i] || speeds[i] == commanded_[i]) continue;
      libsumo::Vehicle::setSpeed(vehicles_[i], speeds[i]);
      commanded_[i] = speeds[i];
    }
  });
}

void Session::step() {
  guarded("advance the simulation", [] { libsumo::Simulation::step(); });
}

int Session::collisions() const {
  return guarded("count collisions", [] { return static_cast<int>(libsumo::Simulation::getCollisions().size()); });
}

int Session::teleports() const {
  return guarded("count teleports", [] { return libsumo::Simulation::getStartingTeleportNumber(); });
}

double Session::odometer(std::size_t robot) const {
  return guarded("read an odometer", [&] { return libsumo::Vehicle::getDistance(vehicles_.at(robot)); });
}

void Session::readRouteStates(std::vector<RouteState>& states) const {
  states.resize(vehicles_.size());
  guarded("read the robots' routes", [&] {
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
      if (!active_[i]) continue;
      const std::string& id = vehicles_[i];
      states[i].route_index = libsumo::Vehicle::getRouteIndex(id);
      states[i].stopped = (libsumo::Vehicle::getStopState(id) & 1) != 0;
      states[i].odometer = libsumo::Vehicle::getDistance(id);
    }
  });
}

StoppingPlace Session::stoppingPlace(const std::string& id) const {
  return guarded(fmt::format("find the stopping place '{}'", id), [&] {
    const std::string lane = libsumo::BusStop::getLaneID(id);
    return StoppingPlace{lane.substr(0, lane.rfind('_')), libsumo::BusStop::getStartPos(id),
                         libsumo::BusStop::getEndPos(id)};
  });
}

double Session::laneLength(const std::string& edge) const {
  return guarded(fmt::format("report the length of edge '{}'", edge), [&] { return libsumo::Lane::getLength(edge + "_0"); });
}

void Session::setRoute(std::size_t robot, const std::vector<std::string>& edges) {
  guarded(fmt::format("route robot {}", robot), [&] { libsumo::Vehicle::setRoute(vehicles_.at(robot), edges); });
}

std::vector<std::string> Session::route(std::size_t robot) const {
  return guarded(fmt::format("report robot {}'s route", robot), [&] { return libsumo::Vehicle::getRoute(vehicles_.at(robot)); });
}

int Session::routeIndex(std::size_t robot) const {
  return guarded(fmt::format("report robot {}'s route index", robot),
                 [&] { return libsumo::Vehicle::getRouteIndex(vehicles_.at(robot)); });
}

void Session::addStop(std::size_t robot, const std::string& stopping_place, double duration) {
  guarded(fmt::format("add a stop at '{}' for robot {}", stopping_place, robot), [&] {
    const double end = libsumo::BusStop::getEndPos(stopping_place);
    libsumo::Vehicle::setStop(vehicles_.at(robot), stopping_place, end, 0, duration, libsumo::STOP_BUS_STOP);
  });
}

void Session::resume(std::size_t robot) {
  guarded(fmt::format("resume robot {}", robot), [&] { libsumo::Vehicle::resume(vehicles_.at(robot)); });
}

void Session::remove(std::size_t robot) {
  guarded(fmt::format("remove robot {}", robot), [&] { libsumo::Vehicle::remove(vehicles_.at(robot)); });
  active_[robot] = false;
}

void Session::close() {
  if (!open_) return;
  open_ = false;
  guarded("close", [] { libsumo::Simulation::close(); });
}

}  // namespace jamlab::sumo
