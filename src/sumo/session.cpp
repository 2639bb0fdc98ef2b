#include "sumo/session.hpp"

#include <fmt/format.h>

#include <libsumo/libsumo.h>

#include <exception>
#include <limits>
#include <utility>

#include "common/errors.hpp"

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
      edges_(options.edges),
      commanded_(options.vehicles.size(), std::numeric_limits<double>::quiet_NaN()) {
  for (std::size_t k = 0; k < edges_.size(); ++k) edge_index_.emplace(edges_[k], static_cast<int>(k));
  guarded("load the scenario", [&] {
    // SUMO's warnings would go to the terminal whatever --log says; what they report that
    // matters (collisions, teleports) is counted through the API instead.
    libsumo::Simulation::load({"-c", options.configuration.string(), "--log", options.log.string(), "--no-step-log",
                               "true", "--duration-log.disable", "true", "--no-warnings", "true"});
  });
  open_ = true;
  step();
  const int present = guarded("count robots", [] { return libsumo::Vehicle::getIDCount(); });
  if (present != static_cast<int>(vehicles_.size())) {
    close();
    throw SimulationError(fmt::format("SUMO inserted {} of {} robots at the start (see {})", present,
                                      vehicles_.size(), options.log.string()));
  }
  guarded("take over the robots' speed", [this] {
    for (const std::string& id : vehicles_) libsumo::Vehicle::setSpeedMode(id, 0);
  });
}

Session::~Session() {
  if (open_) {
    try {
      close();
    } catch (const std::exception&) {
      // Closing during unwinding: the original error is the one to report.
    }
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
      if (speeds[i] == commanded_[i]) continue;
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

void Session::close() {
  if (!open_) return;
  open_ = false;
  guarded("close", [] { libsumo::Simulation::close(); });
}

}  // namespace jamlab::sumo
